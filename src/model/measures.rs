//! What a run measures beside its summary: the mixing index, dispersion, drum measures,
//! pictures and ParaView files (the scenario's `measures` section).

use crate::math::Vec3;

/// Which grains are the tracer of the mixing index.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub enum Tracer {
    /// The grains of one species (index into `Model::species`).
    Species(u16),
    /// The grains whose coordinate `axis` (0 x, 1 y, 2 z) was below the median at the
    /// reference time (the start of the run after settling): an initial-position split.
    Below(usize),
}

/// Settings of the mixing index (`mixing.csv`, the mixing time in `run.json`).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct MixingSpec {
    /// The tracer.
    pub tracer: Tracer,
    /// Side of the cubic sample cells (m).
    pub cell_m: f64,
    /// Cells with fewer grains are left out.
    pub min_count: usize,
    /// The mixing time is the first output time after which Lacey's index stays at or
    /// above this.
    pub threshold: f64,
}

/// A direction to look along, for snapshots.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub enum View {
    /// Orthographic along a coordinate axis (0 x, 1 y, 2 z): from +x (y right, z up), from
    /// −y (x right, z up) or from +z (x right, y up): the other two axes right-handed.
    Along(usize),
    /// Orthographic from the (+x, −y, +z) octant, z up.
    ThreeQuarter,
}

/// How snapshot discs are coloured.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub enum Coloring {
    /// By species.
    Species,
    /// By the coordinate (0 x, 1 y, 2 z) at the reference time, blue to red.
    Initial(usize),
}

/// PNG snapshots of the grains.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Snapshots {
    /// Simulated times (s); each is drawn at the first output at or after it.
    pub times_s: Vec<f64>,
    /// View.
    pub view: View,
    /// Colouring.
    pub color: Coloring,
    /// Image width and height (pixels).
    pub size_px: u32,
}

/// The axis of a vessel (its rotation's, an impeller's): dispersion is also split into
/// axial, radial and tangential parts about it, and a horizontal one gets drum measures.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct VesselAxis {
    /// A point of the axis (m).
    pub point: Vec3,
    /// Unit direction.
    pub direction: Vec3,
    /// The vessel's angular velocity about it at full speed (rad/s; 0 for a fixed vessel
    /// with a turning impeller).
    pub omega_rad_s: f64,
    /// The vessel's radius about the axis (m), for the Froude number.
    pub radius_m: f64,
}

/// Settings of the Markov-chain mixing model (`measure::markov`, the `markov*` outputs).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct MarkovSpec {
    /// The frame of the cells.
    pub frame: crate::measure::markov::Frame,
    /// The wall whose pose is the vessel frame (the turning vessel), if any.
    pub vessel: Option<usize>,
    /// The turning vessel's period at full speed (s), for the default lag.
    pub period_s: Option<f64>,
    /// Cell side (m).
    pub cell_m: f64,
    /// Lag (s); None: the default (one period in the vessel frame, else from the implied
    /// timescales).
    pub tau_s: Option<f64>,
    /// Fit window (s); None: from the reference time to the end of the run.
    pub fit_window_s: Option<(f64, f64)>,
    /// Predict until (s); None: the default (see `measure::markov::Options::until_s`).
    pub predict_until_s: Option<f64>,
    /// Keep the track file (`markov_track.bin`) for `mixdem markov`.
    pub record: bool,
}

/// Everything a run measures beside the summary.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Measures {
    /// Mixing index settings; None: no `mixing.csv` (a scene of one species and no split).
    pub mixing: Option<MixingSpec>,
    /// The vessel's axis, if it has one.
    pub axis: Option<VesselAxis>,
    /// Snapshots.
    pub snapshots: Snapshots,
    /// Write `vtk/` files every this much simulated time (s); None: no VTK output.
    pub vtk_interval_s: Option<f64>,
    /// The Markov-chain mixing model; None: nothing of it is computed.
    pub markov: Option<MarkovSpec>,
}

impl Default for Measures {
    fn default() -> Self {
        Measures {
            mixing: None,
            axis: None,
            snapshots: Snapshots {
                times_s: Vec::new(),
                view: View::ThreeQuarter,
                color: Coloring::Species,
                size_px: 640,
            },
            vtk_interval_s: None,
            markov: None,
        }
    }
}
