//! The engine's spatial order (`backend::engine::order`): grains listed in any order are
//! sorted into the engine's slots every 1,000 evaluations, and the results stay
//! bit-identical for any number of threads and across a resume; everything the caller
//! sees stays by id.

mod common;

use common::*;
use mixdem::math::{Rng, Vec3};
use mixdem::model::Model;
use mixdem::run::{BackendKind, Simulation};

fn bits(v: &[Vec3]) -> Vec<[u64; 3]> {
    v.iter()
        .map(|p| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()])
        .collect()
}

fn assert_same(a: &Simulation, b: &Simulation, what: &str) {
    assert_eq!(bits(&a.state.x), bits(&b.state.x), "{what}: positions");
    assert_eq!(bits(&a.state.v), bits(&b.state.v), "{what}: velocities");
    assert_eq!(bits(&a.state.w), bits(&b.state.w), "{what}: spins");
    assert_eq!(a.stats(), b.stats(), "{what}: counters");
}

/// `m` with its grains listed in a random order (every per-grain field moved together).
fn shuffled(m: &Model, seed: u64) -> Model {
    let n = m.grains.len();
    let mut perm: Vec<usize> = (0..n).collect();
    let mut rng = Rng::new(seed);
    for i in (1..n).rev() {
        let j = ((rng.uniform() * (i + 1) as f64) as usize).min(i);
        perm.swap(i, j);
    }
    let mut out = m.clone();
    let g = &mut out.grains;
    let src = &m.grains;
    g.radius = perm.iter().map(|&k| src.radius[k]).collect();
    g.material = perm.iter().map(|&k| src.material[k]).collect();
    g.species = perm.iter().map(|&k| src.species[k]).collect();
    g.position = perm.iter().map(|&k| src.position[k]).collect();
    g.velocity = perm.iter().map(|&k| src.velocity[k]).collect();
    g.angular_velocity = perm.iter().map(|&k| src.angular_velocity[k]).collect();
    g.rotation_locked = perm.iter().map(|&k| src.rotation_locked[k]).collect();
    g.clump = perm.iter().map(|&k| src.clump[k]).collect();
    out
}

fn sim_on(m: &Model, backend: BackendKind, dt: f64, threads: usize) -> Simulation {
    mixdem::experiments::build::sim(m, backend, dt, Some(threads), None)
}

/// 4,335 grains thrown at up to 2 m/s and listed at random, over 2,100 steps: sorted at the
/// first evaluation and at the 1,001st and 2,001st. One thread stepping one at a time, two
/// threads stepping one at a time, teams of one and two threads in uneven runs, and a run
/// stopped after step 1,500 (its state and histories taken as a checkpoint takes them) and
/// resumed in a new simulation all end in the same state to the bit, on both backends.
#[test]
fn a_shuffled_bed_is_bit_identical_on_any_thread_count_across_sorts_and_a_resume() {
    let m = shuffled(&small_bed(17, 15, 0.01, 2.0, 7), 3);
    let dt = auto_dt(&m);
    let (steps, stop_at) = (2100u64, 1500u64);
    for backend in [BackendKind::Kernel, BackendKind::Rapier] {
        let mut a = sim_on(&m, backend, dt, 1);
        let mut per_step = sim_on(&m, backend, dt, 2);
        for _ in 0..steps {
            a.step();
            per_step.step();
        }
        assert!(a.stats().grain_contacts > 300, "{:?}", a.stats());
        assert_same(
            &a,
            &per_step,
            &format!("{backend:?}, two threads step by step"),
        );
        for threads in [1, 2] {
            let mut b = sim_on(&m, backend, dt, threads);
            let mut n = 0;
            while n < stop_at {
                n += b.advance(37.min(stop_at - n), None);
            }
            // what a checkpoint keeps, into a new simulation
            let (state, stats, histories) = (b.state.clone(), b.stats(), b.backend.histories());
            let mut c = sim_on(&m, backend, dt, threads);
            c.state = state;
            c.interactions.stats = stats;
            c.backend.restore(histories, &c.state);
            while n < steps {
                n += c.advance(53.min(steps - n), None);
            }
            assert_same(&a, &c, &format!("{backend:?}, team of {threads}, resumed"));
        }
    }
}

/// The caller's state stays by id: after a run that sorted the grains, every grain keeps
/// its radius, material and species where the scenario listed it, and the shuffled
/// listing of a bed settles as the ordered one does (the same physics: mean height and
/// contacts within rounding-level chaos, 2%).
#[test]
fn the_state_stays_by_id_and_the_listing_order_changes_no_physics() {
    let ordered = small_bed(12, 8, 0.01, 0.3, 5);
    let m = shuffled(&ordered, 11);
    let dt = auto_dt(&m);
    let mut a = sim_on(&m, BackendKind::Kernel, dt, 2);
    let mut o = sim_on(&ordered, BackendKind::Kernel, dt, 2);
    for _ in 0..2 {
        a.advance(1100, None);
        o.advance(1100, None);
    }
    assert_eq!(a.state.radius, m.grains.radius);
    assert_eq!(a.state.material, m.grains.material);
    assert_eq!(a.state.species, m.grains.species);
    let mean_z = |s: &Simulation| s.state.x.iter().map(|x| x.z).sum::<f64>() / s.state.len() as f64;
    let (za, zo) = (mean_z(&a), mean_z(&o));
    assert!(
        (za - zo).abs() < 0.02 * zo,
        "mean height {za} against {zo} m"
    );
    let (ca, co) = (
        a.stats().grain_contacts as f64,
        o.stats().grain_contacts as f64,
    );
    assert!((ca - co).abs() < 0.02 * co, "contacts {ca} against {co}");
}
