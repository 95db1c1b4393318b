//! The command line as a user meets it: the main job, `check`, the time-step guard, and
//! outputs that cannot be written (a clear error naming the file, exit 1, and no file
//! that looks complete when it is not).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod bin;
use bin::{mixdem, stderr};

fn tmp_dir(name: &str) -> PathBuf {
    bin::tmp_dir("cli", name)
}

fn repo(p: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(p)
        .to_string_lossy()
        .into_owned()
}

/// Rows of a CSV file as (header, rows of f64).
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    (header, rows)
}

/// The README's main job: settle.json writes run.json, summary.csv and particle
/// snapshots, and the bed comes to rest (kinetic energy below 1e-3 of its peak).
#[test]
fn settle_scenario_runs_and_comes_to_rest() {
    let out = tmp_dir("settle");
    let o = mixdem(&[
        "run",
        &repo("scenarios/settle.json"),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(run["status"], "completed");
    assert!(run["dt"]["dt_s"].as_f64().unwrap() > 0.0);
    let (header, rows) = read_csv(&out.join("summary.csv"));
    for col in [
        "t_s",
        "ke_trans_J",
        "ke_rot_J",
        "pe_grav_J",
        "contacts",
        "max_overlap_over_d",
        "coordination",
    ] {
        assert!(header.iter().any(|h| h == col), "summary.csv lacks {col}");
    }
    let ke = |r: &Vec<f64>| r[2] + r[3];
    let peak = rows.iter().map(ke).fold(0.0, f64::max);
    let last = ke(rows.last().unwrap());
    assert!(
        peak > 0.0 && last < 1e-3 * peak,
        "KE final {last} vs peak {peak}"
    );
    let snaps = std::fs::read_dir(out.join("particles")).unwrap().count();
    assert_eq!(snaps, rows.len(), "one particle snapshot per summary row");
    let (ph, prow) = read_csv(&out.join("particles/000000.csv"));
    assert_eq!(ph[..6], ["id", "species", "r_m", "x_m", "y_m", "z_m"]);
    assert!(prow.len() > 1000);
}

/// Malformed JSON: exit 2 and the line:col of the error.
#[test]
fn check_reports_syntax_error_with_line_and_column() {
    let d = tmp_dir("syntax");
    let f = d.join("bad.json");
    std::fs::write(
        &f,
        "{\n  \"version\": 1,\n  \"materials\": [\n    {\"name\": \"a\" \"young_pa\": 1}\n  ]\n}\n",
    )
    .unwrap();
    let o = mixdem(&["check", f.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let msg = stderr(&o);
    assert!(msg.contains("bad.json:4:18"), "{msg}");
}

/// Unknown and out-of-range fields: exit 2 naming the field.
#[test]
fn check_names_unknown_and_out_of_range_fields() {
    let good = std::fs::read_to_string(repo("tests/scenarios/cli/drop.json")).unwrap();
    let d = tmp_dir("fields");
    for (name, text, expect) in [
        (
            "unknown",
            good.replace("\"poisson\"", "\"poison\""),
            "poison",
        ),
        (
            "range",
            good.replace("\"poisson\": 0.3", "\"poisson\": 0.7"),
            "materials[0].poisson",
        ),
        (
            "duration",
            good.replace("\"duration_s\": 0.05", "\"duration_s\": 0"),
            "run.duration_s",
        ),
    ] {
        let f = d.join(format!("{name}.json"));
        std::fs::write(&f, text).unwrap();
        let o = mixdem(&["check", f.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{name}");
        assert!(stderr(&o).contains(expect), "{name}: {}", stderr(&o));
    }
    let o = mixdem(&["check", &repo("tests/scenarios/cli/drop.json")]);
    assert!(o.status.success(), "{}", stderr(&o));
}

/// A fixed dt at 3× the stability limit is refused (exit 2, the limit named); with
/// --allow-unstable the run is stopped by the guard with exit 3 naming the cause, and no
/// non-finite number is written as a result.
#[test]
fn unstable_time_step_is_refused_or_stopped() {
    let d = tmp_dir("unstable");
    let probe = d.join("probe");
    let o = mixdem(&[
        "run",
        &repo("tests/scenarios/cli/drop.json"),
        "--out",
        probe.to_str().unwrap(),
        "--quiet",
        "--duration",
        "0.001",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(probe.join("run.json")).unwrap()).unwrap();
    let limit = run["dt"]["limits"]["stability_s"].as_f64().unwrap();
    let good = std::fs::read_to_string(repo("tests/scenarios/cli/drop.json")).unwrap();
    let f = d.join("fast.json");
    let dt = 3.0 * limit;
    std::fs::write(
        &f,
        good.replace(
            "\"duration_s\": 0.05",
            &format!("\"duration_s\": 0.05, \"dt_s\": {dt:e}"),
        ),
    )
    .unwrap();

    let o = mixdem(&[
        "run",
        f.to_str().unwrap(),
        "--out",
        d.join("refused").to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("stability limit"), "{}", stderr(&o));

    let out = d.join("stopped");
    let o = mixdem(&[
        "run",
        f.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--allow-unstable",
    ]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let msg = stderr(&o);
    assert!(
        msg.contains("overlap") || msg.contains("non-finite"),
        "{msg}"
    );
    assert!(msg.contains("stability limit"), "{msg}");
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(run["status"], "unstable");
    let text = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    assert!(
        !text.to_lowercase().contains("nan") && !text.contains("inf"),
        "{text}"
    );
}

/// `scenarios/impact.json` run into `out`.
fn impact_into(out: &Path) -> Output {
    mixdem(&[
        "run",
        &repo("scenarios/impact.json"),
        "--quiet",
        "--out",
        &out.to_string_lossy(),
    ])
}

#[test]
fn an_output_folder_that_cannot_be_made_is_named() {
    let dir = tmp_dir("notdir");
    // a file where the output folder's parent should be: no user can write below it
    let file = dir.join("plain-file");
    std::fs::write(&file, "x").unwrap();
    let out = file.join("run");
    let o = impact_into(&out);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("cannot write") && err.contains("plain-file/run"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A full disk, made with /dev/full (every write fails with ENOSPC): the run stops with
/// the file and the cause, and run.json says the run failed, and why.
#[cfg(target_os = "linux")]
#[test]
fn a_full_disk_stops_the_run_with_the_file_and_the_cause() {
    let dir = tmp_dir("full");
    let out = dir.join("run");
    std::fs::create_dir_all(&out).unwrap();
    std::os::unix::fs::symlink("/dev/full", out.join("summary.csv")).unwrap();
    let o = impact_into(&out);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("summary.csv") && err.contains("No space left on device"),
        "{err}"
    );
    let run_json = std::fs::read_to_string(out.join("run.json")).unwrap();
    let doc: serde_json::Value = serde_json::from_str(&run_json).unwrap();
    assert_eq!(doc["status"], "failed", "{run_json}");
    let cause = doc["error"].as_str().unwrap_or_default();
    assert!(
        cause.contains("summary.csv") && cause.contains("No space left on device"),
        "{run_json}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A whole-file write that fails half way leaves neither the file nor its temporary.
#[cfg(target_os = "linux")]
#[test]
fn a_failed_atomic_write_leaves_no_file() {
    let dir = tmp_dir("atomic");
    let target = dir.join("frame.csv");
    let part = dir.join("frame.csv.part");
    std::os::unix::fs::symlink("/dev/full", &part).unwrap();
    let e = mixdem::output::write_atomic(&target, &vec![b'x'; 1 << 16]).unwrap_err();
    assert!(e.to_string().contains("frame.csv"), "{e}");
    assert!(!target.exists(), "no file may look complete");
    assert!(
        std::fs::symlink_metadata(&part).is_err(),
        "the temporary is removed"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `mixdem mesh` writes a generator's parts as STL that the mesh reader takes back, and
/// names a bad parameter with the kind's parameters.
#[test]
fn mesh_writes_generated_parts_and_names_bad_parameters() {
    let d = tmp_dir("mesh");
    let out = d.join("mixer.stl");
    let o = mixdem(&[
        "mesh",
        "flat_blade",
        "--blade_height_m",
        "0.03",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for part in ["vessel", "impeller"] {
        let path = d.join(format!("mixer_{part}.stl"));
        let m = mixdem::geometry::mesh_io::load_mesh(&path).expect("the STL reads back");
        let want = mixdem::geometry::mixers::generate_part(
            "flat_blade",
            part,
            &[("blade_height_m".to_string(), 0.03)].into_iter().collect(),
        )
        .unwrap();
        assert_eq!(m.triangles.len(), want.triangles.len(), "{part}");
    }
    let o = mixdem(&["mesh", "drum", "--radius", "0.1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("drum has no parameter \"radius\"")
            && stderr(&o).contains("\"radius_m\""),
        "{}",
        stderr(&o)
    );
    let o = mixdem(&["mesh"]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("ribbon: helical ribbon mixer"));
}

/// Output into a pipe whose reader is gone (`mixdem schema | head -0`) ends the process
/// quietly, by SIGPIPE as any Unix tool, and is not reported as a bug (exit 70).
#[cfg(unix)]
#[test]
fn a_closed_stdout_pipe_is_not_a_bug() {
    use std::os::unix::process::ExitStatusExt;
    let (reader, writer) = std::io::pipe().expect("a pipe");
    drop(reader);
    let o = Command::new(env!("CARGO_BIN_EXE_mixdem"))
        .arg("schema")
        .stdout(writer)
        .output()
        .expect("mixdem runs");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_ne!(o.status.code(), Some(70), "reported as a bug: {err}");
    assert!(!err.contains("bug"), "{err}");
    assert_eq!(
        o.status.signal(),
        Some(13),
        "not ended by SIGPIPE: {:?}",
        o.status
    );
}
