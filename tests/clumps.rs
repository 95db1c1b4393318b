//! Clumps in whole runs: a tetrahedral clump dropped on a plane comes to rest on three of
//! its spheres, a pile of clumps agrees between the two backends, and the outputs carry
//! each grain's clump and orientation.

mod common;

use std::path::Path;
use std::process::Command;

use mixdem::compare::{Tolerances, compare_backends};
use mixdem::dynamics::GrainState;
use mixdem::run::BackendKind;
use mixdem::scenario::load_str;

/// One tetrahedron of four 8 mm spheres, 6 mm apart, tilted by `tilt_deg` about an
/// oblique axis and dropped from 30 mm onto a floor (z = 0).
fn dropped_tetra(tilt_deg: f64) -> String {
    format!(
        r#"{{
  "version": 1,
  "materials": [
    {{"name": "grain", "young_pa": 1e7, "poisson": 0.3, "density_kg_m3": 2500,
     "restitution": 0.5, "mu_static": 0.5, "mu_dynamic": 0.4}}
  ],
  "contact": {{"normal": {{"law": "hertz_mindlin"}}, "tangential": {{"law": "mindlin"}}}},
  "clumps": [{{"name": "tetra", "tetrahedron": {{"diameter_m": 0.008, "spacing_m": 0.006}}}}],
  "grains": [{{"explicit": [{{"position_m": [0, 0, 0.03],
                "orientation": {{"axis": [1, 2, 0.5], "angle_deg": {tilt_deg}}}}}],
              "clump": "tetra", "material": "grain"}}],
  "walls": [{{"name": "floor", "material": "grain",
             "plane": {{"point_m": [0, 0, 0], "normal": [0, 0, 1]}}}}],
  "run": {{"duration_s": 0.6, "output_interval_s": 0.1, "seed": 1}}
}}"#
    )
}

/// The tetrahedron comes to rest on three spheres, on either backend and from several
/// tilts (none 0°: untilted, it lands exactly on an edge and balances there by symmetry):
/// three spheres touch the floor, the fourth stands clear above them, and the centre of
/// mass is at the closed-form height of a regular tetrahedron on a face, r + a √(2/3) / 4
/// (a the edge), less the Hertz overlap of a sphere carrying a third of the weight,
/// δ = (M g / 3 / (4/3 E* √r))^{2/3} = 6.5 µm. Allowed 2 nm (0.03% of δ: the motion's last
/// traces after 0.6 s).
#[test]
fn a_tetrahedron_dropped_on_a_plane_rests_on_three_spheres() {
    let (r, a) = (0.004, 0.006);
    let rest_z = r + a * (2.0f64 / 3.0).sqrt() / 4.0;
    // E* of two equal materials, E/(2(1 − ν²)); R* = r against a plane
    let e_star = 1e7 / (2.0 * (1.0 - 0.3f64 * 0.3));
    for backend in [BackendKind::Rapier, BackendKind::Kernel] {
        for tilt in [11.0, 37.0, 123.0] {
            let m = load_str(&dropped_tetra(tilt), Path::new("tetra.json")).unwrap();
            let dt = common::auto_dt(&m);
            let mut sim = mixdem::experiments::build::sim(&m, backend, dt, Some(1), None);
            let steps = (m.control.duration_s / dt) as u64;
            sim.advance(steps, None);
            let s: &GrainState = &sim.state;
            let label = format!("{backend:?}, tilt {tilt}°");
            let mut heights: Vec<f64> = s.x.iter().map(|p| p.z).collect();
            heights.sort_by(f64::total_cmp);
            let touching = heights.iter().filter(|&&z| z < r).count();
            assert_eq!(touching, 3, "{label}: sphere heights {heights:?}");
            assert!(
                heights[3] > r + 0.5 * a,
                "{label}: top sphere at {}",
                heights[3]
            );
            let z = s.clumps.x[0].z;
            let load = s.clumps.mass[0] * 9.81 / 3.0;
            let delta = (load / (4.0 / 3.0 * e_star * r.sqrt())).powf(2.0 / 3.0);
            let want = rest_z - delta;
            eprintln!("{label}: centre of mass at {z:.9e} m, closed form {want:.9e} m");
            assert!(
                (z - want).abs() < 2e-9,
                "{label}: centre at {z}, not {want}"
            );
            let ke = s.ke_trans() + s.ke_rot();
            let pe = s.clumps.mass[0] * 9.81 * 0.03;
            assert!(ke < 1e-6 * pe, "{label}: still moving, KE {ke:e} J");
            assert_eq!(sim.stats().wall_contacts, 3, "{label}");
        }
    }
}

/// A pile of 432 tetrahedral clumps poured into a box settles to the same packing on
/// both backends (`mixdem compare`, the issue's limit: within 2%), a packing fraction
/// of a loose random pile of such clumps (0.5–0.65), and a coordination that counts no
/// contact inside a clump.
#[test]
fn a_clump_pile_agrees_between_the_backends() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/clump_pile.json");
    let m = mixdem::scenario::load_path(&path).unwrap();
    let report = compare_backends(&m, Some(0.4), Tolerances::default(), Some(2)).unwrap();
    println!("{}", report.verdict());
    let last = report.rows.last().unwrap();
    assert!(report.pass, "{}", report.verdict());
    assert!(report.packing_rel < 0.02);
    for k in 0..2 {
        let phi = last.packing[k];
        assert!((0.5..0.65).contains(&phi), "packing {phi}");
        // a sphere of a settled clump touches a few others, and its own clump's three
        // spheres would add 3 to every grain
        let z = last.coordination[k];
        assert!((0.5..3.0).contains(&z), "coordination {z}");
    }
}

/// The CLI's outputs of a clump scene: the particle CSVs carry the clump and a unit
/// quaternion, the same for every sphere of a clump; the VTP files a clump array.
#[test]
fn outputs_carry_the_clump_and_its_orientation() {
    let dir = std::env::temp_dir().join(format!("mixdem-clumps-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let scenario = dir.join("tetra.json");
    let text = dropped_tetra(37.0)
        .replace("\"seed\": 1", "\"seed\": 1, \"particles\": true")
        .replace(
            "\"run\"",
            "\"measures\": {\"vtk_interval_s\": 0.01},\n  \"run\"",
        );
    std::fs::write(&scenario, text).unwrap();
    let out = dir.join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_mixdem"))
        .args(["run", "--quiet", "--duration", "0.05", "--out"])
        .arg(&out)
        .arg(&scenario)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(out.join("particles/000000.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(&header[12..], ["clump", "qw", "qx", "qy", "qz"]);
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 4);
    for row in &rows {
        assert_eq!(row[12], 0.0, "clump id");
        let q = &row[13..17];
        let norm: f64 = q.iter().map(|v| v * v).sum();
        assert!((norm - 1.0).abs() < 1e-12);
        assert_eq!(q, &rows[0][13..17]);
    }
    // the orientation written is the scenario's (the template frame's, at t = 0)
    let half = 37f64.to_radians() / 2.0;
    assert!(
        (rows[0][13] - half.cos()).abs() < 1e-12,
        "qw {}",
        rows[0][13]
    );
    let vtp = std::fs::read_to_string(out.join("vtk/particles_000000.vtp")).unwrap();
    assert!(vtp.contains("Name=\"clump\""), "no clump array");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Insertion: a random fill of spheres and a lattice fill of clumps in one box, and a
/// random fill of dimers above, all made of the scenario's sources: every clump whole
/// and rigid (its spheres at the template's distances), no sphere overlapping a sphere
/// of another grain or clump, and the orientations spread over all directions (the mean
/// of each clump's long axis, squared, near 1/3 per coordinate).
#[test]
fn fills_mix_spheres_and_clumps_with_random_orientations_and_no_overlaps() {
    let text = r#"{
  "version": 1,
  "materials": [{"name": "g", "young_pa": 1e7, "poisson": 0.3, "density_kg_m3": 2500,
                 "restitution": 0.5, "mu_static": 0.5}],
  "clumps": [{"name": "tetra", "tetrahedron": {"diameter_m": 0.008, "overlap": 0.25}},
             {"name": "dimer", "dimer": {"diameter_m": 0.006, "overlap": 0.5}}],
  "grains": [
    {"fill": {"box": {"min_m": [0, 0, 0], "max_m": [0.1, 0.1, 0.05]}},
     "arrangement": "random", "count": 300, "size": {"mono": {"diameter_m": 0.005}},
     "material": "g"},
    {"fill": {"box": {"min_m": [0, 0, 0.05], "max_m": [0.1, 0.1, 0.12]}},
     "clump": "tetra", "material": "g"},
    {"fill": {"box": {"min_m": [0, 0, 0.12], "max_m": [0.1, 0.1, 0.2]}},
     "arrangement": "random", "count": 400, "clump": "dimer", "material": "g"}
  ],
  "run": {"duration_s": 0.1}
}"#;
    let m = load_str(text, Path::new("mix.json")).unwrap();
    let g = &m.grains;
    let free = g
        .clump
        .iter()
        .filter(|&&c| c == mixdem::model::NO_CLUMP)
        .count();
    assert_eq!(free, 300);
    let cl = &g.clumps;
    let tetras = (0..cl.len()).filter(|&c| cl.template[c] == 0).count();
    assert!(tetras >= 100, "{tetras} tetrahedra");
    assert_eq!(cl.len() - tetras, 400);
    for c in 0..cl.len() {
        let t = cl.template_of(c);
        let first = cl.first[c] as usize;
        for (k, (o, r)) in t.spheres.iter().enumerate() {
            let i = first + k;
            assert_eq!(g.clump[i], c as u32);
            assert_eq!(g.radius[i], *r);
            let want = (*o - t.mass.centre_m).length();
            assert!(((g.position[i] - cl.position[c]).length() - want).abs() < 1e-12);
        }
    }
    let n = g.len();
    for i in 0..n {
        for j in i + 1..n {
            let apart = g.clump[i] == mixdem::model::NO_CLUMP || g.clump[i] != g.clump[j];
            let reach = g.radius[i] + g.radius[j];
            if apart {
                let d = (g.position[i] - g.position[j]).length();
                assert!(d >= reach * (1.0 - 1e-9), "grains {i} and {j} overlap");
            }
        }
    }
    // the dimers' axes: uniform on the sphere gives ⟨a_k²⟩ = 1/3, with a standard
    // error of 0.3/√400 = 0.015 each: allowed 5 of them
    let mut sq = mixdem::math::Vec3::ZERO;
    for c in (0..cl.len()).filter(|&c| cl.template[c] == 1) {
        let f = cl.first[c] as usize;
        let a = (g.position[f + 1] - g.position[f]).normalize();
        sq += a * a;
    }
    sq /= 400.0;
    for k in 0..3 {
        assert!((sq[k] - 1.0 / 3.0).abs() < 0.075, "⟨a²⟩ = {sq}");
    }
}

/// A clump scene gives the same state to the bit on one, two and three threads (each
/// clump is stepped on its own, whatever the split), on either backend.
#[test]
fn clumps_are_bit_identical_on_any_thread_count() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/clump_pile.json");
    let m = mixdem::scenario::load_path(&path).unwrap();
    let dt = common::auto_dt(&m);
    for backend in [BackendKind::Kernel, BackendKind::Rapier] {
        let states: Vec<GrainState> = [1, 2, 3]
            .into_iter()
            .map(|threads| {
                let mut sim = mixdem::experiments::build::sim(&m, backend, dt, Some(threads), None);
                sim.advance(3000, None);
                sim.state
            })
            .collect();
        assert!(
            states[0].clumps.v.iter().any(|v| v.length() > 0.1),
            "nothing moved"
        );
        for s in &states[1..] {
            assert!(s.x == states[0].x && s.v == states[0].v && s.w == states[0].w);
            assert!(s.clumps.l == states[0].clumps.l && s.clumps.q == states[0].clumps.q);
        }
    }
}
