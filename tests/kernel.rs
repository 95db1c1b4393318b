//! The reference kernel against the Rapier backend, and their thread-count determinism.

mod common;

use common::*;
use mixdem::run::BackendKind;

fn sim_on(
    m: &mixdem::model::Model,
    backend: BackendKind,
    dt: f64,
    threads: usize,
) -> mixdem::run::Simulation {
    mixdem::experiments::build::sim(m, backend, dt, Some(threads), None)
}

fn bits(v: &[mixdem::math::Vec3]) -> Vec<[u64; 3]> {
    v.iter()
        .map(|p| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()])
        .collect()
}

/// A small bed whose floor is a triangle mesh (a fan of 8 triangles round the centre, so
/// grains sit on faces, shared edges and the centre vertex) instead of a plane.
fn bed_on_mesh_floor() -> mixdem::model::Model {
    use mixdem::geometry::mesh::TriMeshData;
    use mixdem::model::{Wall, WallShape};
    use std::sync::Arc;
    let mut m = small_bed(10, 5, 0.01, 0.3, 21);
    let side = 10.0 * 1.1 * 0.01;
    let c = 0.5 * side;
    let mut vertices = vec![mixdem::math::Vec3::new(c, c, 0.0)];
    for k in 0..8 {
        let a = std::f64::consts::FRAC_PI_4 * k as f64;
        // corners of a square larger than the box, on its diagonals and mid-sides
        let r = if k % 2 == 0 { side } else { side * 2f64.sqrt() };
        vertices.push(mixdem::math::Vec3::new(
            c + r * a.cos(),
            c + r * a.sin(),
            0.0,
        ));
    }
    let triangles = (0..8u32).map(|k| [0, 1 + k, 1 + (k + 1) % 8]).collect();
    m.walls[0] = Wall {
        dynamics: None,
        removed_at_s: None,
        motion: None,
        name: "mesh floor".into(),
        material: 1,
        shape: WallShape::Mesh {
            mesh: Arc::new(TriMeshData {
                vertices,
                triangles,
            }),
            source: "in code".into(),
        },
    };
    m
}

fn assert_same(a: &mixdem::run::Simulation, b: &mixdem::run::Simulation, what: &str) {
    assert_eq!(bits(&a.state.x), bits(&b.state.x), "{what}: positions");
    assert_eq!(bits(&a.state.v), bits(&b.state.v), "{what}: velocities");
    assert_eq!(bits(&a.state.w), bits(&b.state.w), "{what}: spins");
    assert_eq!(a.stats(), b.stats(), "{what}: counters");
}

/// Results are bit-identical for 1, 2 and 3 threads on both backends: every grain
/// receives its wall, second-grain and own pair terms in entry order, whatever the
/// chunking.
#[test]
fn bit_identical_for_any_thread_count() {
    let m = small_bed(12, 6, 0.01, 0.3, 5);
    let dt = auto_dt(&m);
    for backend in [BackendKind::Kernel, BackendKind::Rapier] {
        let mut a = sim_on(&m, backend, dt, 1);
        // 2 and 3 threads: different chunkings of the parallel path (4 chunks per thread)
        let mut others = [sim_on(&m, backend, dt, 2), sim_on(&m, backend, dt, 3)];
        for _ in 0..1500 {
            a.step();
            others.iter_mut().for_each(|b| b.step());
        }
        assert!(
            a.stats().grain_contacts > 300,
            "the bed must be in contact: {:?}",
            a.stats()
        );
        for (k, b) in others.iter().enumerate() {
            assert_same(&a, b, &format!("{backend:?}, 1 vs {} threads", k + 2));
        }
    }
}

/// Scenes of at least `PARALLEL_MIN_GRAINS` grains on several threads run whole runs of
/// steps as one team (`Simulation::advance`), and step by step through the per-step
/// parallel path otherwise (a team of one on one thread). All are bit-identical to one thread stepping one at a time,
/// across list rebuilds in the middle of a run and for runs of uneven lengths.
#[test]
fn team_runs_and_parallel_steps_match_one_thread_to_the_bit() {
    use mixdem::dynamics::integrator::PARALLEL_MIN_GRAINS;
    // 4,335 grains, thrown at up to 2 m/s: over the threshold, and moving past half the
    // skin within the run
    let m = small_bed(17, 15, 0.01, 2.0, 7);
    assert!(m.grains.len() >= PARALLEL_MIN_GRAINS);
    let dt = auto_dt(&m);
    let steps = 600u64;
    for backend in [BackendKind::Kernel, BackendKind::Rapier] {
        let mut a = sim_on(&m, backend, dt, 1);
        let mut per_step = sim_on(&m, backend, dt, 2);
        let mut teams = [1, 2, 3].map(|t| sim_on(&m, backend, dt, t));
        let x0 = a.state.x.clone();
        for _ in 0..steps {
            a.step();
            per_step.step();
        }
        for b in teams.iter_mut() {
            let mut n = 0;
            while n < steps {
                n += b.advance(37.min(steps - n), None);
            }
        }
        let moved = a
            .state
            .x
            .iter()
            .zip(&x0)
            .map(|(x, x0)| (*x - *x0).length())
            .fold(0.0, f64::max);
        assert!(
            moved > 0.1 * 0.01,
            "{backend:?}: some grain must move past half the skin (0.1 d) to rebuild the \
             list mid-run; moved {moved:e} m in {steps} steps of {dt:e} s"
        );
        assert!(a.stats().grain_contacts > 300, "{:?}", a.stats());
        assert_same(
            &a,
            &per_step,
            &format!("{backend:?}, per-step parallel path"),
        );
        for (k, b) in teams.iter().enumerate() {
            assert_same(&a, b, &format!("{backend:?}, team of {}", k + 1));
            assert_eq!(a.state.step, b.state.step);
            assert_eq!(a.state.time.to_bits(), b.state.time.to_bits());
        }
    }
}

/// A run of steps with a stop test ends after the same step and in the same state on a
/// team of any size as stepping one at a time and testing after each step: for a test on
/// the step's statistics, and for a grain whose velocity is not finite.
#[test]
fn team_runs_stop_at_the_same_step_as_single_steps() {
    let m = small_bed(17, 15, 0.01, 2.0, 7);
    let dt = auto_dt(&m);
    let finite = |sim: &mixdem::run::Simulation| {
        let s = &sim.state;
        (0..s.len()).all(|i| s.x[i].is_finite() && s.v[i].is_finite() && s.w[i].is_finite())
    };
    for backend in [BackendKind::Kernel, BackendKind::Rapier] {
        // the contacts fall as the thrown grains part: stop at the first step past 300
        // with no more contacts than the reference has at step 380
        let mut a = sim_on(&m, backend, dt, 1);
        let counts: Vec<usize> = (0..400)
            .map(|_| {
                a.step();
                a.stats().grain_contacts
            })
            .collect();
        let limit = counts[379];
        let first = (300..400).find(|&k| counts[k] <= limit).unwrap() as u64;
        let expect = first + 1 - 300;
        let test = move |st: &mixdem::dynamics::StepStats| st.grain_contacts <= limit;
        let mut a = sim_on(&m, backend, dt, 1);
        for _ in 0..first + 1 {
            a.step();
        }
        for t in [1, 2, 3] {
            let mut b = sim_on(&m, backend, dt, t);
            assert_eq!(b.advance(300, None), 300);
            assert_eq!(
                b.advance(1000, Some(&test)),
                expect,
                "{backend:?}, team of {t}"
            );
            assert_same(&a, &b, &format!("{backend:?}, team of {t}, stopped"));
        }
        // a grain's velocity not finite: the first step ends the run
        let never = |_: &mixdem::dynamics::StepStats| false;
        for t in [1, 2, 3] {
            let mut b = sim_on(&m, backend, dt, t);
            assert_eq!(b.advance(25, Some(&never)), 25);
            b.state.v[4000].x = f64::NAN;
            assert_eq!(b.advance(25, Some(&never)), 1, "{backend:?}, team of {t}");
            assert!(!finite(&b));
        }
    }
}

/// The two backends list the same pairs (the engine keeps the candidates closer than
/// r_i + r_j + skin, whichever search found them) and share the force loop, so their
/// trajectories are identical to the bit: on planes, and on a mesh floor, where Rapier's
/// trimesh BVH and the kernel's triangle grid must offer the same touching triangles.
#[test]
fn kernel_and_rapier_agree_to_the_bit() {
    for (name, m) in [
        ("plane floor", small_bed(10, 5, 0.01, 0.3, 9)),
        ("mesh floor", bed_on_mesh_floor()),
    ] {
        let dt = auto_dt(&m);
        let mut a = sim_on(&m, BackendKind::Kernel, dt, 2);
        let mut b = sim_on(&m, BackendKind::Rapier, dt, 1);
        let mut wall_contacts = 0;
        for step in 0..1500 {
            a.step();
            b.step();
            assert_eq!(a.stats(), b.stats(), "{name}, step {step}");
            wall_contacts = wall_contacts.max(a.stats().wall_contacts);
        }
        assert!(a.stats().grain_contacts > 50, "{name}: {:?}", a.stats());
        assert!(wall_contacts > 40, "{name}: the floor must carry the bed");
        assert_same(&a, &b, name);
    }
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
        dynamics: None,
        removed_at_s: None,
        motion: None,
        name: "drum".into(),
        material: 1,
        shape: WallShape::Cylinder {
            base: Vec3::ZERO,
            axis: Vec3::Y,
            radius_m: radius,
            height_m: 0.02,
            bottom: false,
            orifice_radius_m: 0.0,
            orifice_opens_at_s: 0.0,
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
