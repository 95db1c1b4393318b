//! Scenario-file types of the `measures` section: mixing index, vessel axis, snapshots
//! and ParaView output. Every field is optional; the defaults are chosen from the scene.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::file::Vec3Spec;

/// What a run measures beside its summary. Default: everything on, with the defaults
/// below.
#[derive(Clone, Debug, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MeasuresSpec {
    /// Lacey's mixing index, written to `mixing.csv`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mixing: Option<MixingFileSpec>,
    /// The vessel's axis, for axial/radial/tangential dispersion and the drum measures.
    /// Default: the axis of the first rotating wall (its motion's, or a spinning
    /// cylinder's own), if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axis: Option<AxisSpec>,
    /// PNG snapshots of the grains into `png/`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub snapshots: Option<SnapshotsSpec>,
    /// Write ParaView files (`vtk/particles_NNNNNN.vtp`, `vtk/particles.pvd`, and the
    /// meshes of moving walls) every this much simulated time (s). Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vtk_interval_s: Option<f64>,
    /// A Markov-chain model of the mixing fitted from the run's trajectories, which
    /// predicts Lacey's index and the mixing time beyond the run (`markov.csv`,
    /// `report.markov` in `run.json`). Default: none (nothing of it is computed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub markov: Option<MarkovFileSpec>,
}

/// The Markov-chain mixing model. Every field is optional.
#[derive(Clone, Debug, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MarkovFileSpec {
    /// "lab" or "vessel": the frame the cells are fixed in. Default: "vessel" when the
    /// first turning wall is a mesh that is neither a body of revolution nor 4-fold (or
    /// more) symmetric about its axis, and no wall stays put (V-blender, double cone,
    /// tote: each cell is then a place in the vessel and the flow periodic), else "lab"
    /// (drums, mills with lifters, fixed vessels with impellers or ribbons).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frame: Option<String>,
    /// Side of the cubic cells (m). Default 3 mean particle diameters.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cell_m: Option<f64>,
    /// The lag τ (s), rounded to whole output intervals. Default: one vessel period in
    /// the vessel frame; in the lab frame, the shortest lag at which the implied
    /// timescale has levelled off.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tau_s: Option<f64>,
    /// The window [from, to] (s) whose transitions are counted. Default: from the
    /// reference time (the first output after settling) to the end of the run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fit_window_s: Option<[f64; 2]>,
    /// Predict until this simulated time (s). Default: twice the predicted mixing time
    /// (at least the run's end, at most one hour after the reference time).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub predict_until_s: Option<f64>,
    /// Keep the sampled trajectories (`markov_track.bin`, 12 bytes per particle per
    /// output) so that `mixdem markov RUN_DIR` can refit without rerunning. Default true.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub record: Option<bool>,
}

/// Lacey's index: the tracer, the cell size and the count below which a cell is left out.
#[derive(Clone, Debug, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MixingFileSpec {
    /// The tracer is this species. Default: the second species of `species`, if the
    /// scene has two or more, else an initial-position split along `split_axis`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tracer_species: Option<String>,
    /// The tracer is the half of the grains below the median of this coordinate ("x",
    /// "y" or "z") at the start of the run (after settling). Default "z" (when no
    /// tracer species applies).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub split_axis: Option<String>,
    /// Side of the cubic sample cells (m). Default 4 mean grain diameters: about 75
    /// grains in a full cell at a packing fraction of 0.6.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cell_m: Option<f64>,
    /// Cells with fewer grains are left out. Default 20 (a fraction from fewer grains is
    /// mostly noise; cells cut by the free surface or the walls drop out).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min_count: Option<usize>,
    /// The mixing time is the first output time from which the index stays at or above
    /// this. Default 0.8.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub threshold: Option<f64>,
}

/// A vessel's axis.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AxisSpec {
    /// A point of the axis (m).
    pub point_m: Vec3Spec,
    /// Its direction (normalised).
    pub direction: Vec3Spec,
    /// The vessel's radius (m), for the Froude number. Default: the farthest reach of
    /// the first rotating wall from the axis, else 0 (no Froude number).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius_m: Option<f64>,
}

/// PNG snapshots.
#[derive(Clone, Debug, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SnapshotsSpec {
    /// Simulated times (s, ≥ 0); each is drawn at the first output at or after it.
    /// Default: 5 times evenly spaced from the start to the end of the run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub times_s: Option<Vec<f64>>,
    /// "x", "y" or "z" (orthographic along that axis: from +x with y right, from −y with
    /// x right, from +z with x right; z up in the first two) or
    /// "three_quarter". Default: along the vessel's axis if it is horizontal and a
    /// coordinate axis, else "three_quarter".
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub view: Option<String>,
    /// "species", or "initial_x", "initial_y", "initial_z" (the coordinate at the start
    /// of the run, blue to red). Default: "species" with two or more species, else
    /// "initial_z".
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub color: Option<String>,
    /// Image width and height (pixels, 64 to 4096). Default 640.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub size_px: Option<u32>,
}
