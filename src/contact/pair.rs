//! A material pair's composed contact law and the table of all pairs of a run.
//!
//! The pair-derived constants (E*, G*, ζ from e) are computed once here at setup; the hot
//! loop only calls [`PairLaw::evaluate`], which dispatches statically on small enums.
//! [`PairTable::new`] composes every law as the scenario states it; [`PairTable::pruned`]
//! drops the parts whose coefficients make them give zero (see `run::needs`).

use super::cohesion::{BridgeVolume, Dmt, Jkr, LiquidBridge, Sjkr};
use super::cohesion::{Cohesion, CohesionLaw};
use super::damping::{Shape, zeta_for};
use super::normal::{
    Generalized, Hertz, HertzMindlin, LinearSpringDashpot, NormalLaw, WaltonBraun,
};
use super::rolling::{ConstantTorque, RollingLaw, SpringDashpot};
use super::tangential::{Coulomb, GeneralizedTangential, LinearSpring, Mindlin, TangentialLaw};
use super::{ContactOutput, ContactScale, ContactState, Kinematics, PairGeometry};
use crate::model::{
    Cohesion as CohesionModel, CohesionLawKind, Material, Model, NormalLawKind, RollingLawKind,
    TangentialLawKind,
};

/// Everything needed to evaluate one contact of a material pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairLaw {
    /// Normal law.
    pub normal: NormalLaw,
    /// Tangential law.
    pub tangential: TangentialLaw,
    /// Rolling law.
    pub rolling: RollingLaw,
    /// Friction coefficients.
    pub friction: Coulomb,
    /// Clamp attractive normal force to zero (the normal law's; cohesion is added after).
    pub clamp: bool,
    /// Cohesion law.
    pub cohesion: CohesionLaw,
}

impl PairLaw {
    /// Forces and torques on grain i for this contact; updates its state.
    #[inline(always)]
    pub fn evaluate(
        &self,
        g: &PairGeometry,
        k: &Kinematics,
        s: &mut ContactState,
    ) -> ContactOutput {
        if !self.cohesion.is_none() {
            return self.evaluate_cohesive(g, k, s);
        }
        self.evaluate_dry(g, k, s)
    }

    /// [`Self::evaluate`] of a law without cohesion (its cohesion law is not looked at):
    /// the engine's path for runs without any, so that their hot loop is the one it was.
    #[inline(always)]
    pub fn evaluate_dry(
        &self,
        g: &PairGeometry,
        k: &Kinematics,
        s: &mut ContactState,
    ) -> ContactOutput {
        // the Hertzian scale, once, for the laws that use it
        let c = if self.normal.uses_scale() || self.tangential.uses_scale() {
            ContactScale::new(g, k.overlap)
        } else {
            ContactScale::default()
        };
        let nf = self.normal.force_scaled(g, k, &c, s);
        let total = nf.total();
        let clamped = self.clamp && total < 0.0;
        let fn_n = if clamped { 0.0 } else { total };
        let ft = self
            .tangential
            .force_scaled(g, k, &c, fn_n, &self.friction, s);
        let m_roll = self.rolling.torque(g, k, fn_n, nf.stiffness, s);
        let (elastic, viscous) = if clamped {
            (0.0, 0.0)
        } else {
            (nf.elastic, nf.viscous)
        };
        ContactOutput {
            fn_n,
            fn_elastic: elastic,
            fn_viscous: viscous,
            ft,
            m_roll,
            ..Default::default()
        }
    }

    /// [`Self::evaluate`] with a cohesion law: its force is added to the (clamped) normal
    /// force, and the Coulomb and rolling limits see |F_n + offset|, the net normal load
    /// with the law's offset (JKR's 2F_c). A bonded pair apart (δ ≤ 0) has only the
    /// cohesive force; its tangential and rolling springs end.
    #[inline(never)]
    fn evaluate_cohesive(
        &self,
        g: &PairGeometry,
        k: &Kinematics,
        s: &mut ContactState,
    ) -> ContactOutput {
        let Cohesion {
            adhesive,
            viscous: coh_viscous,
            friction_offset,
        } = self.cohesion.force(g, k.overlap, k.overlap_rate, s);
        if k.overlap <= 0.0 {
            s.xi = Default::default();
            s.m_roll = Default::default();
            s.sliding = false;
            return ContactOutput {
                fn_n: adhesive + coh_viscous,
                fn_adhesive: adhesive,
                fn_cohesive_viscous: coh_viscous,
                ..Default::default()
            };
        }
        let c = if self.normal.uses_scale() || self.tangential.uses_scale() {
            ContactScale::new(g, k.overlap)
        } else {
            ContactScale::default()
        };
        let nf = self.normal.force_scaled(g, k, &c, s);
        let total = nf.total();
        let clamped = self.clamp && total < 0.0;
        let (repulsive, elastic, viscous) = if clamped {
            (0.0, 0.0, 0.0)
        } else {
            (total, nf.elastic, nf.viscous)
        };
        let fn_n = repulsive + adhesive + coh_viscous;
        let load = (fn_n + friction_offset).abs();
        let ft = self
            .tangential
            .force_scaled(g, k, &c, load, &self.friction, s);
        let m_roll = self.rolling.torque(g, k, load, nf.stiffness, s);
        ContactOutput {
            fn_n,
            fn_elastic: elastic,
            fn_viscous: viscous,
            fn_adhesive: adhesive,
            fn_cohesive_viscous: coh_viscous,
            ft,
            m_roll,
        }
    }

    /// The same law without the parts that can only give zero: no tangential law where
    /// μ_s = μ_d = 0, no rolling law where μ_r = 0.
    ///
    /// Exact: with μ = 0 the Coulomb cap is 0, so the full tangential law returns the trial
    /// force times 0 (±0 per component, trial force finite), and a rolling law with μ_r = 0
    /// returns a torque of ±0 (its stiffness, cap and damping are all 0). Only the sign of
    /// a zero can differ, which no sum of forces keeps (see `run::needs`). The histories
    /// such a law would keep (ξ, the sliding flag, the rolling spring) enter no force.
    pub fn pruned(self) -> PairLaw {
        let frictionless = self.friction.mu_static == 0.0 && self.friction.mu_dynamic == 0.0;
        let rolling_free = match self.rolling {
            RollingLaw::None => true,
            RollingLaw::ConstantTorque(l) => l.mu_r == 0.0,
            RollingLaw::SpringDashpot(l) => l.mu_r == 0.0,
        };
        PairLaw {
            tangential: if frictionless {
                TangentialLaw::None
            } else {
                self.tangential
            },
            rolling: if rolling_free {
                RollingLaw::None
            } else {
                self.rolling
            },
            ..self
        }
    }
}

/// Effective Young's modulus: 1/E* = (1−ν₁²)/E₁ + (1−ν₂²)/E₂ (Pa).
pub fn effective_young(a: &Material, b: &Material) -> f64 {
    1.0 / ((1.0 - a.poisson * a.poisson) / a.young_pa + (1.0 - b.poisson * b.poisson) / b.young_pa)
}

/// Effective shear modulus: 1/G* = (2−ν₁)/G₁ + (2−ν₂)/G₂, G = E/(2(1+ν)) (Pa).
pub fn effective_shear(a: &Material, b: &Material) -> f64 {
    let g = |m: &Material| m.young_pa / (2.0 * (1.0 + m.poisson));
    1.0 / ((2.0 - a.poisson) / g(a) + (2.0 - b.poisson) / g(b))
}

/// The composed laws of every material pair of a run, `n × n`, symmetric.
#[derive(Clone, Debug)]
pub struct PairTable {
    n: usize,
    laws: Vec<PairLaw>,
    /// Some pair's rolling law reads the rolling inertia.
    roll_inertia: bool,
}

impl PairTable {
    /// Compute all pair constants from the model, every law as the scenario states it
    /// (the time-step limits are computed from this table, pruned or not).
    pub fn new(model: &Model) -> Self {
        let n = model.materials.len();
        let mut laws = Vec::with_capacity(n * n);
        for a in 0..n {
            for b in 0..n {
                laws.push(Self::pair_law(model, a as u16, b as u16));
            }
        }
        let roll_inertia = laws.iter().any(|l| l.rolling.uses_inertia());
        PairTable {
            n,
            laws,
            roll_inertia,
        }
    }

    /// Every pair law [pruned](PairLaw::pruned).
    pub fn pruned(mut self) -> Self {
        for l in &mut self.laws {
            *l = l.pruned();
        }
        self.roll_inertia = self.laws.iter().any(|l| l.rolling.uses_inertia());
        self
    }

    /// The largest gap (m) at which a cohesive bond of some pair can hold between grains
    /// of radii up to `r_max` (m): 0 without a law that acts beyond contact.
    pub fn reach(&self, r_max: f64) -> f64 {
        self.laws
            .iter()
            .map(|l| l.cohesion.reach(r_max))
            .fold(0.0, f64::max)
    }

    /// Whether some pair's rolling law reads the rolling inertia (else a grain pair's
    /// contact need not load the grains' moments of inertia).
    #[inline]
    pub fn uses_roll_inertia(&self) -> bool {
        self.roll_inertia
    }

    /// The law of materials `a` and `b`.
    #[inline]
    pub fn get(&self, a: u16, b: u16) -> &PairLaw {
        &self.laws[a as usize * self.n + b as usize]
    }

    /// All pair laws (for the time-step limits).
    pub fn iter(&self) -> impl Iterator<Item = (u16, u16, &PairLaw)> {
        let n = self.n;
        self.laws
            .iter()
            .enumerate()
            .map(move |(i, l)| ((i / n) as u16, (i % n) as u16, l))
    }

    fn pair_law(model: &Model, a: u16, b: u16) -> PairLaw {
        let (ma, mb) = (&model.materials[a as usize], &model.materials[b as usize]);
        let c = model.pair(a, b);
        let laws = &model.laws;
        let clamp = laws.clamp_attractive;
        let e_star = effective_young(ma, mb);
        let g_star = effective_shear(ma, mb);
        let (normal, zeta) = match laws.normal {
            NormalLawKind::Linear { stiffness_n_m } => {
                let zeta = zeta_for(Shape::Linear, c.restitution, clamp);
                (
                    NormalLaw::Linear(LinearSpringDashpot {
                        k: stiffness_n_m,
                        zeta,
                    }),
                    zeta,
                )
            }
            NormalLawKind::Hertz => (NormalLaw::Hertz(Hertz { e_star }), 0.0),
            NormalLawKind::HertzMindlin => {
                let zeta = zeta_for(Shape::Hertz, c.restitution, clamp);
                (
                    NormalLaw::HertzMindlin(HertzMindlin::new(e_star, zeta)),
                    zeta,
                )
            }
            NormalLawKind::WaltonBraun { k_load_n_m } => {
                let k_unload = k_load_n_m / (c.restitution * c.restitution);
                (
                    NormalLaw::WaltonBraun(WaltonBraun {
                        k_load: k_load_n_m,
                        k_unload,
                    }),
                    0.0,
                )
            }
            NormalLawKind::Generalized { k, alpha, c: damp } => (
                NormalLaw::Generalized(Generalized { k, alpha, c: damp }),
                0.0,
            ),
        };
        let tangential = match laws.tangential {
            TangentialLawKind::None => TangentialLaw::None,
            TangentialLawKind::Spring { stiffness_n_m } => TangentialLaw::Spring(LinearSpring {
                k: stiffness_n_m,
                zeta,
            }),
            TangentialLawKind::Mindlin => TangentialLaw::Mindlin(Mindlin::new(g_star, zeta)),
            TangentialLawKind::Generalized { k, beta, c: damp } => {
                TangentialLaw::Generalized(GeneralizedTangential { k, beta, c: damp })
            }
        };
        let rolling = match laws.rolling {
            RollingLawKind::None => RollingLaw::None,
            RollingLawKind::ConstantTorque => {
                RollingLaw::ConstantTorque(ConstantTorque { mu_r: c.mu_rolling })
            }
            RollingLawKind::SpringDashpot { damping } => RollingLaw::SpringDashpot(SpringDashpot {
                mu_r: c.mu_rolling,
                damping,
            }),
        };
        PairLaw {
            normal,
            tangential,
            rolling,
            friction: Coulomb::new(c.mu_static, c.mu_dynamic, &laws.friction),
            clamp,
            cohesion: cohesion_law(&laws.cohesion, (a as usize, b as usize), e_star),
        }
    }
}

/// The cohesion law of materials `a` and `b` (grain i of `a`): none where the law is absent
/// or its coefficient for the pair is zero (it could only give zero).
fn cohesion_law(c: &CohesionModel, (a, b): (usize, usize), e_star: f64) -> CohesionLaw {
    if c.law == CohesionLawKind::None {
        return CohesionLaw::None;
    }
    let n = c.liquid_fraction.len();
    let k = &c.pairs[a * n + b];
    match c.law {
        CohesionLawKind::None => CohesionLaw::None,
        CohesionLawKind::Jkr if k.work_of_adhesion_j_m2 > 0.0 => CohesionLaw::Jkr(Jkr {
            w: k.work_of_adhesion_j_m2,
            e_star,
        }),
        CohesionLawKind::Dmt if k.work_of_adhesion_j_m2 > 0.0 => CohesionLaw::Dmt(Dmt {
            w: k.work_of_adhesion_j_m2,
        }),
        CohesionLawKind::Sjkr if k.cohesion_energy_density_j_m3 > 0.0 => CohesionLaw::Sjkr(Sjkr {
            k: k.cohesion_energy_density_j_m3,
        }),
        CohesionLawKind::LiquidBridge if k.surface_tension_n_m > 0.0 => {
            let volume = match c.bridge_volume_m3 {
                Some(v) => BridgeVolume::Fixed(v),
                None => BridgeVolume::Content(c.liquid_fraction[a], c.liquid_fraction[b]),
            };
            let law = LiquidBridge::new(
                k.surface_tension_n_m,
                k.contact_angle_rad,
                volume,
                k.viscosity_pa_s,
            );
            if law.bridge_volume((1.0, 1.0)) > 0.0 {
                CohesionLaw::Bridge(law)
            } else {
                CohesionLaw::None
            }
        }
        _ => CohesionLaw::None,
    }
}

/// The largest gap (m) at which a cohesive bond of `model` can hold (0 without cohesion,
/// or with laws that act only in contact): the neighbour list and the wall pass keep pairs
/// out to it.
pub fn cohesion_reach(model: &Model) -> f64 {
    if model.laws.cohesion.law == CohesionLawKind::None {
        return 0.0;
    }
    let r_max = model.grains.radius.iter().copied().fold(0.0, f64::max);
    PairTable::new(model).reach(r_max)
}
