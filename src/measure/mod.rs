//! Measures computed from a grain configuration alone (positions and radii), so that any
//! backend — or another kernel's output — is measured the same way.

pub mod beverloo;
mod bulk;

pub use bulk::{BulkRegion, coordination, packing_fraction};
