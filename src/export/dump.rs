//! Reading one LIGGGHTS (LAMMPS) `dump custom` text snapshot back into mixdem.

use std::path::Path;

use super::ExportError;

/// One snapshot of a `dump custom` file, rows sorted by atom id.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DumpFrame {
    /// Time step number (`ITEM: TIMESTEP`).
    pub step: u64,
    /// Atom ids, ascending (mixdem grain `i` was exported as id `i + 1`).
    pub ids: Vec<u64>,
    /// Radius (m), column `radius`.
    pub radius: Vec<f64>,
    /// Position (m), columns `x y z` (or the unwrapped/scaled-free `xu yu zu`).
    pub x: Vec<[f64; 3]>,
    /// Velocity (m/s), columns `vx vy vz`.
    pub v: Vec<[f64; 3]>,
}

/// Parse the `dump custom` text file at `path` (one snapshot: `ITEM: TIMESTEP`,
/// `ITEM: NUMBER OF ATOMS`, `ITEM: BOX BOUNDS`, `ITEM: ATOMS id ...`). Columns are found by
/// name; `id`, `radius`, `x y z` (or `xu yu zu`) and `vx vy vz` are needed, others are
/// ignored. Only the first snapshot is read if the file holds several.
pub fn read_liggghts_dump(path: &Path) -> Result<DumpFrame, ExportError> {
    let text = std::fs::read_to_string(path).map_err(|e| ExportError::io("read", path, e))?;
    parse_dump(&text, path)
}

/// Parse dump text; `path` only names the file in errors.
pub(crate) fn parse_dump(text: &str, path: &Path) -> Result<DumpFrame, ExportError> {
    let bad = |line: usize, what: String| ExportError::Dump {
        path: path.to_path_buf(),
        line,
        what,
    };
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim()));
    let mut next = |want: &str| -> Result<(usize, &str), ExportError> {
        lines
            .next()
            .ok_or_else(|| bad(0, format!("file ends before {want}")))
    };
    let mut step = None;
    let mut count = None;
    loop {
        let (n, l) = next("ITEM: ATOMS")?;
        if l.is_empty() {
            continue;
        }
        let item = l
            .strip_prefix("ITEM:")
            .ok_or_else(|| bad(n, format!("expected an `ITEM:` line, found {l:?}")))?
            .trim();
        if item == "TIMESTEP" {
            let (n, v) = next("the time step value")?;
            step = Some(
                v.parse::<u64>()
                    .map_err(|_| bad(n, format!("time step {v:?} is not an integer")))?,
            );
        } else if item == "NUMBER OF ATOMS" {
            let (n, v) = next("the atom count")?;
            count = Some((
                v.parse::<usize>()
                    .map_err(|_| bad(n, format!("atom count {v:?} is not an integer")))?,
                n,
            ));
        } else if item.starts_with("BOX BOUNDS") {
            for _ in 0..3 {
                next("the three box bound lines")?;
            }
        } else if let Some(cols) = item.strip_prefix("ATOMS") {
            let step = step.ok_or_else(|| bad(n, "no ITEM: TIMESTEP before ITEM: ATOMS".into()))?;
            let (count, count_line) = count
                .ok_or_else(|| bad(n, "no ITEM: NUMBER OF ATOMS before ITEM: ATOMS".into()))?;
            let names: Vec<&str> = cols.split_whitespace().collect();
            let col = |want: &'static str, alt: &str| -> Result<usize, ExportError> {
                names
                    .iter()
                    .position(|c| *c == want || *c == alt)
                    .ok_or_else(|| ExportError::DumpColumn {
                        path: path.to_path_buf(),
                        column: want,
                    })
            };
            let idx = [
                col("id", "id")?,
                col("radius", "radius")?,
                col("x", "xu")?,
                col("y", "yu")?,
                col("z", "zu")?,
                col("vx", "vx")?,
                col("vy", "vy")?,
                col("vz", "vz")?,
            ];
            // each row holds at least one character and one separator per column: a
            // count the file cannot hold is refused before anything is allocated for it
            let most = text.len() / (2 * names.len().max(1));
            if count > most {
                return Err(bad(
                    count_line,
                    format!(
                        "ITEM: NUMBER OF ATOMS declares {count} atoms, but the file ({} bytes) can hold                          at most {most} rows of {} columns",
                        text.len(),
                        names.len()
                    ),
                ));
            }
            let mut rows: Vec<(u64, f64, [f64; 3], [f64; 3])> = Vec::with_capacity(count);
            for k in 0..count {
                let (n, l) = next("the last atom row")
                    .map_err(|_| bad(0, format!("file ends after {k} of the {count} atom rows")))?;
                let f: Vec<&str> = l.split_whitespace().collect();
                if f.len() != names.len() {
                    return Err(bad(
                        n,
                        format!("{} values for {} columns", f.len(), names.len()),
                    ));
                }
                let num = |c: usize| -> Result<f64, ExportError> {
                    f[idx[c]].parse::<f64>().map_err(|_| {
                        bad(
                            n,
                            format!("{} = {:?} is not a number", names[idx[c]], f[idx[c]]),
                        )
                    })
                };
                let id = f[idx[0]]
                    .parse::<u64>()
                    .map_err(|_| bad(n, format!("id {:?} is not an integer", f[idx[0]])))?;
                rows.push((
                    id,
                    num(1)?,
                    [num(2)?, num(3)?, num(4)?],
                    [num(5)?, num(6)?, num(7)?],
                ));
            }
            rows.sort_by_key(|r| r.0);
            if let Some(w) = rows.windows(2).find(|w| w[0].0 == w[1].0) {
                return Err(bad(0, format!("atom id {} appears twice", w[0].0)));
            }
            return Ok(DumpFrame {
                step,
                ids: rows.iter().map(|r| r.0).collect(),
                radius: rows.iter().map(|r| r.1).collect(),
                x: rows.iter().map(|r| r.2).collect(),
                v: rows.iter().map(|r| r.3).collect(),
            });
        } else {
            return Err(bad(n, format!("unknown item {item:?}")));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SAMPLE: &str = "ITEM: TIMESTEP\n2000\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n\
        ITEM: ATOMS id type radius x y z vx vy vz omegax omegay omegaz\n\
        7 1 0.005 0.1 0.2 0.3 1 2 3 0 0 0\n\
        3 2 0.004 0.4 0.5 0.6 -1 -2 -3e-2 0 0 0\n";

    #[test]
    fn parses_and_sorts_by_id() {
        let f = parse_dump(SAMPLE, Path::new("d.txt")).unwrap();
        assert_eq!(f.step, 2000);
        assert_eq!(f.ids, vec![3, 7]);
        assert_eq!(f.radius, vec![0.004, 0.005]);
        assert_eq!(f.x[1], [0.1, 0.2, 0.3]);
        assert_eq!(f.v[0], [-1.0, -2.0, -0.03]);
    }

    #[test]
    fn columns_by_name() {
        let t = "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n\
            ITEM: ATOMS vz vy vx zu yu xu radius id\n3 2 1 0.3 0.2 0.1 0.01 1\n";
        let f = parse_dump(t, Path::new("d.txt")).unwrap();
        assert_eq!(
            (f.x[0], f.v[0], f.radius[0]),
            ([0.1, 0.2, 0.3], [1.0, 2.0, 3.0], 0.01)
        );
    }

    #[test]
    fn errors_name_file_and_line() {
        let p = Path::new("bad.txt");
        let e = parse_dump(&SAMPLE.replace("0.4 0.5", "0.4 x"), p).unwrap_err();
        assert!(matches!(e, ExportError::Dump { line: 11, .. }), "{e}");
        assert!(e.to_string().contains("bad.txt"), "{e}");
        let e = parse_dump(&SAMPLE.replace(" radius", ""), p).unwrap_err();
        assert!(
            matches!(
                e,
                ExportError::DumpColumn {
                    column: "radius",
                    ..
                }
            ),
            "{e}"
        );
        let e = parse_dump(&SAMPLE.replace("\n2\n", "\n3\n"), p).unwrap_err();
        assert!(e.to_string().contains("after 2 of the 3"), "{e}");
        assert!(parse_dump("", p).is_err());
        // a count the file cannot hold is refused before it is allocated
        let e = parse_dump(&SAMPLE.replace("\n2\n", "\n99999999999\n"), p).unwrap_err();
        assert!(matches!(e, ExportError::Dump { line: 4, .. }), "{e}");
        assert!(e.to_string().contains("declares 99999999999 atoms"), "{e}");
        assert!(
            parse_dump(&SAMPLE.replace("7 1", "3 1"), p)
                .unwrap_err()
                .to_string()
                .contains("twice")
        );
        assert!(matches!(
            read_liggghts_dump(Path::new("/no/such/dump")),
            Err(ExportError::Io { .. })
        ));
    }
}
