//! The Markov model as a user meets it: a scenario's `measures.markov` through the
//! binary, `mixdem markov RUN_DIR` refitting from the recorded track, bad input, and a
//! run without it computing nothing of it.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn mixdem() -> Command {
    Command::new(env!("CARGO_BIN_EXE_mixdem"))
}

fn run(cmd: &mut Command) -> Output {
    cmd.output().expect("mixdem runs")
}

fn tmp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mixdem-markov-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A small drum: 300 grains of 6 mm, left and right species, half a second of turning.
fn drum(measures: &str) -> String {
    format!(
        r#"{{
  "version": 1, "name": "drum",
  "materials": [{{"name": "glass", "young_pa": 1e7, "poisson": 0.3, "density_kg_m3": 2500,
    "restitution": 0.6, "mu_static": 0.5, "mu_dynamic": 0.4}}],
  "contact": {{"normal": {{"law": "hertz_mindlin"}}, "tangential": {{"law": "mindlin"}}}},
  "species": ["left", "right"],
  "grains": [{{"fill": {{"box": {{"min_m": [-0.035, 0.004, -0.045], "max_m": [0.035, 0.036, 0.02]}}}},
    "arrangement": "random", "count": 300, "size": {{"mono": {{"diameter_m": 0.006}}}},
    "material": "glass",
    "species": {{"split": {{"axis": "x", "at_m": 0.0, "below": "left", "above": "right"}}}}}}],
  "walls": [{{"name": "drum", "material": "glass",
    "mesh": {{"generate": {{"kind": "drum", "params": {{"radius_m": 0.06, "length_m": 0.04}}}}}},
    "motion": {{"rotation": {{"point_m": [0, 0, 0], "axis": [0, 1, 0], "rpm": 60, "start_s": 0.2}}}}}}],
  "run": {{"duration_s": 0.5, "settle_s": 0.2, "output_interval_s": 0.01, "seed": 1}},
  "measures": {measures}
}}"#
    )
}

fn go(dir: &Path, scenario: &str, out: &str) -> (PathBuf, Output) {
    let path = dir.join(format!("{out}.json"));
    std::fs::write(&path, scenario).unwrap();
    let out = dir.join(out);
    let o = run(mixdem().arg("run").arg(&path).arg("--out").arg(&out).args([
        "--quiet",
        "--threads",
        "1",
    ]));
    (out, o)
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn a_run_with_markov_fits_and_reports_and_one_without_computes_nothing_of_it() {
    let dir = tmp_dir("run");
    let (with, o) = go(&dir, &drum(r#"{"markov": {}}"#), "with");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (without, o) = go(&dir, &drum("{}"), "without");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // the model only observes: every table of the run is the same to the byte
    for t in ["summary", "walls", "energy", "mixing", "dispersion", "drum"] {
        let f = format!("{t}.csv");
        assert!(
            std::fs::read(with.join(&f)).unwrap() == std::fs::read(without.join(&f)).unwrap(),
            "{f} differs"
        );
    }
    // and without it there is nothing of it
    for f in [
        "markov.csv",
        "markov_cells.csv",
        "markov_transitions.csv",
        "markov_track.bin",
        "png/markov.png",
    ] {
        assert!(!without.join(f).exists(), "{f} written without markov");
        assert!(with.join(f).exists(), "{f} missing with markov");
    }
    assert!(
        json(&without.join("run.json"))["report"]
            .get("markov")
            .is_none()
    );
    let rep = &json(&with.join("run.json"))["report"]["markov"];
    assert_eq!(
        rep["frame"], "lab",
        "a drum is symmetric about its axis: {rep}"
    );
    assert!(rep["cells"].as_u64().unwrap() > 10, "{rep}");
    assert!(rep["lambda2"].as_f64().unwrap() < 1.0, "{rep}");
    assert!(rep["checks"]["chapman_kolmogorov"].is_array(), "{rep}");
    // 0.3 s of a 1 s turn: no two whole turns fit, the implied timescales choose
    assert_eq!(rep["tau_from"], "implied timescales", "{rep}");
    let csv = std::fs::read_to_string(with.join("markov.csv")).unwrap();
    assert!(csv.starts_with("t_s,lacey_predicted,lacey_low,lacey_high,lacey_dem\n"));

    // refit from the track with another lag, into another folder
    let refit = dir.join("refit");
    let o = run(mixdem()
        .arg("markov")
        .arg(&with)
        .args(["--tau", "0.05", "--fit", "0.25,0.5", "--out"])
        .arg(&refit));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r = json(&refit.join("markov.json"));
    // rounded to whole output intervals (of 0.01 s up to the time step's rounding)
    assert!((r["tau_s"].as_f64().unwrap() - 0.05).abs() < 1e-4, "{r}");
    assert_eq!(r["tau_from"], "given");
    assert!(refit.join("markov.csv").exists());

    // bad input: exit 2, naming what to fix
    let bad = |args: &[&str], dir: &Path, want: &str| {
        let o = run(mixdem().arg("markov").arg(dir).args(args));
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: {err}");
    };
    bad(&["--fit", "0.4,0.3"], &with, "FROM,TO");
    bad(&["--tau", "0"], &with, "--tau");
    bad(&["--frame", "spin"], &with, "lab or vessel");
    bad(&[], &without, "markov_track.bin");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_lab_frame_lag_is_whole_turns_of_the_turning_wall_where_two_fit() {
    let dir = tmp_dir("turns");
    let fast = drum(r#"{"markov": {}}"#)
        .replace(r#""rpm": 60"#, r#""rpm": 120"#)
        .replace(r#""duration_s": 0.5"#, r#""duration_s": 1.3"#);
    let (out, o) = go(&dir, &fast, "fast");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rep = &json(&out.join("run.json"))["report"]["markov"];
    // 1.1 s after the start of a 0.5 s turn: two lags of one turn fit, not of two
    assert_eq!(rep["tau_from"], "whole turns", "{rep}");
    // the nearest whole number of samples: within half an output interval (0.01 s)
    assert!(
        (rep["tau_s"].as_f64().unwrap() - 0.5).abs() <= 0.005,
        "{rep}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_vessel_frame_without_a_turning_vessel_is_refused() {
    let dir = tmp_dir("frame");
    let s = drum(r#"{"markov": {"frame": "vessel"}}"#).replace(
        r#""motion": {"rotation": {"point_m": [0, 0, 0], "axis": [0, 1, 0], "rpm": 60, "start_s": 0.2}}"#,
        r#""motion": null"#,
    );
    let path = dir.join("s.json");
    std::fs::write(&path, s.replace(r#", "motion": null"#, "")).unwrap();
    let o = run(mixdem().arg("check").arg(&path));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("measures.markov.frame"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_default_frame_turns_with_vessels_whose_flow_repeats_only_with_their_own_turn() {
    use mixdem::measure::markov::Frame;
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let cases = [
        ("drum", Frame::Lab),
        ("mill", Frame::Lab),
        ("mill_tetra", Frame::Lab),
        ("v_blender", Frame::Vessel),
        ("double_cone", Frame::Vessel),
        ("flat_blade", Frame::Lab),
        ("ribbon", Frame::Lab),
    ];
    for (name, want) in cases {
        let path = root.join(format!("{name}.json"));
        let mut doc: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        doc["measures"]["markov"] = serde_json::json!({});
        let model = mixdem::scenario::load_str(&doc.to_string(), &path).expect(name);
        let m = model.measures.markov.expect("markov");
        assert_eq!(m.frame, want, "{name}");
        assert!(m.period_s.is_some(), "{name}: a turning wall has a period");
    }
}

#[cfg(unix)]
#[test]
fn an_interrupted_run_is_not_fitted_and_keeps_its_track_for_a_refit() {
    let dir = tmp_dir("sigint");
    // record false: the track must stay all the same, for the refit or a resume
    let s = drum(r#"{"markov": {"record": false}}"#)
        .replace(r#""duration_s": 0.5"#, r#""duration_s": 30"#);
    let path = dir.join("long.json");
    std::fs::write(&path, s).unwrap();
    let out = dir.join("out");
    let mut child = mixdem()
        .arg("run")
        .arg(&path)
        .arg("--out")
        .arg(&out)
        .args(["--quiet", "--threads", "1"])
        .spawn()
        .unwrap();
    // some samples after the reference time (0.2 s; one every 0.01 s)
    let track = out.join("markov_track.bin");
    let t0 = std::time::Instant::now();
    while std::fs::metadata(&track).map_or(0, |m| m.len()) < 20 * 300 * 12 {
        assert!(t0.elapsed().as_secs() < 120, "no track within 120 s");
        assert!(child.try_wait().unwrap().is_none(), "the run ended early");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130));
    let doc = json(&out.join("run.json"));
    assert_eq!(doc["status"], "interrupted");
    let err = doc["report"]["markov"]["error"]
        .as_str()
        .unwrap_or_default();
    assert!(err.contains("interrupted"), "{doc}");
    assert!(track.exists() && !out.join("markov.csv").exists());
    let o = run(mixdem().arg("markov").arg(&out).args(["--tau", "0.05"]));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.join("markov.csv").exists());
    let _ = std::fs::remove_dir_all(&dir);
}
