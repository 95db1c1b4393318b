//! Scenario files: the JSON format (version 1), loading, validation into a [`Model`], and
//! grain creation (lattice and random fills).
//!
//! A scenario is one JSON object, all SI units, field names carrying their unit:
//! `version` (1, required), `name`, `gravity_m_s2`, `materials` (by name), `pairs`
//! (per-pair coefficient overrides), `contact` (normal, tangential, friction and rolling
//! laws), `species`, `grains` (sources: a `fill` of a box or cylinder, on a lattice or by
//! random insertion, or an `explicit` list), `walls` (plane, box, cylinder, mesh) and `run`.
//! Every field, its unit and default is described in [`file`] and in the JSON Schema from
//! [`json_schema`] (`mixdem schema`); `tests/scenarios/good/full.json` uses every section.
//!
//! Loading never panics: every problem is a [`ScenarioError`] whose message names the file,
//! the line and column or the field path (`materials[0].poisson`), and a fix.
//!
//! ```no_run
//! let model = mixdem::scenario::load_path(std::path::Path::new("scenarios/settle.json"))?;
//! println!("{} grains", model.grains.len());
//! # Ok::<(), mixdem::scenario::ScenarioError>(())
//! ```
//!
//! [`Model`]: crate::model::Model

mod clumps;
mod draws;
pub mod file;
mod file_choice;
mod file_clumps;
mod file_grains;
mod file_laws;
pub mod file_measures;
mod file_walls;
mod fill;
mod grain_rules;
mod grains;
mod grid;
mod inputs;
mod laws;
mod load;
mod measures;
mod overlaps;
mod run_control;
mod validate;
mod walls;

pub use fill::MAX_GRAINS;
pub use inputs::input_files;
pub use load::{FORMAT_VERSION, ScenarioError, load_path, load_str, parse_str};
pub use measures::DEFAULT_SNAPSHOTS;

/// The draft-07 JSON Schema of the scenario file ([`file::ScenarioFile`]), with the doc
/// comments (units, defaults) as descriptions.
pub fn json_schema() -> serde_json::Value {
    schemars::generate::SchemaSettings::draft07()
        .into_generator()
        .into_root_schema_for::<file::ScenarioFile>()
        .to_value()
}
