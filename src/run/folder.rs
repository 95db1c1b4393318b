//! The files a run writes into its folder, and clearing them before a new run there, so
//! that no file of an older run passes for the new one's (an old frame past the new run's
//! last, or an old checkpoint that `resume` would go on from).

use std::path::Path;

use super::checkpoint;
use super::observe::TABLES;

/// Files of the run folder itself that a run writes.
fn top_files() -> Vec<String> {
    let mut v: Vec<String> = [
        "run.json",
        "summary.csv",
        checkpoint::FILE,
        checkpoint::UNSTABLE_FILE,
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    v.extend(TABLES.iter().map(|t| format!("{t}.csv")));
    v
}

/// Whether `name` in the sub-folder `sub` is a file a run writes there.
fn is_run_file(sub: &str, name: &str) -> bool {
    let name = name.strip_suffix(".part").unwrap_or(name);
    match sub {
        "particles" => name
            .strip_suffix(".csv")
            .is_some_and(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit())),
        "vtk" => {
            ((name.starts_with("particles_") || name.starts_with("walls_"))
                && name.ends_with(".vtp"))
                || name == "particles.pvd"
                || name == "walls.pvd"
        }
        "png" => {
            (name.starts_with("snapshot_") && name.ends_with(".png"))
                || ["lacey.png", "power.png", "kinetic_energy.png"].contains(&name)
        }
        _ => false,
    }
}

/// Remove every file an earlier run wrote into `dir` (run.json, summary.csv, the measures'
/// tables, checkpoint.bin, unstable.bin, particles/*.csv, vtk/*.vtp and *.pvd, the PNGs
/// of png/, and their `.part` leftovers). Other files, and links, are left alone. Returns the first
/// file that could not be removed.
pub fn clear(dir: &Path) -> Result<(), crate::output::OutputError> {
    // regular files only: a link in their place (to /dev/null, say) is the user's
    let gone = |p: &Path| match std::fs::symlink_metadata(p) {
        Ok(m) if m.is_file() => {
            std::fs::remove_file(p).map_err(|e| crate::output::OutputError::new(p, e))
        }
        _ => Ok(()),
    };
    for name in top_files() {
        gone(&dir.join(&name))?;
        gone(&dir.join(format!("{name}.part")))?;
    }
    for sub in ["particles", "vtk", "png"] {
        let Ok(entries) = std::fs::read_dir(dir.join(sub)) else {
            continue;
        };
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            if is_run_file(sub, &name) && e.file_type().is_ok_and(|t| t.is_file()) {
                gone(&e.path())?;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn run_files_are_told_from_others() {
        assert!(is_run_file("particles", "000047.csv"));
        assert!(is_run_file("particles", "000047.csv.part"));
        assert!(!is_run_file("particles", "notes.csv"));
        assert!(is_run_file("vtk", "walls_000003.vtp"));
        assert!(is_run_file("vtk", "particles.pvd"));
        assert!(!is_run_file("vtk", "mine.vtu"));
        assert!(is_run_file("png", "snapshot_0000.1000s.png"));
        assert!(is_run_file("png", "power.png"));
        assert!(!is_run_file("png", "photo.png"));
    }
}
