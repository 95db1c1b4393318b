//! Skipping what a scene cannot need (`run::needs`): the rules, and pruned runs against
//! unpruned ones, which must agree to the bit.

mod common;

use common::*;
use mixdem::contact::rolling::RollingLaw;
use mixdem::contact::tangential::TangentialLaw;
use mixdem::math::{Rng, Vec3};
use mixdem::model::{Model, NormalLawKind, RollingLawKind, TangentialLawKind, Wall, WallShape};
use mixdem::run::driver::make_backend;
use mixdem::run::{BackendKind, Needs, Simulation};

fn sim(m: &Model, backend: BackendKind, dt: f64, prune: bool) -> Simulation {
    Simulation::with_pruning(m, make_backend(backend, m, Some(2)), dt, prune)
}

fn bits(v: &[Vec3]) -> Vec<[u64; 3]> {
    v.iter()
        .map(|p| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()])
        .collect()
}

/// Set every friction coefficient of `materials` (ids) and of their pairs.
fn set_friction(m: &mut Model, mu: f64, mu_r: f64) {
    for mat in &mut m.materials {
        (mat.mu_static, mat.mu_dynamic, mat.mu_rolling) = (mu, mu, mu_r);
    }
    for p in &mut m.pairs {
        (p.mu_static, p.mu_dynamic, p.mu_rolling) = (mu, mu, mu_r);
    }
}

/// Step a pruned and an unpruned run of `m` side by side for `steps`; both must agree to
/// the bit at every 100th step, and the bed must have collided.
fn assert_pruning_exact(m: &Model, backend: BackendKind, steps: usize, what: &str) {
    let dt = auto_dt(m);
    let mut a = sim(m, backend, dt, true);
    let mut b = sim(m, backend, dt, false);
    let (mut contacts, mut wall_contacts) = (0, 0);
    for n in 1..=steps {
        a.step();
        b.step();
        contacts += a.stats().grain_contacts;
        wall_contacts += a.stats().wall_contacts;
        if n % 100 == 0 || n == steps {
            let at = format!("{what}, {backend:?}, step {n}");
            assert_eq!(bits(&a.state.x), bits(&b.state.x), "{at}: positions");
            assert_eq!(bits(&a.state.v), bits(&b.state.v), "{at}: velocities");
            assert_eq!(bits(&a.state.w), bits(&b.state.w), "{at}: spins");
            assert_eq!(bits(&a.state.f), bits(&b.state.f), "{at}: forces");
            assert_eq!(bits(&a.state.t), bits(&b.state.t), "{at}: torques");
            // the ledger's losses are one of the pruned parts (no wall moves here)
            let counters = |s: mixdem::dynamics::StepStats| mixdem::dynamics::StepStats {
                loss: Default::default(),
                ..s
            };
            assert_eq!(counters(a.stats()), counters(b.stats()), "{at}: counters");
        }
    }
    assert!(
        contacts > 100 * steps && wall_contacts > 10 * steps,
        "{what}: the bed barely collided ({contacts} grain and {wall_contacts} wall contacts)"
    );
}

/// A frictionless bed whose laws would still compute friction and rolling (Mindlin,
/// spring-dashpot rolling with μ_r = 0), some grains spinning from the start.
fn frictionless_bed() -> Model {
    let mut m = small_bed(10, 4, 0.01, 0.3, 3);
    set_friction(&mut m, 0.0, 0.0);
    m.laws.rolling = RollingLawKind::SpringDashpot { damping: 0.3 };
    let mut rng = Rng::new(9);
    for w in m.grains.angular_velocity.iter_mut().step_by(3) {
        *w = Vec3::new(rng.range(-50.0, 50.0), rng.range(-50.0, 50.0), 0.0);
    }
    m
}

/// All μ = 0: tangential forces, rolling and rotation are skipped, and the run is
/// bit-identical to the unpruned one on both backends (spins stay as they start).
#[test]
fn frictionless_bed_pruned_equals_unpruned() {
    let m = frictionless_bed();
    let needs = Needs::of(&m);
    assert!(
        !needs.tangential && !needs.rolling && !needs.rotation,
        "{needs:?}"
    );
    let dt = auto_dt(&m);
    let (a, b) = (
        sim(&m, BackendKind::Kernel, dt, true),
        sim(&m, BackendKind::Kernel, dt, false),
    );
    assert!(!a.integrator.rotation && b.integrator.rotation);
    for (_, _, l) in a.interactions.laws.iter() {
        assert_eq!(l.tangential, TangentialLaw::None);
        assert_eq!(l.rolling, RollingLaw::None);
    }
    for (_, _, l) in b.interactions.laws.iter() {
        assert!(matches!(l.tangential, TangentialLaw::Mindlin(_)), "{l:?}");
        assert!(matches!(l.rolling, RollingLaw::SpringDashpot(_)), "{l:?}");
    }
    for backend in [BackendKind::Kernel, BackendKind::Rapier] {
        assert_pruning_exact(&m, backend, 1500, "frictionless bed");
    }
}

/// Frictional grains on a frictionless floor, μ_r = 0 under both rolling laws: the wall
/// pairs lose their tangential law and every pair its rolling law while rotation is
/// integrated, bit-identically to the unpruned run. Gravity and some spins have −0.0
/// components, and one grain lies alone on the floor with a spin of −0.0, where only the
/// sign of a zero could tell the pruned floor contact from the unpruned one.
#[test]
fn zero_rolling_friction_and_frictionless_walls_pruned_equal_unpruned() {
    let mut m = small_bed(10, 4, 0.01, 0.3, 4);
    m.walls.truncate(1); // the floor only
    set_friction(&mut m, 0.5, 0.0);
    for (a, b) in [(0, 1), (1, 0), (1, 1)] {
        let p = &mut m.pairs[a * 2 + b];
        (p.mu_static, p.mu_dynamic) = (0.0, 0.0);
    }
    m.gravity = Vec3::new(-0.0, -0.0, -9.81);
    for w in m.grains.angular_velocity.iter_mut().step_by(4) {
        *w = Vec3::new(-0.0, 0.0, -0.0);
    }
    m.grains
        .push(0.005, 0, 0, Vec3::new(0.5, 0.5, 0.00499), Vec3::ZERO);
    *m.grains.angular_velocity.last_mut().unwrap() = Vec3::new(-0.0, -0.0, -0.0);
    for (rolling, backends) in [
        (
            RollingLawKind::SpringDashpot { damping: 0.3 },
            &[BackendKind::Kernel, BackendKind::Rapier][..],
        ),
        (RollingLawKind::ConstantTorque, &[BackendKind::Kernel][..]),
    ] {
        m.laws.rolling = rolling.clone();
        let needs = Needs::of(&m);
        assert!(
            needs.tangential && !needs.rolling && needs.rotation,
            "{needs:?}"
        );
        let pruned = sim(&m, BackendKind::Kernel, auto_dt(&m), true);
        let laws = &pruned.interactions.laws;
        assert!(matches!(
            laws.get(0, 0).tangential,
            TangentialLaw::Mindlin(_)
        ));
        assert_eq!(laws.get(0, 1).tangential, TangentialLaw::None);
        assert!(laws.iter().all(|(_, _, l)| l.rolling == RollingLaw::None));
        let full = sim(&m, BackendKind::Kernel, auto_dt(&m), false);
        assert_ne!(full.interactions.laws.get(0, 0).rolling, RollingLaw::None);
        for &backend in backends {
            assert_pruning_exact(&m, backend, 1500, &format!("{rolling:?}"));
        }
    }
}

fn mesh_wall() -> Wall {
    use mixdem::geometry::mesh::TriMeshData;
    Wall {
        dynamics: None,
        removed_at_s: None,
        motion: None,
        name: "mesh".into(),
        material: 1,
        shape: WallShape::Mesh {
            mesh: std::sync::Arc::new(TriMeshData {
                vertices: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
                triangles: vec![[0, 1, 2]],
            }),
            source: "in code".into(),
        },
    }
}

/// Each rule of `Needs::of`, and the reasons `skipped` gives.
#[test]
fn needs_follow_the_rules() {
    let bed = || small_bed(3, 1, 0.01, 0.0, 1);
    // the bed as built: Mindlin with μ = 0.5 and 0.4, no rolling law, Hertz–Mindlin
    let m = bed();
    let n = Needs::of(&m);
    assert!(n.tangential && n.rotation, "{n:?}");
    assert!(
        !n.rolling && !n.hysteresis && !n.meshes && !n.particles,
        "{n:?}"
    );
    let whats: Vec<_> = n.skipped(&m).iter().map(|s| s.what).collect();
    assert_eq!(
        whats,
        [
            "rolling resistance",
            "loading-history bookkeeping (largest overlap)",
            "mesh contact",
            "particle snapshots",
            "grain–grain contact losses (the dissipation columns of energy.csv)"
        ]
    );
    // pruning off: everything the laws name, and rotation
    let u = Needs::unpruned(&m);
    assert!(u.tangential && u.rotation && !u.rolling, "{u:?}");

    // tangential law none: no friction and no torque, whatever μ
    let mut m = bed();
    m.laws.tangential = TangentialLawKind::None;
    let n = Needs::of(&m);
    assert!(!n.tangential && !n.rotation, "{n:?}");
    let skipped = n.skipped(&m);
    assert_eq!(skipped[0].what, "tangential forces and history");
    assert_eq!(skipped[0].why, "tangential law is none");
    assert_eq!(skipped[2].what, "rotation");
    assert!(Needs::unpruned(&m).rotation);

    // all μ = 0; μ only on the grain–wall pair counts; μ only on pairs that cannot touch
    // (a material no grain or wall uses) does not
    let mut m = bed();
    set_friction(&mut m, 0.0, 0.0);
    let n = Needs::of(&m);
    assert!(!n.tangential && !n.rotation, "{n:?}");
    assert_eq!(
        n.skipped(&m)[0].why,
        "every material pair that can touch has mu_static = mu_dynamic = 0"
    );
    m.pairs[1].mu_dynamic = 0.1; // glass–steel
    assert!(Needs::of(&m).tangential);
    m.pairs[1].mu_dynamic = 0.0;
    m.pairs[3].mu_static = 0.1; // steel–steel: two walls never touch
    assert!(!Needs::of(&m).tangential);
    m.materials.push(m.materials[0].clone());
    let mut pairs = Vec::new();
    for a in 0..3 {
        for b in 0..3 {
            let mut p = m.pairs[0].clone();
            p.mu_static = if a == 2 || b == 2 { 0.3 } else { 0.0 };
            pairs.push(p);
        }
    }
    m.pairs = pairs;
    assert!(!Needs::of(&m).tangential, "an unused material's μ counts");

    // rolling: a rolling law and some μ_r > 0; it alone makes torques
    let mut m = bed();
    set_friction(&mut m, 0.0, 0.0);
    m.laws.rolling = RollingLawKind::ConstantTorque;
    let n = Needs::of(&m);
    assert!(!n.rolling && !n.rotation, "{n:?}");
    assert_eq!(
        n.skipped(&m)[1].why,
        "every material pair that can touch has mu_rolling = 0"
    );
    m.pairs[0].mu_rolling = 0.01;
    let n = Needs::of(&m);
    assert!(n.rolling && n.rotation && !n.tangential, "{n:?}");
    m.laws.rolling = RollingLawKind::None;
    assert!(!Needs::of(&m).rolling);

    // a spinning grain alone needs no rotation: without torques its spin is constant
    let mut m = bed();
    set_friction(&mut m, 0.0, 0.0);
    m.grains.angular_velocity[0] = Vec3::new(0.0, 10.0, 0.0);
    assert!(!Needs::of(&m).rotation);

    // hysteresis, meshes, particles
    let mut m = bed();
    m.laws.normal = NormalLawKind::WaltonBraun { k_load_n_m: 1e3 };
    assert!(Needs::of(&m).hysteresis);
    m.laws.normal = NormalLawKind::Hertz;
    let n = Needs::of(&m);
    assert!(!n.hysteresis);
    assert!(
        n.skipped(&m)
            .iter()
            .any(|s| s.why == "normal law hertz is not hysteretic")
    );
    m.walls.push(mesh_wall());
    assert!(Needs::of(&m).meshes);
    m.control.write_particles = true;
    let n = Needs::of(&m);
    assert!(n.particles, "{n:?}");
    let whats: Vec<_> = n.skipped(&m).iter().map(|s| s.what).collect();
    assert_eq!(
        whats,
        [
            "rolling resistance",
            "loading-history bookkeeping (largest overlap)",
            "grain–grain contact losses (the dissipation columns of energy.csv)"
        ]
    );
    // a wall that moves: the ledger sums the losses
    let mut moving = mesh_wall();
    moving.motion = Some(mixdem::model::Motion::Translation {
        velocity_m_s: mixdem::math::Vec3::new(0.0, 0.0, 0.1),
        start_s: 0.0,
    });
    m.walls.push(moving);
    assert!(Needs::of(&m).losses);
}

/// `mixdem run` lists the skipped parts in run.json (none of the pruned ones with
/// --no-prune), and the pruned and unpruned outputs are the same text.
#[test]
fn run_json_lists_what_was_skipped() {
    let scenario =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenarios/cli/drop.json");
    let text = std::fs::read_to_string(scenario).unwrap().replace(
        "\"mu_static\": 0.5, \"mu_dynamic\": 0.4",
        "\"mu_static\": 0, \"mu_dynamic\": 0",
    );
    assert!(text.contains("\"mu_dynamic\": 0}"), "drop.json changed");
    let dir = std::env::temp_dir().join(format!("mixdem-prune-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("frictionless.json");
    std::fs::write(&file, text).unwrap();
    let run = |name: &str, extra: &[&str]| {
        let out = dir.join(name);
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_mixdem"))
            .args([
                "run",
                file.to_str().unwrap(),
                "--quiet",
                "--backend",
                "kernel",
            ])
            .args(["--duration", "0.003", "--out", out.to_str().unwrap()])
            .args(extra)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
        let skipped: Vec<String> = json["skipped"]
            .as_array()
            .expect("run.json has a skipped list")
            .iter()
            .map(|s| {
                assert!(s["why"].as_str().is_some_and(|w| !w.is_empty()), "{s}");
                s["what"].as_str().unwrap().to_string()
            })
            .collect();
        (out, json, skipped)
    };
    let (pruned, json, skipped) = run("pruned", &[]);
    assert_eq!(json["prune"], true);
    assert_eq!(
        skipped,
        [
            "tangential forces and history",
            "rolling resistance",
            "rotation",
            "loading-history bookkeeping (largest overlap)",
            "mesh contact",
            "grain–grain contact losses (the dissipation columns of energy.csv)"
        ]
    );
    assert_eq!(
        json["skipped"][0]["why"],
        "every material pair that can touch has mu_static = mu_dynamic = 0"
    );
    let (full, json, skipped) = run("full", &["--no-prune"]);
    assert_eq!(json["prune"], false);
    assert_eq!(
        skipped,
        [
            "rolling resistance",
            "loading-history bookkeeping (largest overlap)",
            "mesh contact"
        ]
    );
    let read = |d: &std::path::Path, f: &str| std::fs::read_to_string(d.join(f)).unwrap();
    let last = std::fs::read_dir(pruned.join("particles")).unwrap().count() - 1;
    let snap = format!("particles/{last:06}.csv");
    assert!(last > 0);
    assert_eq!(read(&pruned, "summary.csv"), read(&full, "summary.csv"));
    assert_eq!(read(&pruned, &snap), read(&full, &snap));
}

/// The rolling inertia is left out of a grain pair's geometry and computed by
/// `evaluate_pair` only for a law that reads it: the spring-dashpot rolling torque comes
/// out as with I_r = [(I_i + m_i R_i²)⁻¹ + (I_j + m_j R_j²)⁻¹]⁻¹, and differs from I_r = 0.
#[test]
fn rolling_inertia_is_computed_where_the_law_uses_it() {
    use mixdem::contact::{ContactState, PairTable};
    use mixdem::dynamics::{GrainState, evaluate_pair, grain_pair};
    let mut m = small_bed(2, 1, 0.01, 0.0, 1);
    set_friction(&mut m, 0.5, 0.1);
    m.laws.rolling = RollingLawKind::SpringDashpot { damping: 0.3 };
    m.grains.radius[..2].copy_from_slice(&[0.005, 0.004]);
    m.grains.position[1] = m.grains.position[0] + Vec3::new(0.0089, 0.0, 0.0);
    m.grains.angular_velocity[1] = Vec3::new(0.0, 3.0, 1.0);
    let s = GrainState::new(&m);
    let dt = 1e-6;
    let c = grain_pair(&s, 0, 1, dt).expect("the grains overlap");
    assert_eq!(c.geo.i_roll, 0.0);
    let law = *PairTable::new(&m).get(0, 0);
    assert!(law.rolling.uses_inertia());
    let forces = evaluate_pair(&c, &law, &mut ContactState::default(), false, dt, false);
    let roll = |i: usize| s.inertia[i] + s.mass[i] * s.radius[i] * s.radius[i];
    let torque_with = |i_roll: f64| {
        let mut geo = c.geo;
        geo.i_roll = i_roll;
        let out = law.evaluate(&geo, &c.kin, &mut ContactState::default());
        (c.arms.0 * c.kin.normal).cross(out.ft) + out.m_roll
    };
    let i_roll = 1.0 / (1.0 / roll(0) + 1.0 / roll(1));
    assert_eq!(forces.torque_i, torque_with(i_roll));
    assert_ne!(
        forces.torque_i,
        torque_with(0.0),
        "the dashpot is not at work"
    );
}
