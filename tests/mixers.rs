//! Mixer runs end to end: the power balance (shaft power = dissipation at steady state)
//! in a rotating drum and a flat-blade mixer, and the run's measure files, pictures and
//! ParaView frames.

use std::path::{Path, PathBuf};

use mixdem::run::{self, BackendKind, RunOptions};

fn run_scenario(name: &str, backend: BackendKind) -> PathBuf {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/scenarios/mixers/{name}.json"));
    let model = mixdem::scenario::load_path(&path).expect("scenario loads");
    let out = std::env::temp_dir().join(format!("mixdem-mixers-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let opts = RunOptions {
        out_dir: out.clone(),
        backend,
        steps: None,
        duration_s: None,
        allow_unstable: false,
        progress: false,
        scenario_path: Some(path),
        threads: None,
        prune: true,
        checkpoint_every_s: None,
    };
    let report = run::run(&model, &opts).expect("run");
    assert_eq!(report.status, "completed", "{report:?}");
    out
}

/// The rows of a CSV file as (header → value) maps.
fn table(path: &Path) -> Vec<std::collections::HashMap<String, String>> {
    let mut r = csv::Reader::from_path(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let h = r.headers().unwrap().clone();
    r.records()
        .map(|rec| {
            let rec = rec.unwrap();
            h.iter()
                .zip(rec.iter())
                .map(|(a, b)| (a.to_string(), b.to_string()))
                .collect()
        })
        .collect()
}

fn num(row: &std::collections::HashMap<String, String>, k: &str) -> f64 {
    row[k]
        .parse()
        .unwrap_or_else(|_| panic!("{k} = {:?}", row[k]))
}

/// Mean shaft power torque·ω of `wall` and mean dissipation over t in (t0, t1].
fn balance(dir: &Path, wall: &str, (t0, t1): (f64, f64)) -> (f64, f64) {
    let inside = |r: &std::collections::HashMap<String, String>| {
        let t = num(r, "t_s");
        t > t0 && t <= t1 + 1e-9
    };
    let walls: Vec<_> = table(&dir.join("walls.csv"))
        .into_iter()
        .filter(|r| r["wall"] == wall && inside(r))
        .collect();
    let energy: Vec<_> = table(&dir.join("energy.csv"))
        .into_iter()
        .filter(inside)
        .collect();
    assert_eq!(walls.len(), energy.len());
    assert!(walls.len() >= 10, "{} rows", walls.len());
    let shaft = walls
        .iter()
        .map(|r| num(r, "torque_Nm") * num(r, "omega_rad_s"))
        .sum::<f64>()
        / walls.len() as f64;
    let loss = energy.iter().map(|r| num(r, "dissipation_W")).sum::<f64>() / energy.len() as f64;
    (shaft, loss)
}

/// Every PNG in `dir` decodes, and is not one colour.
fn pictures_decode(dir: &Path, at_least: usize) {
    let pngs: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "png"))
        .collect();
    assert!(
        pngs.len() >= at_least,
        "{} pictures in {}",
        pngs.len(),
        dir.display()
    );
    for p in pngs {
        let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&p).unwrap()));
        let mut r = dec.read_info().unwrap();
        let mut buf = vec![0; r.output_buffer_size().unwrap()];
        let info = r.next_frame(&mut buf).unwrap();
        let px = &buf[..info.buffer_size()];
        let first = &px[..3];
        let other = px.chunks(3).filter(|c| c != &first).count();
        assert!(other > px.len() / 300, "{} is nearly blank", p.display());
    }
}

/// Drum of 400 grains of 5 mm (R = 50 mm, four lifters) at 40 rpm on the Rapier backend.
/// The window is two lifter passes (a quarter turn each, 0.375 s) once the bed has
/// reached its motion (0.375 s after the start): whole passes, so that the bed's energy,
/// which rises and falls with each lifter, returns to where it was. Tolerance 5% (the
/// issue's): the remaining difference is the change of the bed's energy over the window.
#[test]
fn a_drum_draws_the_power_its_contacts_dissipate_and_writes_its_measures() {
    let dir = run_scenario("small_drum", BackendKind::Rapier);
    let (shaft, loss) = balance(&dir, "drum", (0.625, 1.375));
    eprintln!(
        "drum: shaft power {shaft:.5} W, dissipation {loss:.5} W, {:+.2}%",
        100.0 * (loss / shaft - 1.0)
    );
    assert!(shaft > 0.0);
    assert!(
        (loss / shaft - 1.0).abs() < 0.05,
        "shaft {shaft} W, dissipation {loss} W"
    );
    // the bookkeeping itself: E − E0 − W + D stays a small fraction of the work done
    let energy = table(&dir.join("energy.csv"));
    let last = energy.last().unwrap();
    assert!(
        num(last, "balance_J").abs() < 0.01 * num(last, "wall_work_J"),
        "{last:?}"
    );
    // mixing, dispersion and drum measures from the reference time (after settling) on
    let mixing = table(&dir.join("mixing.csv"));
    assert!(mixing.len() >= 20);
    let m0 = num(&mixing[0], "lacey");
    let m1 = num(mixing.last().unwrap(), "lacey");
    assert!(
        m0 < 0.3 && m1 > m0 + 0.2,
        "side by side at first, mixing after: {m0} → {m1}"
    );
    let disp = table(&dir.join("dispersion.csv"));
    assert!(num(disp.last().unwrap(), "D_axial_m2_s") > 0.0);
    let drum = table(&dir.join("drum.csv"));
    let angle = num(drum.last().unwrap(), "angle_deg");
    let fr = num(drum.last().unwrap(), "froude");
    assert!(angle > 10.0 && angle < 60.0, "dynamic angle {angle}°");
    assert!((fr - (40.0f64 * std::f64::consts::TAU / 60.0).powi(2) * 0.05 / 9.81).abs() < 1e-9);
    pictures_decode(&dir.join("png"), 5);
    // ParaView frames: read by VTK itself where the vtk package is installed (CI installs
    // it and sets MIXDEM_REQUIRE_VTK, so there it cannot be skipped)
    let py = std::process::Command::new("python3")
        .arg(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/vtk_read.py"))
        .arg(&dir)
        .output();
    let required = std::env::var_os("MIXDEM_REQUIRE_VTK").is_some();
    match py {
        Ok(o) if o.status.success() => eprintln!("{}", String::from_utf8_lossy(&o.stdout)),
        Ok(o) if o.status.code() == Some(2) && !required => {
            eprintln!(
                "note: VTK reader check skipped: {}",
                String::from_utf8_lossy(&o.stdout)
            )
        }
        Ok(o) => panic!(
            "VTK check failed: {}{}",
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        ),
        Err(e) if !required => eprintln!("note: VTK reader check skipped: no python3 ({e})"),
        Err(e) => panic!("python3: {e}"),
    }
}

/// Flat-blade mixer of 900 grains of 5 mm (R = 60 mm, blades 20 mm high) at 60 rpm on
/// the kernel backend; the window is 0.75 s (three quarter turns, each half turn brings
/// the blade back to where it was) from 0.375 s after the start. Tolerance 5%.
#[test]
fn a_flat_blade_mixer_draws_the_power_its_contacts_dissipate() {
    let dir = run_scenario("small_blade", BackendKind::Kernel);
    let (shaft, loss) = balance(&dir, "blades", (0.625, 1.375));
    eprintln!(
        "flat blade: shaft power {shaft:.5} W, dissipation {loss:.5} W, {:+.2}%",
        100.0 * (loss / shaft - 1.0)
    );
    assert!(shaft > 0.0);
    assert!(
        (loss / shaft - 1.0).abs() < 0.05,
        "shaft {shaft} W, dissipation {loss} W"
    );
    // the vessel and the blades together carry the bed's weight: over whole rows of the
    // window the bed's vertical momentum changes little (5%: its change over 0.75 s)
    let walls = table(&dir.join("walls.csv"));
    let load: f64 = walls
        .iter()
        .filter(|r| num(r, "t_s") > 0.625 && num(r, "t_s") <= 1.375 + 1e-9)
        .map(|r| num(r, "force_z_N"))
        .sum::<f64>()
        / 15.0;
    let weight = 900.0 * 2500.0 * std::f64::consts::PI / 6.0 * 0.005f64.powi(3) * 9.81;
    assert!(
        (-load / weight - 1.0).abs() < 0.05,
        "walls carry {load} N, weight {weight} N"
    );
    assert!(!table(&dir.join("mixing.csv")).is_empty());
    assert!(
        !dir.join("drum.csv").exists(),
        "a vertical axis has no drum measures"
    );
    pictures_decode(&dir.join("png"), 4);
}
