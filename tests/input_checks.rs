//! Inputs that used to pass `mixdem check` and then misbehave: a time step of 0 or one that
//! needs more steps than a run can take, absurd moduli, dashpots left out of the stability
//! bound, scenario names that leave `out/`, a byte-order mark, and Lacey's index over one
//! cell. `run` and `check` must refuse the same scenarios (exit 2).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use mixdem::contact::PairTable;
use mixdem::dynamics::timestep::{Driver, damped_bound, limits, stiffness_field};
use mixdem::scenario::{load_path, load_str, slug};

mod bin;
use bin::stderr;

fn mixdem_in(cwd: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mixdem"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("mixdem runs")
}

fn tmp_dir(name: &str) -> PathBuf {
    bin::tmp_dir("inputs", name)
}

/// A small scene: 8 grains in a box on a floor; `material` and `top` are spliced into the
/// material and the top level, `run` into the run section.
fn scene(material: &str, top: &str, run: &str) -> String {
    format!(
        r#"{{"version": 1, {top}
  "materials": [{{"name": "g", "young_pa": 1e7, "poisson": 0.3, "density_kg_m3": 2500,
                 "restitution": 0.5, "mu_static": 0.5 {material}}}],
  "grains": [{{"fill": {{"box": {{"min_m": [0, 0, 0], "max_m": [0.05, 0.05, 0.05]}}}},
              "count": 8, "size": {{"mono": {{"diameter_m": 0.01}}}}, "material": "g"}}],
  "walls": [{{"name": "floor", "material": "g",
              "plane": {{"point_m": [0, 0, 0], "normal": [0, 0, 1]}}}}],
  "run": {{"duration_s": 0.05, "particles": false {run}}}}}"#
    )
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// `run` and `check` both refuse (exit 2, quickly) a scenario whose automatic dt comes out
/// as 0, naming the parameter that sets it.
#[test]
fn a_zero_time_step_is_refused_by_check_and_run() {
    let dir = tmp_dir("zero-dt");
    let file = write(
        &dir,
        "fast.json",
        &scene("", "", r#", "expected_speed_m_s": 1e200"#),
    );
    let f = file.to_str().unwrap();
    for args in [vec!["check", f], vec!["run", "--quiet", f]] {
        let start = Instant::now();
        let o = mixdem_in(&dir, &args);
        assert!(start.elapsed() < Duration::from_secs(20), "{args:?} hung");
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(e.contains("run.expected_speed_m_s"), "{e}");
        assert!(e.contains("not a positive number"), "{e}");
    }
    assert!(!dir.join("out").exists(), "a refused run wrote outputs");
}

/// `--duration` can ask for more steps than a run can take: refused before anything runs.
#[test]
fn a_duration_beyond_the_step_limit_is_refused() {
    let dir = tmp_dir("long");
    let file = write(&dir, "long.json", &scene("", "", ""));
    let o = mixdem_in(
        &dir,
        &[
            "run",
            "--quiet",
            "--duration",
            "1e300",
            file.to_str().unwrap(),
        ],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("--duration 1.000e300: with dt = "), "{e}");
    assert!(e.contains("more than the 1.000e10 a run can take"), "{e}");
    assert!(e.contains("Fix: give a duration of at most"), "{e}");
}

/// A refused `--duration` leaves an earlier run in the same folder as it was: the check
/// comes before the new run clears the folder.
#[test]
fn a_refused_duration_leaves_the_earlier_run_in_its_folder() {
    let dir = tmp_dir("long-keep");
    let file = write(&dir, "keep.json", &scene("", "", ""));
    let (f, out) = (file.to_str().unwrap(), dir.join("out"));
    let out = out.to_str().unwrap();
    let first = mixdem_in(&dir, &["run", "--quiet", "--steps", "5", "--out", out, f]);
    assert_eq!(first.status.code(), Some(0), "{}", stderr(&first));
    let before = std::fs::read(dir.join("out/summary.csv")).unwrap();
    let o = mixdem_in(
        &dir,
        &["run", "--quiet", "--duration", "1e300", "--out", out, f],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let after = std::fs::read(dir.join("out/summary.csv"));
    assert_eq!(
        after.ok(),
        Some(before),
        "the earlier run's summary.csv was touched"
    );
}

/// Grains of 1e-300 m need dt ≈ 1e-303 s: refused, blaming the grain size (not
/// young_pa, which is sane).
#[test]
fn a_vanishing_grain_is_blamed_for_its_time_step() {
    let text = scene("", "", "").replace(r#""diameter_m": 0.01"#, r#""diameter_m": 1e-300"#);
    let e = load_str(&text, Path::new("tiny.json"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("tiny.json: grains: the automatic time step"),
        "{e}"
    );
    assert!(e.contains("use grain diameters of at least"), "{e}");
}

/// The generalized law's dashpot enters the stability bound (it was left out: dt then
/// ignored c), and a large c is what the limit names.
#[test]
fn the_generalized_dashpot_sets_the_stability_bound() {
    let with_c = |c: f64| {
        let text = scene(
            "",
            &format!(
                r#""contact": {{"normal": {{"law": "generalized", "k": 1e4, "alpha": 1.0,
                                 "c": {c}}}, "tangential": {{"law": "none"}}}},"#
            ),
            "",
        );
        let model = load_str(&text, Path::new("gen.json")).expect("loads");
        let lim = limits(&model, &PairTable::new(&model));
        (model, lim)
    };
    let (_, free) = with_c(0.0);
    let (model, damped) = with_c(10.0);
    // the stiffest contact: two 1 cm grains, m* = m/2 with m = 2500 π/6 (0.01)³ kg
    let m_eff = 0.5 * 2500.0 * 4.0 / 3.0 * std::f64::consts::PI * 0.005f64.powi(3);
    let expected = damped_bound(1e4 / m_eff, 10.0 / m_eff);
    assert!(damped.stability_s < 0.5 * free.stability_s, "{damped:?}");
    // the two bounds are computed the same way from the same numbers
    assert!(
        (damped.stability_s - expected).abs() <= 1e-12 * expected,
        "{} vs {expected}",
        damped.stability_s
    );
    assert_eq!(damped.stability_by, Driver::NormalDashpot);
    assert_eq!(
        damped.stability_by.field_and_fix(&model).0,
        "contact.normal.c"
    );
    // a pure dashpot (ω = 0) needs dt < 2m/c; the undamped bound is 2/ω
    assert_eq!(damped_bound(0.0, 4.0), 0.5);
    assert_eq!(damped_bound(4.0, 0.0), 1.0);
    // the guard's advice to stiffen the contacts names the law's own parameter
    assert_eq!(stiffness_field(&model), "contact.normal.k");
}

/// The rolling spring-dashpot enters the bound: a large μ_r makes it the limit.
#[test]
fn the_rolling_spring_enters_the_stability_bound() {
    let rolling = r#""contact": {"rolling": {"law": "spring_dashpot", "damping": 0.3}},"#;
    let load = |mu: &str| {
        let text = scene(&format!(r#", "mu_rolling": {mu}"#), rolling, "");
        let model = load_str(&text, Path::new("roll.json")).expect("loads");
        limits(&model, &PairTable::new(&model))
    };
    let low = load("0.01");
    let high = load("50");
    assert!(
        low.stability_by != (Driver::Rolling { a: 0, b: 0 }),
        "{low:?}"
    );
    assert_eq!(high.stability_by, Driver::Rolling { a: 0, b: 0 });
    assert!(high.stability_s < low.stability_s);
}

/// The guard writes an absurd overlap as a short number, not 240 digits.
#[test]
fn percentages_in_messages_stay_short() {
    assert_eq!(mixdem::run::guard::percent(0.1234), "12.3");
    let huge = mixdem::run::guard::percent(5.8e237);
    assert!(huge.len() < 12, "{huge}");
    assert!(huge.contains("e239"), "{huge}");
}

/// Scenario names that are paths stay one folder under `out/`, for run and compare.
#[test]
fn scenario_names_cannot_leave_the_output_folder() {
    for name in ["..", "../x", "/abs/path", ".hidden", "a b/c"] {
        let s = slug(name);
        assert!(!s.is_empty() && !s.starts_with('.'), "{name}: {s}");
        assert!(
            s.chars()
                .all(|c| c.is_ascii_alphanumeric() || "._-".contains(c)),
            "{name}: {s}"
        );
    }
    assert_eq!(slug(&"x".repeat(1000)).len(), mixdem::scenario::SLUG_MAX);
    let dir = tmp_dir("slug");
    let work = dir.join("work");
    std::fs::create_dir_all(&work).unwrap();
    let file = write(
        &dir,
        "escape.json",
        &scene("", r#""name": "../escape","#, ""),
    );
    let f = file.to_str().unwrap();
    let o = mixdem_in(&work, &["run", "--quiet", "--steps", "2", f]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(work.join("out/___escape/run.json").is_file());
    assert!(!work.join("escape").exists() && !dir.join("escape").exists());
    let o = mixdem_in(&work, &["compare", "--duration", "1e-4", f]);
    assert!(
        work.join("out/___escape-compare").is_dir(),
        "{}",
        stderr(&o)
    );
    assert!(!dir.join("escape-compare").exists());
}

/// A UTF-8 byte-order mark is not an error.
#[test]
fn a_byte_order_mark_is_accepted() {
    let dir = tmp_dir("bom");
    let text = format!("\u{feff}{}", scene("", "", ""));
    let file = write(&dir, "bom.json", &text);
    let model = load_path(&file).expect("a file with a BOM loads");
    assert_eq!(model.grains.len(), 8);
}

/// A variant written as a number shows the object users write instead.
#[test]
fn a_variant_written_as_a_number_shows_its_shape() {
    let text =
        scene("", "", "").replace(r#"{"mono": {"diameter_m": 0.01}}"#, r#"{"uniform": 0.01}"#);
    let e = load_str(&text, Path::new("shape.json"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains(r#"expected an object: "uniform": {"min_m": <number>, "max_m": <number>}"#),
        "{e}"
    );
    assert!(!e.contains("struct variant"), "{e}");
}
