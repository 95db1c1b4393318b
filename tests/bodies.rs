//! Bodies moved by the grains: momentum exchanged without loss, the body world's joints
//! and motors, and scenes without bodies unchanged.

use std::path::Path;

use mixdem::experiments::build::sim;
use mixdem::math::Vec3;
use mixdem::model::Model;
use mixdem::run::BackendKind;
use mixdem::run::simulation::Simulation;
use mixdem::scenario::load_str;

/// A free steel ball (r = 20 mm) at rest in zero gravity, hit off-centre by a jet of 24
/// glass grains (d = 4 mm) at 2 m/s, with friction (so it spins).
fn jet() -> Model {
    let mut grains = Vec::new();
    for k in 0..24 {
        let x = -0.03 - 0.006 * k as f64;
        let (y, z) = (
            0.008 + 0.0007 * (k % 5) as f64,
            -0.004 + 0.0009 * (k % 7) as f64,
        );
        grains.push(format!(
            r#"{{"position_m": [{x}, {y}, {z}], "diameter_m": 0.004, "velocity_m_s": [2, 0.05, 0]}}"#
        ));
    }
    let text = format!(
        r#"{{
  "version": 1, "name": "jet", "gravity_m_s2": [0, 0, 0],
  "materials": [
    {{"name": "glass", "young_pa": 1e8, "poisson": 0.25, "density_kg_m3": 2500,
      "restitution": 0.7, "mu_static": 0.5}},
    {{"name": "steel", "young_pa": 2e8, "poisson": 0.3, "density_kg_m3": 7800,
      "restitution": 0.7, "mu_static": 0.4}}
  ],
  "grains": [{{"explicit": [{}], "material": "glass"}}],
  "walls": [{{"name": "ball", "material": "steel",
    "mesh": {{"generate": {{"kind": "ball", "params": {{"radius_m": 0.02, "segments": 24}}}}}},
    "dynamics": {{"kind": "free", "gravity": false}}}}],
  "run": {{"duration_s": 0.1, "expected_speed_m_s": 3}}
}}"#,
        grains.join(",")
    );
    load_str(&text, Path::new("jet.json")).unwrap()
}

/// Linear and angular momentum (about the origin) of the grains and the bodies.
fn momentum(s: &Simulation) -> (Vec3, Vec3) {
    let g = &s.state;
    let (mut p, mut h) = (Vec3::ZERO, Vec3::ZERO);
    for i in 0..g.len() {
        p += g.mass[i] * g.v[i];
        h += g.x[i].cross(g.mass[i] * g.v[i]) + g.inertia[i] * g.w[i];
    }
    let (pb, hb) = s
        .bodies
        .as_ref()
        .map_or((Vec3::ZERO, Vec3::ZERO), |b| b.momentum());
    (p + pb, h + hb)
}

#[test]
fn a_free_body_hit_by_a_jet_takes_what_the_grains_lose_to_1e9() {
    let m = jet();
    let dt = 2e-6;
    for backend in [BackendKind::Kernel, BackendKind::Rapier] {
        let mut s = sim(&m, backend, dt, Some(1), None);
        let (p0, h0) = momentum(&s);
        // the jet reaches the ball by 4 ms, the last grain leaves it by about 0.08 s
        let mut touched = 0;
        for _ in 0..40_000 {
            s.step();
            touched += usize::from(s.stats().wall_contacts > 0);
        }
        assert_eq!(
            s.stats().wall_contacts,
            0,
            "{backend:?}: contacts at the end"
        );
        assert!(
            touched > 1000,
            "{backend:?}: the jet hit the ball in {touched} steps"
        );
        let (p1, h1) = momentum(&s);
        let (_, bp) = (0, s.bodies.as_ref().unwrap().momentum().0);
        // the ball took a good part of the jet's momentum
        assert!(bp.x > 0.2 * p0.x, "{backend:?}: ball {bp}, jet {p0}");
        let dp = (p1 - p0).length() / p0.length();
        let dh = (h1 - h0).length() / h0.length();
        eprintln!("{backend:?}: momentum {dp:e}, angular {dh:e}, ball {bp}");
        assert!(dp < 1e-9 && dh < 1e-9, "{backend:?}: {dp:e} {dh:e}");
    }
}
