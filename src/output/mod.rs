//! Outputs of a run: the run record, the summary table and particle snapshots. Every
//! whole file is written atomically (temporary file, fsync, rename), so a file that is
//! there is complete; the summary table grows by whole flushed rows.

mod atomic;
mod particles;
pub mod plot;
mod summary;

pub use atomic::{OutputError, write_atomic};
pub use particles::write_particles;
pub use summary::{SummaryRow, SummaryWriter};
