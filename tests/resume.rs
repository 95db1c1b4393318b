//! Checkpoint and resume: a run killed with SIGKILL after a checkpoint and resumed ends
//! with outputs bit-identical to a run that was never stopped.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

fn mixdem() -> Command {
    Command::new(env!("CARGO_BIN_EXE_mixdem"))
}

fn run(cmd: &mut Command) -> Output {
    cmd.output().expect("mixdem runs")
}

fn tmp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mixdem-resume-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// 600 grains and 40 tetrahedral clumps poured with friction into a box whose floor is a
/// mesh (a fan of triangles, `fan_floor`): contacts with histories on grains, planes and
/// triangles, wall contacts handed from one triangle to the next, the clumps' rigid-body
/// state, and list rebuilds between checkpoints.
const SCENARIO: &str = r#"{
  "version": 1,
  "name": "resume",
  "materials": [
    {"name": "glass", "young_pa": 2.16e6, "poisson": 0.3, "density_kg_m3": 2500,
     "restitution": 0.5, "mu_static": 0.5, "mu_dynamic": 0.4}
  ],
  "contact": {"normal": {"law": "hertz_mindlin"}, "tangential": {"law": "mindlin"}},
  "clumps": [{"name": "tetra", "tetrahedron": {"diameter_m": 0.008, "spacing_m": 0.006}}],
  "grains": [
    {"fill": {"box": {"min_m": [0, 0, 0.03], "max_m": [0.1, 0.1, 0.15]}},
     "arrangement": "random", "count": 600,
     "size": {"uniform": {"min_m": 0.009, "max_m": 0.011}},
     "material": "glass"},
    {"fill": {"box": {"min_m": [0, 0, 0.155], "max_m": [0.1, 0.1, 0.2]}},
     "clump": "tetra", "count": 40, "material": "glass"}
  ],
  "walls": [
    {"name": "bin", "material": "glass", "box": {"min_m": [0, 0, 0], "max_m": [0.1, 0.1, 0.2], "open_top": true}},
    {"name": "fan", "material": "glass", "mesh": {"file": "fan.stl"}}
  ],
  "run": {"duration_s": 0.3, "output_interval_s": 0.01, "seed": 3},
  "measures": {"markov": {}}
}"#;

/// A floor at z = 0.02 m of 8 triangles round the box's centre line, facing up.
fn fan_floor() -> String {
    let (c, z) = (0.05, 0.02);
    let corner = |k: usize| {
        let a = std::f64::consts::FRAC_PI_4 * k as f64;
        let r = if k.is_multiple_of(2) {
            0.06
        } else {
            0.06 * 2f64.sqrt()
        };
        (c + r * a.cos(), c + r * a.sin())
    };
    let mut stl = String::from("solid fan\n");
    for k in 0..8 {
        let ((x1, y1), (x2, y2)) = (corner(k), corner(k + 1));
        stl += &format!(
            "facet normal 0 0 1\nouter loop\nvertex {c} {c} {z}\nvertex {x1} {y1} {z}\n\
             vertex {x2} {y2} {z}\nendloop\nendfacet\n"
        );
    }
    stl + "endsolid fan\n"
}

/// Every output file of a run folder but the checkpoint and run.json, with its bytes.
fn outputs(dir: &Path) -> Vec<(String, Vec<u8>)> {
    // the tables (the energy ledger's sums among them) and the pictures too
    // the Markov model's track too (appended as the run goes, cut back on resume)
    let tables = [
        "summary.csv",
        "walls.csv",
        "energy.csv",
        "mixing.csv",
        "dispersion.csv",
        "markov_track.bin",
    ];
    let mut files: Vec<(String, Vec<u8>)> = tables
        .iter()
        .map(|t| {
            let name = t.to_string();
            let bytes = std::fs::read(dir.join(&name)).unwrap();
            (name, bytes)
        })
        .collect();
    let mut frames: Vec<_> = ["particles", "png"]
        .iter()
        .flat_map(|d| std::fs::read_dir(dir.join(d)).unwrap())
        .map(|e| e.unwrap().path())
        .collect();
    frames.sort();
    for f in frames {
        let name = f.file_name().unwrap().to_string_lossy().into_owned();
        files.push((name, std::fs::read(&f).unwrap()));
    }
    files
}

fn status(dir: &Path) -> String {
    let text = std::fs::read_to_string(dir.join("run.json")).unwrap();
    let doc: serde_json::Value = serde_json::from_str(&text).unwrap();
    doc["status"].as_str().unwrap_or_default().to_string()
}

#[test]
fn a_killed_run_resumed_ends_bit_identical_to_one_never_stopped() {
    let dir = tmp_dir("kill");
    let scenario = dir.join("resume.json");
    std::fs::write(&scenario, SCENARIO).unwrap();
    std::fs::write(dir.join("fan.stl"), fan_floor()).unwrap();
    let (whole, cut) = (dir.join("whole"), dir.join("cut"));
    let args = |out: &Path, threads: &str| {
        let mut c = mixdem();
        c.arg("run").arg(&scenario).arg("--out").arg(out);
        c.args([
            "--quiet",
            "--backend",
            "kernel",
            "--checkpoint-every",
            "0.02",
        ]);
        c.args(["--threads", threads]);
        c
    };
    let o = run(&mut args(&whole, "2"));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    // the same run on one thread, killed once its first checkpoints are on disk
    let mut child = args(&cut, "1").spawn().expect("mixdem starts");
    let ck = cut.join("checkpoint.bin");
    let t0 = Instant::now();
    let mut seen = 0;
    let mut last = None;
    while seen < 2 && t0.elapsed() < Duration::from_secs(120) {
        let m = std::fs::metadata(&ck).and_then(|m| m.modified()).ok();
        if m.is_some() && m != last {
            seen += 1;
            last = m;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    child.kill().expect("SIGKILL");
    let _ = child.wait();
    assert!(seen >= 2, "no checkpoint within 120 s");
    assert_eq!(
        status(&cut),
        "running",
        "the run ended before it was killed: make the scenario longer"
    );
    let before = outputs(&cut).len();
    assert!(
        before < outputs(&whole).len(),
        "the killed run must miss frames"
    );

    // resumed on two threads: every output as the whole run's, to the byte
    let o = run(mixdem()
        .args(["resume", "--quiet", "--threads", "2"])
        .arg(&cut));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(status(&cut), "completed");
    let (a, b) = (outputs(&whole), outputs(&cut));
    assert_eq!(a.len(), b.len(), "frames");
    for ((na, ba), (nb, bb)) in a.iter().zip(&b) {
        assert_eq!(na, nb);
        assert!(ba == bb, "{na} differs after resuming");
    }

    // an edited scenario is refused, naming it
    std::fs::write(&scenario, SCENARIO.replace("\"seed\": 3", "\"seed\": 4")).unwrap();
    let o = run(mixdem().args(["resume", "--quiet"]).arg(&cut));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("resume.json") && err.contains("changed"),
        "{err}"
    );
    // and a folder without a checkpoint names the file it looked for
    let o = run(mixdem()
        .args(["resume", "--quiet"])
        .arg(whole.join("particles")));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("checkpoint.bin"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
