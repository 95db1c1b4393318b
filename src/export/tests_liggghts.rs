//! Ignored tests that run LIGGGHTS on exports (`apt-get install -y liggghts`, then
//! `cargo test --release --lib export::tests_liggghts -- --ignored --nocapture`); without
//! liggghts on PATH they print a note and pass.

use std::fs::read_to_string;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::tests::{box_model, scratch};
use super::*;
use crate::geometry::mesh::TriMeshData;
use crate::math::Vec3;
use crate::model::*;

/// `liggghts` if it is on PATH.
fn liggghts_on_path() -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join("liggghts"))
        .find(|p| p.is_file())
}

/// Run `stdbuf -oL liggghts -in in.mixdem` in `dir`; None (with a note) if liggghts is not on
/// PATH, panics with the log if it fails.
fn run_liggghts(dir: &Path) -> Option<String> {
    if liggghts_on_path().is_none() {
        println!("note: liggghts is not on PATH (apt-get install -y liggghts); skipping");
        return None;
    }
    let out = std::process::Command::new("stdbuf")
        .args(["-oL", "liggghts", "-in", "in.mixdem"])
        .current_dir(dir)
        .output()
        .expect("start stdbuf liggghts");
    let log = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "liggghts failed in {dir:?}:\n{log}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    Some(log)
}

#[test]
#[ignore = "needs liggghts on PATH: apt-get install -y liggghts, then run with --ignored"]
fn liggghts_reads_cylinders_meshes_and_rolling() {
    let mut m = box_model(4, 2, 0.01);
    for p in &mut m.grains.position {
        *p += Vec3::new(0.05, 0.05, 0.0);
    }
    let silo = |name: &str, radius_m: f64, orifice_radius_m: f64| Wall {
        dynamics: None,
        removed_at_s: None,
        motion: None,
        name: name.into(),
        material: 1,
        shape: WallShape::Cylinder {
            base: Vec3::new(0.07, 0.07, 0.0),
            axis: Vec3::Z,
            radius_m,
            height_m: 0.1,
            bottom: true,
            orifice_radius_m,
            orifice_opens_at_s: 0.0,
            angular_velocity_rad_s: 0.0,
        },
    };
    let tri = TriMeshData {
        vertices: vec![
            Vec3::new(-0.1, -0.1, -0.05),
            Vec3::new(0.3, -0.1, -0.05),
            Vec3::new(-0.1, 0.3, -0.05),
        ],
        triangles: vec![[0, 1, 2]],
    };
    let floor = Wall {
        dynamics: None,
        removed_at_s: None,
        motion: None,
        name: "catch".into(),
        material: 1,
        shape: WallShape::Mesh {
            mesh: Arc::new(tri),
            source: "code".into(),
        },
    };
    m.walls = vec![silo("silo", 0.05, 0.012), silo("outer", 0.12, 0.0), floor];
    m.laws.rolling = RollingLawKind::SpringDashpot { damping: 0.3 };
    m.pairs.iter_mut().for_each(|p| p.mu_rolling = 0.05);
    let dir = scratch("silo");
    let r = export_liggghts(&m, 5e-5, 400, 200, &dir).unwrap();
    let Some(log) = run_liggghts(&dir) else {
        return;
    };
    assert!(log.contains("Loop time of"), "{log}");
    let frame = read_liggghts_dump(&r.dump_dir.join("dump.400.txt")).unwrap();
    assert_eq!(frame.ids.len(), m.grains.len());
    let _ = std::fs::remove_dir_all(&dir);
}

/// Σ (x − c) × v along z of a set of grains (per unit mass).
fn spin_z(x: impl Iterator<Item = [f64; 3]>, v: impl Iterator<Item = [f64; 3]>) -> f64 {
    x.zip(v).map(|(x, v)| x[0] * v[1] - x[1] * v[0]).sum()
}

#[test]
#[ignore = "needs liggghts on PATH: apt-get install -y liggghts, then run with --ignored"]
fn liggghts_turns_a_rotating_cylinder_the_same_way() {
    // grains resting on the closed bottom of a vertical cylinder turning at +5 rad/s about +z
    let mut m = box_model(4, 1, 0.01);
    for p in &mut m.grains.position {
        *p = Vec3::new(p.x - 0.024, p.y - 0.024, 0.0051);
    }
    m.grains.velocity.iter_mut().for_each(|v| *v = Vec3::ZERO);
    m.walls = vec![Wall {
        dynamics: None,
        removed_at_s: None,
        motion: None,
        name: "turntable".into(),
        material: 1,
        shape: WallShape::Cylinder {
            base: Vec3::ZERO,
            axis: Vec3::Z,
            radius_m: 0.05,
            height_m: 0.05,
            bottom: true,
            orifice_radius_m: 0.0,
            orifice_opens_at_s: 0.0,
            angular_velocity_rad_s: 5.0,
        },
    }];
    let (dt, steps) = (5e-5, 2000);
    let dir = scratch("turn");
    let r = export_liggghts(&m, dt, steps, steps, &dir).unwrap();
    assert!(read_to_string(&r.input).is_ok_and(|t| t.contains("move/mesh mesh mesh0 rotate")));
    if run_liggghts(&dir).is_none() {
        return;
    }
    let f = read_liggghts_dump(&r.dump_dir.join(format!("dump.{steps}.txt"))).unwrap();
    let l_lig = spin_z(f.x.iter().copied(), f.v.iter().copied());
    let mut sim = crate::run::Simulation::new(
        &m,
        crate::run::driver::make_backend(crate::run::BackendKind::Kernel, &m, Some(1)),
        dt,
    );
    for _ in 0..steps {
        sim.step();
    }
    let s = &sim.state;
    let l_mix = spin_z(
        s.x.iter().map(|x| x.to_array()),
        s.v.iter().map(|v| v.to_array()),
    );
    println!(
        "sum (x × v)_z after {steps} steps: liggghts {l_lig:.4e}, mixdem kernel {l_mix:.4e} m²/s"
    );
    assert!(
        l_lig > 0.0 && l_mix > 0.0,
        "liggghts {l_lig}, mixdem {l_mix}"
    );
    assert!(
        (l_lig / l_mix - 1.0).abs() < 0.05,
        "liggghts {l_lig}, mixdem {l_mix}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
#[ignore = "needs liggghts on PATH: apt-get install -y liggghts, then run with --ignored"]
fn liggghts_runs_the_export() {
    let (n, layers, d) = (8, 5, 0.01);
    let m = box_model(n, layers, d);
    let dir = scratch("run");
    let r = export_liggghts(&m, 5e-5, 2000, 500, &dir).unwrap();
    if run_liggghts(&dir).is_none() {
        return;
    }
    let frame = read_liggghts_dump(&r.dump_dir.join("dump.2000.txt")).unwrap();
    assert_eq!(frame.step, 2000);
    assert_eq!(frame.ids, (1..=(n * n * layers) as u64).collect::<Vec<_>>());
    let side = n as f64 * 1.2 * d;
    let tol = 0.1 * d; // Hertz overlaps of a settling bed are far below this
    for (x, rad) in frame.x.iter().zip(&frame.radius) {
        assert!(x[0] > rad - tol && x[0] < side - rad + tol, "{x:?}");
        assert!(x[1] > rad - tol && x[1] < side - rad + tol, "{x:?}");
        assert!(x[2] > rad - tol && x[2] < 0.2, "{x:?}");
    }
    // the same scene run by mixdem's kernel lands at about the same height
    let mut sim = crate::run::Simulation::new(
        &m,
        crate::run::driver::make_backend(crate::run::BackendKind::Kernel, &m, Some(1)),
        5e-5,
    );
    for _ in 0..2000 {
        sim.step();
    }
    let mean = |z: &mut dyn Iterator<Item = f64>| {
        let v: Vec<f64> = z.collect();
        v.iter().sum::<f64>() / v.len() as f64
    };
    let z_lig = mean(&mut frame.x.iter().map(|x| x[2]));
    let z_mix = mean(&mut sim.state.x.iter().map(|x| x.z));
    println!("mean z after 2000 steps: liggghts {z_lig:.5} m, mixdem kernel {z_mix:.5} m");
    assert!(
        (z_lig - z_mix).abs() < 0.5 * d,
        "liggghts {z_lig} vs mixdem {z_mix}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
