//! A small silo through the command line: the orifice holds until it opens, grains that
//! fall below the sink leave the scene (counted with their mass in summary.csv, gone from
//! the particle frames), and `mixdem beverloo` reads the run.

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

#[test]
fn a_silo_holds_until_its_orifice_opens_then_discharges_into_the_sink() {
    let out = std::env::temp_dir().join(format!("mixdem-silo-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let scenario = repo("tests/scenarios/small_silo.json");
    for backend in ["kernel", "rapier"] {
        let dir = out.join(backend);
        let o = Command::new(env!("CARGO_BIN_EXE_mixdem"))
            .args([
                "run",
                scenario.to_str().unwrap(),
                "--quiet",
                "--backend",
                backend,
            ])
            .arg("--out")
            .arg(&dir)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let text = std::fs::read_to_string(dir.join("summary.csv")).unwrap();
        let mut lines = text.lines();
        let head: Vec<&str> = lines.next().unwrap().split(',').collect();
        let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
        let (t, n, kg) = (col("t_s"), col("removed"), col("removed_kg"));
        let rows: Vec<Vec<f64>> = lines
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        // d = 4 mm glass (2500 kg/m³)
        let m = 2500.0 * std::f64::consts::PI / 6.0 * 0.004f64.powi(3);
        for r in &rows {
            if r[t] < 0.25 {
                assert_eq!(
                    r[n], 0.0,
                    "{backend}: a grain left before the opening at {}",
                    r[t]
                );
            }
            assert!((r[kg] - r[n] * m).abs() <= 1e-12 * m * r[n].max(1.0));
        }
        let last = rows.last().unwrap();
        assert!(last[n] >= 20.0, "{backend}: only {} grains left", last[n]);
        let removed: Vec<f64> = rows.iter().map(|r| r[n]).collect();
        assert!(removed.windows(2).all(|w| w[1] >= w[0]));
        // the last frame lists the grains still in the scene
        let frames = std::fs::read_dir(dir.join("particles")).unwrap().count();
        let frame = dir.join("particles").join(format!("{:06}.csv", frames - 1));
        let listed = std::fs::read_to_string(frame).unwrap().lines().count() - 1;
        assert_eq!(listed as f64, 300.0 - last[n], "{backend}");
    }
    let o = Command::new(env!("CARGO_BIN_EXE_mixdem"))
        .args(["beverloo", "--after-open", "0.05"])
        .args([out.join("kernel"), out.join("rapier")])
        .arg("--csv")
        .arg(out.join("silo.csv"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(out.join("silo.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3, "{csv}");
    assert!(csv.starts_with("backend,mu_d,mu_s,D0_m,W_kg_s"));
    let _ = std::fs::remove_dir_all(&out);
}
