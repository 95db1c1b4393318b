//! Measures computed from a grain configuration alone (positions, radii, labels), so that any
//! backend — or another kernel's output — is measured the same way.

pub mod beverloo;
mod bulk;
pub mod dispersion;
pub mod drum;
pub mod markov;
pub mod mixing;

pub use bulk::{BulkRegion, coordination, coordination_apart, packing_fraction};
