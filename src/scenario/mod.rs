//! Scenario files: the JSON format (version 1), loading, validation into a [`Model`], and
//! grain creation (lattice and random fills).
//!
//! ```no_run
//! let model = mixdem::scenario::load_path(std::path::Path::new("scenarios/settle.json"))?;
//! println!("{} grains", model.grains.len());
//! # Ok::<(), mixdem::scenario::ScenarioError>(())
//! ```
//!
//! [`Model`]: crate::model::Model

mod draws;
pub mod file;
mod file_choice;
mod file_grains;
mod file_laws;
mod file_walls;
mod fill;
mod grain_rules;
mod grains;
mod grid;
mod laws;
mod load;
mod overlaps;
mod run_control;
mod validate;
mod walls;

pub use fill::MAX_GRAINS;
pub use load::{FORMAT_VERSION, ScenarioError, load_path, load_str, parse_str};

/// The draft-07 JSON Schema of the scenario file ([`file::ScenarioFile`]), with the doc
/// comments (units, defaults) as descriptions.
pub fn json_schema() -> serde_json::Value {
    schemars::generate::SchemaSettings::draft07()
        .into_generator()
        .into_root_schema_for::<file::ScenarioFile>()
        .to_value()
}
