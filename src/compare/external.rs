//! Another kernel's output as one side of a comparison: particle CSVs in mixdem's columns
//! (`particles/NNNNNN.csv`, or `NNNNNN.csv` directly in the folder).

use std::path::{Path, PathBuf};

use crate::math::Vec3;

/// One frame of another kernel: positions and radii, sorted by grain id.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Frame {
    /// Grain ids.
    pub ids: Vec<u64>,
    /// Radii (m).
    pub radius: Vec<f64>,
    /// Positions (m).
    pub x: Vec<Vec3>,
    /// The file it was read from.
    pub path: PathBuf,
}

/// An external output could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ExternalError {
    /// Folder or file unreadable.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The path.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// No frames found.
    #[error(
        "no particle frames in {0}: expected mixdem particle CSVs (NNNNNN.csv, or particles/NNNNNN.csv) or LIGGGHTS dump files (dump*.txt)"
    )]
    Empty(PathBuf),
    /// A malformed LIGGGHTS dump file (the error names the file and line).
    #[error(transparent)]
    Dump(#[from] crate::export::ExportError),
    /// A malformed file.
    #[error("{path}:{line}: {problem}")]
    Format {
        /// The file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// What is wrong.
        problem: String,
    },
}

/// The frame files of `dir`, in order.
pub fn frame_files(dir: &Path) -> Result<Vec<PathBuf>, ExternalError> {
    let sub = dir.join("particles");
    let dir = if sub.is_dir() { sub } else { dir.to_path_buf() };
    let rd = std::fs::read_dir(&dir).map_err(|e| ExternalError::Io {
        path: dir.clone(),
        source: e,
    })?;
    let mut files: Vec<PathBuf> = rd
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "csv" || x == "txt"))
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(ExternalError::Empty(dir));
    }
    Ok(files)
}

/// Read a particle CSV with at least the columns `id, r_m, x_m, y_m, z_m`.
pub fn read_csv_frame(path: &Path) -> Result<Frame, ExternalError> {
    let text = std::fs::read_to_string(path).map_err(|e| ExternalError::Io {
        path: path.into(),
        source: e,
    })?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines
        .next()
        .unwrap_or("")
        .split(',')
        .map(str::trim)
        .collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or_else(|| ExternalError::Format {
                path: path.into(),
                line: 1,
                problem: format!("missing column {name} (need id, r_m, x_m, y_m, z_m)"),
            })
    };
    let cols = [
        col("id")?,
        col("r_m")?,
        col("x_m")?,
        col("y_m")?,
        col("z_m")?,
    ];
    let mut rows = Vec::new();
    for (k, line) in lines.enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split(',').collect();
        let num = |c: usize| -> Result<f64, ExternalError> {
            f.get(c)
                .and_then(|v| v.trim().parse::<f64>().ok())
                .filter(|v| v.is_finite())
                .ok_or_else(|| ExternalError::Format {
                    path: path.into(),
                    line: k + 2,
                    problem: format!("column {} is not a finite number", header[c]),
                })
        };
        let v = [
            num(cols[0])?,
            num(cols[1])?,
            num(cols[2])?,
            num(cols[3])?,
            num(cols[4])?,
        ];
        rows.push((v[0] as u64, v[1], Vec3::new(v[2], v[3], v[4])));
    }
    rows.sort_by_key(|r| r.0);
    Ok(Frame {
        path: path.to_path_buf(),
        ids: rows.iter().map(|r| r.0).collect(),
        radius: rows.iter().map(|r| r.1).collect(),
        x: rows.iter().map(|r| r.2).collect(),
    })
}

/// All frames of an external output folder, in time order: LIGGGHTS `dump*.txt` files
/// (`dump custom` with id, radius, x y z; ordered by their time step) or mixdem particle
/// CSVs (ordered by name).
pub fn load_frames(dir: &Path) -> Result<Vec<Frame>, ExternalError> {
    let files = frame_files(dir)?;
    let is_dump = |p: &PathBuf| {
        p.file_name()
            .is_some_and(|n| n.to_string_lossy().starts_with("dump"))
    };
    if files.iter().any(is_dump) {
        let mut frames = Vec::new();
        for f in files.iter().filter(|p| is_dump(p)) {
            let d = crate::export::read_liggghts_dump(f)?;
            let x = d.x.iter().map(|p| Vec3::from_array(*p)).collect();
            frames.push((
                d.step,
                Frame {
                    path: f.clone(),
                    ids: d.ids,
                    radius: d.radius,
                    x,
                },
            ));
        }
        frames.sort_by_key(|f| f.0);
        return Ok(frames.into_iter().map(|f| f.1).collect());
    }
    files.iter().map(|f| read_csv_frame(f)).collect()
}
