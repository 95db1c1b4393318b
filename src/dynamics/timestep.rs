//! Stability limits of the explicit time step and the automatic choice of dt.
//!
//! Three limits are computed over every material pair the run can form, for its smallest
//! (lightest) grain, against a grain of the same size and against a wall:
//! - the Rayleigh step dt_R = π R √(ρ/G) / (0.1631 ν + 0.8766) (validation.md §6);
//! - the elastic Hertz contact time at the expected top speed,
//!   t_c = 2.8683 (m*²/(R* E*² v))^{1/5} (validation.md §2), for every law with a
//!   Hertz-like stiffness, and the duration π/ω of a collision for spring laws;
//! - the stability bound of velocity Verlet on the stiffest spring a contact reaches,
//!   dt < (2/ω)(√(1+ζ²) − ζ), ω² = k_max/m*, with the tangential spring acting on
//!   3.5/m* (translation plus rotation of solid spheres). A fixed dt above this bound is
//!   refused (it would blow up), unless the user insists.
//!
//! The automatic dt is `safety × min(dt_R, t_c, 2/ω)`. The default safety 0.2 is the
//! usual 20% of the Rayleigh step and gives 10–16 steps per collision at the expected top
//! speed (the 2/ω bound is 0.5–0.64 t_c). Measured by `mixdem bench accuracy` at the
//! default, for a single impact at that top speed: error in e 0.55% (Hertz–Mindlin, e =
//! 0.5), 1.3% (Walton–Braun), 3.5% (linear spring-dashpot), F_max 0.24% (Hertz); slower
//! contacts (most contacts in a bed) last longer and are resolved better. Set
//! `run.dt_safety` to 0.1 to divide those errors by about four (second order).

use crate::contact::normal::{NormalLaw, hertz};
use crate::contact::tangential::TangentialLaw;
use crate::contact::{PairGeometry, PairTable};
use crate::model::Model;

/// Default fraction of the smallest limit used as dt.
pub const DEFAULT_SAFETY: f64 = 0.2;

/// The limits of a run, in seconds.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Limits {
    /// Rayleigh time step.
    pub rayleigh_s: f64,
    /// Shortest collision duration at the expected speed.
    pub contact_time_s: f64,
    /// Velocity Verlet stability bound on the stiffest contact spring.
    pub stability_s: f64,
}

impl Limits {
    /// The smallest of the three.
    pub fn min(&self) -> f64 {
        self.rayleigh_s
            .min(self.contact_time_s)
            .min(self.stability_s)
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
    };
    // smallest grain (and its mass) per material
    let nmat = model.materials.len();
    let mut smallest: Vec<Option<(f64, f64)>> = vec![None; nmat];
    for i in 0..g.len() {
        let mat = &model.materials[g.material[i] as usize];
        let r = g.radius[i];
        let m = mat.density_kg_m3 * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
        let s = &mut smallest[g.material[i] as usize];
        if s.is_none_or(|(_, m0)| m < m0) {
            *s = Some((r, m));
        }
        let shear = mat.young_pa / (2.0 * (1.0 + mat.poisson));
        let dt_r = std::f64::consts::PI * r * (mat.density_kg_m3 / shear).sqrt()
            / (0.1631 * mat.poisson + 0.8766);
        lim.rayleigh_s = lim.rayleigh_s.min(dt_r);
    }
    let wall_mats: Vec<u16> = model.walls.iter().map(|w| w.material).collect();
    for a in 0..nmat {
        let Some((r, m)) = smallest[a] else { continue };
        // against a like grain of the other grain materials, and against each wall material
        let mut partners: Vec<(u16, PairGeometry)> = Vec::new();
        for (b, sb) in smallest.iter().enumerate() {
            if let Some((rb, mb)) = *sb {
                partners.push((
                    b as u16,
                    PairGeometry {
                        r_eff: r * rb / (r + rb),
                        m_eff: m * mb / (m + mb),
                        i_roll: 0.0,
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
                    i_roll: 0.0,
                },
            ));
        }
        for (b, geo) in partners {
            let law = laws.get(a as u16, b);
            let k_n = law.normal.max_stiffness(&geo, v);
            let zeta = law.normal.damping_ratio();
            let tc = match law.normal {
                NormalLaw::Hertz(h) => hertz::contact_time(h.e_star, &geo, v),
                NormalLaw::HertzMindlin(h) => hertz::contact_time(h.e_star, &geo, v),
                NormalLaw::WaltonBraun(wb) => {
                    0.5 * std::f64::consts::PI
                        * ((geo.m_eff / wb.k_load).sqrt() + (geo.m_eff / wb.k_unload).sqrt())
                }
                _ => std::f64::consts::PI * (geo.m_eff / k_n).sqrt(),
            };
            lim.contact_time_s = lim.contact_time_s.min(tc);
            let k_t = match law.tangential {
                TangentialLaw::None => 0.0,
                TangentialLaw::Spring(s) => s.k,
                TangentialLaw::Mindlin(mi) => {
                    let d = hertz_like_overlap(&law.normal, &geo, v);
                    8.0 * mi.g_star * (geo.r_eff * d).sqrt()
                }
                TangentialLaw::Generalized(_) => 0.0,
            };
            let omega2 = (k_n / geo.m_eff).max(3.5 * k_t / geo.m_eff);
            if omega2 > 0.0 {
                let bound = 2.0 / omega2.sqrt() * ((1.0 + zeta * zeta).sqrt() - zeta);
                lim.stability_s = lim.stability_s.min(bound);
            }
        }
    }
    lim
}

fn hertz_like_overlap(law: &NormalLaw, geo: &PairGeometry, v: f64) -> f64 {
    match law {
        NormalLaw::Hertz(h) => hertz::max_overlap(h.e_star, geo, v),
        NormalLaw::HertzMindlin(h) => hertz::max_overlap(h.e_star, geo, v),
        _ => geo.r_eff * 0.01,
    }
}
