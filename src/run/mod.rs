//! Running a model: the simulation, the time-step choice, outputs and the stability guard.

pub mod driver;
pub mod guard;
pub mod needs;
pub mod simulation;
pub mod timestep;

pub use driver::{BackendKind, RunError, RunOptions, RunReport, run};
pub use needs::{Needs, Skipped};
pub use simulation::Simulation;
