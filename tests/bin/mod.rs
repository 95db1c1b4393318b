//! Helpers shared by the tests that run the `mixdem` binary as a user does: the command,
//! a fresh scratch folder per test, stderr as text.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// The built `mixdem` binary, as a command to add arguments to.
pub fn command() -> Command {
    Command::new(env!("CARGO_BIN_EXE_mixdem"))
}

/// Run `mixdem ARGS` to its end.
pub fn mixdem(args: &[&str]) -> Output {
    command().args(args).output().expect("mixdem runs")
}

/// An empty folder `mixdem-PREFIX-PID-NAME` in the temporary folder (emptied if there).
pub fn tmp_dir(prefix: &str, name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mixdem-{prefix}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The process's stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}
