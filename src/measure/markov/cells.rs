//! The cells of a Markov model: a grid of cubes of side `cell_m` over the region the
//! particles visit, in the lab frame or in the turning vessel's own, and the labelling of
//! every particle at every sample with its cell.
//!
//! Which cells the chain keeps is decided from the transitions (`fit::select`): a cell
//! left too rarely gives a row that is mostly noise, and it is dropped, not merged into
//! a neighbour (a merge would make one cell of two places the flow treats differently).

use super::track::Track;
use crate::math::Vec3;

/// The frame the cells are fixed in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Frame {
    /// The laboratory: for drums, mills and fixed vessels with impellers (a steady flow).
    Lab,
    /// The turning vessel's own frame: for a vessel that is not symmetric about its axis
    /// (V-blender, double cone, tote), where each cell is a place in the vessel and the
    /// flow is periodic.
    Vessel,
}

impl Frame {
    /// The name used in scenarios and `run.json`.
    pub fn name(self) -> &'static str {
        match self {
            Frame::Lab => "lab",
            Frame::Vessel => "vessel",
        }
    }
}

/// No cell: the particle has left the scene, or its cell is not in the chain.
pub const NONE: u32 = u32::MAX;

/// A grid of cubes over a box.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    /// The box's lower corner (m).
    pub lo: Vec3,
    /// Cube side (m).
    pub cell_m: f64,
    /// Cubes along x, y and z.
    pub dims: [u64; 3],
}

impl Grid {
    /// The cube of a point, as one index (x fastest).
    #[inline]
    pub fn key(&self, p: Vec3) -> u64 {
        let c = ((p - self.lo) / self.cell_m).floor();
        let at = |k: usize| (c[k].max(0.0) as u64).min(self.dims[k] - 1);
        at(0) + self.dims[0] * (at(1) + self.dims[1] * at(2))
    }

    /// The centre of cube `key` (m).
    pub fn centre(&self, key: u64) -> Vec3 {
        let (x, r) = (key % self.dims[0], key / self.dims[0]);
        let (y, z) = (r % self.dims[1], r / self.dims[1]);
        self.lo + (Vec3::new(x as f64, y as f64, z as f64) + 0.5) * self.cell_m
    }
}

/// The centre of particle `p` at sample `k` of `track` in `frame` (None: gone).
#[inline]
pub fn framed(track: &Track, k: usize, p: usize, frame: Frame) -> Option<Vec3> {
    let x = track.sample(k)[p];
    if x[0].is_nan() {
        return None;
    }
    let w = Vec3::new(f64::from(x[0]), f64::from(x[1]), f64::from(x[2]));
    Some(match frame {
        Frame::Lab => w,
        Frame::Vessel => {
            let (rot, shift) = track.poses[k];
            rot.inverse() * (w - shift)
        }
    })
}

/// The grid of side `cell_m` over every centre of the track in `frame`, and every
/// particle's cube at every sample (`u64::MAX`: gone), sample after sample.
pub fn label(track: &Track, frame: Frame, cell_m: f64) -> (Grid, Vec<u64>) {
    let (n, m) = (track.len(), track.samples());
    let mut pts = Vec::with_capacity(n * m);
    let (mut lo, mut hi) = (Vec3::splat(f64::INFINITY), Vec3::splat(f64::NEG_INFINITY));
    for k in 0..m {
        for p in 0..n {
            let x = framed(track, k, p, frame);
            if let Some(x) = x {
                lo = lo.min(x);
                hi = hi.max(x);
            }
            pts.push(x);
        }
    }
    if !lo.is_finite() {
        lo = Vec3::ZERO;
        hi = Vec3::ZERO;
    }
    let dims = ((hi - lo) / cell_m)
        .floor()
        .to_array()
        .map(|c| c as u64 + 1);
    let grid = Grid { lo, cell_m, dims };
    let keys = pts
        .iter()
        .map(|x| x.map_or(u64::MAX, |x| grid.key(x)))
        .collect();
    (grid, keys)
}
