//! Benchmarks: the settled-bed speed comparison with LIGGGHTS ([`speed`]).
//!
//! How to run them and how the figures are measured is in `compare/liggghts/README.md`.

pub mod alloc;
pub mod in_bed;
mod liggghts_bed;
pub mod speed;

pub use speed::{
    BenchRun, Scene, SpeedPlan, SpeedRow, bed_model, blade_model, measure_speed, run_bed,
    run_liggghts_bed, run_scene, write_speed_csv,
};
