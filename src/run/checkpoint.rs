//! Checkpoints: everything a run needs to go on bit-identically after it stopped.
//!
//! A checkpoint holds the grain state (with the forces of its step, which the next kick
//! uses), every contact history and the engine's evaluation counter
//! ([`Histories`]), and where the outputs stood (frames written, the length of
//! `summary.csv`). No random numbers are drawn once a run has started (a fill draws its
//! own while the model is built, from the scenario's seed), so there is no generator
//! state to keep: the model is rebuilt from the scenario, whose bytes must not have
//! changed.
//!
//! The file is `checkpoint.bin` in the run folder: a header (`MIXDEMCK`, format number),
//! then postcard (serde, every f64 kept to the bit, NaN included). It is written through
//! [`write_atomic`](crate::output::write_atomic), so a run killed while writing leaves the
//! previous checkpoint whole.

use std::path::{Path, PathBuf};

use crate::backend::Histories;
use crate::dynamics::{GrainState, StepStats};

use super::BackendKind;
use super::guard::EnergyWatch;
use super::observe::ObserverState;

/// The checkpoint's file name in a run folder.
pub const FILE: &str = "checkpoint.bin";
/// A stopped run's state at the step the guard stopped it (for inspection).
pub const UNSTABLE_FILE: &str = "unstable.bin";

const MAGIC: &[u8; 8] = b"MIXDEMCK";
const FORMAT: u32 = 4;

/// The run's settings that a resumed run keeps.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Settings {
    /// The scenario file.
    pub scenario: PathBuf,
    /// FNV-1a hash of its bytes.
    pub scenario_hash: u64,
    /// Backend.
    pub backend: BackendKind,
    /// The run's simulated time limit override (s).
    pub duration_s: Option<f64>,
    /// The run's step-count override (`--steps`).
    pub steps: Option<u64>,
    /// A fixed dt above the limit was allowed.
    pub allow_unstable: bool,
    /// Pruned laws (`run::needs`).
    pub prune: bool,
    /// Simulated time between checkpoints (s).
    pub checkpoint_every_s: Option<f64>,
    /// The time step (s).
    pub dt_s: f64,
}

/// Where the outputs stood.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Outputs {
    /// Particle frames written.
    pub frames: usize,
    /// Bytes of `summary.csv`.
    pub summary_bytes: u64,
    /// Peak kinetic energy so far (J).
    pub ke_peak_j: f64,
    /// Kinetic energy at the last output (J).
    pub ke_now_j: f64,
}

/// A run's full state at the end of a step.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Checkpoint {
    /// The version of mixdem that wrote it.
    pub mixdem_version: String,
    /// The run's settings.
    pub settings: Settings,
    /// The outputs so far.
    pub outputs: Outputs,
    /// Grains.
    pub state: GrainState,
    /// Statistics of the last force evaluation.
    pub stats: StepStats,
    /// Contact histories.
    pub histories: Histories,
    /// The stability guard's energy reference, from the run's start.
    pub energy: EnergyWatch,
    /// Where the measures stood.
    pub observers: ObserverState,
}

/// Why a checkpoint could not be read or used.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    /// The file could not be read.
    #[error("cannot read {path}: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// Not a checkpoint, or from another format.
    #[error("{path} is not a mixdem checkpoint of format {FORMAT}{found}")]
    NotACheckpoint {
        /// The file.
        path: PathBuf,
        /// What was found instead, if a format number.
        found: String,
    },
    /// The contents do not decode.
    #[error("{path} is damaged: {message}")]
    Damaged {
        /// The file.
        path: PathBuf,
        /// The decoder's message.
        message: String,
    },
    /// The scenario was edited (or is gone) since the run started.
    #[error(
        "the scenario {scenario} {how} since the checkpoint was written; a resumed run must \
         rebuild the same model: restore the file or start a new run"
    )]
    ScenarioChanged {
        /// The scenario.
        scenario: PathBuf,
        /// "changed" or "cannot be read (…)".
        how: String,
    },
    /// The rebuilt model does not match the checkpoint.
    #[error("the checkpoint does not fit the scenario {scenario}: {what}")]
    Mismatch {
        /// The scenario.
        scenario: PathBuf,
        /// What differs.
        what: String,
    },
}

impl Checkpoint {
    /// The file's bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = MAGIC.to_vec();
        out.extend_from_slice(&FORMAT.to_le_bytes());
        // serialising plain data into memory cannot fail
        let body = postcard::to_allocvec(self).unwrap_or_default();
        out.extend_from_slice(&body);
        out
    }

    /// Read `path`.
    pub fn read(path: &Path) -> Result<Self, CheckpointError> {
        let bytes = std::fs::read(path).map_err(|source| CheckpointError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_bytes(&bytes, path)
    }

    /// Decode a checkpoint file's bytes (`path` names it in errors).
    pub fn from_bytes(bytes: &[u8], path: &Path) -> Result<Self, CheckpointError> {
        let not = |found: String| CheckpointError::NotACheckpoint {
            path: path.to_path_buf(),
            found,
        };
        if bytes.len() < 12 || &bytes[..8] != MAGIC {
            return Err(not(String::new()));
        }
        let format = u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]);
        if format != FORMAT {
            return Err(not(format!(" (it is format {format})")));
        }
        postcard::from_bytes(&bytes[12..]).map_err(|e| CheckpointError::Damaged {
            path: path.to_path_buf(),
            message: e.to_string(),
        })
    }

    /// Check that the scenario file still has the bytes the run started from.
    pub fn check_scenario(&self) -> Result<(), CheckpointError> {
        let path = &self.settings.scenario;
        let changed = |how: String| CheckpointError::ScenarioChanged {
            scenario: path.clone(),
            how,
        };
        let bytes = std::fs::read(path).map_err(|e| changed(format!("cannot be read ({e})")))?;
        if fnv1a(&bytes) != self.settings.scenario_hash {
            return Err(changed("changed".into()));
        }
        Ok(())
    }
}

/// FNV-1a, 64 bits: a fingerprint of a scenario file (not a defence against tampering).
pub fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn damaged_and_foreign_files_are_named_errors() {
        let p = Path::new("run/checkpoint.bin");
        let e = Checkpoint::from_bytes(b"{\"not\": 1}", p).unwrap_err();
        assert!(e.to_string().contains("not a mixdem checkpoint"), "{e}");
        let mut old = MAGIC.to_vec();
        old.extend_from_slice(&7u32.to_le_bytes());
        let e = Checkpoint::from_bytes(&old, p).unwrap_err();
        assert!(e.to_string().contains("it is format 7"), "{e}");
        let mut cut = MAGIC.to_vec();
        cut.extend_from_slice(&FORMAT.to_le_bytes());
        cut.extend_from_slice(&[3, 1]);
        let e = Checkpoint::from_bytes(&cut, p).unwrap_err();
        assert!(e.to_string().contains("damaged"), "{e}");
    }

    #[test]
    fn fnv1a_matches_the_reference_values() {
        // the published FNV-1a 64 test vectors
        assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a(b"foobar"), 0x8594_4171_f739_67e8);
    }
}
