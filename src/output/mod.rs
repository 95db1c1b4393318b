//! Outputs of a run: the run record, the summary table and particle snapshots. Every
//! whole file is written atomically (temporary file, fsync, rename), so a file that is
//! there is complete; the summary table grows by whole flushed rows. Particle snapshots go
//! through a writer thread ([`BackgroundWriter`]), so a run does not wait for the disk.

mod atomic;
mod background;
mod particles;
pub mod plot;
pub mod render;
mod summary;
pub mod table;
pub mod vtk;

pub use atomic::{OutputError, write_atomic};
pub use background::BackgroundWriter;
pub use particles::{clump_id, particles_csv, write_particles};
pub use summary::{SummaryRow, SummaryWriter};
pub use table::Table;
