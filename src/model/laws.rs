//! Which contact laws a run uses, with their raw (user-level) parameters.
//!
//! The pair-derived constants (E*, G*, damping from e) are computed once from these at
//! setup by `contact::PairTable`; the per-contact state lives in `contact::ContactState`.

/// Normal force law and its law-specific constants.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub enum NormalLawKind {
    /// Linear spring-dashpot F = k δ + c δ̇ (Cundall & Strack 1979); c from e.
    Linear {
        /// Normal stiffness k (N/m).
        stiffness_n_m: f64,
    },
    /// Hertz elastic F = 4/3 E* √R* δ^{3/2}, no damping.
    Hertz,
    /// Hertz with Tsuji (1992) damping from e.
    HertzMindlin,
    /// Walton & Braun (1986) partially latched spring: k_load on loading, k_unload = k_load/e².
    WaltonBraun {
        /// Loading stiffness k1 (N/m).
        k_load_n_m: f64,
    },
    /// Generalized spring-dashpot F = k δ^α + c δ̇ (Bertrand et al. 2005, eq. 8).
    Generalized {
        /// k (N/m^α).
        k: f64,
        /// Exponent α.
        alpha: f64,
        /// Damping c (N s/m).
        c: f64,
    },
}

impl NormalLawKind {
    /// The law's name in a scenario (`contact.normal.law`).
    pub fn name(&self) -> &'static str {
        match self {
            NormalLawKind::Linear { .. } => "linear",
            NormalLawKind::Hertz => "hertz",
            NormalLawKind::HertzMindlin => "hertz_mindlin",
            NormalLawKind::WaltonBraun { .. } => "walton_braun",
            NormalLawKind::Generalized { .. } => "generalized",
        }
    }
}

/// Tangential force law.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub enum TangentialLawKind {
    /// No tangential force (frictionless).
    None,
    /// Linear spring k_t = ratio · k_n(ref) with damping, capped by Coulomb.
    Spring {
        /// Tangential stiffness k_t (N/m).
        stiffness_n_m: f64,
    },
    /// Mindlin k_t = 8 G* √(R* δ), damped with the Tsuji β, capped by Coulomb.
    Mindlin,
    /// Generalized F_t = k_t ξ^β + c_t ξ̇ (Bertrand et al. 2005, eq. 8), capped by Coulomb.
    Generalized {
        /// k_t (N/m^β).
        k: f64,
        /// Exponent β.
        beta: f64,
        /// Damping c_t (N s/m).
        c: f64,
    },
}

/// Which speed selects static or dynamic friction.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub enum FrictionMode {
    /// μ_s while the contact sticks; it slides once the cap is reached and sticks again when
    /// its slip speed falls to `epsilon_m_s` or below.
    SlipSpeed {
        /// Slip speed (m/s) at or below which a sliding contact sticks again.
        epsilon_m_s: f64,
    },
    /// The source paper's variant (eq. 15): μ_s when both grains move at `epsilon_m_s` or
    /// less, μ_d otherwise.
    GrainSpeed {
        /// Grain speed threshold (m/s).
        epsilon_m_s: f64,
    },
}

/// Rolling resistance law.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub enum RollingLawKind {
    /// No rolling resistance.
    None,
    /// Constant directional torque μ_r R* |F_n| against the relative rolling velocity.
    ConstantTorque,
    /// Elastic-plastic spring-dashpot (Ai et al. 2011): spring k_r = 2.25 k_n μ_r² R*²,
    /// damping ratio `damping`, capped at μ_r R* |F_n|.
    SpringDashpot {
        /// Viscous damping ratio η_r of the rolling dashpot.
        damping: f64,
    },
}

/// The laws used for every contact of a run.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ContactLaws {
    /// Normal law.
    pub normal: NormalLawKind,
    /// Tangential law.
    pub tangential: TangentialLawKind,
    /// Static/dynamic friction selection.
    pub friction: FrictionMode,
    /// Rolling resistance.
    pub rolling: RollingLawKind,
    /// Clamp attractive normal force to zero (grains separate when F_n reaches 0); the
    /// damping is then chosen so the requested e is what comes out.
    pub clamp_attractive: bool,
    /// Cohesion, added to the normal law.
    pub cohesion: Cohesion,
}

/// Which cohesion law acts on every contact (`contact.cohesion.law`).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub enum CohesionLawKind {
    /// No cohesion (the default).
    #[default]
    None,
    /// JKR with the hysteresis of contact (`contact::cohesion::Jkr`).
    Jkr,
    /// DMT (`contact::cohesion::Dmt`).
    Dmt,
    /// LIGGGHTS' simplified JKR (`contact::cohesion::Sjkr`).
    Sjkr,
    /// Capillary liquid bridges (`contact::cohesion::LiquidBridge`).
    LiquidBridge,
}

impl CohesionLawKind {
    /// The law's name in a scenario.
    pub fn name(&self) -> &'static str {
        match self {
            CohesionLawKind::None => "none",
            CohesionLawKind::Jkr => "jkr",
            CohesionLawKind::Dmt => "dmt",
            CohesionLawKind::Sjkr => "sjkr",
            CohesionLawKind::LiquidBridge => "liquid_bridge",
        }
    }
}

/// The cohesion coefficients of one material pair (the mix of the two materials' values,
/// or the scenario's override).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct CohesionCoefficients {
    /// Work of adhesion w (J/m²; 2γ_s for like solids), JKR and DMT.
    pub work_of_adhesion_j_m2: f64,
    /// Cohesion energy density k (J/m³), SJKR.
    pub cohesion_energy_density_j_m3: f64,
    /// Surface tension γ of the liquid (N/m), bridges.
    pub surface_tension_n_m: f64,
    /// Contact angle θ of the liquid on the solids (rad), bridges.
    pub contact_angle_rad: f64,
    /// Viscosity η of the liquid (Pa s), bridges' lubrication; 0: none.
    pub viscosity_pa_s: f64,
}

/// Cohesion in a run: the law and its coefficients.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct Cohesion {
    /// The law.
    pub law: CohesionLawKind,
    /// Coefficients by material pair, `pairs[a * n + b]`, symmetric (empty without a law).
    pub pairs: Vec<CohesionCoefficients>,
    /// Each material's liquid content: liquid volume over grain volume (bridges).
    pub liquid_fraction: Vec<f64>,
    /// Every bridge's volume (m³), instead of one from the liquid content.
    pub bridge_volume_m3: Option<f64>,
}
