//! Running a model: the simulation, the time-step choice, outputs and the stability guard.

pub mod simulation;

pub use simulation::Simulation;
