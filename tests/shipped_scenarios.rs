//! Every shipped scenario (`scenarios/*.json`, found at test time) runs 200 steps on both
//! backends: exit 0, no panic, and every CSV it writes parses with finite numbers.

#[path = "fuzz/run.rs"]
mod run;

use std::path::{Path, PathBuf};
use std::time::Duration;

/// Fewer files than this means the glob went wrong (the folder holds 12 today).
const MIN_SCENARIOS: usize = 12;

fn shipped() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    v.sort();
    v
}

#[test]
fn every_shipped_scenario_runs_200_steps_on_both_backends() {
    let files = shipped();
    assert!(
        files.len() >= MIN_SCENARIOS,
        "only {} scenarios found in scenarios/",
        files.len()
    );
    let out = run::tmp_dir("shipped");
    let jobs: Vec<(PathBuf, &str)> = files
        .iter()
        .flat_map(|f| ["rapier", "kernel"].map(|b| (f.clone(), b)))
        .collect();
    let failures: Vec<String> = run::par_map(&jobs, 2, |(file, backend)| {
        let stem = file.file_stem().unwrap().to_string_lossy();
        let dir = out.join(format!("{stem}-{backend}"));
        let o = run::mixdem(
            &[
                "run",
                file.to_str().unwrap(),
                "--steps",
                "200",
                "--quiet",
                "--backend",
                backend,
                "--out",
                dir.to_str().unwrap(),
            ],
            Duration::from_secs(120),
        );
        let who = format!("{} --backend {backend}", file.display());
        if o.code != Some(0) || o.panicked() {
            return Some(format!("{who}: {}", o.describe()));
        }
        match run::check_csvs(&dir) {
            Ok(0) => Some(format!("{who}: wrote no CSV file")),
            Ok(_) => None,
            Err(e) => Some(format!("{who}: {e}")),
        }
    })
    .into_iter()
    .flatten()
    .collect();
    let _ = std::fs::remove_dir_all(&out);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// A wall whose name holds a comma stays one field of walls.csv (the silo's wall is
/// named "silo discharge (D0 = 0.10 m, mu_d = 0.05, mu_s = 0.5)").
#[test]
fn a_wall_name_with_a_comma_is_one_walls_csv_field() {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/silo.json");
    let dir = run::tmp_dir("comma-wall");
    let o = run::mixdem(
        &[
            "run",
            file.to_str().unwrap(),
            "--steps",
            "100",
            "--quiet",
            "--backend",
            "kernel",
            "--out",
            dir.to_str().unwrap(),
        ],
        Duration::from_secs(120),
    );
    assert_eq!(o.code, Some(0), "{}", o.describe());
    let mut r = csv::Reader::from_path(dir.join("walls.csv")).unwrap();
    let names: Vec<String> = r
        .records()
        .map(|rec| rec.expect("rows as wide as the header")[1].to_string())
        .collect();
    assert!(!names.is_empty());
    assert!(
        names
            .iter()
            .all(|n| n == "silo discharge (D0 = 0.10 m, mu_d = 0.05, mu_s = 0.5)"),
        "{names:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
