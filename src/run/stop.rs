//! A request to stop the run between two step batches, as a signal handler makes it.
//!
//! The run loop reads it at the end of each batch (the steps up to the next output,
//! checkpoint or sink check) and stops there: checkpoint (when the run writes them),
//! outputs flushed, run.json `interrupted`.

use std::sync::atomic::{AtomicI32, Ordering};

static REQUESTED: AtomicI32 = AtomicI32::new(0);

/// Ask the running loop to stop at its next batch end; `signal` (> 0) is what the report
/// names (2 for SIGINT, 15 for SIGTERM). Only an atomic store: safe in a signal handler.
pub fn request(signal: i32) {
    REQUESTED.store(signal, Ordering::SeqCst);
}

/// The signal of a pending stop request, if one was made.
pub fn requested() -> Option<i32> {
    match REQUESTED.load(Ordering::SeqCst) {
        0 => None,
        s => Some(s),
    }
}
