//! Small reference experiments built in code — impacts, oblique impacts, inclines, a
//! settled bed, a rotating drum — used by the accuracy benchmark and the tests, each with
//! the quantity it measures and (where one exists) its closed form.

pub mod accuracy;
pub mod build;
pub mod cases;
pub mod chung_ooi;
pub mod cohesion;
pub mod cohesive_bulk;
pub mod drum;
pub mod gas;
pub mod repose;
pub mod silo;
pub mod validate;
pub mod validate_report;
