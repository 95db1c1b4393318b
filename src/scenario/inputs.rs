//! The files a scenario's model is built from: the scenario itself and the mesh files its
//! walls read (resolved like `load_path` does, relative to the scenario's folder).

use std::path::{Path, PathBuf};

/// The scenario at `path` first, then each mesh file its walls name, in order, each made
/// absolute where it can be (canonicalized). A scenario that cannot be read or parsed
/// gives only its own path.
pub fn input_files(path: &Path) -> Vec<PathBuf> {
    let abs = |p: &Path| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf());
    let mut files = vec![abs(path)];
    let Ok(text) = std::fs::read_to_string(path) else {
        return files;
    };
    let Ok(file) = super::parse_str(&text, path) else {
        return files;
    };
    let folder = path.parent().unwrap_or(Path::new(""));
    for w in &file.walls {
        if let Some(f) = w.mesh.as_ref().and_then(|m| m.file.as_ref()) {
            let p = abs(&folder.join(f));
            if !files.contains(&p) {
                files.push(p);
            }
        }
    }
    files
}
