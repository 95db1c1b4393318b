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
        // ids are whole numbers (f64 holds them exactly below 2^53)
        if !(v[0] >= 0.0 && v[0].fract() == 0.0 && v[0] < 9.007_199_254_740_992e15) {
            return Err(ExternalError::Format {
                path: path.into(),
                line: k + 2,
                problem: format!("id {} is not a whole number 0 or more", v[0]),
            });
        }
        rows.push((v[0] as u64, v[1], Vec3::new(v[2], v[3], v[4]), k + 2));
    }
    rows.sort_by_key(|r| r.0);
    if let Some(w) = rows.windows(2).find(|w| w[0].0 == w[1].0) {
        return Err(ExternalError::Format {
            path: path.into(),
            line: w[1].3.max(w[0].3),
            problem: format!(
                "id {} appears twice (lines {} and {})",
                w[0].0,
                w[0].3.min(w[1].3),
                w[0].3.max(w[1].3)
            ),
        });
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(name: &str, body: &str) -> Result<Frame, ExternalError> {
        let dir = std::env::temp_dir().join(format!("mixdem-ext-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("000000.csv");
        std::fs::write(&p, format!("id,r_m,x_m,y_m,z_m\n{body}")).unwrap();
        let r = read_csv_frame(&p);
        let _ = std::fs::remove_dir_all(&dir);
        r
    }

    /// A particle CSV's ids are whole and unique: a fractional id was truncated into
    /// another grain's, and a repeated one paired two grains with one.
    #[test]
    fn ids_are_whole_and_unique() {
        let ok = frame("ok", "1,0.01,0,0,0\n0,0.01,1,0,0\n").unwrap();
        assert_eq!(ok.ids, vec![0, 1]);
        let e = frame("frac", "0,0.01,0,0,0\n1.5,0.01,1,0,0\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains(":3: id 1.5 is not a whole number"), "{e}");
        let e = frame("neg", "-1,0.01,0,0,0\n").unwrap_err().to_string();
        assert!(e.contains("id -1 is not a whole number"), "{e}");
        let e = frame("twice", "4,0.01,0,0,0\n2,0.01,1,0,0\n4,0.01,2,0,0\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("id 4 appears twice (lines 2 and 4)"), "{e}");
    }
}
