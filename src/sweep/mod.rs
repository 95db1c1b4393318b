//! Parameter sweeps: a study of many variants of one scenario, prepared as complete run
//! folders that any scheduler can run (GNU parallel, Slurm job arrays, or `mixdem sweep
//! --run` here), and collected into one table of outcomes.
//!
//! A spec ([`Spec`]) names a base scenario and parameters, each a JSON pointer into the
//! scenario with its values; [`design`] combines them (a full grid, zipped, or a Latin
//! hypercube); [`prepare`] writes `runs/NNNN/scenario.json` for each point, every one
//! validated before anything runs, with `sweep.json`, `jobs.txt` and `slurm.sh`;
//! [`state`] tells a finished run from one to resume or start; [`collect`] reads the run
//! folders into `sweep.csv`.

pub mod collect;
pub mod design;
mod error;
pub mod plot;
pub mod prepare;
pub mod spec;
pub mod state;

pub use error::SweepError;
pub use prepare::{Prepared, RunEntry, prepare};
pub use spec::{Design, Parameter, Spec, ValueRange};
