//! Serde types of the JSON scenario file (format version 1), exactly as a user writes it.
//!
//! Nothing here is checked beyond JSON types: ranges, references and defaults that depend
//! on other fields are handled by `validate`. Every object rejects unknown fields, and the
//! doc comments (units, defaults) become the descriptions of [`super::json_schema`].
//! Field names carry their SI unit (`_m`, `_pa`, `_kg_m3`, `_s`, `_m_s`, `_rad_s`, ...).

use std::collections::BTreeMap;

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

pub use super::file_choice::{
    AutoKeyword, AxisName, DtChoice, SpeciesChoice, SpeciesRuleSpec, SplitSpec,
};

/// A 3-vector `[x, y, z]`.
pub type Vec3Spec = [f64; 3];

/// A mixdem scenario: materials, contact laws, grains, walls and run control (SI units).
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(title = "mixdem scenario")]
pub struct ScenarioFile {
    /// Format version. Only version 1 exists; the field is required.
    #[schemars(range(min = 1, max = 1))]
    pub version: u32,
    /// Scenario name used in outputs. Default: the scenario file's name without extension.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Gravitational acceleration (m/s²). Default `[0, 0, -9.81]` (z is up).
    #[serde(default = "default_gravity")]
    pub gravity_m_s2: Vec3Spec,
    /// Materials, referred to by name from grains, walls and pairs. At least one.
    pub materials: Vec<MaterialSpec>,
    /// Coefficient overrides for particular pairs of materials. Default: none. Without an
    /// override a pair uses restitution = the smaller of the two materials' values and each
    /// friction coefficient (static, dynamic, rolling) = the mean of the two.
    #[serde(default)]
    pub pairs: Vec<PairSpec>,
    /// Contact laws used for every contact. Default: Hertz–Mindlin with Mindlin tangential
    /// force, slip-speed friction selection, no rolling resistance.
    #[serde(default)]
    pub contact: ContactSpec,
    /// Species labels (for mixing measures and colouring), unique. Default `["default"]`.
    #[serde(default = "default_species")]
    pub species: Vec<String>,
    /// Grain sources, created in order (grain ids follow this order). At least one grain
    /// in total. Grains of different sources must not overlap.
    pub grains: Vec<GrainSourceSpec>,
    /// Static walls. Default: none.
    #[serde(default)]
    pub walls: Vec<WallSpec>,
    /// Duration, time step, outputs and random seed.
    pub run: RunSpec,
}

fn default_gravity() -> Vec3Spec {
    [0.0, 0.0, -9.81]
}

fn default_species() -> Vec<String> {
    vec!["default".to_string()]
}

/// One material: elastic constants, density and its own contact coefficients.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    /// Unique name.
    pub name: String,
    /// Young's modulus E (Pa), > 0.
    pub young_pa: f64,
    /// Poisson's ratio ν, in [0, 0.5).
    pub poisson: f64,
    /// Density ρ (kg/m³), > 0. Required for wall materials too (where it is unused).
    pub density_kg_m3: f64,
    /// Coefficient of normal restitution e, in (0, 1].
    pub restitution: f64,
    /// Static friction coefficient μ_s, ≥ 0.
    pub mu_static: f64,
    /// Dynamic (sliding) friction coefficient μ_d, in [0, μ_s]. Default: `mu_static`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mu_dynamic: Option<f64>,
    /// Rolling friction coefficient μ_r (dimensionless), ≥ 0. Default 0.
    #[serde(default)]
    pub mu_rolling: f64,
}

/// Override of the coefficients of one pair of materials; each coefficient is optional and
/// falls back to the mixing rule (restitution: smaller value; frictions: mean).
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PairSpec {
    /// The two material names (order irrelevant; both may be the same material).
    pub materials: [String; 2],
    /// Coefficient of restitution e of the pair, in (0, 1].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub restitution: Option<f64>,
    /// Static friction μ_s of the pair, ≥ 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mu_static: Option<f64>,
    /// Dynamic friction μ_d of the pair, in [0, μ_s].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mu_dynamic: Option<f64>,
    /// Rolling friction μ_r of the pair, ≥ 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mu_rolling: Option<f64>,
}

/// Contact laws used for every grain–grain and grain–wall contact.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ContactSpec {
    /// Normal force law. Default `{"law": "hertz_mindlin"}`.
    #[serde(default)]
    pub normal: NormalLawSpec,
    /// Tangential force law. Default `{"law": "mindlin"}`.
    #[serde(default)]
    pub tangential: TangentialLawSpec,
    /// How static or dynamic friction is selected. Default
    /// `{"select_by": "slip_speed", "epsilon_m_s": 1e-4}`.
    #[serde(default)]
    pub friction: FrictionSpec,
    /// Rolling resistance law. Default `{"law": "none"}`.
    #[serde(default)]
    pub rolling: RollingLawSpec,
    /// Clamp attractive normal forces to zero (grains separate when F_n reaches 0; the
    /// damping is chosen so the requested restitution is what comes out). Default true.
    #[serde(default = "yes")]
    pub clamp_attractive: bool,
}

impl Default for ContactSpec {
    fn default() -> Self {
        ContactSpec {
            normal: NormalLawSpec::default(),
            tangential: TangentialLawSpec::default(),
            friction: FrictionSpec::default(),
            rolling: RollingLawSpec::default(),
            clamp_attractive: true,
        }
    }
}

fn yes() -> bool {
    true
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
        FrictionSpec::SlipSpeed { epsilon_m_s: default_epsilon() }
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

/// One source of grains: either a `fill` of a region or an `explicit` list. Exactly one of
/// the two must be given. Each source draws its random numbers from its own stream derived
/// from `run.seed` and the source's index, so editing one source leaves the others as they were.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GrainSourceSpec {
    /// Region to fill with grains. Every grain lies entirely inside it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fill: Option<RegionSpec>,
    /// Grains given one by one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub explicit: Option<Vec<ExplicitGrainSpec>>,
    /// Material name of the grains.
    pub material: String,
    /// Fill only: how grains are placed. Default `"lattice"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arrangement: Option<Arrangement>,
    /// Fill only: number of grains. Required for `"random"`; for `"lattice"` it takes the
    /// first `count` lattice points (bottom z layers first, then y, then x; along the axis
    /// first for a cylinder) and it is an error if fewer fit. Default (lattice): every
    /// lattice point.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub count: Option<u64>,
    /// Fill, lattice only: lattice spacing (m), ≥ the largest diameter. Default 1.01 × the
    /// largest diameter of `size`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spacing_m: Option<f64>,
    /// Fill only (required there): grain size distribution.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub size: Option<SizeSpec>,
    /// Species of the grains. Default: the first species. For `explicit` only a species
    /// name is allowed here; it is the default of the grains that name none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub species: Option<SpeciesChoice>,
    /// Initial velocity (m/s) of every grain (default for explicit grains). Default zero.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity_m_s: Option<Vec3Spec>,
    /// Initial angular velocity (rad/s) of every grain (default for explicit grains).
    /// Default zero.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angular_velocity_rad_s: Option<Vec3Spec>,
    /// Hold the grains' rotation fixed (default for explicit grains). Default false.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotation_locked: Option<bool>,
}

/// How a fill places its grains.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Arrangement {
    /// Simple cubic lattice with spacing `spacing_m`, one radius (of the largest grain)
    /// away from the region's boundary.
    #[default]
    Lattice,
    /// Non-overlapping random sequential insertion of `count` grains, uniform in the region,
    /// largest grains first (so grain ids of a random fill are ordered by decreasing size).
    Random,
}

/// A region to fill: `{"box": {...}}` or `{"cylinder": {...}}`.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum RegionSpec {
    /// Axis-aligned box.
    #[serde(rename = "box")]
    Cuboid(BoxRegionSpec),
    /// Solid cylinder.
    Cylinder(CylinderRegionSpec),
}

/// An axis-aligned box region.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BoxRegionSpec {
    /// Lower corner (m).
    pub min_m: Vec3Spec,
    /// Upper corner (m), > `min_m` on every axis.
    pub max_m: Vec3Spec,
}

/// A solid cylinder region from `base_m` along `axis` for `height_m`.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CylinderRegionSpec {
    /// Centre of the bottom disc (m).
    pub base_m: Vec3Spec,
    /// Axis direction (normalised; non-zero). Default `[0, 0, 1]`.
    #[serde(default = "default_axis")]
    pub axis: Vec3Spec,
    /// Radius (m), > 0.
    pub radius_m: f64,
    /// Height along the axis (m), > 0.
    pub height_m: f64,
}

fn default_axis() -> Vec3Spec {
    [0.0, 0.0, 1.0]
}

/// Grain size distribution (diameters).
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum SizeSpec {
    /// Every grain has the same diameter.
    Mono {
        /// Diameter (m), > 0.
        diameter_m: f64,
    },
    /// Diameters uniformly distributed (by number) between `min_m` and `max_m`.
    Uniform {
        /// Smallest diameter (m), > 0.
        min_m: f64,
        /// Largest diameter (m), ≥ `min_m`.
        max_m: f64,
    },
    /// A list of diameters with their fractions. The realised counts match the fractions
    /// exactly (largest-remainder rounding), shuffled among the grains.
    Discrete {
        /// Diameters (m), each > 0.
        diameters_m: Vec<f64>,
        /// Fractions, one per diameter, ≥ 0, summing to 1.
        fractions: Vec<f64>,
        /// Whether `fractions` count grains (`"number"`) or mass (`"mass"`). Default
        /// `"number"`. Mass fractions become number fractions by dividing by d³.
        #[serde(default)]
        by: FractionBasis,
    },
}

/// What the fractions of a discrete size distribution measure.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum FractionBasis {
    /// Fractions of the number of grains.
    #[default]
    Number,
    /// Fractions of the total mass (equal densities within a source).
    Mass,
}

/// One explicitly placed grain.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ExplicitGrainSpec {
    /// Centre position (m).
    pub position_m: Vec3Spec,
    /// Diameter (m), > 0.
    pub diameter_m: f64,
    /// Initial velocity (m/s). Default: the source's `velocity_m_s`, else zero.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity_m_s: Option<Vec3Spec>,
    /// Initial angular velocity (rad/s). Default: the source's value, else zero.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angular_velocity_rad_s: Option<Vec3Spec>,
    /// Hold the rotation fixed. Default: the source's value, else false.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotation_locked: Option<bool>,
    /// Species name. Default: the source's species, else the first species.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub species: Option<String>,
}

/// A wall: a name, a material and exactly one shape key (`plane`, `box`, `cylinder` or
/// `mesh`).
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    /// Unique name used in outputs (a box's faces are named `NAME.xmin`, `NAME.xmax`, ...).
    pub name: String,
    /// Material name.
    pub material: String,
    /// Infinite plane.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plane: Option<PlaneWallSpec>,
    /// Axis-aligned box made of inward-facing infinite planes.
    #[serde(default, rename = "box", skip_serializing_if = "Option::is_none")]
    pub cuboid: Option<BoxWallSpec>,
    /// Finite cylinder with the grains inside, optionally with a flat bottom and an orifice.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cylinder: Option<CylinderWallSpec>,
    /// Static triangle mesh read from an STL or OBJ file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mesh: Option<MeshWallSpec>,
}

/// An infinite plane; grains live on the side its normal points to.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PlaneWallSpec {
    /// A point of the plane (m).
    pub point_m: Vec3Spec,
    /// Normal pointing into the grains' side (normalised; non-zero).
    pub normal: Vec3Spec,
}

/// An axis-aligned box wall: 6 inward-facing infinite planes `NAME.xmin`, `NAME.xmax`,
/// `NAME.ymin`, `NAME.ymax`, `NAME.zmin`, `NAME.zmax` (5 without `zmax` when `open_top`).
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BoxWallSpec {
    /// Lower corner (m).
    pub min_m: Vec3Spec,
    /// Upper corner (m), > `min_m` on every axis.
    pub max_m: Vec3Spec,
    /// Leave out the top face (the plane at `max_m` z). Default false (closed box).
    #[serde(default)]
    pub open_top: bool,
}

/// A finite cylinder wall with the grains inside.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CylinderWallSpec {
    /// Centre of the bottom end (m).
    pub base_m: Vec3Spec,
    /// Axis direction from the bottom up (normalised; non-zero). Default `[0, 0, 1]`.
    #[serde(default = "default_axis")]
    pub axis: Vec3Spec,
    /// Inner radius (m), > 0.
    pub radius_m: f64,
    /// Height (m), > 0.
    pub height_m: f64,
    /// Flat bottom at `base_m`. Default false (an open tube).
    #[serde(default)]
    pub bottom: bool,
    /// Radius of a central circular orifice in the bottom (m), in [0, `radius_m`).
    /// Default 0 (closed). Needs `bottom`.
    #[serde(default)]
    pub orifice_radius_m: f64,
}

/// A mesh wall: the file's vertices are scaled, then rotated, then translated.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MeshWallSpec {
    /// STL or OBJ file, relative to the scenario file's folder (or absolute).
    pub file: String,
    /// Uniform scale factor applied first (e.g. 0.001 for a file in millimetres), > 0.
    /// Default 1.
    #[serde(default = "default_scale")]
    pub scale: f64,
    /// Rotation applied after scaling. Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotate: Option<RotationSpec>,
    /// Translation applied last (m). Default zero.
    #[serde(default)]
    pub translate_m: Vec3Spec,
}

fn default_scale() -> f64 {
    1.0
}

/// A rotation about an axis through the origin, right-handed.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RotationSpec {
    /// Rotation axis (normalised; non-zero).
    pub axis: Vec3Spec,
    /// Angle (degrees).
    pub angle_deg: f64,
}

/// Run control: duration, time step, outputs and seed.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    /// Simulated time after the settling phase (s), > 0.
    pub duration_s: f64,
    /// Settling phase run before `duration_s` (s), ≥ 0; outputs are written through it.
    /// Default 0.
    #[serde(default)]
    pub settle_s: f64,
    /// Time step: `"auto"` (the stability limit × `dt_safety`) or a fixed step in seconds
    /// (> 0). Default `"auto"`.
    #[serde(default)]
    pub dt_s: DtChoice,
    /// With `dt_s = "auto"`: fraction of the smallest stability limit used, in (0, 1].
    /// Default 0.2. Not allowed with a fixed `dt_s`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dt_safety: Option<f64>,
    /// Highest relative impact speed expected (m/s), > 0, for the Hertz contact-time limit.
    /// Default: max(largest initial grain surface speed |v| + |ω| r, √(2 |g| h), 0.1), with h
    /// the extent along gravity of all grain centres plus one largest diameter, or the drop
    /// from the highest grain to the lowest floor (a plane facing up, a cylinder bottom, a
    /// mesh's lowest vertex) when that is larger.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub expected_speed_m_s: Option<f64>,
    /// Interval between outputs (s), > 0. Default `duration_s` / 100.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub output_interval_s: Option<f64>,
    /// Write per-grain snapshots at every output. Default true.
    #[serde(default = "yes")]
    pub particles: bool,
    /// Seed of every random choice (insertion, sizes, species). Default 1.
    #[serde(default = "default_seed")]
    pub seed: u64,
}

fn default_seed() -> u64 {
    1
}

/// Fractions of species by name (used by [`SpeciesRuleSpec::Fractions`]).
pub type SpeciesFractions = BTreeMap<String, f64>;
