//! Why an export to another code, or the reading back of its output, failed.

use std::path::PathBuf;

/// Why [`export_liggghts`](super::export_liggghts) or
/// [`read_liggghts_dump`](super::read_liggghts_dump) failed. Every variant names the file,
/// field or wall at fault and says how to fix it.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// A file or folder could not be written or read.
    #[error(
        "cannot {action} {path:?}: {source}; check that the folder exists and is writable (or the file readable)"
    )]
    Io {
        /// "write", "create folder" or "read".
        action: &'static str,
        /// The file or folder.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// An argument of the export call is out of range.
    #[error("export argument {name} = {value} is invalid: {fix}")]
    Argument {
        /// The argument's name.
        name: &'static str,
        /// Its value, as text.
        value: String,
        /// How to fix it.
        fix: &'static str,
    },
    /// A contact law (or law option) that LIGGGHTS cannot express, or that is not exported.
    #[error("model field {field} = {found} cannot be exported to LIGGGHTS: {fix}")]
    UnsupportedLaw {
        /// The model field, e.g. `laws.normal`.
        field: &'static str,
        /// What the model has there.
        found: String,
        /// Why, and what to use instead.
        fix: &'static str,
    },
    /// A material pair whose restitution cannot be mapped onto LIGGGHTS's Tsuji β.
    #[error(
        "material pair ({a}, {b}): e = {restitution} needs damping ratio ζ = {zeta:.4} with this clamp convention, \
         but LIGGGHTS's β = ln e/√(ln²e + π²) only covers ζ < 1; raise the pair's restitution"
    )]
    Restitution {
        /// First material name.
        a: String,
        /// Second material name.
        b: String,
        /// The pair's restitution.
        restitution: f64,
        /// The damping ratio mixdem uses for it.
        zeta: f64,
    },
    /// A wall whose shape has no LIGGGHTS equivalent in this export.
    #[error("wall {wall:?} ({index}): {what}; {fix}")]
    Wall {
        /// Wall name.
        wall: String,
        /// Wall index in `model.walls`.
        index: usize,
        /// What is wrong.
        what: String,
        /// How to fix it.
        fix: &'static str,
    },
    /// Grains whose rotation is held fixed: LIGGGHTS's `fix nve/sphere` always rotates them.
    #[error(
        "{count} grains have rotation_locked (first: grain {first}); LIGGGHTS's fix nve/sphere integrates every \
         grain's rotation, so the export would not be the same run; unlock them in the model"
    )]
    RotationLocked {
        /// How many grains are locked.
        count: usize,
        /// Index of the first one.
        first: usize,
    },
    /// A dump file could not be parsed.
    #[error(
        "dump file {path:?}, line {line}: {what}; expected a LIGGGHTS `dump custom` text file (ITEM: TIMESTEP / NUMBER OF ATOMS / BOX BOUNDS / ATOMS ...)"
    )]
    Dump {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What is wrong there.
        what: String,
    },
    /// A dump file lacks a column this reader needs.
    #[error(
        "dump file {path:?} has no column {column:?} in its ITEM: ATOMS line; add it to the `dump ... custom` command (id type radius x y z vx vy vz ...)"
    )]
    DumpColumn {
        /// The file.
        path: PathBuf,
        /// The missing column.
        column: &'static str,
    },
}

impl ExportError {
    /// An I/O error on `path`.
    pub(crate) fn io(
        action: &'static str,
        path: impl Into<PathBuf>,
        source: std::io::Error,
    ) -> Self {
        ExportError::Io {
            action,
            path: path.into(),
            source,
        }
    }
}
