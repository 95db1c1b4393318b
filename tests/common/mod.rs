//! Helpers shared by the physics tests: small models built in code (the library's
//! `experiments::build`), and simulations on each backend.
#![allow(dead_code, unused_imports)]

pub use mixdem::experiments::build::{laws, material, model, plane, rigid, small_bed, sphere_mass};
use mixdem::model::Model;
use mixdem::run::{BackendKind, Simulation};

/// A Rapier-backed simulation of the model at time step dt.
pub fn rapier_sim(m: &Model, dt: f64) -> Simulation {
    mixdem::experiments::build::sim(m, BackendKind::Rapier, dt, None, None)
}

/// A kernel-backed simulation of the model at time step dt with `threads` workers.
pub fn kernel_sim(m: &Model, dt: f64, threads: usize) -> Simulation {
    mixdem::experiments::build::sim(m, BackendKind::Kernel, dt, Some(threads), None)
}

/// The automatic time step of a model (default safety).
pub fn auto_dt(m: &Model) -> f64 {
    mixdem::experiments::build::auto_dt(m, mixdem::dynamics::timestep::DEFAULT_SAFETY)
}
