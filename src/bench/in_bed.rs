//! `in.bed` read back: the parameters of the LIGGGHTS bed a `bench speed` run times,
//! checked against the built-in bed mixdem times ([`bed_model`](super::bed_model)), so
//! the ratio of their costs compares the same scene.

use super::speed::{BED_DT_S, BED_FILL_M, BED_SPACING_M, bed_model};
use crate::model::WallShape;

/// `../shared/bench/liggghts/in.bed`, the LIGGGHTS input [`bed_model`] was built from
/// (its first comment shortened).
pub const IN_BED: &str = "# settled bed benchmark\natom_style granular\natom_modify map array\n\
    boundary f f f\nnewton off\ncommunicate single vel yes\nunits si\nsoft_particles yes\n\
    region reg block 0 0.2 0 0.2 0 0.4 units box\ncreate_box 1 reg\nneighbor 0.002 bin\nneigh_modify delay 0\n\
    fix m1 all property/global youngsModulus peratomtype 2.16e6\n\
    fix m2 all property/global poissonsRatio peratomtype 0.3\n\
    fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5\n\
    fix m4 all property/global coefficientFriction peratomtypepair 1 0.5\n\
    pair_style gran model hertz tangential history\npair_coeff * *\ntimestep 5e-5\n\
    fix gravi all gravity 9.81 vector 0.0 0.0 -1.0\n\
    fix zw all wall/gran model hertz tangential history primitive type 1 zplane 0.0\n\
    fix xw1 all wall/gran model hertz tangential history primitive type 1 xplane 0.0\n\
    fix xw2 all wall/gran model hertz tangential history primitive type 1 xplane 0.2\n\
    fix yw1 all wall/gran model hertz tangential history primitive type 1 yplane 0.0\n\
    fix yw2 all wall/gran model hertz tangential history primitive type 1 yplane 0.2\n\
    lattice sc 0.0101\nregion fill block 0.006 0.194 0.006 0.194 0.006 0.394 units box\n\
    create_atoms 1 region fill\nset group all diameter 0.01 density 2500\n\
    fix integr all nve/sphere\nthermo 2000\nrun 4000\nrun 4000\n";

/// Commands that change how LIGGGHTS runs or reports, not the scene.
const NEUTRAL: &[&str] = &[
    "atom_style",
    "atom_modify",
    "boundary",
    "newton",
    "communicate",
    "units",
    "soft_particles",
    "hard_particles",
    "neighbor",
    "neigh_modify",
    "thermo",
    "thermo_style",
    "thermo_modify",
    "create_box",
    "pair_coeff",
    "processors",
    "log",
    "echo",
];

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

fn nums(words: &[&str]) -> Option<Vec<f64>> {
    words.iter().map(|w| w.parse().ok()).collect()
}

/// How the bed in `text` (an `in.bed`) differs from the built-in one timed for
/// `settle` + `timed` steps; empty when it is the same scene. Each difference names the
/// command, what the file has and what the built-in bed has.
pub fn differences(text: &str, settle: u64, timed: u64) -> Vec<String> {
    let m = bed_model();
    let mat = &m.materials[0];
    let mut want: Vec<(&str, Vec<f64>)> = vec![
        ("youngsModulus", vec![mat.young_pa]),
        ("poissonsRatio", vec![mat.poisson]),
        ("coefficientRestitution", vec![mat.restitution]),
        ("coefficientFriction", vec![mat.mu_static]),
        ("timestep", vec![BED_DT_S]),
        ("lattice sc", vec![BED_SPACING_M]),
        ("region fill block", BED_FILL_M.to_vec()),
        ("diameter", vec![2.0 * m.grains.radius[0]]),
        ("density", vec![mat.density_kg_m3]),
        ("gravity", m.gravity.to_array().to_vec()),
    ];
    let mut walls: Vec<String> = m
        .walls
        .iter()
        .filter_map(|w| match &w.shape {
            WallShape::Plane { point, normal } => {
                let k = normal.abs().max_position();
                Some(format!("{}plane {}", ["x", "y", "z"][k], point[k]))
            }
            _ => None,
        })
        .collect();
    let mut found: Vec<(String, Vec<f64>)> = Vec::new();
    let mut runs = Vec::new();
    let mut out = Vec::new();
    let mut file_walls = Vec::new();
    for (n, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        let w: Vec<&str> = line.split_whitespace().collect();
        let Some(&cmd) = w.first() else { continue };
        let at = format!("line {}", n + 1);
        let mut value = |key: &str, v: Option<Vec<f64>>| match v {
            Some(v) => found.push((key.to_string(), v)),
            None => out.push(format!("{at}: {key}: {line:?} is not understood")),
        };
        match (cmd, w.as_slice()) {
            _ if NEUTRAL.contains(&cmd) => {}
            ("run", [_, s]) => match s.parse::<u64>() {
                Ok(s) => runs.push(s),
                Err(_) => out.push(format!("{at}: run {s:?} is not a step count")),
            },
            ("timestep", [_, dt]) => value("timestep", nums(&[dt])),
            ("lattice", [_, "sc", a]) => value("lattice sc", nums(&[a])),
            ("region", [_, "fill", "block", b @ ..]) => {
                value("region fill block", nums(&b[..6.min(b.len())]))
            }
            ("region", [_, "reg", ..]) | ("create_atoms", [_, "1", "region", "fill"]) => {}
            ("set", [_, "group", "all", "diameter", d, "density", rho]) => {
                value("diameter", nums(&[d]));
                value("density", nums(&[rho]));
            }
            ("pair_style", [_, rest @ ..])
                if rest.join(" ") == "gran model hertz tangential history" => {}
            ("fix", [_, _, "all", "property/global", key, _, v @ ..]) => {
                value(key, v.last().and_then(|x| x.parse().ok()).map(|x| vec![x]))
            }
            ("fix", [_, _, "all", "gravity", g, "vector", x, y, z]) => {
                value(
                    "gravity",
                    nums(&[g, x, y, z]).map(|v| {
                        let len = (v[1] * v[1] + v[2] * v[2] + v[3] * v[3]).sqrt();
                        v[1..].iter().map(|c| v[0] * c / len).collect()
                    }),
                );
            }
            ("fix", [_, _, "all", "wall/gran", rest @ ..])
                if rest.starts_with(&[
                    "model",
                    "hertz",
                    "tangential",
                    "history",
                    "primitive",
                    "type",
                    "1",
                ]) =>
            {
                match rest.get(7..) {
                    Some([plane, v]) if plane.ends_with("plane") && v.parse::<f64>().is_ok() => {
                        file_walls.push(format!("{plane} {}", v.parse::<f64>().unwrap_or(0.0)))
                    }
                    _ => out.push(format!(
                        "{at}: a wall the built-in bed does not have: {line:?}"
                    )),
                }
            }
            ("fix", [_, "integr", "all", "nve/sphere"]) => {}
            _ => out.push(format!("{at}: {line:?} is not part of the built-in bed")),
        }
    }
    for (key, v) in want.drain(..) {
        match found.iter().find(|f| f.0 == key) {
            None => out.push(format!("no {key} (the built-in bed has {v:?})")),
            Some(f) if f.1.len() != v.len() || !f.1.iter().zip(&v).all(|(a, b)| close(*a, *b)) => {
                out.push(format!("{key} {:?}, the built-in bed has {v:?}", f.1))
            }
            Some(_) => {}
        }
    }
    walls.sort();
    file_walls.sort();
    if walls != file_walls {
        out.push(format!(
            "walls {file_walls:?}, the built-in bed has {walls:?}"
        ));
    }
    if runs != [settle, timed] {
        out.push(format!(
            "run lines {runs:?}, but mixdem settles {settle} and times {timed} steps \
             (--settle, --timed; leave them out to take in.bed's)"
        ));
    }
    out
}

/// The step counts of `in.bed`'s two `run` lines (settle, timed), if it has two.
pub fn run_steps(text: &str) -> Option<(u64, u64)> {
    let runs: Vec<u64> = text
        .lines()
        .filter_map(|l| {
            let w: Vec<&str> = l.split('#').next()?.split_whitespace().collect();
            match w.as_slice() {
                ["run", s] => s.parse().ok(),
                _ => None,
            }
        })
        .collect();
    match runs.as_slice() {
        [a, b] => Some((*a, *b)),
        _ => None,
    }
}

/// Why `bench speed` refused its plan or failed.
#[derive(Debug, thiserror::Error)]
pub enum SpeedError {
    /// A flag out of range (bad input).
    #[error("{0}")]
    Plan(String),
    /// `in.bed` could not be read (bad input).
    #[error("cannot read {path:?}: {source}")]
    Read {
        /// The file.
        path: std::path::PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// `in.bed` is another scene than the built-in bed mixdem times (bad input).
    #[error(
        "{path:?} is not the bed mixdem times, so the ratio would compare two scenes: {differences}; \
         give the in.bed mixdem's bed was built from, or --no-liggghts"
    )]
    BedDiffers {
        /// The file.
        path: std::path::PathBuf,
        /// What differs, `; `-separated.
        differences: String,
    },
    /// LIGGGHTS ran and failed.
    #[error("LIGGGHTS bed failed: {0}")]
    Liggghts(String),
}

impl SpeedError {
    /// The input was at fault (exit 2), not the run.
    pub fn is_bad_input(&self) -> bool {
        !matches!(self, SpeedError::Liggghts(_))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bed_in_bed_describes_is_the_built_in_one() {
        assert_eq!(differences(IN_BED, 4000, 4000), Vec::<String>::new());
        assert_eq!(run_steps(IN_BED), Some((4000, 4000)));
    }

    #[test]
    fn every_difference_is_named() {
        let d = |text: &str| differences(text, 4000, 4000).join("; ");
        let e = d(&IN_BED.replace("2.16e6", "5e7"));
        assert!(e.contains("youngsModulus [50000000.0]"), "{e}");
        let e = d(&IN_BED.replace("lattice sc 0.0101", "lattice sc 0.02"));
        assert!(e.contains("lattice sc [0.02]"), "{e}");
        let e = d(&IN_BED.replace("xplane 0.2", "xplane 0.3"));
        assert!(e.contains("walls"), "{e}");
        let e = d(&IN_BED.replace("0.0 0.0 -1.0", "1.0 0.0 0.0"));
        assert!(e.contains("gravity"), "{e}");
        let e = d(&IN_BED.replace("thermo 2000", "fix cohesion all cohesion/sjkr"));
        assert!(e.contains("is not part of the built-in bed"), "{e}");
        let e = d(&IN_BED.replace("density 2500", "density 1000"));
        assert!(e.contains("density [1000.0]"), "{e}");
        let e = differences(IN_BED, 100, 4000).join("; ");
        assert!(
            e.contains("run lines [4000, 4000], but mixdem settles 100"),
            "{e}"
        );
    }

    #[test]
    fn scratch_folders_go_unless_kept() {
        use super::super::liggghts_bed::Scratch;
        let s = Scratch::new("mixdem_scratch_test", false).unwrap();
        let dir = s.dir.clone();
        std::fs::write(dir.join("bed.log"), "x").unwrap();
        drop(s);
        assert!(!dir.exists());
        let s = Scratch::new("mixdem_scratch_test_kept", true).unwrap();
        let dir = s.dir.clone();
        drop(s);
        assert!(dir.is_dir());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn no_rounds_or_no_timed_steps_are_refused() {
        use super::super::speed::{SpeedPlan, check_plan};
        let plan = SpeedPlan {
            in_bed: None,
            rounds: 0,
            ..SpeedPlan::default()
        };
        let e = check_plan(&plan).unwrap_err();
        assert!(
            e.is_bad_input() && e.to_string().contains("--rounds 0"),
            "{e}"
        );
        let plan = SpeedPlan {
            in_bed: None,
            timed_steps: 0,
            ..SpeedPlan::default()
        };
        assert!(
            check_plan(&plan)
                .unwrap_err()
                .to_string()
                .contains("--timed 0")
        );
    }
}
