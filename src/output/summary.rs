//! The summary table `summary.csv`: one row per output interval, flushed as written.

use std::path::Path;

use super::{OutputError, Table};

/// One row of the summary table.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct SummaryRow {
    /// Time (s).
    pub t_s: f64,
    /// Step number.
    pub step: u64,
    /// Translational kinetic energy (J).
    pub ke_trans_j: f64,
    /// Rotational kinetic energy (J).
    pub ke_rot_j: f64,
    /// Gravitational potential energy, zero at z = 0 along g (J).
    pub pe_grav_j: f64,
    /// Grain–grain contacts.
    pub contacts: usize,
    /// Grain–wall contacts.
    pub wall_contacts: usize,
    /// Largest overlap over the smaller diameter of its pair.
    pub max_overlap_over_d: f64,
    /// Mean grain–grain contacts per grain, 2 C / N.
    pub coordination: f64,
    /// Largest grain speed (m/s).
    pub max_speed_m_s: f64,
    /// Grains gone through the sink so far.
    pub removed: usize,
    /// Their mass (kg): a silo's discharged mass.
    pub removed_kg: f64,
}

const HEADER: &str = "t_s,step,ke_trans_J,ke_rot_J,pe_grav_J,contacts,wall_contacts,max_overlap_over_d,coordination,max_speed_m_s,removed,removed_kg";

/// Appends rows to `summary.csv`.
pub struct SummaryWriter(Table);

impl SummaryWriter {
    /// Create the file (replacing an old one) and write the header.
    pub fn create(path: &Path) -> Result<Self, OutputError> {
        Table::create(path, HEADER).map(SummaryWriter)
    }

    /// Go on with the file of a stopped run: keep its first `bytes` bytes (the rows up to
    /// its checkpoint), drop the rest, and append from there.
    pub fn resume(path: &Path, bytes: u64) -> Result<Self, OutputError> {
        Table::resume(path, bytes).map(SummaryWriter)
    }

    /// Bytes written so far (the header included).
    pub fn bytes(&self) -> u64 {
        self.0.bytes()
    }

    /// Append one row and flush it.
    pub fn write(&mut self, r: &SummaryRow) -> Result<(), OutputError> {
        let line = format!(
            "{:e},{},{:e},{:e},{:e},{},{},{:e},{:e},{:e},{},{:e}",
            r.t_s,
            r.step,
            r.ke_trans_j,
            r.ke_rot_j,
            r.pe_grav_j,
            r.contacts,
            r.wall_contacts,
            r.max_overlap_over_d,
            r.coordination,
            r.max_speed_m_s,
            r.removed,
            r.removed_kg
        );
        self.0.line(&line)
    }
}
