//! What can go wrong preparing or collecting a sweep.

use std::path::PathBuf;

/// A sweep error: each names the file, the run or the field, and what to do.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The spec is not valid JSON or does not have the spec's shape.
    #[error("{path}:{line}:{column}: {message}")]
    Syntax {
        /// The spec file.
        path: PathBuf,
        /// Line (1-based).
        line: usize,
        /// Column (1-based).
        column: usize,
        /// What is wrong, and where in the spec.
        message: String,
    },
    /// A field of the spec has a value it cannot take.
    #[error("{path}: {field} {message}; {fix}")]
    Invalid {
        /// The spec file.
        path: PathBuf,
        /// The field (e.g. `parameters[1].range.steps`).
        field: String,
        /// What is wrong.
        message: String,
        /// How to fix it.
        fix: String,
    },
    /// A variant of the base scenario is not a valid scenario.
    #[error("run {run} ({values}): {message}")]
    Variant {
        /// The run id (`0003`).
        run: String,
        /// Its parameter values, `pointer = value, …`.
        values: String,
        /// What is wrong with it (the field and the fix).
        message: String,
    },
    /// A run folder's files could not be read while collecting.
    #[error("{path}: {message}")]
    Collect {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
}

impl SweepError {
    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        SweepError::Io {
            path: path.into(),
            source,
        }
    }

    /// Whether the error is the input's (exit 2), not the machine's.
    pub fn is_bad_input(&self) -> bool {
        !matches!(self, SweepError::Io { .. })
    }
}
