//! A run's life in its folder, as the binary meets it: a bug (panic) reported as one line
//! with exit 70 and run.json `crashed`; SIGTERM and SIGINT stop the run cleanly (exit 143
//! and 130, a checkpoint to resume from); a failed output leaves run.json `failed` with
//! its error; the folder's lock; a new run clears an older run's files; resume refuses
//! changed inputs and damaged checkpoints and works from any folder.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output};
use std::time::{Duration, Instant};

mod bin;
use bin::stderr;

fn mixdem() -> Command {
    Command::new(env!("CARGO_BIN_EXE_mixdem"))
}

fn run(cmd: &mut Command) -> Output {
    cmd.output().expect("mixdem runs")
}

fn tmp_dir(name: &str) -> PathBuf {
    bin::tmp_dir("life", name)
}

fn repo(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

fn drop_scenario() -> PathBuf {
    repo("tests/scenarios/cli/drop.json")
}

fn run_json(dir: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(dir.join("run.json")).unwrap()).unwrap()
}

/// The particle frames of a run folder, sorted by name.
fn frames(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir.join("particles"))
        .map(|rd| {
            rd.flatten()
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// Wait until `path` exists (the run has written it), at most a minute.
fn wait_for(path: &Path, child: &mut Child) {
    let t0 = Instant::now();
    while !path.exists() {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before writing {}",
            path.display()
        );
        assert!(t0.elapsed() < Duration::from_secs(60), "{}", path.display());
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn signal(child: &Child, sig: &str) {
    let ok = Command::new("kill")
        .args([sig, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
}

#[test]
fn a_panic_is_one_line_naming_a_bug_exit_70_and_run_json_crashed() {
    // "1": the first output, on the main thread; "loop": the first output of the step
    // loop, on the kernel backend's rayon worker
    for (hook, backend) in [("1", "rapier"), ("loop", "kernel")] {
        let out = tmp_dir(&format!("panic-{hook}"));
        let o = run(mixdem()
            .args(["run", drop_scenario().to_str().unwrap(), "--quiet"])
            .args(["--backend", backend, "--out", out.to_str().unwrap()])
            .env("MIXDEM_TEST_PANIC", hook));
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(70), "{hook}: {err}");
        assert_eq!(err.lines().count(), 1, "{hook}: one line: {err}");
        assert!(err.contains("bug in mixdem"), "{err}");
        assert!(err.contains(env!("CARGO_PKG_VERSION")), "{err}");
        assert!(err.contains("drop.json"), "{err}");
        assert!(
            err.contains("driver.rs") && err.contains("test hook"),
            "{err}"
        );
        if hook == "loop" {
            assert!(!err.contains("thread main"), "{err}");
        }
        let doc = run_json(&out);
        assert_eq!(doc["status"], "crashed", "{doc}");
        // the rest of run.json is kept
        assert_eq!(
            doc["backend"],
            if hook == "1" { "Rapier" } else { "Kernel" }
        );
        assert!(doc["model"].is_object() && doc["dt"].is_object(), "{doc}");
        let _ = std::fs::remove_dir_all(&out);
    }
}

#[cfg(unix)]
#[test]
fn sigterm_stops_with_a_checkpoint_and_resume_ends_as_an_unstopped_run() {
    let dir = tmp_dir("sigterm");
    let (stopped, whole) = (dir.join("stopped"), dir.join("whole"));
    let args = |out: &Path| {
        let mut c = mixdem();
        c.args(["run", drop_scenario().to_str().unwrap(), "--quiet"])
            // long enough (a few seconds) that the signal surely comes before the end,
            // on an idle machine or a loaded one
            .args(["--duration", "5", "--checkpoint-every", "0.05"])
            .args(["--out", out.to_str().unwrap()]);
        c
    };
    let mut child = args(&stopped)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    wait_for(&stopped.join("particles/000002.csv"), &mut child);
    signal(&child, "-TERM");
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(143), "{:?} {}", o.status, stderr(&o));
    assert!(stderr(&o).contains("SIGTERM"), "{}", stderr(&o));
    assert_eq!(run_json(&stopped)["status"], "interrupted");
    assert!(stopped.join("checkpoint.bin").exists());
    // every frame whole, and summary.csv has a row for each
    let n = frames(&stopped).len();
    assert!(n >= 3, "{n} frames");
    for f in frames(&stopped) {
        let text = std::fs::read_to_string(stopped.join("particles").join(&f)).unwrap();
        assert!(text.ends_with('\n') && text.lines().count() == 126, "{f}");
    }
    let summary = std::fs::read_to_string(stopped.join("summary.csv")).unwrap();
    assert_eq!(summary.lines().count(), n + 1);
    let o = run(mixdem().args(["resume", stopped.to_str().unwrap(), "--quiet"]));
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(run_json(&stopped)["status"], "completed");
    // the same outputs as a run that was never stopped
    let o = run(&mut args(&whole));
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(frames(&stopped), frames(&whole));
    let last = format!("particles/{}", frames(&whole).last().unwrap());
    assert!(n < frames(&whole).len(), "stopped before the end");
    for f in ["summary.csv", &last] {
        let a = std::fs::read(stopped.join(f)).unwrap();
        assert!(a == std::fs::read(whole.join(f)).unwrap(), "{f} differs");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[cfg(unix)]
#[test]
fn sigint_without_checkpoints_exits_130_and_says_there_is_none() {
    let out = tmp_dir("sigint");
    let mut child = mixdem()
        .args(["run", drop_scenario().to_str().unwrap(), "--quiet"])
        .args(["--duration", "30", "--out", out.to_str().unwrap()])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    wait_for(&out.join("particles/000001.csv"), &mut child);
    signal(&child, "-INT");
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    assert!(stderr(&o).contains("no checkpoint"), "{}", stderr(&o));
    assert_eq!(run_json(&out)["status"], "interrupted");
    assert!(!out.join("checkpoint.bin").exists());
    let _ = std::fs::remove_dir_all(&out);
}

#[cfg(unix)]
#[test]
fn a_second_run_into_a_locked_folder_exits_1_naming_the_first() {
    let out = tmp_dir("lock");
    let mut first = mixdem()
        .args(["run", drop_scenario().to_str().unwrap(), "--quiet"])
        .args(["--duration", "30", "--out", out.to_str().unwrap()])
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    wait_for(&out.join("particles/000001.csv"), &mut first);
    let pid = format!("pid {}", first.id());
    let o = run(mixdem()
        .args(["run", drop_scenario().to_str().unwrap(), "--quiet"])
        .args(["--out", out.to_str().unwrap()]));
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("in use by another mixdem run") && stderr(&o).contains(&pid),
        "{}",
        stderr(&o)
    );
    assert!(stderr(&o).contains("started "), "{}", stderr(&o));
    let o = run(mixdem().args(["resume", out.to_str().unwrap(), "--quiet"]));
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains(&pid), "{}", stderr(&o));
    // the first run went on untouched
    assert_eq!(run_json(&out)["status"], "running");
    signal(&first, "-TERM");
    assert_eq!(first.wait().unwrap().code(), Some(143));
    let _ = std::fs::remove_dir_all(&out);
}

/// An output that cannot be written once the run has started (png/ is a plain file, so
/// the folder for the pictures cannot be made; root too is refused).
#[test]
fn a_run_that_fails_after_starting_leaves_run_json_failed_with_the_cause() {
    let out = tmp_dir("failed");
    std::fs::write(out.join("png"), "a file where the folder goes").unwrap();
    let o = run(mixdem()
        .args(["run", drop_scenario().to_str().unwrap(), "--quiet"])
        .args(["--out", out.to_str().unwrap()]));
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let doc = run_json(&out);
    assert_eq!(doc["status"], "failed", "{doc}");
    let cause = doc["error"].as_str().unwrap_or_default();
    assert!(
        cause.contains("cannot write") && cause.contains("png"),
        "{doc}"
    );
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_new_run_clears_the_older_runs_files_and_leaves_nothing_to_resume() {
    let out = tmp_dir("reuse");
    let o = run(mixdem()
        .args(["run", drop_scenario().to_str().unwrap(), "--quiet"])
        .args(["--duration", "0.3", "--checkpoint-every", "0.1"])
        .args(["--out", out.to_str().unwrap()]));
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(frames(&out).len() > 30);
    assert!(out.join("checkpoint.bin").exists());
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let o = run(mixdem()
        .args(["run", drop_scenario().to_str().unwrap(), "--quiet"])
        .args(["--steps", "10", "--out", out.to_str().unwrap()]));
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(frames(&out), ["000000.csv", "000001.csv"]);
    assert!(!out.join("checkpoint.bin").exists());
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).unwrap(),
        "mine"
    );
    let before = std::fs::read(out.join("run.json")).unwrap();
    let o = run(mixdem().args(["resume", out.to_str().unwrap(), "--quiet"]));
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("checkpoint.bin"), "{}", stderr(&o));
    assert!(std::fs::read(out.join("run.json")).unwrap() == before);
    let _ = std::fs::remove_dir_all(&out);
}

/// `floor_drop.json` and its mesh copied into `dir`; returns the scenario's path.
fn copy_floor_drop(dir: &Path) -> PathBuf {
    for f in ["floor_drop.json", "floor.stl"] {
        std::fs::copy(repo("tests/scenarios/cli").join(f), dir.join(f)).unwrap();
    }
    dir.join("floor_drop.json")
}

#[test]
fn resume_refuses_a_changed_mesh_file_naming_it() {
    let dir = tmp_dir("mesh");
    let scenario = copy_floor_drop(&dir);
    let out = dir.join("run");
    let o = run(mixdem()
        .args(["run", scenario.to_str().unwrap(), "--quiet"])
        .args(["--checkpoint-every", "0.05", "--out", out.to_str().unwrap()]));
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let stl = std::fs::read_to_string(dir.join("floor.stl")).unwrap();
    std::fs::write(dir.join("floor.stl"), stl.replace("-0.01", "-0.02")).unwrap();
    let o = run(mixdem().args(["resume", out.to_str().unwrap(), "--quiet"]));
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("floor.stl changed since the checkpoint"),
        "{}",
        stderr(&o)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn resume_and_beverloo_find_the_scenario_from_another_folder() {
    let dir = tmp_dir("cwd");
    copy_floor_drop(&dir);
    let o = run(mixdem()
        .current_dir(&dir)
        .args(["run", "floor_drop.json", "--quiet", "--out", "run"])
        .args(["--checkpoint-every", "0.05"]));
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = dir.join("run");
    let stored = run_json(&out)["scenario"].as_str().unwrap().to_string();
    assert!(Path::new(&stored).is_absolute(), "{stored}");
    let elsewhere = tmp_dir("cwd-elsewhere");
    let o =
        run(mixdem()
            .current_dir(&elsewhere)
            .args(["resume", out.to_str().unwrap(), "--quiet"]));
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // beverloo reads the scenario (and finds it is no silo) instead of missing the file
    let o = run(mixdem()
        .current_dir(&elsewhere)
        .args(["beverloo", out.to_str().unwrap()]));
    assert!(stderr(&o).contains("not a silo"), "{}", stderr(&o));
    // a run folder that is no silo run is bad input, not an output error
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&elsewhere);
}

#[test]
fn a_damaged_checkpoint_is_refused() {
    let out = tmp_dir("crc");
    let o = run(mixdem()
        .args(["run", drop_scenario().to_str().unwrap(), "--quiet"])
        .args(["--checkpoint-every", "0.02", "--out", out.to_str().unwrap()]));
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let ck = out.join("checkpoint.bin");
    let good = std::fs::read(&ck).unwrap();
    // the header is 24 bytes; then the payload
    let n = good.len();
    let mut damaged: Vec<(String, Vec<u8>)> = [24, 24 + (n - 24) / 3, n / 2, n - 9, n - 1]
        .iter()
        .map(|&k| {
            let mut b = good.clone();
            b[k] ^= 1 << (k % 8);
            (format!("bit flipped at {k}"), b)
        })
        .collect();
    damaged.push(("a byte appended".into(), [&good[..], &[0]].concat()));
    damaged.push(("one byte cut".into(), good[..n - 1].to_vec()));
    damaged.push(("cut in the header".into(), good[..16].to_vec()));
    for (what, bytes) in damaged {
        std::fs::write(&ck, bytes).unwrap();
        let o = run(mixdem().args(["resume", out.to_str().unwrap(), "--quiet"]));
        assert_eq!(o.status.code(), Some(2), "{what}: {}", stderr(&o));
        let err = stderr(&o);
        assert!(
            err.contains("is damaged") && err.contains("earlier copy of the checkpoint"),
            "{what}: {err}"
        );
    }
    std::fs::write(&ck, good).unwrap();
    let o = run(mixdem().args(["resume", out.to_str().unwrap(), "--quiet"]));
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn beverloo_refuses_nan_and_negative_windows() {
    let dir = tmp_dir("bev");
    let d = dir.to_str().unwrap();
    for (flag, v) in [
        ("--until", "nan"),
        ("--until", "-1"),
        ("--after-open", "nan"),
        ("--after-open", "inf"),
        ("--after-open", "-0.1"),
    ] {
        let o = run(mixdem().args(["beverloo", d, &format!("{flag}={v}")]));
        assert_eq!(o.status.code(), Some(2), "{flag} {v}: {}", stderr(&o));
        assert!(stderr(&o).contains(flag), "{}", stderr(&o));
    }
    let _ = std::fs::remove_dir_all(&dir);
}
