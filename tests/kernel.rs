//! The reference kernel against the Rapier backend, and its thread-count determinism.

mod common;

use common::*;

fn bits(v: &[mixdem::math::Vec3]) -> Vec<[u64; 3]> {
    v.iter()
        .map(|p| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()])
        .collect()
}

/// Kernel results are bit-identical for 1, 2 and 3 threads: every grain receives its
/// wall, second-grain and own pair terms in entry order, whatever the chunking.
#[test]
fn kernel_is_bit_identical_for_any_thread_count() {
    let m = small_bed(12, 6, 0.01, 0.3, 5);
    let dt = auto_dt(&m);
    let mut a = kernel_sim(&m, dt, 1);
    // 2 and 3 threads: different chunkings of the parallel path (4 chunks per thread)
    let mut others = [kernel_sim(&m, dt, 2), kernel_sim(&m, dt, 3)];
    for _ in 0..1500 {
        a.step();
        others.iter_mut().for_each(|b| b.step());
    }
    assert!(
        a.stats().grain_contacts > 300,
        "the bed must be in contact: {:?}",
        a.stats()
    );
    for b in &others {
        assert_eq!(bits(&a.state.x), bits(&b.state.x));
        assert_eq!(bits(&a.state.v), bits(&b.state.v));
        assert_eq!(bits(&a.state.w), bits(&b.state.w));
        assert_eq!(a.stats(), b.stats());
    }
}

/// Kernel and Rapier backends find the same contacts and give the same trajectories over
/// the first 100 steps: RMS difference below 1e-6 grain diameters (they differ only in
/// the order forces are summed, i.e. round-off, which chaos amplifies later).
#[test]
fn kernel_matches_rapier_over_100_steps() {
    let d = 0.01;
    let m = small_bed(10, 5, d, 0.3, 9);
    let dt = auto_dt(&m);
    let mut a = kernel_sim(&m, dt, 2);
    let mut b = rapier_sim(&m, dt);
    let mut max_rms: f64 = 0.0;
    for _ in 0..100 {
        a.step();
        b.step();
        assert_eq!(a.stats().grain_contacts, b.stats().grain_contacts);
        assert_eq!(a.stats().wall_contacts, b.stats().wall_contacts);
        let n = a.state.len() as f64;
        let ms: f64 = a
            .state
            .x
            .iter()
            .zip(&b.state.x)
            .map(|(p, q)| (*p - *q).length_squared())
            .sum::<f64>()
            / n;
        max_rms = max_rms.max(ms.sqrt() / d);
    }
    assert!(a.stats().grain_contacts > 50, "{:?}", a.stats());
    assert!(max_rms < 1e-6, "RMS deviation {max_rms} d");
}

/// A single contact is summed the same way on both backends: impacts agree to the bit.
#[test]
fn impact_is_identical_on_both_backends() {
    use mixdem::experiments::cases::impact;
    use mixdem::model::{NormalLawKind, TangentialLawKind};
    use mixdem::run::BackendKind;
    let mats = || vec![material("m", 380e9, 0.23, 4000.0, 0.5, 0.0, 0.0), rigid()];
    let l = || laws(NormalLawKind::HertzMindlin, TangentialLawKind::None, true);
    let a = impact(
        mats(),
        l(),
        0.0025,
        3.9,
        true,
        6.11e-6 / 50.0,
        BackendKind::Rapier,
    );
    let b = impact(
        mats(),
        l(),
        0.0025,
        3.9,
        true,
        6.11e-6 / 50.0,
        BackendKind::Kernel,
    );
    assert_eq!(a.e.to_bits(), b.e.to_bits());
    assert_eq!(a.f_max.to_bits(), b.f_max.to_bits());
}

/// A rotating drum drags a grain resting at its bottom into spin until its contact point
/// moves with the wall: ω_grain = ω_drum R / r (no slip), on both backends. Checks that
/// the wall's velocity enters the tangential force. Tolerance 1%: the average over a whole
/// number of rocking periods leaves a residue of the decaying oscillation.
#[test]
fn rotating_drum_spins_a_grain_up_to_no_slip() {
    use mixdem::math::Vec3;
    use mixdem::model::{GrainSet, NormalLawKind, TangentialLawKind, Wall, WallShape};
    use mixdem::run::BackendKind;
    let (radius, r, omega) = (0.05, 0.005, 0.5);
    let mats = vec![
        material("glass", 1e7, 0.3, 2500.0, 0.5, 0.5, 0.5),
        material("steel", 2e11, 0.3, 7800.0, 0.5, 0.5, 0.5),
    ];
    let mut g = GrainSet::default();
    let delta = 2e-6;
    g.push(
        r,
        0,
        0,
        Vec3::new(0.0, 0.01, -(radius - r + delta)),
        Vec3::ZERO,
    );
    let drum = Wall {
        name: "drum".into(),
        material: 1,
        shape: WallShape::Cylinder {
            base: Vec3::ZERO,
            axis: Vec3::Y,
            radius_m: radius,
            height_m: 0.02,
            bottom: false,
            orifice_radius_m: 0.0,
            angular_velocity_rad_s: omega,
        },
    };
    let m = model(
        mats,
        laws(
            NormalLawKind::HertzMindlin,
            TangentialLawKind::Mindlin,
            true,
        ),
        g,
        vec![drum],
        Vec3::new(0.0, 0.0, -9.81),
    );
    for b in [BackendKind::Rapier, BackendKind::Kernel] {
        let mut s = mixdem::experiments::build::sim(&m, b, auto_dt(&m), Some(1), None);
        // the grain also rocks like a pendulum about the bottom (period
        // 2π√(7(R−r)/(5g)) ≈ 0.5 s, lightly damped): average ω over four periods
        let (mut sum, mut n) = (0.0, 0usize);
        while s.state.time < 2.5 {
            s.step();
            if s.state.time > 0.5 {
                sum += s.state.w[0].y;
                n += 1;
            }
        }
        let expect = omega * radius / r;
        let got = sum / n as f64;
        assert!(
            (got - expect).abs() / expect < 0.01,
            "{b:?}: ω_y = {got} vs {expect}"
        );
    }
}
