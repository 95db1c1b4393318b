//! The reference cases: what each measures and its reference value.

use crate::math::Vec3;
use crate::model::*;
use crate::run::BackendKind;

use super::build::*;

/// What one head-on impact measured.
#[derive(Clone, Copy, Debug)]
pub struct Impact {
    /// Realised restitution −v_out/v_in of the normal relative velocity.
    pub e: f64,
    /// Contact duration from the overlap's zero crossings, interpolated (s); NaN if the
    /// overlap did not return to zero (a latched or clamped contact).
    pub t_c: f64,
    /// Largest normal force seen at a step (N).
    pub f_max: f64,
    /// Largest overlap (m).
    pub delta_max: f64,
    /// |ΔKE| / KE_in.
    pub de_rel: f64,
}

/// One elastic normal impact of Chung & Ooi (2011) tests 1–3 (validation.md §4).
#[derive(Clone, Copy, Debug)]
pub struct ChungOoiCase {
    /// Case, e.g. "T1 glass".
    pub name: &'static str,
    /// Young's modulus (Pa).
    pub young_pa: f64,
    /// Poisson's ratio.
    pub poisson: f64,
    /// Density (kg/m³).
    pub density: f64,
    /// Radius (m).
    pub r: f64,
    /// Impact speed (m/s): on the plane, or of each of two equal spheres.
    pub v: f64,
    /// On a rigid plane (else two equal spheres head-on).
    pub wall: bool,
    /// Expected elastic δ_max (µm), F_max (kN), t_c (µs).
    pub delta_um: f64,
    /// See `delta_um`.
    pub f_kn: f64,
    /// See `delta_um`.
    pub t_c_us: f64,
}

const fn co(
    name: &'static str,
    (young_pa, poisson, density): (f64, f64, f64),
    (r, v, wall): (f64, f64, bool),
    (delta_um, f_kn, t_c_us): (f64, f64, f64),
) -> ChungOoiCase {
    ChungOoiCase {
        name,
        young_pa,
        poisson,
        density,
        r,
        v,
        wall,
        delta_um,
        f_kn,
        t_c_us,
    }
}

/// Tests 1–2: two equal spheres at ±10 m/s, and spheres on a rigid plane at 0.2 m/s.
pub const CHUNG_OOI_1_2: [ChungOoiCase; 4] = [
    co(
        "T1 glass",
        (48e9, 0.20, 2800.0),
        (0.010, 10.0, false),
        (274.1, 10.70, 40.36),
    ),
    co(
        "T1 limestone",
        (20e9, 0.25, 2500.0),
        (0.010, 10.0, false),
        (368.3, 7.108, 54.23),
    ),
    co(
        "T2 Al alloy",
        (70e9, 0.30, 2699.0),
        (0.10, 0.2, true),
        (49.72, 11.37, 732.1),
    ),
    co(
        "T2 Mg alloy",
        (40e9, 0.35, 1800.0),
        (0.10, 0.2, true),
        (52.12, 7.233, 767.5),
    ),
];

/// Test 3: spheres of R = 2.5 mm on a rigid plane at 3.9 m/s (δ_max, F_max and t_c of the
/// elastic impact as tabulated).
pub const CHUNG_OOI_3: [ChungOoiCase; 2] = [
    co(
        "Al oxide",
        (380e9, 0.23, 4000.0),
        (0.0025, 3.9, true),
        (8.09, 0.615, 6.11),
    ),
    co(
        "cast iron",
        (100e9, 0.25, 7000.0),
        (0.0025, 3.9, true),
        (17.19, 0.507, 12.98),
    ),
];

/// The model of [`impact`] (without the starting gap).
pub fn impact_model(
    materials: Vec<Material>,
    laws: ContactLaws,
    r: f64,
    v: f64,
    wall: bool,
) -> Model {
    let mut g = GrainSet::default();
    g.push(r, 0, 0, Vec3::new(r, 0.0, 0.0), Vec3::new(-v, 0.0, 0.0));
    if !wall {
        g.push(
            r,
            0,
            0,
            Vec3::new(4.0 * r, 0.0, 0.0),
            Vec3::new(v, 0.0, 0.0),
        );
    }
    let walls = if wall {
        vec![plane(Vec3::ZERO, Vec3::X, 1)]
    } else {
        vec![]
    };
    let mut m = model(materials, laws, g, walls, Vec3::ZERO);
    m.control.expected_speed_m_s = if wall { v } else { 2.0 * v };
    m
}

/// One head-on impact along x, g = 0. With `wall`, grain 0 (material 0) hits a plane at
/// x = 0 of material 1; otherwise two grains of material 0 approach with ±v. The start
/// is 2.37 steps of approach from touching: an arbitrary phase of the step grid.
pub fn impact(
    materials: Vec<Material>,
    laws: ContactLaws,
    r: f64,
    v: f64,
    wall: bool,
    dt: f64,
    backend: BackendKind,
) -> Impact {
    let mut g = GrainSet::default();
    let gap = 2.37 * v * dt;
    let walls = if wall {
        g.push(
            r,
            0,
            0,
            Vec3::new(r + gap, 0.0, 0.0),
            Vec3::new(-v, 0.0, 0.0),
        );
        vec![plane(Vec3::ZERO, Vec3::X, 1)]
    } else {
        g.push(
            r,
            0,
            0,
            Vec3::new(-(r + 0.5 * gap), 0.0, 0.0),
            Vec3::new(v, 0.0, 0.0),
        );
        g.push(
            r,
            0,
            0,
            Vec3::new(r + 0.5 * gap, 0.0, 0.0),
            Vec3::new(-v, 0.0, 0.0),
        );
        vec![]
    };
    let m = model(materials, laws, g, walls, Vec3::ZERO);
    let mut sim = sim(&m, backend, dt, Some(1), None);
    let overlap = |s: &crate::dynamics::GrainState| {
        if wall {
            r - s.x[0].x
        } else {
            2.0 * r - (s.x[1].x - s.x[0].x)
        }
    };
    let rel_v =
        |s: &crate::dynamics::GrainState| if wall { -s.v[0].x } else { s.v[0].x - s.v[1].x };
    let v_in = rel_v(&sim.state);
    let ke_in = sim.state.ke_trans();
    let (mut t_start, mut t_end) = (None, None);
    let (mut f_max, mut d_max) = (0.0f64, 0.0f64);
    let mut prev = overlap(&sim.state);
    let mut steps_after = 0;
    for _ in 0..1_000_000 {
        sim.step();
        let d = overlap(&sim.state);
        let t = sim.state.time;
        if prev <= 0.0 && d > 0.0 && t_start.is_none() {
            t_start = Some(t - dt * d / (d - prev));
        }
        if prev > 0.0 && d <= 0.0 && t_start.is_some() && t_end.is_none() {
            t_end = Some(t - dt * d / (d - prev));
        }
        f_max = f_max.max(sim.state.f[0].length());
        d_max = d_max.max(d);
        prev = d;
        let released =
            t_start.is_some() && sim.state.f[0].length() == 0.0 && rel_v(&sim.state) < 0.0;
        if t_end.is_some() || released {
            steps_after += 1;
            if steps_after > 3 {
                break;
            }
        }
    }
    let t_c = match (t_start, t_end) {
        (Some(a), Some(b)) => b - a,
        _ => f64::NAN,
    };
    Impact {
        e: -rel_v(&sim.state) / v_in,
        t_c,
        f_max,
        delta_max: d_max,
        de_rel: ((sim.state.ke_trans() - ke_in) / ke_in).abs(),
    }
}

/// Chung & Ooi (2011) test 4: an Al-oxide sphere (R = 2.5 mm) hits an Al-alloy plane at
/// 3.9 m/s, θ from the normal; e = 0.98, μ = 0.092, Hertz–Mindlin. Returns the rebound
/// angular velocity ω_y (rad/s) and the tangential restitution v_t'/v_t.
pub fn oblique_impact(theta_deg: f64, safety: f64, backend: BackendKind) -> (f64, f64) {
    let (r, v) = (0.0025, 3.9);
    let th = theta_deg.to_radians();
    let mats = vec![
        material("al-oxide", 380e9, 0.23, 4000.0, 0.98, 0.092, 0.092),
        material("al-alloy", 70e9, 0.33, 2700.0, 0.98, 0.092, 0.092),
    ];
    let l = laws(
        NormalLawKind::HertzMindlin,
        TangentialLawKind::Mindlin,
        true,
    );
    let mut g = GrainSet::default();
    let vel = Vec3::new(v * th.sin(), 0.0, -v * th.cos());
    g.push(r, 0, 0, Vec3::new(0.0, 0.0, r), vel);
    let mut m = model(mats, l, g, vec![plane(Vec3::ZERO, Vec3::Z, 1)], Vec3::ZERO);
    m.control.expected_speed_m_s = v;
    let dt = auto_dt(&m, safety);
    m.grains.position[0].z = r + 2.37 * v * th.cos() * dt;
    let mut s = sim(&m, backend, dt, Some(1), None);
    let mut touched = false;
    for _ in 0..1_000_000 {
        s.step();
        let c = s.stats().wall_contacts > 0;
        touched |= c;
        if touched && !c && s.state.v[0].z > 0.0 {
            break;
        }
    }
    (s.state.w[0].y, s.state.v[0].x / vel.x)
}

/// Rigid-body sliding-branch reference of test 4 (validation.md §4), valid for
/// tan θ ≥ 3.5 μ (1+e): (ω' = 2.5 μ (1+e) v cos θ / R about +y for motion along +x,
/// v_t'/v_t = 1 − μ (1+e) cot θ).
pub fn oblique_reference(theta_deg: f64) -> (f64, f64) {
    let (r, v, mu, e) = (0.0025, 3.9, 0.092, 0.98);
    let th = theta_deg.to_radians();
    (
        2.5 * mu * (1.0 + e) * v * th.cos() / r,
        1.0 - mu * (1.0 + e) / th.tan(),
    )
}

/// Friction coefficient of the grain–floor pair of [`incline_roll`].
pub const INCLINE_MU: f64 = 0.25;

/// A sphere (r = 5 mm, E = 1e7 Pa, μ = 0.5 on the grain and 0 on the rigid floor, so
/// μ_s = μ_d = [`INCLINE_MU`] for the pair: `build::model` takes the mean) starting at rest at its equilibrium overlap on
/// a rigid floor under gravity tilted by θ; the acceleration along the slope from the
/// velocity gained between 0.02 s and 0.2 s (closed form for rolling: 5/7 g sin θ).
pub fn incline_roll(theta_deg: f64, safety: f64, backend: BackendKind) -> f64 {
    let (r, rho, g0) = (0.005, 2500.0, 9.81);
    let th = theta_deg.to_radians();
    let mats = vec![material("glass", 1e7, 0.25, rho, 0.5, 0.5, 0.5), rigid()];
    let l = laws(
        NormalLawKind::HertzMindlin,
        TangentialLawKind::Mindlin,
        true,
    );
    let e_star = 1e7 / (1.0 - 0.25f64 * 0.25);
    let w = sphere_mass(r, rho) * g0 * th.cos();
    let delta = (3.0 * w / (4.0 * e_star * r.sqrt())).powf(2.0 / 3.0);
    let mut g = GrainSet::default();
    g.push(r, 0, 0, Vec3::new(0.0, 0.0, r - delta), Vec3::ZERO);
    let m = model(
        mats,
        l,
        g,
        vec![plane(Vec3::ZERO, Vec3::Z, 1)],
        g0 * Vec3::new(th.sin(), 0.0, -th.cos()),
    );
    let mut s = sim(&m, backend, auto_dt(&m, safety), Some(1), None);
    let mut v1 = None;
    while s.state.time < 0.2 {
        s.step();
        if v1.is_none() && s.state.time >= 0.02 {
            v1 = Some((s.state.time, s.state.v[0].x));
        }
    }
    let (t1, v1) = v1.unwrap_or((0.0, 0.0));
    (s.state.v[0].x - v1) / (s.state.time - t1)
}

/// The base pressure (Pa) of a small bed (8×8×6 grains, d = 10 mm) settled for `t_s`: the
/// elastic Hertz force of every grain touching the floor, over the floor area.
pub fn bed_base_pressure(t_s: f64, safety: f64, backend: BackendKind, skin_m: Option<f64>) -> f64 {
    let m = small_bed(8, 6, 0.01, 0.1, 11);
    let mut s = sim(&m, backend, auto_dt(&m, safety), None, skin_m);
    while s.state.time < t_s {
        s.step();
    }
    let e_star = crate::contact::pair::effective_young(&m.materials[0], &m.materials[1]);
    let side = 8.0 * 1.1 * 0.01;
    let st = &s.state;
    let force: f64 = (0..st.len())
        .map(|i| {
            let d = st.radius[i] - st.x[i].z;
            if d > 0.0 {
                4.0 / 3.0 * e_star * st.radius[i].sqrt() * d.powf(1.5)
            } else {
                0.0
            }
        })
        .sum();
    force / (side * side)
}

/// A rotating drum: radius 60 mm, depth 30 mm between two planes, axis along y through
/// the origin, turning at `omega` rad/s; `count` glass grains of 6 mm (E = 5 MPa, e = 0.5,
/// μ_s = 0.5, μ_d = 0.4) loaded as a lattice from the bottom up; steel walls with friction
/// `wall_mu` (μ_s, μ_d) (a pair takes the mean of its two materials').
pub fn drum_model(omega: f64, count: usize, wall_mu: (f64, f64)) -> Model {
    let (radius, depth, d) = (0.06, 0.03, 0.006);
    let mut g = GrainSet::default();
    let sp = 1.1 * d;
    let mut k = 0usize;
    'fill: for iz in 0..20 {
        for ix in 0..20 {
            for iy in 0..4 {
                let p = Vec3::new(
                    -0.045 + ix as f64 * sp,
                    0.006 + iy as f64 * sp,
                    -0.05 + iz as f64 * sp,
                );
                if (p.x * p.x + p.z * p.z).sqrt() < radius - d {
                    g.push(0.5 * d, 0, 0, p, Vec3::ZERO);
                    k += 1;
                    if k == count {
                        break 'fill;
                    }
                }
            }
        }
    }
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
            height_m: depth,
            bottom: false,
            orifice_radius_m: 0.0,
            orifice_opens_at_s: 0.0,
            angular_velocity_rad_s: omega,
        },
    };
    let walls = vec![
        drum,
        plane(Vec3::ZERO, Vec3::Y, 1),
        plane(Vec3::new(0.0, depth, 0.0), -Vec3::Y, 1),
    ];
    let mats = vec![
        material("glass", 5e6, 0.3, 2500.0, 0.5, 0.5, 0.4),
        material("steel", 2e11, 0.3, 7800.0, 0.5, wall_mu.0, wall_mu.1),
    ];
    let l = laws(
        NormalLawKind::HertzMindlin,
        TangentialLawKind::Mindlin,
        true,
    );
    let mut m = model(mats, l, g, walls, Vec3::new(0.0, 0.0, -9.81));
    m.control.expected_speed_m_s = omega.abs() * radius + (2.0 * 9.81 * 2.0 * radius).sqrt();
    m
}

/// Mean kinetic energy (J) over the second half of a `t_s` run of [`drum_model`] with
/// 240 grains at 4 rad/s (Froude number ω²R/g = 0.1, cascading).
pub fn drum_kinetic_energy(
    t_s: f64,
    safety: f64,
    backend: BackendKind,
    skin_m: Option<f64>,
) -> f64 {
    let m = drum_model(4.0, 240, (0.5, 0.4));
    let mut s = sim(&m, backend, auto_dt(&m, safety), None, skin_m);
    let (mut sum, mut n) = (0.0, 0usize);
    while s.state.time < t_s {
        s.step();
        if s.state.time > 0.5 * t_s {
            sum += s.state.ke_trans() + s.state.ke_rot();
            n += 1;
        }
    }
    sum / n.max(1) as f64
}
