//! Scenario-file types of the contact laws (`contact.normal`, `.tangential`, `.friction`,
//! `.rolling`), each selected by a tag field.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Normal force law, selected by `law`.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "law", rename_all = "snake_case", deny_unknown_fields)]
pub enum NormalLawSpec {
    /// Linear spring-dashpot F = k δ + c δ̇ (Cundall & Strack 1979); c follows from e.
    Linear {
        /// Normal stiffness k (N/m), > 0.
        stiffness_n_m: f64,
    },
    /// Hertz elastic F = 4/3 E* √R* δ^{3/2}, undamped (restitution is not applied).
    Hertz {},
    /// Hertz with Tsuji (1992) damping from e (the default).
    HertzMindlin {},
    /// Walton & Braun (1986) latched spring: k_load on loading, k_load/e² on unloading.
    WaltonBraun {
        /// Loading stiffness k1 (N/m), > 0.
        k_load_n_m: f64,
    },
    /// Generalized spring-dashpot F = k δ^α + c δ̇ (Bertrand et al. 2005).
    Generalized {
        /// Stiffness k (N/m^α), > 0.
        k: f64,
        /// Exponent α, > 0. Default 1.5.
        #[serde(default = "default_alpha")]
        alpha: f64,
        /// Damping c (N·s/m), ≥ 0.
        c: f64,
    },
}

/// Tangential force law, selected by `law`; every law except `none` is capped by Coulomb
/// friction.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "law", rename_all = "snake_case", deny_unknown_fields)]
pub enum TangentialLawSpec {
    /// Mindlin k_t = 8 G* √(R* δ), damped with the Tsuji coefficient (the default).
    Mindlin {},
    /// Linear tangential spring with damping.
    Spring {
        /// Tangential stiffness k_t (N/m), > 0.
        stiffness_n_m: f64,
    },
    /// No tangential force (frictionless).
    None {},
    /// Generalized F_t = k ξ^β + c ξ̇ (Bertrand et al. 2005).
    Generalized {
        /// Stiffness k (N/m^β), > 0.
        k: f64,
        /// Exponent β, > 0. Default 1.
        #[serde(default = "default_beta")]
        beta: f64,
        /// Damping c (N·s/m), ≥ 0.
        c: f64,
    },
}

/// Which speed selects static or dynamic friction, selected by `select_by`.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "select_by", rename_all = "snake_case", deny_unknown_fields)]
pub enum FrictionSpec {
    /// μ_s while a contact sticks; it slides at the Coulomb cap and sticks again once its
    /// slip speed is at or below `epsilon_m_s` (the default).
    SlipSpeed {
        /// Slip-speed threshold (m/s), ≥ 0. Default 1e-4.
        #[serde(default = "default_epsilon")]
        epsilon_m_s: f64,
    },
    /// μ_s while both grains move at `epsilon_m_s` or slower, μ_d otherwise.
    GrainSpeed {
        /// Grain-speed threshold (m/s), ≥ 0. Default 1e-4.
        #[serde(default = "default_epsilon")]
        epsilon_m_s: f64,
    },
}

impl Default for NormalLawSpec {
    fn default() -> Self {
        NormalLawSpec::HertzMindlin {}
    }
}

impl Default for TangentialLawSpec {
    fn default() -> Self {
        TangentialLawSpec::Mindlin {}
    }
}

impl Default for RollingLawSpec {
    fn default() -> Self {
        RollingLawSpec::None {}
    }
}

impl Default for FrictionSpec {
    fn default() -> Self {
        FrictionSpec::SlipSpeed {
            epsilon_m_s: default_epsilon(),
        }
    }
}

/// Rolling resistance law, selected by `law`; uses each pair's μ_r.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "law", rename_all = "snake_case", deny_unknown_fields)]
pub enum RollingLawSpec {
    /// No rolling resistance (the default).
    None {},
    /// Constant torque μ_r R* |F_n| against the relative rolling velocity.
    ConstantTorque {},
    /// Elastic-plastic spring-dashpot (Ai et al. 2011), capped at μ_r R* |F_n|.
    SpringDashpot {
        /// Viscous damping ratio η_r of the rolling dashpot, ≥ 0. Default 0.3.
        #[serde(default = "default_rolling_damping")]
        damping: f64,
    },
}

fn default_alpha() -> f64 {
    1.5
}

fn default_beta() -> f64 {
    1.0
}

fn default_epsilon() -> f64 {
    1e-4
}

fn default_rolling_damping() -> f64 {
    0.3
}

/// Cohesion law, selected by `law`, with each material pair's coefficients from the
/// materials (or `pairs`).
#[derive(Clone, Debug, Default, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "law", rename_all = "snake_case", deny_unknown_fields)]
pub enum CohesionSpec {
    /// No cohesion (the default).
    #[default]
    None,
    /// JKR (Johnson, Kendall & Roberts 1971) with the hysteresis of contact: no pull before
    /// the grains touch, a neck that holds them down to δ_c = −(3/4)(π²w²R*/E*²)^{1/3};
    /// pull-off force (3/2)π w R*. Needs `work_of_adhesion_j_m2`.
    Jkr {},
    /// DMT: the Hertz force less 2π w R* in contact. Needs `work_of_adhesion_j_m2`.
    Dmt {},
    /// LIGGGHTS' simplified JKR: −k × the contact-circle area in contact. Needs
    /// `cohesion_energy_density_j_m3`.
    Sjkr {},
    /// Capillary liquid bridges (Willett et al. 2000), formed on contact, ruptured at
    /// (1 + θ/2)V^{1/3} (Lian et al. 1993), with a lubrication force where the liquid has a
    /// viscosity. Needs `surface_tension_n_m` and `liquid_fraction` (or `bridge_volume_m3`).
    LiquidBridge {
        /// Every bridge's volume (m³), > 0, instead of 5% of its two grains' liquid.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        bridge_volume_m3: Option<f64>,
    },
}
