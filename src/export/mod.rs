//! Exports of a validated model to other DEM codes, and readers for what they write back.
//!
//! [`export_liggghts`] writes a LIGGGHTS 3.8 run of a [`Model`](crate::model::Model);
//! [`read_liggghts_dump`] reads one of its `dump custom` snapshots. What maps to what, and
//! what cannot be expressed, is in `compare/liggghts/README.md`.

mod dump;
mod error;
mod liggghts;
mod liggghts_laws;
mod liggghts_walls;
#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_liggghts;

pub use dump::{DumpFrame, read_liggghts_dump};
pub use error::ExportError;
pub use liggghts::{ExportReport, LIGGGHTS_HARD_E, LIGGGHTS_SOFT_E, export_liggghts};
pub use liggghts_laws::PairMapping;
