//! Moving walls: a grain rolling in a rotating drum whose shell is a triangle mesh
//! against the same drum as an analytic cylinder, on both backends.

use std::sync::Arc;

use mixdem::experiments::build::{auto_dt, laws, material, model, plane, sim};
use mixdem::geometry::generate::cylinder_shell;
use mixdem::math::Vec3;
use mixdem::model::*;
use mixdem::run::BackendKind;

const R_DRUM: f64 = 0.1;
const R_GRAIN: f64 = 0.005;
const DEPTH: f64 = 0.03;
const OMEGA: f64 = 2.0;

/// One grain at rest at the bottom of a drum (axis y) that spins up to ω = 2 rad/s over
/// 0.05 s: the drum's shell a mesh of `segments` facets or an analytic cylinder.
fn drum(segments: Option<u32>) -> Model {
    let mut g = GrainSet::default();
    let start = Vec3::new(0.0, 0.5 * DEPTH, -(R_DRUM - R_GRAIN));
    g.push(R_GRAIN, 0, 0, start, Vec3::ZERO);
    let spin = Motion::Rotation {
        point: Vec3::ZERO,
        axis: Vec3::Y,
        omega_rad_s: OMEGA,
        start_s: 0.0,
        ramp_s: 0.05,
    };
    let shape = match segments {
        // the vertices on a circle a little wider, so that the facets' mean radius is R
        Some(n) => {
            let half = std::f64::consts::PI / f64::from(n);
            let r_v = R_DRUM * half / half.sin();
            WallShape::Mesh {
                mesh: Arc::new(cylinder_shell(r_v, DEPTH, n)),
                source: "drum shell".into(),
            }
        }
        None => WallShape::Cylinder {
            base: Vec3::ZERO,
            axis: Vec3::Y,
            radius_m: R_DRUM,
            height_m: DEPTH,
            bottom: false,
            orifice_radius_m: 0.0,
            orifice_opens_at_s: 0.0,
            angular_velocity_rad_s: 0.0,
        },
    };
    let shell = Wall {
        name: "drum".into(),
        material: 1,
        shape,
        dynamics: None,
        removed_at_s: None,
        motion: Some(spin),
    };
    let walls = vec![
        shell,
        plane(Vec3::ZERO, Vec3::Y, 1),
        plane(Vec3::new(0.0, DEPTH, 0.0), -Vec3::Y, 1),
    ];
    let mats = vec![
        material("glass", 1e7, 0.3, 2500.0, 0.5, 0.5, 0.4),
        material("steel", 2e11, 0.3, 7800.0, 0.5, 0.5, 0.4),
    ];
    let l = laws(
        NormalLawKind::HertzMindlin,
        TangentialLawKind::Mindlin,
        true,
    );
    let mut m = model(mats, l, g, walls, Vec3::new(0.0, 0.0, -9.81));
    m.control.expected_speed_m_s = 1.0;
    m
}

/// The grain's angle about the axis from the bottom (rad) and its spin ω_y (rad/s),
/// every 0.01 s for 1.5 s.
fn trace(m: &Model, b: BackendKind) -> Vec<(f64, f64)> {
    let mut s = sim(m, b, auto_dt(m, 0.2), Some(1), None);
    let mut out = Vec::new();
    let mut next = 0.0;
    while s.state.time < 1.5 {
        s.step();
        if s.state.time >= next {
            next += 0.01;
            let x = s.state.x[0];
            out.push((x.x.atan2(-x.z), s.state.w[0].y));
        }
    }
    out
}

#[test]
fn a_grain_rolls_alike_in_a_meshed_and_an_analytic_rotating_drum() {
    let exact = trace(&drum(None), BackendKind::Kernel);
    let meshed = trace(&drum(Some(1440)), BackendKind::Kernel);
    let rapier = trace(&drum(Some(1440)), BackendKind::Rapier);
    // rolling without slip on the wall, the grain swings about the bottom as a pendulum
    // and its spin is ω_g = (ω R + (R − r) dφ/dt) / r: over the window its mean is
    // ω R / r (40 rad/s) plus (R − r)/r times φ's change over the window's length. The
    // mean of 0.01 s samples stands for the integral to about 0.2% (end weights)
    let late: Vec<usize> = (0..exact.len())
        .filter(|&k| k as f64 * 0.01 >= 0.3)
        .collect();
    let mean = |t: &[(f64, f64)]| late.iter().map(|&k| t[k].1).sum::<f64>() / late.len() as f64;
    let swing = late.iter().map(|&k| exact[k].0.abs()).fold(0.0, f64::max);
    eprintln!(
        "mean spin: exact {:.4}, meshed {:.4}, rapier {:.4} rad/s; swing {swing:.4} rad",
        mean(&exact),
        mean(&meshed),
        mean(&rapier)
    );
    let rolling = OMEGA * R_DRUM / R_GRAIN;
    assert!(
        swing > 0.05,
        "the grain barely swings ({swing} rad): nothing to compare"
    );
    let (k0, k1) = (late[0], *late.last().unwrap());
    for (name, t) in [("exact", &exact), ("meshed", &meshed), ("rapier", &rapier)] {
        let dphi_dt = (t[k1].0 - t[k0].0) / ((k1 - k0) as f64 * 0.01);
        let want = rolling + (R_DRUM - R_GRAIN) / R_GRAIN * dphi_dt;
        let m = mean(t);
        assert!(
            (m - want).abs() < 0.01 * want,
            "{name}: mean spin {m} against (ω R + (R − r) Δφ/Δt) / r = {want}"
        );
    }
    // the traces, point by point: the angle within 1% of the swing, the spin within 1%
    // of ω R / r
    for (k, (e, m)) in exact.iter().zip(&meshed).enumerate() {
        assert!(
            (e.0 - m.0).abs() < 0.01 * swing && (e.1 - m.1).abs() < 0.01 * rolling,
            "t = {:.2} s: exact {e:?}, meshed {m:?}",
            k as f64 * 0.01
        );
    }
    // the two backends find the same triangles: the same run
    for (m, r) in meshed.iter().zip(&rapier) {
        assert!((m.0 - r.0).abs() < 1e-9 && (m.1 - r.1).abs() < 1e-6);
    }
}

/// The blade stress case: a flat blade 1 mm thick (35 mm long, 22 mm tall) turning at
/// 250 rad/s (10 m/s at its tip) through a bed of 5 mm glass-like grains in a cylinder,
/// from rest to full speed at once, for one revolution. Every step, each grain is placed
/// in the blade's own frame: a grain over the blade's face (its centre within the face's
/// extent) must stay on its side — a sign change of its distance to the mid-plane there
/// would be a grain through the blade. The contacts must stay within the guard's 10% of
/// a diameter (E = 5 GPa: Hertz's own peak overlap at 10 m/s is about 5% of d).
#[test]
fn no_grain_crosses_a_thin_blade_at_ten_metres_a_second() {
    use mixdem::geometry::generate::cuboid;
    let (d, half_t) = (0.005, 0.0005);
    let (x0, x1, z0, z1) = (0.005, 0.040, 0.003, 0.025);
    let (r_vessel, omega) = (0.05, 250.0);
    let mut g = GrainSet::default();
    let sp = 1.05 * d;
    for k in 0..3 {
        for j in -10..=10 {
            for i in -10..=10 {
                let p = Vec3::new(
                    f64::from(i) * sp,
                    f64::from(j) * sp,
                    0.5 * d + f64::from(k) * sp,
                );
                let clear_of_blade = p.y.abs() > half_t + 0.6 * d || p.x < x0 - 0.6 * d;
                if p.truncate().length() < r_vessel - 0.6 * d && clear_of_blade {
                    g.push(0.5 * d, 0, 0, p, Vec3::ZERO);
                }
            }
        }
    }
    let n = g.len();
    let blade = Wall {
        name: "blade".into(),
        material: 1,
        shape: WallShape::Mesh {
            mesh: Arc::new(cuboid(
                Vec3::new(x0, -half_t, z0),
                Vec3::new(x1, half_t, z1),
            )),
            source: "blade".into(),
        },
        dynamics: None,
        removed_at_s: None,
        motion: Some(Motion::Rotation {
            point: Vec3::ZERO,
            axis: Vec3::Z,
            omega_rad_s: omega,
            start_s: 0.0,
            ramp_s: 0.0,
        }),
    };
    let vessel = Wall {
        name: "vessel".into(),
        material: 1,
        shape: WallShape::Cylinder {
            base: Vec3::ZERO,
            axis: Vec3::Z,
            radius_m: r_vessel,
            height_m: 0.1,
            bottom: true,
            orifice_radius_m: 0.0,
            orifice_opens_at_s: 0.0,
            angular_velocity_rad_s: 0.0,
        },
        dynamics: None,
        removed_at_s: None,
        motion: None,
    };
    let mats = vec![
        material("glass", 5e9, 0.3, 2500.0, 0.5, 0.5, 0.4),
        material("steel", 2e11, 0.3, 7800.0, 0.5, 0.5, 0.4),
    ];
    let l = laws(
        NormalLawKind::HertzMindlin,
        TangentialLawKind::Mindlin,
        true,
    );
    let mut m = model(
        mats,
        l,
        g,
        vec![blade.clone(), vessel],
        Vec3::new(0.0, 0.0, -9.81),
    );
    m.control.expected_speed_m_s = blade.max_surface_speed() + 1.0;
    let motion = blade.motion.unwrap();
    for b in [BackendKind::Kernel, BackendKind::Rapier] {
        let mut s = sim(&m, b, auto_dt(&m, 0.2), Some(2), None);
        // over the face: Some(which side), and whether it touches the face
        let side = |s: &mixdem::run::Simulation, i: usize| {
            let p = motion.pose(s.state.time).to_own(s.state.x[i]);
            let over = (x0..=x1).contains(&p.x) && (z0..=z1).contains(&p.z);
            over.then_some((p.y > 0.0, p.y.abs() < half_t + 0.5 * d))
        };
        let mut last: Vec<Option<(bool, bool)>> = (0..n).map(|i| side(&s, i)).collect();
        let (mut crossings, mut peak, mut touched) = (0, 0.0f64, 0usize);
        let turn = std::f64::consts::TAU / omega;
        while s.state.time < turn {
            s.step();
            peak = peak.max(s.stats().max_overlap_over_d);
            let mut on_face = 0;
            for (i, was) in last.iter_mut().enumerate() {
                let now = side(&s, i);
                if let (Some(a), Some(b)) = (*was, now) {
                    crossings += usize::from(a.0 != b.0);
                }
                on_face += usize::from(now.is_some_and(|(_, touch)| touch));
                *was = now;
            }
            touched = touched.max(on_face);
        }
        eprintln!(
            "{}: {n} grains, {crossings} crossings, peak overlap {:.2}% of d, up to {touched} grains on the blade's faces at once",
            b.name(),
            100.0 * peak
        );
        assert_eq!(crossings, 0, "{}: grains went through the blade", b.name());
        assert!(peak < 0.1, "{}: overlap {peak} of d", b.name());
        assert!(
            touched >= 10,
            "{}: the blade met too few grains to test",
            b.name()
        );
    }
}

/// A scenario's `motion` reaches the model: rpm in rad/s, the ramp and start, and the
/// wall's surface speed in the default expected speed.
#[test]
fn a_scenario_motion_loads_with_its_speed() {
    let text = r#"{
      "version": 1,
      "materials": [{"name": "glass", "young_pa": 1e7, "poisson": 0.3, "density_kg_m3": 2500,
                     "restitution": 0.5, "mu_static": 0.5}],
      "grains": [{"fill": {"box": {"min_m": [-0.02, -0.02, -0.02], "max_m": [0.02, 0.02, 0.02]}},
                  "size": {"mono": {"diameter_m": 0.01}}, "material": "glass"}],
      "walls": [{"name": "drum", "material": "glass",
                 "cylinder": {"base_m": [0, -0.05, 0], "axis": [0, 1, 0], "radius_m": 0.1,
                              "height_m": 0.1},
                 "motion": {"rotation": {"point_m": [0, 0, 0], "axis": [0, 1, 0], "rpm": 600,
                                         "ramp_s": 0.5, "start_s": 0.1}}}],
      "run": {"duration_s": 0.01}
    }"#;
    let m = mixdem::scenario::load_str(text, std::path::Path::new("inline.json")).unwrap();
    let Some(Motion::Rotation {
        omega_rad_s,
        ramp_s,
        start_s,
        ..
    }) = m.walls[0].motion
    else {
        panic!("no rotation: {:?}", m.walls[0].motion);
    };
    assert!((omega_rad_s - 20.0 * std::f64::consts::PI).abs() < 1e-12);
    assert_eq!((ramp_s, start_s), (0.5, 0.1));
    // the wall's rim moves at ω R = 6.28 m/s, faster than any fall in this scene
    let rim = omega_rad_s * 0.1;
    assert!(m.control.expected_speed_m_s >= rim);
    assert!(m.control.expected_speed_m_s < rim + 1.0);
}
