//! Parameter studies as a user meets them: `mixdem sweep` preparing run folders, jobs.txt
//! run by GNU parallel and `--run` here giving the same table, slurm.sh running one
//! array task's run, a killed study finishing without redoing its finished runs, and a
//! bad spec refused before anything runs.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn mixdem() -> Command {
    Command::new(env!("CARGO_BIN_EXE_mixdem"))
}

fn run(cmd: &mut Command) -> Output {
    cmd.output().expect("the command runs")
}

fn tmp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mixdem-sweep-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A small drum: 200 grains of 6 mm, left and right species, 0.3 s of turning.
const DRUM: &str = r#"{
  "version": 1, "name": "drum",
  "materials": [{"name": "glass", "young_pa": 1e7, "poisson": 0.3, "density_kg_m3": 2500,
    "restitution": 0.6, "mu_static": 0.5, "mu_dynamic": 0.4}],
  "contact": {"normal": {"law": "hertz_mindlin"}, "tangential": {"law": "mindlin"}},
  "species": ["left", "right"],
  "grains": [{"fill": {"box": {"min_m": [-0.035, 0.004, -0.045], "max_m": [0.035, 0.036, 0.02]}},
    "arrangement": "random", "count": 200, "size": {"mono": {"diameter_m": 0.006}},
    "material": "glass",
    "species": {"split": {"axis": "x", "at_m": 0.0, "below": "left", "above": "right"}}}],
  "walls": [{"name": "drum", "material": "glass",
    "mesh": {"generate": {"kind": "drum", "params": {"radius_m": 0.06, "length_m": 0.04}}},
    "motion": {"rotation": {"point_m": [0, 0, 0], "axis": [0, 1, 0], "rpm": 60, "start_s": 0.2}}}],
  "run": {"duration_s": 0.3, "settle_s": 0.2, "output_interval_s": 0.01, "seed": 1},
  "measures": {}
}"#;

/// A 2 × 2 study of the drum (speed × grains) in `dir`, with `extra` spec fields.
fn study(dir: &Path, extra: &str) -> PathBuf {
    std::fs::write(dir.join("drum.json"), DRUM).unwrap();
    let spec = dir.join("spec.json");
    std::fs::write(
        &spec,
        format!(
            r#"{{"version": 1, "base": "drum.json", "design": "grid",
  "parameters": [{{"pointer": "/walls/0/motion/rotation/rpm", "values": [30, 60]}},
                 {{"pointer": "/grains/0/count", "range": {{"from": 150, "to": 200, "steps": 2}}}}]{extra}}}"#
        ),
    )
    .unwrap();
    spec
}

/// The table without the wall-clock column.
fn outcomes(dir: &Path) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    let mut rows: Vec<Vec<String>> = text
        .lines()
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    let wall = rows[0].iter().position(|h| h == "wall_s").unwrap();
    for r in &mut rows {
        r.remove(wall);
    }
    rows
}

fn ok(o: &Output) {
    assert!(
        o.status.success(),
        "{}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn gnu_parallel_over_jobs_txt_and_run_here_give_the_same_table_to_the_bit() {
    let dir = tmp_dir("same");
    let spec = study(&dir, "");
    // through GNU parallel, as on a cluster's login node
    let a = dir.join("a");
    ok(&run(mixdem().arg("sweep").arg(&spec).arg("--out").arg(&a)));
    let jobs = std::fs::read_to_string(a.join("jobs.txt")).unwrap();
    assert_eq!(jobs.lines().count(), 4, "{jobs}");
    assert!(jobs.lines().all(|l| l.contains(" run ")), "{jobs}");
    let have_parallel = Command::new("parallel")
        .arg("--version")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if have_parallel {
        let o = run(Command::new("parallel")
            .args(["-j", "2"])
            .stdin(std::fs::File::open(a.join("jobs.txt")).unwrap()));
        ok(&o);
    } else {
        // .ci/run installs GNU parallel and sets this: there the test must not fall back
        assert!(
            std::env::var_os("MIXDEM_REQUIRE_PARALLEL").is_none(),
            "GNU parallel is required here: apt-get install -y parallel"
        );
        eprintln!("note: GNU parallel is not installed; the job lines run one by one with sh");
        for line in jobs.lines() {
            ok(&run(Command::new("sh").arg("-c").arg(line)));
        }
    }
    ok(&run(mixdem().arg("collect").arg(&a)));
    // and here, two runs at a time
    let b = dir.join("b");
    ok(&run(mixdem()
        .arg("sweep")
        .arg(&spec)
        .arg("--out")
        .arg(&b)
        .args(["--run", "--jobs", "2", "--quiet"])));
    let (ta, tb) = (outcomes(&a), outcomes(&b));
    assert_eq!(ta.len(), 5);
    assert_eq!(ta[0][..4], ["run", "rpm", "count", "status"]);
    assert!(ta[1..].iter().all(|r| r[3] == "completed"), "{ta:?}");
    // the design: the first parameter slowest, the range's integers
    let design: Vec<(&str, &str)> = ta[1..]
        .iter()
        .map(|r| (r[1].as_str(), r[2].as_str()))
        .collect();
    assert_eq!(
        design,
        [("30", "150"), ("30", "200"), ("60", "150"), ("60", "200")]
    );
    assert_eq!(
        ta, tb,
        "the same runs give the same outcomes, whoever runs them"
    );
    // the outcomes are measured, not left empty: a faster drum takes more power
    let col = |n: &str| ta[0].iter().position(|h| h == n).unwrap();
    let power = |r: usize| ta[r][col("power_drum_W")].parse::<f64>().unwrap();
    assert!(power(3) > power(1) && power(4) > power(2), "{ta:?}");
    assert!(ta[1][col("lacey_end")].parse::<f64>().is_ok());
    // a turning drum's bed is a crescent, not the box the bulk packing fraction samples
    assert!(ta[1][col("packing_fraction")].is_empty(), "{ta:?}");
    assert!(b.join("sweep.png").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn slurm_sh_runs_exactly_its_array_task() {
    let dir = tmp_dir("slurm");
    let spec = study(&dir, "");
    let out = dir.join("s");
    ok(&run(mixdem()
        .arg("sweep")
        .arg(&spec)
        .arg("--out")
        .arg(&out)));
    let slurm = out.join("slurm.sh");
    let text = std::fs::read_to_string(&slurm).unwrap();
    assert!(text.contains("#SBATCH --array=0-3"), "{text}");
    ok(&run(Command::new("bash").arg("-n").arg(&slurm)));
    ok(&run(Command::new("bash")
        .arg(&slurm)
        .env("SLURM_ARRAY_TASK_ID", "3")
        .env("SLURM_CPUS_PER_TASK", "1")));
    for id in ["0000", "0001", "0002", "0003"] {
        let ran = out.join("runs").join(id).join("run.json").exists();
        assert_eq!(ran, id == "0003", "run {id}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The status in a run's run.json, if any.
fn status(run: &Path) -> Option<String> {
    let t = std::fs::read_to_string(run.join("run.json")).ok()?;
    let v: serde_json::Value = serde_json::from_str(&t).ok()?;
    v["status"].as_str().map(str::to_string)
}

#[test]
fn a_killed_study_finishes_on_the_next_call_without_redoing_finished_runs() {
    let dir = tmp_dir("killed");
    // longer runs with checkpoints, so that the kill lands inside one
    let spec = study(&dir, r#", "checkpoint_every_s": 0.05"#);
    let text = std::fs::read_to_string(dir.join("drum.json"))
        .unwrap()
        .replace(r#""duration_s": 0.3"#, r#""duration_s": 1.0"#);
    std::fs::write(dir.join("drum.json"), text).unwrap();
    let out = dir.join("k");
    let mut child = mixdem()
        .arg("sweep")
        .arg(&spec)
        .arg("--out")
        .arg(&out)
        .args(["--run", "--jobs", "1", "--threads", "1", "--quiet"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // kill it hard once the first run has completed and the second has begun
    let (first, second) = (out.join("runs/0000"), out.join("runs/0001"));
    let t = Instant::now();
    while !(status(&first).as_deref() == Some("completed") && status(&second).is_some()) {
        assert!(
            t.elapsed() < Duration::from_secs(240),
            "the study did not start"
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "the study ended before the kill"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    // the run it left is stopped (by the kernel's SIGTERM on its parent's death), not done
    let t = Instant::now();
    while status(&second).as_deref() == Some("running") && t.elapsed() < Duration::from_secs(30) {
        std::thread::sleep(Duration::from_millis(50));
    }
    assert_ne!(status(&second).as_deref(), Some("completed"));
    let before = std::fs::read(first.join("run.json")).unwrap();
    let o = run(mixdem()
        .arg("sweep")
        .arg(&spec)
        .arg("--out")
        .arg(&out)
        .args(["--run", "--jobs", "2", "--quiet"]));
    ok(&o);
    let said = String::from_utf8_lossy(&o.stdout);
    assert!(
        said.contains("1 of 4 runs already ended (skipped)"),
        "{said}"
    );
    assert_eq!(
        std::fs::read(first.join("run.json")).unwrap(),
        before,
        "the finished run was run again"
    );
    let table = outcomes(&out);
    assert!(table[1..].iter().all(|r| r[3] == "completed"), "{table:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_bad_pointer_or_an_invalid_variant_is_refused_before_anything_runs() {
    let dir = tmp_dir("bad");
    std::fs::write(dir.join("drum.json"), DRUM).unwrap();
    let refused = |spec: &str, want: &[&str]| {
        let path = dir.join("spec.json");
        std::fs::write(&path, spec).unwrap();
        let out = dir.join("out");
        let o = run(mixdem()
            .arg("sweep")
            .arg(&path)
            .arg("--out")
            .arg(&out)
            .args(["--run", "--quiet"]));
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{spec}: {err}");
        for w in want {
            assert!(err.contains(w), "{spec}: {err} lacks {w:?}");
        }
        assert!(!out.exists(), "{spec}: something was written");
    };
    // a pointer to nothing
    refused(
        r#"{"version": 1, "base": "drum.json",
            "parameters": [{"pointer": "/walls/3/motion/rotation/rpm", "values": [30]}]}"#,
        &["run 0000", "/walls/3/motion/rotation/rpm"],
    );
    // the second run's grain count is not a count: named by run and field
    refused(
        r#"{"version": 1, "base": "drum.json",
            "parameters": [{"pointer": "/grains/0/count", "values": [150, 2.5]}]}"#,
        &["run 0001", "/grains/0/count = 2.5", "count"],
    );
    // the spec itself: a typo'd field, with its line and column
    refused(
        r#"{"version": 1, "base": "drum.json", "desing": "grid",
            "parameters": [{"pointer": "/grains/0/count", "values": [150]}]}"#,
        &["spec.json:1:", "desing"],
    );
    // a time step above the stability limit: `check` lets it pass, a run refuses it
    refused(
        r#"{"version": 1, "base": "drum.json",
            "parameters": [{"pointer": "/run/dt_s", "values": [1e-5, 1e-2]}]}"#,
        &["run 0001", "run.dt_s", "stability limit"],
    );
    // a parameter named like an outcome column
    refused(
        r#"{"version": 1, "base": "drum.json",
            "parameters": [{"pointer": "/grains/0/count", "name": "grains", "values": [150]}]}"#,
        &["parameters[0]", "\"grains\""],
    );
    // the schema of the spec
    let o = run(mixdem().args(["schema", "--sweep"]));
    ok(&o);
    let schema: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(schema["title"], "mixdem sweep");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn every_shipped_study_prepares_with_every_variant_valid() {
    let dir = tmp_dir("shipped");
    let specs = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/sweeps");
    let mut n = 0;
    for e in std::fs::read_dir(&specs).unwrap().flatten() {
        let p = e.path();
        if p.extension().is_none_or(|x| x != "json") {
            continue;
        }
        let out = dir.join(p.file_stem().unwrap());
        ok(&run(mixdem().arg("sweep").arg(&p).arg("--out").arg(&out)));
        let jobs = std::fs::read_to_string(out.join("jobs.txt")).unwrap();
        assert!(jobs.lines().count() >= 2, "{}: {jobs}", p.display());
        n += 1;
    }
    assert!(n >= 1, "no study in {}", specs.display());
    let _ = std::fs::remove_dir_all(&dir);
}

/// A small silo: 1,000 grains of 6 mm over an orifice that opens at 0.4 s, 0.8 s in all.
const SILO: &str = r#"{
  "version": 1, "name": "silo",
  "materials": [{"name": "glass", "young_pa": 2e6, "poisson": 0.3, "density_kg_m3": 2500,
    "restitution": 0.5, "mu_static": 0.5, "mu_dynamic": 0.3}],
  "contact": {"normal": {"law": "hertz_mindlin"}, "tangential": {"law": "mindlin"}},
  "grains": [{"fill": {"cylinder": {"base_m": [0, 0, 0], "radius_m": 0.04, "height_m": 0.25}},
    "arrangement": "random", "count": 1000, "size": {"mono": {"diameter_m": 0.006}},
    "material": "glass"}],
  "walls": [{"name": "silo", "material": "glass",
    "cylinder": {"base_m": [0, 0, 0], "radius_m": 0.04, "height_m": 0.3, "bottom": true,
      "orifice_radius_m": 0.02, "orifice_opens_at_s": 0.4}}],
  "run": {"duration_s": 0.8, "output_interval_s": 0.01, "particles": false,
    "sink_below_z_m": -0.02, "seed": 1}
}"#;

#[test]
fn collect_gives_a_silo_its_discharge_rate_and_leaves_what_it_does_not_measure_empty() {
    let dir = tmp_dir("silo");
    std::fs::write(dir.join("silo.json"), SILO).unwrap();
    let spec = dir.join("spec.json");
    std::fs::write(
        &spec,
        r#"{"version": 1, "base": "silo.json", "design": "zip",
            "parameters": [{"pointer": "/walls/0/cylinder/orifice_radius_m", "name": "orifice_m",
                            "values": [0.015, 0.018, 0.018]},
                           {"pointer": "/walls/0/cylinder/orifice_opens_at_s", "name": "opens_s",
                            "values": [0.4, 0.4, 5.0]}]}"#,
    )
    .unwrap();
    let out = dir.join("s");
    ok(&run(mixdem()
        .arg("sweep")
        .arg(&spec)
        .arg("--out")
        .arg(&out)
        .args(["--run", "--jobs", "2", "--quiet"])));
    let t = outcomes(&out);
    let col = |n: &str| t[0].iter().position(|h| h == n).unwrap();
    let rate = |r: usize| t[r][col("discharge_kg_s")].parse::<f64>().unwrap();
    let err = |r: usize| t[r][col("discharge_err_kg_s")].parse::<f64>().unwrap();
    assert!(rate(1) > 0.0 && err(1) >= 0.0, "{t:?}");
    // a draining silo's grains are no bulk bed; the one that stays shut has one, and no
    // discharge to measure
    assert!(t[1][col("packing_fraction")].is_empty(), "{t:?}");
    let phi = t[3][col("packing_fraction")].parse::<f64>().unwrap();
    assert!(phi > 0.45 && phi < 0.7, "a settled bed's bulk: {t:?}");
    assert!(t[3][col("discharge_kg_s")].is_empty(), "{t:?}");
    // Beverloo: W grows as (D0 - k d)^(5/2), 1.8 times from D0 = 30 to 36 mm at k = 1.4
    // (5 and 6 diameters: neither jams; neither runs dry by 0.8 s, with 0.28 kg of grains)
    assert!(rate(2) > 1.3 * rate(1), "{t:?}");
    // no vessel turns, no wall moves, no Markov model: those cells are empty
    for c in ["froude", "angle_deg", "mixing_time_predicted_s"] {
        assert!(t[1][col(c)].is_empty(), "{c}: {t:?}");
    }
    assert!(!t[0].iter().any(|h| h.starts_with("power_")), "{:?}", t[0]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_run_that_goes_unstable_is_recorded_and_the_others_go_on() {
    let dir = tmp_dir("unstable");
    std::fs::write(dir.join("drum.json"), DRUM).unwrap();
    let spec = dir.join("spec.json");
    // the second run's overlap limit is far below what the grains reach: the guard stops it
    std::fs::write(
        &spec,
        r#"{"version": 1, "base": "drum.json",
            "parameters": [{"pointer": "/run/max_overlap_over_d", "values": [0.2, 0.0001, 0.2]},
                           {"pointer": "/run/seed", "values": [1, 1, 2]}],
            "design": "zip"}"#,
    )
    .unwrap();
    let out = dir.join("u");
    let go = || {
        run(mixdem()
            .arg("sweep")
            .arg(&spec)
            .arg("--out")
            .arg(&out)
            .args(["--run", "--jobs", "2", "--quiet"]))
    };
    let o = go();
    assert_eq!(
        o.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(String::from_utf8_lossy(&o.stdout).contains("not completed: 0001 (unstable)"));
    let t = outcomes(&out);
    let status: Vec<&str> = t[1..].iter().map(|r| r[3].as_str()).collect();
    assert_eq!(status, ["completed", "unstable", "completed"], "{t:?}");
    // the next call runs nothing again: the same inputs would end the same way
    let before = std::fs::read(out.join("runs/0001/run.json")).unwrap();
    let o = go();
    assert_eq!(o.status.code(), Some(3));
    assert!(String::from_utf8_lossy(&o.stdout).contains("3 of 3 runs already ended"));
    assert_eq!(
        std::fs::read(out.join("runs/0001/run.json")).unwrap(),
        before
    );
    let _ = std::fs::remove_dir_all(&dir);
}
