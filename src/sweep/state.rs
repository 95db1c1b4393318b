//! Where a run of a study stands, from its folder: what `mixdem sweep --run` does with it.

use std::path::Path;

/// A run folder's state.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum RunState {
    /// `run.json` says completed: skipped.
    Completed,
    /// It ended for good (`unstable`, `failed`, `crashed`): recorded, not run again (the
    /// same inputs give the same end).
    Ended(String),
    /// Stopped before its end, with a checkpoint: resumed from it.
    Resumable,
    /// Never started, or stopped without a checkpoint: started afresh.
    Fresh,
}

/// The state of the run in `dir`.
pub fn of(dir: &Path) -> RunState {
    let status = std::fs::read_to_string(dir.join("run.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .and_then(|v| v["status"].as_str().map(str::to_string));
    match status.as_deref() {
        Some("completed") => RunState::Completed,
        Some(s @ ("unstable" | "failed" | "crashed")) => RunState::Ended(s.to_string()),
        _ if dir.join(crate::run::checkpoint::FILE).exists() => RunState::Resumable,
        _ => RunState::Fresh,
    }
}
