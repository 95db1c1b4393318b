//! Runs of random valid scenarios and of the scenes at the edges of the engine's arrays
//! (no walls, one grain, no contacts, a wall gone at t = 0, every grain gone through the
//! sink, clumps only, a mesh far from every grain): no panic, no hang, no abort, exit 0
//! or 3 (unstable is a fair outcome of random physics), finite CSVs.
//!
//! The fuzzer's default suite runs 200 scenarios; `fuzz_many` (ignored) runs
//! `MIXDEM_FUZZ_RUNS` (default 5000) from seed `MIXDEM_FUZZ_SEED` (default 1000000). A
//! failing scenario is written to `CARGO_TARGET_TMPDIR/fuzz-failures/` with its replay
//! command. `MIXDEM_FUZZ_BIN` names another mixdem binary to run (a copy, so that a
//! long fuzz is not disturbed by a rebuild).

#[path = "fuzz/run.rs"]
mod run;
#[path = "fuzz/scene.rs"]
mod scene;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// A run past this is a hang (the scenes take well under a second).
const LIMIT: Duration = Duration::from_secs(60);
/// Backend × worker threads of each scenario.
const VARIANTS: [(&str, &str); 4] = [
    ("rapier", "1"),
    ("rapier", "2"),
    ("kernel", "1"),
    ("kernel", "2"),
];

/// Run `file` for `steps` steps on one variant; the outcome, its class ("0", "3", or a
/// failure) and the output folder.
fn run_variant(
    file: &Path,
    steps: u64,
    (backend, threads): (&str, &str),
    tag: &str,
    extra: &[&str],
) -> (String, Option<String>) {
    let out = run::tmp_dir(&format!("{tag}-{backend}-{threads}"));
    let steps = steps.to_string();
    let mut args = vec![
        "run",
        file.to_str().unwrap(),
        "--steps",
        &steps,
        "--quiet",
        "--backend",
        backend,
        "--threads",
        threads,
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let o = run::mixdem(&args, LIMIT);
    let class = if o.timed_out {
        "hang".to_string()
    } else if let Some(s) = o.signal {
        format!("signal {s}")
    } else if o.panicked() {
        "panic".to_string()
    } else {
        o.code.map_or("none".into(), |c| c.to_string())
    };
    let failure = match class.as_str() {
        "0" => run::check_csvs(&out).err(),
        "3" => None,
        _ => Some(o.describe()),
    }
    .map(|why| {
        format!(
            "{class}: mixdem run {} --steps {steps} --backend {backend} --threads {threads} {}: {why}",
            file.display(),
            extra.join(" ")
        )
    });
    let _ = std::fs::remove_dir_all(&out);
    (class, failure)
}

/// What one scenario gave.
#[derive(Default)]
struct Case {
    refused: Option<String>,
    classes: Vec<String>,
    failures: Vec<String>,
}

/// Draws of a scenario whose explicit grains the loader found inside a mesh wall: the
/// generator places explicit rows without the meshes' geometry, so the loader's own
/// start-up overlap check is the rejection step, and the scenario is drawn again from a
/// seed derived from `seed` (deterministic: a seed replays the same scenario).
const MESH_REDRAWS: u64 = 8;

/// The scenario of `seed`, redrawn while its explicit grains lie in a mesh (see
/// [`MESH_REDRAWS`]), with the loader's verdict on the last draw.
fn draw(seed: u64) -> (String, Result<(), String>) {
    let mut text = scene::scenario(seed);
    for k in 1..=MESH_REDRAWS {
        match mixdem::scenario::load_str(&text, Path::new("fuzz.json")) {
            Ok(_) => return (text, Ok(())),
            Err(e) if k < MESH_REDRAWS && e.to_string().contains("of the mesh") => {
                text = scene::scenario(seed ^ (k << 48));
            }
            Err(e) => return (text, Err(e.to_string())),
        }
    }
    let verdict = mixdem::scenario::load_str(&text, Path::new("fuzz.json"));
    (text, verdict.map(|_| ()).map_err(|e| e.to_string()))
}

fn fuzz_one(seed: u64, fail_dir: &Path) -> Case {
    let (text, verdict) = draw(seed);
    if let Err(e) = verdict {
        return Case {
            refused: Some(e),
            ..Case::default()
        };
    }
    let file = run::tmp_dir(&format!("scene-{seed}")).join(format!("fuzz-{seed}.json"));
    std::fs::write(&file, &text).unwrap();
    // a fixed dt may be past the stability limit, which `run` refuses (exit 2) unless
    // told to go on: then the blow-up is caught by the guard (exit 3)
    let fixed_dt =
        serde_json::from_str::<serde_json::Value>(&text).unwrap()["run"]["dt_s"].is_number();
    let extra: &[&str] = if fixed_dt { &["--allow-unstable"] } else { &[] };
    let mut case = Case::default();
    for v in VARIANTS {
        let (class, failure) = run_variant(&file, 50, v, &format!("fuzz-{seed}"), extra);
        case.classes.push(class);
        case.failures.extend(failure);
    }
    if !case.failures.is_empty() {
        std::fs::create_dir_all(fail_dir).unwrap();
        let keep = fail_dir.join(format!("fuzz-{seed}.json"));
        std::fs::write(&keep, &text).unwrap();
        case.failures = case
            .failures
            .iter()
            .map(|f| {
                format!(
                    "seed {seed}: {}\n  scenario: {}\n  replay: MIXDEM_FUZZ_SEED={seed} MIXDEM_FUZZ_RUNS=1 \
                     cargo test --release --test fuzz_runs fuzz_many -- --ignored --nocapture",
                    f.replace(file.to_str().unwrap(), keep.to_str().unwrap()),
                    keep.display()
                )
            })
            .collect();
    }
    let _ = std::fs::remove_dir_all(file.parent().unwrap());
    case
}

/// Fuzz `count` scenarios from seed `first` on 2 test threads; asserts the outcome.
fn fuzz(first: u64, count: u64) {
    let t0 = Instant::now();
    let fail_dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fuzz-failures");
    let seeds: Vec<u64> = (first..first + count).collect();
    let cases = run::par_map(&seeds, 2, |&seed| {
        if (seed - first).is_multiple_of(250) {
            eprintln!("fuzz: seed {seed} ({:.0} s)", t0.elapsed().as_secs_f64());
        }
        let case = fuzz_one(seed, &fail_dir);
        for f in &case.failures {
            eprintln!("fuzz: FAILED {f}");
        }
        case
    });
    let mut codes: BTreeMap<String, usize> = BTreeMap::new();
    let mut refused = Vec::new();
    let mut failures = Vec::new();
    for (seed, c) in seeds.iter().zip(&cases) {
        if let Some(r) = &c.refused {
            refused.push(format!("seed {seed}: {r}"));
        }
        for k in &c.classes {
            *codes.entry(k.clone()).or_default() += 1;
        }
        failures.extend(c.failures.iter().cloned());
    }
    let runs: usize = codes.values().sum();
    eprintln!(
        "fuzz: {count} scenarios from seed {first}: {} refused by the loader, {runs} runs, \
         exit classes {codes:?}, {:.0} s",
        refused.len(),
        t0.elapsed().as_secs_f64()
    );
    for r in &refused {
        eprintln!("  refused: {r}");
    }
    assert!(
        failures.is_empty(),
        "{} failed runs:\n{}",
        failures.len(),
        failures.join("\n")
    );
    assert!(
        (refused.len() as f64) < 0.05 * count as f64,
        "the generator made {} of {count} scenarios the loader refuses",
        refused.len()
    );
    let unstable = codes.get("3").copied().unwrap_or(0);
    assert!(
        2 * unstable < runs,
        "{unstable} of {runs} runs went unstable: the generator's scenes are too wild"
    );
}

fn env_u64(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

#[test]
fn fuzz_200_random_scenarios_on_both_backends_and_thread_counts() {
    fuzz(0, 200);
}

#[test]
#[ignore = "5,000 scenarios, 20,000 runs of the binary: about 30 minutes on 2 cores (compare/fuzz/fuzz_5000.txt)"]
fn fuzz_many() {
    fuzz(
        env_u64("MIXDEM_FUZZ_SEED", 1_000_000),
        env_u64("MIXDEM_FUZZ_RUNS", 5000),
    );
}

/// A scene at an edge of the engine's arrays: `grains`, `walls` and `extra` (more
/// top-level keys) around a common material and run section (`run` keys added).
fn edge_scene(grains: &str, walls: &str, run: &str, extra: &str) -> String {
    format!(
        r#"{{"version": 1, "materials": [{{"name": "g", "young_pa": 1e7, "poisson": 0.3,
            "density_kg_m3": 2500, "restitution": 0.5, "mu_static": 0.5}}],
          "species": ["a", "b"], {extra}
          "grains": [{grains}], "walls": [{walls}],
          "run": {{"duration_s": 0.01, "output_interval_s": 1e-5 {run}}},
          "measures": {{"mixing": {{"min_count": 1}}, "axis": {{"point_m": [0.05, 0, 0.05],
            "direction": [0, 1, 0]}}, "snapshots": {{"times_s": [0, 1e-4], "size_px": 64}},
            "vtk_interval_s": 2e-5}}}}"#
    )
}

/// Run an edge scene 200 steps on every variant and on 8 kernel threads (more workers
/// than grains): each must end with exit 0 and finite CSVs.
fn edge(name: &str, text: &str) {
    mixdem::scenario::load_str(text, Path::new("edge.json")).expect("a valid scene");
    let file = run::tmp_dir(&format!("edge-{name}")).join(format!("{name}.json"));
    std::fs::write(&file, text).unwrap();
    let failures: Vec<String> = VARIANTS
        .iter()
        .chain(&[("kernel", "8")])
        .filter_map(|&v| {
            let (class, failure) = run_variant(&file, 200, v, name, &[]);
            failure.or((class != "0").then(|| format!("{v:?}: exit {class}")))
        })
        .collect();
    let _ = std::fs::remove_dir_all(file.parent().unwrap());
    assert!(failures.is_empty(), "{name}:\n{}", failures.join("\n"));
}

const ONE: &str = r#"{"explicit": [{"position_m": [0.05, 0.05, 0.05], "diameter_m": 0.01}],
    "material": "g"}"#;
const BOX: &str = r#"{"name": "bin", "material": "g",
    "box": {"min_m": [0, 0, 0], "max_m": [0.1, 0.1, 0.1]}}"#;

#[test]
fn edge_no_walls() {
    edge("no-walls", &edge_scene(ONE, "", "", ""));
}

#[test]
fn edge_one_grain_in_a_box() {
    edge("one-grain", &edge_scene(ONE, BOX, "", ""));
}

#[test]
fn edge_grains_that_never_touch() {
    let far = r#"{"explicit": [
        {"position_m": [0, 0, 0], "diameter_m": 0.01, "species": "b"},
        {"position_m": [1, 0, 0], "diameter_m": 0.01},
        {"position_m": [0, 1, 0], "diameter_m": 0.002}], "material": "g"}"#;
    edge(
        "no-contacts",
        &edge_scene(far, "", "", r#""gravity_m_s2": [0, 0, 0],"#),
    );
}

#[test]
fn edge_every_wall_removed_at_the_start() {
    let walls = r#"{"name": "bin", "material": "g", "removed_at_s": 0,
          "box": {"min_m": [0, 0, 0], "max_m": [0.1, 0.1, 0.1]}},
        {"name": "drum", "material": "g", "removed_at_s": 0,
          "mesh": {"generate": {"kind": "drum", "params": {"radius_m": 0.09, "segments": 16}},
                   "translate_m": [0.05, 0, 0.05]},
          "motion": {"rotation": {"point_m": [0.05, 0, 0.05], "axis": [0, 1, 0], "rpm": 30}}},
        {"name": "floor", "material": "g", "removed_at_s": 0,
          "plane": {"point_m": [0, 0, 0], "normal": [0, 0, 1]}}"#;
    edge("walls-removed", &edge_scene(ONE, walls, "", ""));
}

#[test]
fn edge_every_grain_gone_through_the_sink() {
    let fill = r#"{"fill": {"box": {"min_m": [0, 0, 0], "max_m": [0.1, 0.1, 0.1]}},
        "size": {"mono": {"diameter_m": 0.01}}, "count": 20, "material": "g",
        "species": {"split": {"axis": "x", "at_m": 0.05, "below": "a", "above": "b"}}}"#;
    edge(
        "all-sunk",
        &edge_scene(fill, BOX, r#", "sink_below_z_m": 1.0"#, ""),
    );
}

#[test]
fn edge_every_clump_gone_through_the_sink() {
    let clumps = r#"{"explicit": [{"position_m": [0.05, 0.05, 0.05]},
        {"position_m": [0.05, 0.05, 0.08]}], "clump": "tetra", "material": "g"}"#;
    let templates = r#""clumps": [{"name": "tetra",
        "tetrahedron": {"diameter_m": 0.008, "spacing_m": 0.006}}],"#;
    edge(
        "clumps-sunk",
        &edge_scene(clumps, BOX, r#", "sink_below_z_m": 1.0"#, templates),
    );
}

#[test]
fn edge_clumps_only() {
    let clumps = r#"{"explicit": [{"position_m": [0.05, 0.05, 0.05],
        "orientation": {"axis": [1, 1, 0], "angle_deg": 30}}], "clump": "rod", "material": "g"}"#;
    let templates = r#""clumps": [{"name": "rod",
        "rod": {"count": 3, "diameter_m": 0.008, "overlap": 0.2}}],"#;
    edge("clumps-only", &edge_scene(clumps, BOX, "", templates));
}

#[test]
fn edge_a_mesh_far_from_every_grain() {
    let walls = r#"{"name": "drum", "material": "g",
        "mesh": {"generate": {"kind": "drum", "params": {"segments": 16}},
                 "translate_m": [100, 0, 0]},
        "motion": {"rotation": {"point_m": [100, 0, 0], "axis": [0, 1, 0], "rpm": 30}}}"#;
    edge("far-mesh", &edge_scene(ONE, walls, "", ""));
}
