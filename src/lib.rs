//! mixdem: soft-sphere discrete element simulation of granular mixing.
//!
//! Data flows one way: scenario file → validated [`model::Model`] → a backend world →
//! the step loop → observers → outputs. The contact laws ([`contact`]) and the integrator
//! ([`dynamics`]) are shared by every backend.

pub mod backend;
pub mod bench;
pub mod compare;
pub mod contact;
pub mod dynamics;
pub mod experiments;
pub mod export;
pub mod geometry;
pub mod math;
pub mod measure;
pub mod model;
pub mod output;
pub mod run;
pub mod scenario;
pub mod sweep;
