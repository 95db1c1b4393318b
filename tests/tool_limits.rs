//! The tools' inputs out of range: `mesh`, `compare`, `export liggghts` and `bench speed`
//! refuse what would allocate without bound, run forever or compare what is not
//! comparable, with exit 2 and a message naming the flag, file or parameter.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod bin;
use bin::{mixdem, stderr};

fn tmp_dir(name: &str) -> PathBuf {
    bin::tmp_dir("limits", name)
}

fn repo(p: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(p)
        .to_string_lossy()
        .into_owned()
}

/// Exit 2 with every one of `needles` in the error.
fn refused(o: &Output, needles: &[&str]) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    for n in needles {
        assert!(e.contains(n), "{n:?} not in: {e}");
    }
}

#[test]
fn mesh_parameters_out_of_range_are_refused_before_building() {
    let dir = tmp_dir("mesh");
    let out = dir.join("m.stl");
    let out = out.to_str().unwrap();
    let cases: &[(&[&str], &[&str])] = &[
        // 2e9 vertices were allocated for this: an abort
        (
            &["drum", "--segments", "1e9"],
            &["segments = 1000000000", "whole number ≥ 8 and ≤ 100000"],
        ),
        (
            &["drum", "--lifters", "1.5"],
            &["lifters = 1.5", "whole number"],
        ),
        (
            &["drum", "--lifters", "1000000"],
            &["lifters = 1000000", "≤ 1000"],
        ),
        (
            &["drum", "--lifters", "4", "--lifter_width_m", "10"],
            &["lifter_width_m = 10", "sticks out of the shell"],
        ),
        (
            &["drum", "--lifters", "100"],
            &["lifters = 100", "overlap: at most 56 fit"],
        ),
        (&["drum", "--radius_m", "inf"], &["radius_m = inf", "> 0"]),
        (&["silo", "--radius_m", "nan"], &["radius_m = NaN"]),
        (
            &["flat_blade", "--shaft_radius_m", "0.2"],
            &["shaft_radius_m = 0.2", "not below blade_radius_m"],
        ),
        (
            &["flat_blade", "--blade_thickness_m", "0.1"],
            &["blade_thickness_m = 0.1", "through the vessel wall"],
        ),
        (
            &["v_blender", "--radius_m", "0.3"],
            &["radius_m = 0.3", "too wide for the legs"],
        ),
        (
            &["v_blender", "--axis_fraction", "2"],
            &["axis_fraction = 2", "≤ 1"],
        ),
        (
            &["ribbon", "--turns", "100", "--segments", "100000"],
            &["turns = 100", "above the limit of 1000000"],
        ),
    ];
    for (args, needles) in cases {
        let mut a = vec!["mesh"];
        a.extend_from_slice(args);
        a.extend_from_slice(&["--out", out]);
        refused(&mixdem(&a), needles);
        assert!(!Path::new(out).exists(), "{args:?} wrote a mesh");
    }
    // the defaults and a drum with lifters still build
    let o = mixdem(&["mesh", "drum", "--lifters", "6", "--out", out]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn compare_and_export_refuse_durations_that_never_end_or_never_start() {
    let dir = tmp_dir("duration");
    let scenario = repo("scenarios/impact.json");
    for d in ["inf", "0", "nan", "-1"] {
        let flag = format!("--duration={d}");
        let o = mixdem(&["compare", &scenario, &flag, "--out", dir.to_str().unwrap()]);
        refused(&o, &["--duration", "positive, finite number of seconds"]);
        let out = dir.join("export");
        let o = mixdem(&[
            "export",
            "liggghts",
            &scenario,
            &flag,
            "--out",
            out.to_str().unwrap(),
        ]);
        refused(&o, &["--duration", "positive, finite number of seconds"]);
        assert!(!out.join("in.mixdem").exists(), "--duration {d} exported");
    }
    // a finite duration too long for the time step: refused, not run for ages
    let o = mixdem(&[
        "compare",
        &scenario,
        "--duration",
        "1e6",
        "--out",
        dir.to_str().unwrap(),
    ]);
    refused(&o, &["steps, above the limit of 1e9"]);
    let out = dir.join("export");
    let o = mixdem(&[
        "export",
        "liggghts",
        &scenario,
        "--duration",
        "1e6",
        "--out",
        out.to_str().unwrap(),
    ]);
    refused(&o, &["steps, above the limit of 1e9"]);
}

/// No relative measure with a zero denominator: two grains in free flight have no
/// packing fraction, and the verdict says so instead of printing NaN%.
#[test]
fn compare_of_a_scene_without_a_bed_prints_no_nan() {
    let dir = tmp_dir("impact");
    let o = mixdem(&[
        "compare",
        &repo("scenarios/impact.json"),
        "--out",
        dir.to_str().unwrap(),
    ]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{text}\n{}", stderr(&o));
    assert!(!text.contains("NaN") && !text.contains("inf"), "{text}");
    assert!(text.contains("packing fraction: n/a"), "{text}");
}

fn frame_csv(rows: &[[f64; 4]]) -> String {
    let mut s = "id,species,r_m,x_m,y_m,z_m\n".to_string();
    for (i, [r, x, y, z]) in rows.iter().enumerate() {
        s.push_str(&format!("{i},0,{r},{x},{y},{z}\n"));
    }
    s
}

#[test]
fn compare_against_bad_input_exits_2_naming_the_file() {
    let dir = tmp_dir("against");
    let scenario = repo("scenarios/impact.json");
    let out = dir.join("out");
    let against = |d: &Path| {
        mixdem(&[
            "compare",
            &scenario,
            "--against",
            d.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
    };
    // a folder that is not there
    let missing = dir.join("missing");
    refused(&against(&missing), &["missing", "cannot read"]);
    // an empty one
    let empty = dir.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    refused(&against(&empty), &["no particle frames"]);
    // a malformed CSV
    let bad = dir.join("bad");
    std::fs::create_dir_all(&bad).unwrap();
    std::fs::write(bad.join("000000.csv"), "id,r_m,x_m,y_m,z_m\n0,0.01,x,0,0\n").unwrap();
    refused(
        &against(&bad),
        &["000000.csv:2", "x_m is not a finite number"],
    );
    // another grain count: said as such, not as an infinite deviation
    let other = dir.join("other");
    std::fs::create_dir_all(&other).unwrap();
    std::fs::write(
        other.join("000000.csv"),
        frame_csv(&[[0.01, 0.0, 0.0, 0.0]]),
    )
    .unwrap();
    refused(
        &against(&other),
        &["000000.csv", "the other run has 1 grains, this scenario 2"],
    );
    // a dump declaring more atoms than it can hold: refused before it is allocated
    let huge = dir.join("huge");
    std::fs::create_dir_all(&huge).unwrap();
    std::fs::write(
        huge.join("dump.0.txt"),
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n99999999999\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n\
         ITEM: ATOMS id type radius x y z vx vy vz\n1 1 0.01 0 0 0 0 0 0\n",
    )
    .unwrap();
    refused(
        &against(&huge),
        &["dump.0.txt", "line 4", "declares 99999999999 atoms"],
    );
    assert!(!out.join("compare.json").exists());
}

/// A `liggghts` on PATH that prints the two loop lines of a run of `in.bed`.
fn fake_liggghts(dir: &Path) -> String {
    use std::os::unix::fs::PermissionsExt;
    let bin = dir.join("bin");
    std::fs::create_dir_all(&bin).unwrap();
    let exe = bin.join("liggghts");
    std::fs::write(
        &exe,
        "#!/bin/sh\necho 'Loop time of 1.0 on 1 procs for 1 steps with 14079 atoms'\n\
         echo 'Loop time of 2.0 on 1 procs for 2 steps with 14079 atoms'\n",
    )
    .unwrap();
    std::fs::set_permissions(&exe, std::fs::Permissions::from_mode(0o755)).unwrap();
    format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    )
}

fn bench(dir: &Path, path: &str, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mixdem"))
        .args(["bench", "speed", "--backend", "kernel", "--threads", "1"])
        .args(args)
        .env("PATH", path)
        .env("TMPDIR", dir.join("tmp"))
        .output()
        .expect("mixdem runs")
}

fn scratch_left(dir: &Path) -> usize {
    std::fs::read_dir(dir.join("tmp"))
        .unwrap()
        .filter(|e| {
            e.as_ref().is_ok_and(|e| {
                e.file_name()
                    .to_string_lossy()
                    .starts_with("mixdem_liggghts_bed")
            })
        })
        .count()
}

/// `bench speed` times LIGGGHTS only on the bed mixdem times, refuses no rounds, and
/// leaves no scratch folder behind unless asked to.
#[test]
fn bench_speed_compares_one_scene_and_cleans_up() {
    let dir = tmp_dir("bench");
    std::fs::create_dir_all(dir.join("tmp")).unwrap();
    let path = fake_liggghts(&dir);
    let out = dir.join("out");
    let out = out.to_str().unwrap();
    let bed = mixdem::bench::in_bed::IN_BED.replace("run 4000\nrun 4000", "run 1\nrun 2");
    let other = dir.join("other.bed");
    std::fs::write(&other, bed.replace("2.16e6", "5e7")).unwrap();
    let o = bench(
        &dir,
        &path,
        &["--in-bed", other.to_str().unwrap(), "--out", out],
    );
    refused(
        &o,
        &[
            "other.bed",
            "is not the bed mixdem times",
            "youngsModulus [50000000.0]",
        ],
    );
    let o = bench(
        &dir,
        &path,
        &["--rounds", "0", "--no-liggghts", "--out", out],
    );
    refused(&o, &["--rounds 0"]);
    // the same bed, its run lines setting mixdem's steps: runs, and removes its folder
    let same = dir.join("in.bed");
    std::fs::write(&same, &bed).unwrap();
    let o = bench(
        &dir,
        &path,
        &["--in-bed", same.to_str().unwrap(), "--out", out],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("backend=liggghts") && text.contains("backend=kernel"),
        "{text}"
    );
    assert_eq!(scratch_left(&dir), 0);
    // other step counts than in.bed's would time another stage of the bed
    let o = bench(
        &dir,
        &path,
        &[
            "--in-bed",
            same.to_str().unwrap(),
            "--timed",
            "5",
            "--out",
            out,
        ],
    );
    refused(&o, &["run lines [1, 2], but mixdem settles 1 and times 5"]);
    let o = bench(
        &dir,
        &path,
        &[
            "--in-bed",
            same.to_str().unwrap(),
            "--keep-temp",
            "--out",
            out,
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(scratch_left(&dir), 1);
}
