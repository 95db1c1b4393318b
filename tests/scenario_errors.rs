//! Scenario loader tests: every `tests/scenarios/bad/NAME.json` fails with a message holding
//! the text of `NAME.expect`, the good scenarios load, the JSON Schema is sane, and random
//! mutations of a good scenario never make the loader panic.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use mixdem::math::Rng;
use mixdem::model::{TimeStepChoice, WallShape};
use mixdem::scenario::{ScenarioError, json_schema, load_path, load_str};

fn scenarios(sub: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/scenarios")
        .join(sub)
}

fn json_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("cannot list {}: {e}", dir.display()))
        .map(|entry| entry.expect("directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    files.sort();
    files
}

#[test]
fn bad_scenarios_fail_with_their_expected_message() {
    let files = json_files(&scenarios("bad"));
    assert!(files.len() >= 30, "only {} bad scenarios", files.len());
    let mut failures = Vec::new();
    for file in &files {
        let name = file.file_name().unwrap().to_string_lossy().into_owned();
        let expect_file = file.with_extension("expect");
        let Ok(expected) = std::fs::read_to_string(&expect_file) else {
            failures.push(format!("{name}: no {}", expect_file.display()));
            continue;
        };
        let expected = expected.trim_end_matches(['\n', '\r']);
        match catch_unwind(|| load_path(file)) {
            Err(_) => failures.push(format!("{name}: load_path panicked")),
            Ok(Ok(_)) => failures.push(format!("{name}: loaded, but it must fail")),
            Ok(Err(e)) => {
                let message = e.to_string();
                println!("{name}: {message}");
                if !message.contains(expected) {
                    failures.push(format!("{name}: expected {expected:?} in\n    {message}"));
                }
                if message.lines().count() > 2 {
                    failures.push(format!(
                        "{name}: message has more than two lines:\n{message}"
                    ));
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} bad scenarios did not fail as expected:\n{}",
        failures.len(),
        files.len(),
        failures.join("\n")
    );
}

#[test]
fn error_kinds_carry_positions_and_field_paths() {
    let bad = scenarios("bad");
    match load_path(&bad.join("syntax_missing_comma.json")) {
        Err(ScenarioError::Syntax { line, column, .. }) => assert_eq!((line, column), (3, 3)),
        other => panic!("expected a syntax error, got {other:?}"),
    }
    let e = load_path(&bad.join("poisson_0_6.json")).unwrap_err();
    assert!(matches!(e, ScenarioError::Invalid { .. }));
    assert_eq!(e.field_path(), Some("materials[0].poisson"));
    let e = load_path(&bad.join("unknown_field_material.json")).unwrap_err();
    assert!(matches!(e, ScenarioError::Type { .. }), "{e:?}");
    assert_eq!(e.field_path(), Some("materials[0].youngs_modulus"));
    let e = load_path(&bad.join("version_2.json")).unwrap_err();
    assert!(matches!(e, ScenarioError::Version { found: Some(ref v), .. } if v == "2"));
    let e = load_path(&bad.join("broken_mesh.json")).unwrap_err();
    assert!(matches!(e, ScenarioError::Mesh { .. }), "{e:?}");
    assert_eq!(e.field_path(), Some("walls[1].mesh.file"));
    let e = load_path(&bad.join("no_such_scenario.json")).unwrap_err();
    assert!(matches!(e, ScenarioError::Io { .. }));
    assert!(e.to_string().contains("no_such_scenario.json"));
}

#[test]
fn minimal_scenario_loads_with_defaults() {
    let model = load_path(&scenarios("good").join("minimal.json")).expect("minimal.json loads");
    assert_eq!(model.name, "minimal");
    assert_eq!(model.gravity.to_array(), [0.0, 0.0, -9.81]);
    // 0.05 m box, d = 0.01 at spacing 0.0101: 4 per axis
    assert_eq!(model.grains.len(), 64);
    assert_eq!(model.species.len(), 1);
    assert_eq!(model.species[0].name, "default");
    assert_eq!(model.pairs.len(), 1);
    assert_eq!(model.materials[0].mu_dynamic, 0.5);
    assert_eq!(model.control.dt, TimeStepChoice::Auto { safety: 0.2 });
    assert!((model.control.output_interval_s - 0.005).abs() < 1e-15);
    assert_eq!(model.control.seed, 1);
    assert!(model.control.write_particles);
    // h = 3 spacings between the lowest and highest centres + one diameter
    let h: f64 = 3.0 * 0.0101 + 0.01;
    assert!((model.control.expected_speed_m_s - (2.0 * 9.81 * h).sqrt()).abs() < 1e-9);
}

#[test]
fn full_scenario_loads() {
    let model = load_path(&scenarios("good").join("full.json")).expect("full.json loads");
    assert_eq!(model.name, "mixer");
    assert_eq!(model.grains.len(), 301);
    let names: Vec<&str> = model.walls.iter().map(|w| w.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "bin.xmin", "bin.xmax", "bin.ymin", "bin.ymax", "bin.zmin", "impeller"
        ]
    );
    assert!(matches!(model.walls[5].shape, WallShape::Mesh { .. }));
    // glass–steel override, symmetric
    let (g, s) = (0u16, 1u16);
    assert_eq!(model.pair(g, s), model.pair(s, g));
    assert_eq!(model.pair(g, s).mu_dynamic, 0.2);
    assert_eq!(model.pair(s, s).mu_dynamic, 0.3);
    // split by x at 0.05 for the lattice source
    for i in 0..200 {
        let expected = if model.grains.position[i].x < 0.05 {
            0
        } else {
            1
        };
        assert_eq!(model.grains.species[i], expected);
    }
    // 50/50 fractions of the random source: exactly 50 each
    assert_eq!(
        model.grains.species[200..300]
            .iter()
            .filter(|&&s| s == 0)
            .count(),
        50
    );
    assert_eq!(model.grains.velocity[250].z, -0.5);
    assert_eq!(model.grains.material[300], 1);
    // reproducible
    let again = load_path(&scenarios("good").join("full.json")).unwrap();
    assert_eq!(again.grains.position, model.grains.position);
}

#[test]
fn schema_is_an_object_describing_materials() {
    let schema = json_schema();
    let properties = schema
        .get("properties")
        .and_then(|p| p.as_object())
        .expect("properties");
    assert!(properties.contains_key("materials"));
    assert!(properties.contains_key("run"));
    assert!(
        schema["$schema"]
            .as_str()
            .unwrap_or("")
            .contains("draft-07")
    );
}

const FUZZ_BASE: &str = r#"{
  "version": 1,
  "name": "fuzz",
  "materials": [
    {"name": "glass", "young_pa": 1e7, "poisson": 0.3, "density_kg_m3": 2500,
     "restitution": 0.5, "mu_static": 0.5, "mu_dynamic": 0.4, "mu_rolling": 0.01},
    {"name": "steel", "young_pa": 2e11, "poisson": 0.29, "density_kg_m3": 7800,
     "restitution": 0.7, "mu_static": 0.3}
  ],
  "pairs": [{"materials": ["glass", "steel"], "restitution": 0.6}],
  "contact": {"normal": {"law": "linear", "stiffness_n_m": 1e4},
              "tangential": {"law": "spring", "stiffness_n_m": 5e3},
              "friction": {"select_by": "grain_speed", "epsilon_m_s": 1e-4},
              "rolling": {"law": "constant_torque"}},
  "species": ["A", "B"],
  "grains": [
    {"fill": {"box": {"min_m": [0, 0, 0], "max_m": [0.05, 0.05, 0.05]}}, "count": 20,
     "size": {"discrete": {"diameters_m": [0.008, 0.01], "fractions": [0.5, 0.5], "by": "mass"}},
     "material": "glass", "species": {"fractions": {"A": 0.5, "B": 0.5}}},
    {"fill": {"cylinder": {"base_m": [0.025, 0.025, 0.06], "radius_m": 0.02, "height_m": 0.02}},
     "count": 8, "size": {"uniform": {"min_m": 0.006, "max_m": 0.008}}, "material": "glass",
     "species": {"split": {"axis": "x", "at_m": 0.025, "below": "A", "above": "B"}}},
    {"explicit": [{"position_m": [0.025, 0.025, 0.1], "diameter_m": 0.01, "species": "B"}],
     "material": "steel"}
  ],
  "walls": [
    {"name": "bin", "material": "steel",
     "box": {"min_m": [0, 0, 0], "max_m": [0.05, 0.05, 0.2], "open_top": true}},
    {"name": "tube", "material": "steel",
     "cylinder": {"base_m": [0.025, 0.025, 0], "radius_m": 0.04, "height_m": 0.2,
                  "bottom": true, "orifice_radius_m": 0.005}},
    {"name": "tetra", "material": "steel",
     "mesh": {"file": "../assets/tetra.stl", "scale": 0.001,
              "rotate": {"axis": [0, 0, 1], "angle_deg": 45}}}
  ],
  "run": {"duration_s": 0.5, "settle_s": 0.1, "dt_s": "auto", "dt_safety": 0.2,
          "output_interval_s": 0.01, "particles": false, "seed": 7}
}"#;

/// Number of mutated scenarios fed to the loader.
const MUTATIONS: usize = 20_000;

const INSERTS: &[u8] = b"{}[]\",:-+.eE0123456789 \nabcxyz\\/\x00\xff";

fn mutate(base: &[u8], rng: &mut Rng) -> Vec<u8> {
    let mut bytes = base.to_vec();
    let ops = 1 + (rng.next_u64() % 3) as usize;
    for _ in 0..ops {
        let len = bytes.len().max(1);
        let at = (rng.next_u64() % len as u64) as usize;
        match rng.next_u64() % 5 {
            0 if !bytes.is_empty() => bytes[at] ^= 1 << (rng.next_u64() % 8),
            1 => bytes.truncate(at),
            2 => bytes.insert(
                at.min(bytes.len()),
                INSERTS[(rng.next_u64() % INSERTS.len() as u64) as usize],
            ),
            3 if !bytes.is_empty() => {
                bytes.remove(at);
            }
            _ => {
                // replace a digit by another one (keeps the JSON valid more often)
                if let Some(i) = (at..bytes.len()).find(|&i| bytes[i].is_ascii_digit()) {
                    bytes[i] = b'0' + (rng.next_u64() % 10) as u8;
                }
            }
        }
    }
    bytes
}

#[test]
fn random_mutations_never_panic() {
    let origin = scenarios("good").join("fuzz.json");
    let base_model = load_str(FUZZ_BASE, &origin).expect("the fuzz base scenario loads");
    assert_eq!(base_model.grains.len(), 29);
    fuzz(FUZZ_BASE, MUTATIONS, 2024);
}

/// A scene of clumps for the fuzzer: every kind of template, fill and explicit clumps.
const FUZZ_CLUMPS: &str = r#"{
  "version": 1,
  "materials": [{"name": "g", "young_pa": 1e7, "poisson": 0.3, "density_kg_m3": 2500,
                 "restitution": 0.5, "mu_static": 0.5}],
  "clumps": [
    {"name": "d", "dimer": {"diameter_m": 0.008, "overlap": 0.5}},
    {"name": "t", "triangular_trimer": {"diameter_m": 0.006, "spacing_m": 0.005}},
    {"name": "r", "rod": {"count": 3, "diameter_m": 0.004, "overlap": 0.25}},
    {"name": "s", "spheres": [{"offset_m": [0, 0, 0], "diameter_m": 0.006},
                              {"offset_m": [0.004, 0, 0.001], "diameter_m": 0.004}]}
  ],
  "grains": [
    {"fill": {"box": {"min_m": [0, 0, 0], "max_m": [0.06, 0.06, 0.03]}}, "count": 6,
     "clump": "d", "material": "g"},
    {"fill": {"box": {"min_m": [0, 0, 0.03], "max_m": [0.06, 0.06, 0.06]}}, "count": 5,
     "arrangement": "random", "clump": "t", "material": "g"},
    {"explicit": [{"position_m": [0.03, 0.03, 0.1], "orientation": {"axis": [1, 0, 0], "angle_deg": 30}},
                  {"position_m": [0.03, 0.03, 0.12], "angular_velocity_rad_s": [0, 1, 0]}],
     "clump": "r", "material": "g"},
    {"explicit": [{"position_m": [0.03, 0.03, 0.15]}], "clump": "s", "material": "g"}
  ],
  "run": {"duration_s": 0.1}
}"#;

/// The clump templates and sources under the fuzzer (fewer rounds: each load integrates
/// the templates' mass properties).
#[test]
fn random_mutations_of_clumps_never_panic() {
    let origin = scenarios("good").join("fuzz_clumps.json");
    let base = load_str(FUZZ_CLUMPS, &origin).expect("the clump fuzz base loads");
    assert_eq!(base.grains.clumps.len(), 14);
    fuzz(FUZZ_CLUMPS, 3000, 2025);
}

/// `rounds` mutations of `base` through the loader: none panics or takes 2 s, and some
/// still load.
fn fuzz(base: &str, rounds: usize, seed: u64) {
    let origin = scenarios("good").join("fuzz.json");
    let mut rng = Rng::new(seed);
    let (mut loaded, mut slowest) = (0, (Duration::ZERO, String::new()));
    for round in 0..rounds {
        let text = String::from_utf8_lossy(&mutate(base.as_bytes(), &mut rng)).into_owned();
        let start = Instant::now();
        let result = catch_unwind(AssertUnwindSafe(|| load_str(&text, &origin)));
        let took = start.elapsed();
        match result {
            Err(_) => panic!("load_str panicked on mutation {round}:\n{text}"),
            Ok(Ok(_)) => loaded += 1,
            Ok(Err(e)) => assert!(!e.to_string().is_empty()),
        }
        if took > slowest.0 {
            slowest = (took, text);
        }
    }
    println!(
        "{loaded} of {rounds} mutations still loaded; slowest {:?}",
        slowest.0
    );
    assert!(
        slowest.0 < Duration::from_secs(2),
        "a mutation took {:?}:\n{}",
        slowest.0,
        slowest.1
    );
    assert!(
        loaded > 100,
        "too few mutations stayed valid ({loaded}): the test exercises little"
    );
}

#[test]
fn shipped_scenarios_load() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    if !dir.is_dir() {
        return;
    }
    let failures: Vec<String> = json_files(&dir)
        .iter()
        .filter_map(|f| load_path(f).err().map(|e| e.to_string()))
        .collect();
    assert!(
        failures.is_empty(),
        "shipped scenarios fail to load:\n{}",
        failures.join("\n")
    );
}

fn scenario_with(grains: &str, extra: &str) -> String {
    format!(
        r#"{{"version": 1, {extra}
  "materials": [{{"name": "g", "young_pa": 1e7, "poisson": 0.3, "density_kg_m3": 2500,
                 "restitution": 0.5, "mu_static": 0.5}}],
  "grains": [{grains}], "run": {{"duration_s": 1}}}}"#
    )
}

#[test]
fn extreme_values_neither_panic_nor_hang() {
    let box_fill = |size: &str, more: &str| {
        format!(
            r#"{{"fill": {{"box": {{"min_m": [0, 0, 0], "max_m": [1, 1, 1]}}}}, "size": {size},
                "material": "g" {more}}}"#
        )
    };
    // grains of 1e-300 m need a time step of 1e-303 s: refused (such a run cannot end)
    let tiny = r#"{"mono": {"diameter_m": 1e-300}}"#;
    let cases: Vec<(String, Option<usize>)> = vec![
        (scenario_with(&box_fill(tiny, ""), ""), None),
        (scenario_with(&box_fill(tiny, r#", "count": 5"#), ""), None),
        (
            scenario_with(&box_fill(tiny, r#", "count": 18446744073709551615"#), ""),
            None,
        ),
        (
            scenario_with(&box_fill(tiny, r#", "spacing_m": 1e300"#), ""),
            None,
        ),
        (
            scenario_with(
                &box_fill(
                    r#"{"mono": {"diameter_m": 0.01}}"#,
                    r#", "arrangement": "random", "count": 10000000"#,
                ),
                "",
            ),
            None,
        ),
        (
            scenario_with(
                r#"{"fill": {"cylinder": {"base_m": [0, 0, 0], "axis": [1, 1, 0],
                                          "radius_m": 1e300, "height_m": 1e300}},
                    "size": {"mono": {"diameter_m": 1e-3}}, "count": 3, "material": "g"}"#,
                "",
            ),
            None, // float precision makes such a lattice overlap itself: an error, not a panic
        ),
        (
            scenario_with(
                r#"{"explicit": [{"position_m": [1e300, -1e300, 1e300], "diameter_m": 1e300},
                                 {"position_m": [-1e300, 1e300, -1e300], "diameter_m": 1e-300}],
                    "material": "g"}"#,
                "",
            ),
            None,
        ),
        (
            scenario_with(
                &box_fill(tiny, r#", "count": 2"#),
                r#""gravity_m_s2": [1e308, 1e308, 1e308],"#,
            ),
            None,
        ),
        (
            scenario_with(
                &box_fill(
                    r#"{"discrete": {"diameters_m": [1e-300, 0.01], "fractions": [1, 0],
                                     "by": "mass"}}"#,
                    r#", "count": 4"#,
                ),
                "",
            ),
            None,
        ),
    ];
    for (k, (text, grains)) in cases.iter().enumerate() {
        let start = Instant::now();
        let result = catch_unwind(|| load_str(text, Path::new("extreme.json")));
        let took = start.elapsed();
        let result = result.unwrap_or_else(|_| panic!("case {k} panicked:\n{text}"));
        assert!(took < Duration::from_secs(5), "case {k} took {took:?}");
        match (grains, result) {
            (Some(n), Ok(model)) => assert_eq!(model.grains.len(), *n, "case {k}"),
            (Some(_), Err(e)) => panic!("case {k} should load: {e}"),
            (None, Ok(model)) => assert!(!model.grains.is_empty(), "case {k}"),
            (None, Err(e)) => println!("case {k}: {e}"),
        }
    }
}
