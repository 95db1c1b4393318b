//! The reference kernel against the Rapier backend, and its thread-count determinism.

mod common;

use common::*;

fn bits(v: &[mixdem::math::Vec3]) -> Vec<[u64; 3]> {
    v.iter().map(|p| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()]).collect()
}

/// Kernel results are bit-identical for 1 and 2 threads: every pair is evaluated into its
/// own entry and every grain sums its entries in a fixed order.
#[test]
fn kernel_is_bit_identical_for_any_thread_count() {
    let m = small_bed(12, 6, 0.01, 0.3, 5);
    let dt = auto_dt(&m);
    let mut a = kernel_sim(&m, dt, 1);
    let mut b = kernel_sim(&m, dt, 2);
    for _ in 0..1500 {
        a.step();
        b.step();
    }
    assert!(a.stats().grain_contacts > 300, "the bed must be in contact: {:?}", a.stats());
    assert_eq!(bits(&a.state.x), bits(&b.state.x));
    assert_eq!(bits(&a.state.v), bits(&b.state.v));
    assert_eq!(bits(&a.state.w), bits(&b.state.w));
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
        let ms: f64 = a.state.x.iter().zip(&b.state.x).map(|(p, q)| (*p - *q).length_squared()).sum::<f64>() / n;
        max_rms = max_rms.max(ms.sqrt() / d);
    }
    assert!(a.stats().grain_contacts > 50, "{:?}", a.stats());
    assert!(max_rms < 1e-6, "RMS deviation {max_rms} d");
}
