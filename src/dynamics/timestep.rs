//! Stability limits of the explicit time step and the automatic choice of dt.
//!
//! Three limits are computed over every material pair the run can form, for its smallest
//! (lightest) grain, against a grain of the same size and against a wall:
//! - the Rayleigh step dt_R = π R √(ρ/G) / (0.1631 ν + 0.8766) (validation.md §6);
//! - the elastic Hertz contact time at the expected top speed,
//!   t_c = 2.8683 (m*²/(R* E*² v))^{1/5} (validation.md §2), for every law with a
//!   Hertz-like stiffness, and the duration π/ω of a collision for spring laws;
//! - the stability bound of velocity Verlet on every spring and dashpot a contact has:
//!   the normal spring and dashpot on m*, the tangential ones on m*/3.5 (translation plus
//!   rotation of solid spheres) and the rolling spring k_r = 2.25 k_n μ_r² R*² with its
//!   dashpot η_r 2√(I_r k_r) on the rolling inertia I_r (solid spheres). The dashpots of
//!   the linear and Hertz–Mindlin laws enter as their damping ratio ζ (the normal law's,
//!   for the tangential mode too), the generalized laws' as their coefficient c, the
//!   rolling one as η_r; a generalized tangential spring β k ξ^{β−1} is taken at ξ = the
//!   largest normal overlap. Each is a damped oscillator
//!   x'' + b x' + ω² x = 0 (ω² = k/m, b = c/m = 2ζω), whose explicit central-difference
//!   (velocity Verlet) step is stable for
//!   dt < (2/ω)(√(1+ζ²) − ζ) = 2 / (√(ω² + b²/4) + b/2)
//!   (O'Sullivan & Bray 2004, "Selecting a suitable time step for discrete element
//!   simulations that use the central difference time integration scheme", Eng. Comput.
//!   21, eq. 9; Bathe, *Finite Element Procedures*, §9.4.5). The second form also holds for
//!   a dashpot without spring (ω = 0: dt < 2m/c). A fixed dt above this bound is refused
//!   (it would blow up), unless the user insists.
//!
//! The automatic dt is `safety × min(dt_R, t_c, 2/ω)`. The default safety 0.2 is the
//! usual 20% of the Rayleigh step and gives 10–16 steps per collision at the expected top
//! speed (the 2/ω bound is 0.5–0.64 t_c). Measured by `mixdem bench accuracy` at the
//! default, for a single impact at that top speed: error in e 0.55% (Hertz–Mindlin, e =
//! 0.5), 1.3% (Walton–Braun), 3.5% (linear spring-dashpot), F_max 0.24% (Hertz); slower
//! contacts (most contacts in a bed) last longer and are resolved better. Set
//! `run.dt_safety` to 0.1 to divide those errors by about four (second order).
//!
//! Each limit records its [`Driver`]: the scenario parameter that sets it, named in the
//! messages that refuse a time step.

use crate::contact::cohesion::{CohesionLaw, MIN_GAP_OVER_R};
use crate::contact::normal::{NormalLaw, hertz};
use crate::contact::rolling::RollingLaw;
use crate::contact::tangential::TangentialLaw;
use crate::contact::{PairGeometry, PairTable};
use crate::model::{Model, NormalLawKind, TangentialLawKind};

/// Default fraction of the smallest limit used as dt.
pub const DEFAULT_SAFETY: f64 = 0.2;

/// Above this expected speed (m/s) a Hertz contact-time limit is blamed on
/// `run.expected_speed_m_s` rather than on `young_pa`: granular flows stay far below the
/// speed of sound in the grains (km/s).
const SANE_SPEED_M_S: f64 = 1e3;

/// Below this grain diameter (m) a Rayleigh limit is blamed on the grain size rather than
/// on `young_pa`: DEM grains are at least micrometres (finer powders are not simulated
/// grain by grain).
const MIN_DIAMETER_M: f64 = 1e-6;

/// The scenario parameter that sets a limit.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Driver {
    /// No grain: nothing limits dt.
    Nothing,
    /// The Rayleigh step of material `material` (its `young_pa`, with its density, its
    /// Poisson ratio and its smallest grain).
    Rayleigh {
        /// Material id.
        material: u16,
        /// Diameter of its smallest grain (m).
        diameter_m: f64,
    },
    /// The Hertz contact time of the pair of materials `a`, `b` at the expected speed.
    HertzTime {
        /// Material id of the grain.
        a: u16,
        /// Material id of the partner (grain or wall).
        b: u16,
    },
    /// The normal spring: Young's modulus of `a`, `b` for the Hertz laws, else the law's
    /// stiffness parameter.
    NormalSpring {
        /// Material id of the grain.
        a: u16,
        /// Material id of the partner.
        b: u16,
    },
    /// The normal dashpot `contact.normal.c` of the generalized law.
    NormalDashpot,
    /// The tangential spring (its stiffness parameter; `young_pa` for Mindlin).
    TangentialSpring {
        /// Material id of the grain.
        a: u16,
        /// Material id of the partner.
        b: u16,
    },
    /// The tangential dashpot `contact.tangential.c` of the generalized law.
    TangentialDashpot,
    /// The rolling spring-dashpot: the pair's `mu_rolling` (k_r ∝ μ_r²) and
    /// `contact.rolling.damping`.
    Rolling {
        /// Material id of the grain.
        a: u16,
        /// Material id of the partner.
        b: u16,
    },
    /// A liquid bridge's lubrication dashpot 6πηR*²/S_min: the liquid's `viscosity_pa_s`.
    Lubrication {
        /// Material id of the grain.
        a: u16,
    },
}

impl Driver {
    /// The field path of the parameter (`materials[0].young_pa`, `contact.normal.c`, ...)
    /// and a sentence on how to change it so that dt grows.
    pub fn field_and_fix(&self, model: &Model) -> (String, String) {
        let young = |m: u16| format!("materials[{m}].young_pa");
        let stiffer = |a: u16, b: u16| {
            let e = |m: u16| model.materials.get(m as usize).map_or(0.0, |m| m.young_pa);
            if e(a) >= e(b) { a } else { b }
        };
        let soften = "lower it to a realistic value: soft DEM grains use 1e6–1e8 Pa, and a \
                      stiffer contact needs a smaller time step";
        match *self {
            Driver::Nothing => ("run.dt_s".into(), "add grains".into()),
            Driver::Rayleigh {
                material,
                diameter_m,
            } if diameter_m < MIN_DIAMETER_M => (
                "grains".into(),
                format!(
                    "use grain diameters of at least {MIN_DIAMETER_M:e} m: the smallest grain \
                     of materials[{material}] is {diameter_m:.3e} m, and the time step shrinks \
                     with the grain size"
                ),
            ),
            Driver::Rayleigh { material, .. } => (young(material), soften.into()),
            Driver::HertzTime { a, b } => {
                if model.control.expected_speed_m_s > SANE_SPEED_M_S {
                    (
                        "run.expected_speed_m_s".into(),
                        "give the highest grain speed the scene reaches (m/s), or leave the \
                         field out to estimate it from the drop height"
                            .into(),
                    )
                } else {
                    (young(stiffer(a, b)), soften.into())
                }
            }
            Driver::NormalSpring { a, b } => match model.laws.normal {
                NormalLawKind::Linear { .. } => (
                    "contact.normal.stiffness_n_m".into(),
                    "lower the stiffness".into(),
                ),
                NormalLawKind::WaltonBraun { .. } => (
                    "contact.normal.k_load_n_m".into(),
                    "lower the loading stiffness (the unloading one is k_load/e²: a small \
                     restitution also stiffens it)"
                        .into(),
                ),
                NormalLawKind::Generalized { .. } => {
                    ("contact.normal.k".into(), "lower the stiffness k".into())
                }
                NormalLawKind::Hertz | NormalLawKind::HertzMindlin => {
                    Driver::HertzTime { a, b }.field_and_fix(model)
                }
            },
            Driver::NormalDashpot => (
                "contact.normal.c".into(),
                "lower the damping c: a dashpot c on a grain of mass m needs dt < 2m/c".into(),
            ),
            Driver::TangentialSpring { a, b } => match model.laws.tangential {
                TangentialLawKind::Spring { .. } => (
                    "contact.tangential.stiffness_n_m".into(),
                    "lower the tangential stiffness".into(),
                ),
                TangentialLawKind::Generalized { .. } => (
                    "contact.tangential.k".into(),
                    "lower the tangential stiffness k".into(),
                ),
                _ => Driver::HertzTime { a, b }.field_and_fix(model),
            },
            Driver::TangentialDashpot => (
                "contact.tangential.c".into(),
                "lower the damping c: a dashpot c on a grain of mass m needs dt < 2m/(3.5 c)"
                    .into(),
            ),
            Driver::Lubrication { a } => (
                format!("materials[{a}].viscosity_pa_s"),
                "lower the viscosity: the lubrication force at the smallest gap (1% of R*) is \
                 a dashpot 6πηR*/0.01, which needs dt < 2m/c"
                    .into(),
            ),
            Driver::Rolling { a, b } => (
                format!("materials[{}].mu_rolling", stiffer_mu(model, a, b)),
                "lower mu_rolling (the rolling spring grows with its square) or \
                 contact.rolling.damping"
                    .into(),
            ),
        }
    }
}

/// The material of the pair with the larger rolling friction.
fn stiffer_mu(model: &Model, a: u16, b: u16) -> u16 {
    let mu = |m: u16| {
        model
            .materials
            .get(m as usize)
            .map_or(0.0, |m| m.mu_rolling)
    };
    if mu(a) >= mu(b) { a } else { b }
}

/// The limits of a run, in seconds.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Limits {
    /// Rayleigh time step.
    pub rayleigh_s: f64,
    /// Shortest collision duration at the expected speed.
    pub contact_time_s: f64,
    /// Velocity Verlet stability bound on the stiffest contact spring or dashpot.
    pub stability_s: f64,
    /// What sets the Rayleigh step.
    pub rayleigh_by: Driver,
    /// What sets the contact time.
    pub contact_time_by: Driver,
    /// What sets the stability bound.
    pub stability_by: Driver,
}

impl Limits {
    /// The smallest of the three.
    pub fn min(&self) -> f64 {
        self.rayleigh_s
            .min(self.contact_time_s)
            .min(self.stability_s)
    }

    /// What sets the smallest of the three.
    pub fn min_by(&self) -> Driver {
        let m = self.min();
        if self.stability_s == m {
            self.stability_by
        } else if self.contact_time_s == m {
            self.contact_time_by
        } else {
            self.rayleigh_by
        }
    }
}

/// The stable step of velocity Verlet on x'' + b x' + ω² x = 0, `omega2` = ω² (1/s²),
/// `b` = c/m (1/s): 2 / (√(ω² + b²/4) + b/2), infinite when both are 0 (see the module
/// docs for the source).
pub fn damped_bound(omega2: f64, b: f64) -> f64 {
    2.0 / ((omega2 + 0.25 * b * b).sqrt() + 0.5 * b)
}

/// Keep the smaller of `(limit, driver)` and `(t, by)`; a NaN limit wins (it is the
/// worst: no step is safe).
fn keep(limit: &mut f64, driver: &mut Driver, t: f64, by: Driver) {
    if t < *limit || t.is_nan() && !limit.is_nan() {
        *limit = t;
        *driver = by;
    }
}

/// Compute the limits of `model` with its pair laws.
pub fn limits(model: &Model, laws: &PairTable) -> Limits {
    let g = &model.grains;
    let v = model.control.expected_speed_m_s.max(1e-3);
    let mut lim = Limits {
        rayleigh_s: f64::INFINITY,
        contact_time_s: f64::INFINITY,
        stability_s: f64::INFINITY,
        rayleigh_by: Driver::Nothing,
        contact_time_by: Driver::Nothing,
        stability_by: Driver::Nothing,
    };
    // smallest grain (and its mass) per material
    let nmat = model.materials.len();
    let mut smallest: Vec<Option<(f64, f64)>> = vec![None; nmat];
    for i in 0..g.len() {
        let material = g.material[i];
        let mat = &model.materials[material as usize];
        let r = g.radius[i];
        let m = mat.density_kg_m3 * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
        let s = &mut smallest[material as usize];
        if s.is_none_or(|(_, m0)| m < m0) {
            *s = Some((r, m));
        }
        let shear = mat.young_pa / (2.0 * (1.0 + mat.poisson));
        let dt_r = std::f64::consts::PI * r * (mat.density_kg_m3 / shear).sqrt()
            / (0.1631 * mat.poisson + 0.8766);
        keep(
            &mut lim.rayleigh_s,
            &mut lim.rayleigh_by,
            dt_r,
            Driver::Rayleigh {
                material,
                diameter_m: 2.0 * r,
            },
        );
    }
    let wall_mats: Vec<u16> = model.walls.iter().map(|w| w.material).collect();
    // solid-sphere inertia of a grain, for the rolling spring
    let inertia = |r: f64, m: f64| 0.4 * m * r * r;
    for a in 0..nmat {
        let Some((r, m)) = smallest[a] else { continue };
        // against a like grain of the other grain materials, and against each wall material
        let mut partners: Vec<(u16, PairGeometry)> = Vec::new();
        for (b, sb) in smallest.iter().enumerate() {
            if let Some((rb, mb)) = *sb {
                let (ia, ib) = (inertia(r, m), inertia(rb, mb));
                partners.push((
                    b as u16,
                    PairGeometry {
                        r_eff: r * rb / (r + rb),
                        m_eff: m * mb / (m + mb),
                        i_roll: ia * ib / (ia + ib),
                        radii: (r, rb),
                    },
                ));
            }
        }
        for &w in &wall_mats {
            partners.push((
                w,
                PairGeometry {
                    r_eff: r,
                    m_eff: m,
                    // as the wall contacts take it: about the contact point
                    i_roll: inertia(r, m) + m * r * r,
                    radii: (r, f64::INFINITY),
                },
            ));
        }
        for (b, geo) in partners {
            pair_limits(&mut lim, laws, (a as u16, b), &geo, v);
        }
    }
    lim
}

/// The contact-time and stability limits of the pair of materials `(a, b)` with
/// geometry `geo` at the expected speed `v`.
fn pair_limits(lim: &mut Limits, laws: &PairTable, (a, b): (u16, u16), geo: &PairGeometry, v: f64) {
    let law = laws.get(a, b);
    let k_n = law.normal.max_stiffness(geo, v) + adhesive_stiffness(&law.cohesion, geo, v);
    let tc = match law.normal {
        NormalLaw::Hertz(h) => hertz::contact_time(h.e_star, geo, v),
        NormalLaw::HertzMindlin(h) => hertz::contact_time(h.e_star, geo, v),
        NormalLaw::WaltonBraun(wb) => {
            0.5 * std::f64::consts::PI
                * ((geo.m_eff / wb.k_load).sqrt() + (geo.m_eff / wb.k_unload).sqrt())
        }
        _ => std::f64::consts::PI * (geo.m_eff / k_n).sqrt(),
    };
    let hertz_like = matches!(law.normal, NormalLaw::Hertz(_) | NormalLaw::HertzMindlin(_));
    let tc_by = if hertz_like {
        Driver::HertzTime { a, b }
    } else {
        Driver::NormalSpring { a, b }
    };
    keep(&mut lim.contact_time_s, &mut lim.contact_time_by, tc, tc_by);
    let m = geo.m_eff;
    let mut bound = |t: f64, by: Driver| keep(&mut lim.stability_s, &mut lim.stability_by, t, by);
    // normal: spring k_n, dashpot c = 2ζ√(m k_n) (or the generalized law's own c)
    let (zeta, c_n) = match law.normal {
        NormalLaw::Generalized(l) => (None, l.c),
        other => (Some(other.damping_ratio()), 0.0),
    };
    let omega2 = k_n / m;
    let b_n = zeta.map_or(c_n / m, |z| 2.0 * z * omega2.sqrt());
    let spring_by = Driver::NormalSpring { a, b };
    let normal_by = if 0.25 * b_n * b_n > omega2 && zeta.is_none() {
        Driver::NormalDashpot
    } else {
        spring_by
    };
    bound(damped_bound(omega2, b_n), normal_by);
    // a bridge's lubrication: a dashpot at the smallest gap
    if let CohesionLaw::Bridge(l) = law.cohesion
        && l.viscosity > 0.0
    {
        let c = 6.0 * std::f64::consts::PI * l.viscosity * geo.r_eff / MIN_GAP_OVER_R;
        bound(damped_bound(omega2, b_n + c / m), Driver::Lubrication { a });
    }
    // tangential, on m/3.5: the same ζ as the normal law, or the generalized law's c
    let d = hertz_like_overlap(&law.normal, geo, v);
    let zeta_n = law.normal.damping_ratio();
    let (k_t, b_t, dashpot) = match law.tangential {
        TangentialLaw::None => (0.0, 0.0, false),
        TangentialLaw::Spring(s) => (s.k, 2.0 * zeta_n * (3.5 * s.k / m).sqrt(), false),
        TangentialLaw::Mindlin(mi) => {
            let k = 8.0 * mi.g_star * (geo.r_eff * d).sqrt();
            (k, 2.0 * zeta_n * (3.5 * k / m).sqrt(), false)
        }
        // stiffness β k ξ^{β−1}, taken at ξ = the largest normal overlap
        TangentialLaw::Generalized(l) => (l.beta * l.k * d.powf(l.beta - 1.0), 3.5 * l.c / m, true),
    };
    let w2_t = 3.5 * k_t / m;
    let tangential_by = if dashpot && 0.25 * b_t * b_t > w2_t {
        Driver::TangentialDashpot
    } else {
        Driver::TangentialSpring { a, b }
    };
    if k_t > 0.0 || b_t > 0.0 {
        bound(damped_bound(w2_t, b_t), tangential_by);
    }
    // rolling spring k_r = 2.25 k_n μ_r² R*² on the rolling inertia, damping ratio η_r
    if let RollingLaw::SpringDashpot(l) = law.rolling
        && geo.i_roll > 0.0
    {
        let k_r = 2.25 * k_n * l.mu_r * l.mu_r * geo.r_eff * geo.r_eff;
        let w2_r = k_r / geo.i_roll;
        if w2_r > 0.0 {
            bound(
                damped_bound(w2_r, 2.0 * l.damping * w2_r.sqrt()),
                Driver::Rolling { a, b },
            );
        }
    }
}

/// What a cohesion law adds to the normal stiffness (N/m): JKR's stiffness above Hertz's at
/// the Hertz impact's largest overlap (the neck widens the contact). The other laws add
/// none: DMT's pull is constant in contact, SJKR's −k A and a bridge's pull soften the
/// contact (a negative stiffness lowers ω), and the explicit step is bounded by the
/// stiffest contact.
fn adhesive_stiffness(law: &CohesionLaw, geo: &PairGeometry, v: f64) -> f64 {
    match law {
        CohesionLaw::Jkr(j) => {
            let d = hertz::max_overlap(j.e_star, geo, v);
            let hertz = 2.0 * j.e_star * (geo.r_eff * d).sqrt();
            (j.stiffness(geo.r_eff, d) - hertz).max(0.0)
        }
        _ => 0.0,
    }
}

/// The largest normal overlap of a head-on impact at `v` (m): the Hertz one, else 1% of
/// R* (the scale at which the tangential stiffness of the other laws is taken).
fn hertz_like_overlap(law: &NormalLaw, geo: &PairGeometry, v: f64) -> f64 {
    match law {
        NormalLaw::Hertz(h) => hertz::max_overlap(h.e_star, geo, v),
        NormalLaw::HertzMindlin(h) => hertz::max_overlap(h.e_star, geo, v),
        _ => geo.r_eff * 0.01,
    }
}

impl std::fmt::Display for Driver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Driver::Nothing => write!(f, "no grain"),
            Driver::Rayleigh {
                material,
                diameter_m,
            } => write!(
                f,
                "the Rayleigh step of materials[{material}] on its smallest grain, d = \
                 {diameter_m:.3e} m"
            ),
            Driver::HertzTime { .. } => {
                write!(f, "the Hertz contact time at run.expected_speed_m_s")
            }
            Driver::NormalSpring { .. } => write!(f, "the normal contact spring"),
            Driver::NormalDashpot => write!(f, "the normal dashpot"),
            Driver::TangentialSpring { .. } => write!(f, "the tangential contact spring"),
            Driver::TangentialDashpot => write!(f, "the tangential dashpot"),
            Driver::Rolling { .. } => write!(f, "the rolling spring-dashpot"),
            Driver::Lubrication { .. } => write!(f, "the liquid bridges' lubrication"),
        }
    }
}

/// The scenario parameter that sets the normal contact stiffness of `model`'s law, for
/// messages that ask for stiffer (or softer) contacts: `young_pa` of the materials for the
/// Hertz laws, else the law's own stiffness field.
pub fn stiffness_field(model: &Model) -> &'static str {
    match model.laws.normal {
        NormalLawKind::Hertz | NormalLawKind::HertzMindlin => "the materials' young_pa",
        NormalLawKind::Linear { .. } => "contact.normal.stiffness_n_m",
        NormalLawKind::WaltonBraun { .. } => "contact.normal.k_load_n_m",
        NormalLawKind::Generalized { .. } => "contact.normal.k",
    }
}
