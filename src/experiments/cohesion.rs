//! Cohesive contacts in the engine: two grains (or a grain and a wall) under JKR or a
//! liquid bridge, for the checks against closed forms (`tests/cohesion.rs`).

use super::build::{material, model, plane, rigid, sim, sphere_mass};
use crate::contact::PairGeometry;
use crate::contact::cohesion::Jkr;
use crate::contact::normal::hertz;
use crate::contact::pair::effective_young;
use crate::math::Vec3;
use crate::model::*;
use crate::run::{BackendKind, Simulation};

/// Grain radius of the JKR cases (m).
pub const R: f64 = 1e-3;
/// Grain density (kg/m³).
pub const RHO: f64 = 2500.0;

/// A soft glass-like material (E = 10 MPa, ν = 0.3, ρ = 2500 kg/m³), elastic (e = 1),
/// frictionless; its cohesion comes with the laws ([`cohesive_laws`]).
pub fn soft() -> Material {
    material("soft", 1e7, 0.3, RHO, 1.0, 0.0, 0.0)
}

/// Elastic Hertz contacts, no friction, with the cohesion law `law` and these pair
/// coefficients for every material pair (`n` materials).
pub fn cohesive_laws(law: CohesionLawKind, c: CohesionCoefficients, n: usize) -> ContactLaws {
    ContactLaws {
        normal: NormalLawKind::Hertz,
        tangential: TangentialLawKind::None,
        friction: FrictionMode::SlipSpeed { epsilon_m_s: 1e-4 },
        rolling: RollingLawKind::None,
        clamp_attractive: true,
        cohesion: Cohesion {
            law,
            pairs: vec![c; n * n],
            liquid_fraction: vec![0.0; n],
            bridge_volume_m3: None,
        },
    }
}

/// The JKR pair constants and effective geometry of the head-on case: two grains of
/// [`soft`] (or one on a rigid wall).
pub fn jkr_case(w: f64, wall: bool) -> (Jkr, PairGeometry) {
    let (g, r) = (soft(), rigid());
    let e_star = if wall {
        effective_young(&g, &r)
    } else {
        effective_young(&g, &g)
    };
    let m = sphere_mass(R, RHO);
    let geo = if wall {
        PairGeometry {
            r_eff: R,
            m_eff: m,
            i_roll: 0.0,
            radii: (R, f64::INFINITY),
        }
    } else {
        PairGeometry {
            r_eff: 0.5 * R,
            m_eff: 0.5 * m,
            i_roll: 0.0,
            radii: (R, R),
        }
    };
    (Jkr { w, e_star }, geo)
}

/// Thornton & Ning's sticking velocity V_s = 1.035 (F_c⁵/(m*³E*²R*))^{1/6} (m/s): the
/// approach speed whose kinetic energy the neck takes on separation.
pub fn sticking_velocity(l: &Jkr, g: &PairGeometry) -> f64 {
    let f_c = l.scales(g.r_eff).f_c;
    1.035 * (f_c.powi(5) / (g.m_eff.powi(3) * l.e_star * l.e_star * g.r_eff)).powf(1.0 / 6.0)
}

/// A head-on JKR impact at relative speed `v` (m/s), g = 0, elastic Hertz with JKR of work
/// of adhesion `w`; `wall`: a grain on a rigid plane. Returns whether the grains stick (are
/// still within the bond's reach after 40 contact times).
pub fn jkr_sticks(w: f64, v: f64, wall: bool, backend: BackendKind) -> bool {
    let (l, geo) = jkr_case(w, wall);
    let coef = CohesionCoefficients {
        work_of_adhesion_j_m2: w,
        ..Default::default()
    };
    let laws = cohesive_laws(CohesionLawKind::Jkr, coef, 2);
    let mut g = GrainSet::default();
    let t_c = hertz::contact_time(l.e_star, &geo, v);
    let dt = t_c / 200.0;
    let gap = 2.37 * v * dt;
    let walls = if wall {
        g.push(
            R,
            0,
            0,
            Vec3::new(R + gap, 0.0, 0.0),
            Vec3::new(-v, 0.0, 0.0),
        );
        vec![plane(Vec3::ZERO, Vec3::X, 1)]
    } else {
        g.push(
            R,
            0,
            0,
            Vec3::new(-(R + 0.5 * gap), 0.0, 0.0),
            Vec3::new(0.5 * v, 0.0, 0.0),
        );
        g.push(
            R,
            0,
            0,
            Vec3::new(R + 0.5 * gap, 0.0, 0.0),
            Vec3::new(-0.5 * v, 0.0, 0.0),
        );
        vec![]
    };
    let mut m = model(vec![soft(), rigid()], laws, g, walls, Vec3::ZERO);
    m.control.expected_speed_m_s = v;
    let mut s = sim(&m, backend, dt, Some(1), None);
    let reach = -l.separation(geo.r_eff);
    let gap_of = |s: &Simulation| {
        if wall {
            s.state.x[0].x - R
        } else {
            s.state.x[1].x - s.state.x[0].x - 2.0 * R
        }
    };
    let steps = (40.0 * t_c / dt) as usize;
    for _ in 0..steps {
        s.step();
        if gap_of(&s) > 2.0 * reach {
            return false;
        }
    }
    true
}

/// The approach speed (m/s) between sticking and rebounding, by bisection over
/// [`lo`, `hi`] to a relative width of 1e-3.
pub fn jkr_threshold(w: f64, wall: bool, backend: BackendKind, (lo, hi): (f64, f64)) -> f64 {
    let (mut lo, mut hi) = (lo, hi);
    while hi / lo > 1.001 {
        let mid = (lo * hi).sqrt();
        if jkr_sticks(w, mid, wall, backend) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (lo * hi).sqrt()
}

/// Density of the grains driven at a constant speed (kg/m³): a contact force of 1 N
/// changes a 1 mm grain's speed by 2.4e-10 m/s per second, so the grains move as their
/// initial velocities say (displacement control).
pub const HEAVY: f64 = 1e12;

/// Two grains of radius [`R`] and density [`HEAVY`] on the x axis, starting at overlap
/// `overlap` (m, < 0 apart) and separating at relative speed `v` (m/s, < 0: approaching),
/// with the cohesion `cohesion` on elastic Hertz contacts; each step's overlap (m) and
/// the normal force on grain 0 (N, > 0 repulsive), for `steps` steps of `dt`.
pub fn driven_pair(
    cohesion: Cohesion,
    overlap: f64,
    v: f64,
    dt: f64,
    steps: usize,
    backend: BackendKind,
) -> Vec<(f64, f64)> {
    let mut mat = soft();
    mat.density_kg_m3 = HEAVY;
    let laws = ContactLaws {
        cohesion,
        ..cohesive_laws(CohesionLawKind::None, CohesionCoefficients::default(), 1)
    };
    let half = 0.5 * (2.0 * R - overlap);
    let mut g = GrainSet::default();
    g.push(
        R,
        0,
        0,
        Vec3::new(-half, 0.0, 0.0),
        Vec3::new(-0.5 * v, 0.0, 0.0),
    );
    g.push(
        R,
        0,
        0,
        Vec3::new(half, 0.0, 0.0),
        Vec3::new(0.5 * v, 0.0, 0.0),
    );
    let m = model(vec![mat], laws, g, vec![], Vec3::ZERO);
    let mut s = sim(&m, backend, dt, Some(1), None);
    let mut out = Vec::with_capacity(steps);
    for _ in 0..steps {
        s.step();
        let d = 2.0 * R - (s.state.x[1].x - s.state.x[0].x);
        // the force on grain 0 points to −x when repulsive
        out.push((d, -s.state.f[0].x));
    }
    out
}

/// The cohesion of a JKR pair of work of adhesion `w` (J/m²), one material.
pub fn jkr_cohesion(w: f64) -> Cohesion {
    cohesive_laws(
        CohesionLawKind::Jkr,
        CohesionCoefficients {
            work_of_adhesion_j_m2: w,
            ..Default::default()
        },
        1,
    )
    .cohesion
}

/// The cohesion of liquid bridges of volume `volume` (m³) of water (γ = 0.072 N/m, θ =
/// 20°) of viscosity `viscosity` (Pa s), one material.
pub fn bridge_cohesion(volume: f64, viscosity: f64) -> Cohesion {
    Cohesion {
        bridge_volume_m3: Some(volume),
        ..cohesive_laws(
            CohesionLawKind::LiquidBridge,
            CohesionCoefficients {
                surface_tension_n_m: 0.072,
                contact_angle_rad: 20f64.to_radians(),
                viscosity_pa_s: viscosity,
                ..Default::default()
            },
            1,
        )
        .cohesion
    }
}
