//! Torque-free motion of an asymmetric clump: energy and |L| kept, the intermediate axis
//! unstable; and the rigid placement of the spheres.

use super::*;
use crate::experiments::build;
use crate::math::Quat;
use crate::model::{ClumpTemplate, GrainSet, NormalLawKind, TangentialLawKind};

/// An asymmetric clump (three unequal spheres, not in a line) spinning at `spin`, alone,
/// no gravity: its state and integrator.
fn lone_clump(spin_body: impl Fn(&Clumps) -> Vec3) -> (GrainState, VelocityVerlet) {
    let spheres = vec![
        (Vec3::new(0.0, 0.0, 0.0), 0.004),
        (Vec3::new(0.006, 0.0, 0.0), 0.003),
        (Vec3::new(0.001, 0.005, 0.001), 0.0025),
    ];
    let mut g = GrainSet::default();
    g.clumps
        .templates
        .push(ClumpTemplate::new("a", spheres).unwrap());
    let q = Quat::from_axis_angle(Vec3::new(0.3, -0.5, 0.8).normalize(), 1.1);
    g.push_clump(
        0,
        0,
        0,
        Vec3::new(0.1, 0.2, 0.3),
        q,
        Vec3::new(0.01, 0.0, 0.0),
        Vec3::ZERO,
    );
    let laws = build::laws(NormalLawKind::Hertz, TangentialLawKind::Mindlin, true);
    let m = build::material("m", 1e7, 0.3, 2500.0, 0.5, 0.5, 0.5);
    let model = build::model(vec![m], laws, g, Vec::new(), Vec3::ZERO);
    let mut s = GrainState::new(&model);
    let w = spin_body(&s.clumps);
    let l = s.clumps.q[0] * (s.clumps.moments[0] * (s.clumps.q[0].inverse() * w));
    s.clumps.l[0] = l;
    let integ = VelocityVerlet {
        dt: 2e-5,
        gravity: Vec3::ZERO,
        track_orientation: true,
        rotation: true,
    };
    (s, integ)
}

fn step(s: &mut GrainState, integ: &VelocityVerlet) {
    // no contacts: the forces stay zero
    integ.kick_drift(s);
    integ.kick(s);
}

/// A torque-free asymmetric clump keeps its energy and |L| within 1e-6 relative over
/// 10⁴ steps (the limit). It spins at 60 rad/s about a general axis, dt = 2e-5 s
/// (ω dt = 1.2e-3, a DEM step's size): the splitting's energy error is O((ω dt)²) and
/// bounded, |L| is kept to rounding.
#[test]
fn torque_free_clump_keeps_energy_and_angular_momentum() {
    let (mut s, integ) = lone_clump(|cl| cl.q[0] * Vec3::new(20.0, -35.0, 45.0));
    let (e0, l0) = (s.ke_rot(), s.clumps.l[0].length());
    let (mut de, mut dl) = (0.0f64, 0.0f64);
    let x0 = s.clumps.x[0];
    for _ in 0..10_000 {
        step(&mut s, &integ);
        de = de.max((s.ke_rot() - e0).abs() / e0);
        dl = dl.max((s.clumps.l[0].length() - l0).abs() / l0);
    }
    eprintln!("max |dE/E| = {de:.3e}, max |d|L|/|L|| = {dl:.3e}");
    assert!(de < 1e-6, "energy drifted by {de:e}");
    assert!(dl < 1e-6, "|L| drifted by {dl:e}");
    // it turned a lot: 10⁴ steps of 1.2e-3 rad
    assert!((s.clumps.x[0] - x0 - Vec3::new(0.2, 0.0, 0.0) * 0.01).length() < 1e-12);
    // the spheres follow the body rigidly, with its velocity field
    let cl = &s.clumps;
    let w = cl.omega(0, cl.l[0]);
    for k in cl.members(0) {
        let r = cl.q[0] * cl.offset[k];
        assert!((s.x[k] - cl.x[0] - r).length() < 1e-15);
        assert!((s.v[k] - (cl.v[0] + w.cross(r))).length() < 1e-12);
    }
}

/// Spin about the intermediate principal axis is unstable (the tennis-racket theorem): a
/// spin of 30 rad/s with a 1e-4 perturbation turns over within 2 s, while the same
/// perturbation about the smallest and largest axes stays bounded: 1 − cos of the angle
/// to the axis, of order (1e-4)² = 1e-8 times the moments' ratios, stays below 1e-6.
#[test]
fn intermediate_axis_spin_is_unstable() {
    let (w, eps) = (30.0, 1e-4);
    let mut worst = [0.0f64; 3];
    for axis in 0..3 {
        let spin = move |_: &Clumps| {
            let mut b = Vec3::splat(eps * w);
            b[axis] = w;
            b
        };
        let (mut s, integ) = lone_clump(move |cl| cl.q[0] * spin(cl));
        for _ in 0..100_000 {
            step(&mut s, &integ);
            let cl = &s.clumps;
            let body = cl.q[0].inverse() * cl.omega(0, cl.l[0]);
            let off = 1.0 - (body[axis] / body.length()).abs();
            worst[axis] = worst[axis].max(off);
        }
    }
    eprintln!("largest departure from the spin axis: {worst:?}");
    assert!(worst[0] < 1e-6 && worst[2] < 1e-6, "{worst:?}");
    assert!(
        worst[1] > 0.5,
        "intermediate-axis spin stayed put: {worst:?}"
    );
}

/// The step is second order: the error of a torque-free clump's orientation after 0.1 s
/// (against a run with dt/32) falls by 4 (allowed 3.5–4.5: the next order's share) per
/// halving of dt, from dt = 2e-4 s (ω dt = 0.012).
#[test]
fn the_rotation_step_is_second_order() {
    let spin = |cl: &Clumps| cl.q[0] * Vec3::new(20.0, -35.0, 45.0);
    let run = |dt: f64| {
        let (mut s, mut integ) = lone_clump(spin);
        integ.dt = dt;
        for _ in 0..(0.1 / dt).round() as u64 {
            step(&mut s, &integ);
        }
        s.clumps.q[0]
    };
    let reference = run(2e-4 / 32.0);
    let err = |dt: f64| {
        let q = run(dt);
        // the angle of the rotation between the two orientations
        2.0 * (q.inverse() * reference).xyz().length()
    };
    let errors: Vec<f64> = [2e-4, 1e-4, 5e-5].into_iter().map(err).collect();
    eprintln!("orientation errors: {errors:?}");
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!(
            (3.5..4.5).contains(&ratio),
            "error ratio {ratio}: {errors:?}"
        );
    }
}
