//! Rapier's own contact response is switched off: with contact laws of zero stiffness (and
//! e = 1, so zero damping, and no tangential law) nothing acts between overlapping bodies,
//! so whatever Rapier's impulse solver or position correction would add shows up directly
//! as a change of velocity.
//!
//! The time step is arbitrary here (no contact force to resolve); it is chosen so that a
//! body moves a small fraction of its radius per step and the overlap lasts many steps.

mod common;

use common::*;
use mixdem::math::Vec3;
use mixdem::model::*;

const R: f64 = 0.005;
const RHO: f64 = 2500.0;

fn zero_linear() -> ContactLaws {
    laws(
        NormalLawKind::Linear { stiffness_n_m: 0.0 },
        TangentialLawKind::None,
        true,
    )
}

/// Two grains on a head-on course along x (±0.5 m/s, no gravity) pass through each other:
/// the velocities after the crossing equal the initial ones to 1e-12 relative (there is no
/// force at all, so only rounding could change them; a solver impulse would reverse or
/// stop them), and they end on the far side of each other. The overlap is seen by the
/// broad phase (it reports the pair) throughout the crossing, which is asserted too.
#[test]
fn grains_pass_through_each_other_unchanged() {
    let v = 0.5;
    let dt = 1e-4; // 50 µm per step each, 1% of R: the overlap lasts 4R/(2v dt) = 200 steps
    let mut g = GrainSet::default();
    g.push(
        R,
        0,
        0,
        Vec3::new(-2.0 * R, 1e-4, 0.0),
        Vec3::new(v, 0.0, 0.0),
    );
    g.push(
        R,
        0,
        0,
        Vec3::new(2.0 * R, -1e-4, 0.0),
        Vec3::new(-v, 0.0, 0.0),
    );
    let mats = vec![material("m", 1e7, 0.3, RHO, 1.0, 0.0, 0.0)];
    let md = model(mats, zero_linear(), g, vec![], Vec3::ZERO);
    let mut sim = rapier_sim(&md, dt);
    let v0 = sim.state.v.clone();
    let mut overlapping_steps = 0;
    for _ in 0..800 {
        sim.step();
        overlapping_steps += sim.stats().grain_contacts;
        for (i, v_start) in v0.iter().enumerate() {
            let dv = (sim.state.v[i] - *v_start).length() / v_start.length();
            assert!(
                dv <= 1e-12,
                "step {}: grain {i} velocity {} vs {}",
                sim.state.step,
                sim.state.v[i],
                v_start
            );
            assert!(
                sim.state.w[i] == Vec3::ZERO,
                "grain {i} spins: {}",
                sim.state.w[i]
            );
        }
    }
    // 800 steps × 50 µm = 4 cm each: they started 2 cm apart, so they crossed
    assert!(
        sim.state.x[0].x > sim.state.x[1].x + 2.0 * R,
        "{:?}",
        sim.state.x
    );
    // they overlapped (distance < 2R) for 4R/(2v dt) = 200 steps (±1 for the step phase),
    // and our contact code was handed the pair in each of them
    println!("overlapping steps: {overlapping_steps}");
    assert!(
        overlapping_steps >= 198,
        "pair seen overlapping in {overlapping_steps} steps"
    );
}

/// A grain falls from rest onto the plane z = 0 whose material pair has zero stiffness:
/// it falls through (z < −R at the end) in free fall, v_z = −g t to 1e-9 relative at every
/// step (velocity Verlet is exact for constant acceleration up to rounding, ~1e-15;
/// 1e-9 still catches any impulse), x and y untouched. Two ways to zero stiffness: the
/// linear law with k = 0, and Hertz–Mindlin with a floor of E = 0 (E* = G* = 0).
#[test]
fn grain_falls_through_a_zero_stiffness_floor() {
    let g0 = 9.81;
    let hertz_zero = || {
        let mut l = laws(
            NormalLawKind::HertzMindlin,
            TangentialLawKind::Mindlin,
            true,
        );
        l.friction = FrictionMode::SlipSpeed { epsilon_m_s: 1e-4 };
        l
    };
    let cases: [(&str, ContactLaws, f64); 2] = [
        ("linear k = 0", zero_linear(), 1e7),
        ("Hertz, floor E = 0", hertz_zero(), 0.0),
    ];
    for (name, l, floor_young) in cases {
        let dt = 1e-4;
        let mut g = GrainSet::default();
        let z0 = 1.5 * R;
        g.push(R, 0, 0, Vec3::new(0.0, 0.0, z0), Vec3::ZERO);
        let mats = vec![
            material("grain", 1e7, 0.3, RHO, 1.0, 0.5, 0.5),
            material("floor", floor_young, 0.3, RHO, 1.0, 0.5, 0.5),
        ];
        let md = model(
            mats,
            l,
            g,
            vec![plane(Vec3::ZERO, Vec3::Z, 1)],
            Vec3::new(0.0, 0.0, -g0),
        );
        let mut sim = rapier_sim(&md, dt);
        let mut contact_steps = 0;
        // free fall to z0 − ½ g t² < −2R takes t = √(2 (z0 + 2R)/g) ≈ 0.060 s: run 0.08 s
        for _ in 0..800 {
            sim.step();
            let t = sim.state.time;
            contact_steps += sim.stats().wall_contacts;
            let vz_ref = -g0 * t;
            let v = sim.state.v[0];
            assert!(
                ((v.z - vz_ref) / vz_ref).abs() <= 1e-9,
                "{name}, t = {t}: v_z = {} vs {vz_ref}",
                v.z
            );
            assert!(
                v.x == 0.0 && v.y == 0.0 && sim.state.w[0] == Vec3::ZERO,
                "{name}: v = {v}"
            );
            let z_ref = z0 - 0.5 * g0 * t * t;
            assert!(
                (sim.state.x[0].z - z_ref).abs() <= 1e-9 * z_ref.abs().max(R),
                "{name}, t = {t}: z"
            );
        }
        println!(
            "{name}: z = {:.4} R after {} s, {contact_steps} steps in contact",
            sim.state.x[0].z / R,
            sim.state.time
        );
        assert!(sim.state.x[0].z < -R, "{name}: z = {}", sim.state.x[0].z);
        // the plane is a half-space wall, so the grain counts as in (zero-force) contact from
        // z < R on: the law was evaluated, and gave nothing
        assert!(contact_steps > 10, "{name}: {contact_steps} contact steps");
    }
}
