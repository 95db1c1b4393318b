//! A CSV table that grows by whole flushed rows and can be cut back to a checkpoint's
//! length and appended to (`summary.csv`, `walls.csv`, `mixing.csv`, ...).

use std::fs::File;
use std::io::{BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use super::OutputError;

/// `s` as one CSV field: quoted (inner quotes doubled) when it holds a comma, a quote or a
/// line break, so that a wall named "a, b" stays one column.
pub fn field(s: &str) -> std::borrow::Cow<'_, str> {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\"")).into()
    } else {
        s.into()
    }
}

/// Open the file of a stopped run for appending, cut back to its checkpoint's first
/// `bytes` bytes (an error if it is shorter: the checkpoint saw more of it).
pub fn reopen_cut(path: &Path, bytes: u64) -> Result<BufWriter<File>, OutputError> {
    let err = |e| OutputError::new(path, e);
    let f = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .open(path)
        .map_err(err)?;
    let len = f.metadata().map_err(err)?.len();
    if len < bytes {
        let short = std::io::Error::other(format!(
            "it has {len} bytes, fewer than the {bytes} its checkpoint saw"
        ));
        return Err(err(short));
    }
    f.set_len(bytes).map_err(err)?;
    let mut out = BufWriter::new(f);
    out.seek(SeekFrom::End(0)).map_err(err)?;
    Ok(out)
}

/// Appends rows to a CSV file.
pub struct Table {
    path: PathBuf,
    out: BufWriter<File>,
    len: u64,
}

impl Table {
    /// Create the file (replacing an old one) and write the `header` line.
    pub fn create(path: &Path, header: &str) -> Result<Self, OutputError> {
        let f = File::create(path).map_err(|e| OutputError::new(path, e))?;
        let mut w = Table {
            path: path.to_path_buf(),
            out: BufWriter::new(f),
            len: 0,
        };
        w.line(header)?;
        Ok(w)
    }

    /// Go on with the file of a stopped run: keep its first `bytes` bytes (the rows up to
    /// its checkpoint), drop the rest, and append from there.
    pub fn resume(path: &Path, bytes: u64) -> Result<Self, OutputError> {
        Ok(Table {
            path: path.to_path_buf(),
            out: reopen_cut(path, bytes)?,
            len: bytes,
        })
    }

    /// Bytes written so far (the header included).
    pub fn bytes(&self) -> u64 {
        self.len
    }

    /// Append one line (a newline is added) and flush it.
    pub fn line(&mut self, s: &str) -> Result<(), OutputError> {
        self.out
            .write_all(s.as_bytes())
            .and_then(|_| self.out.write_all(b"\n"))
            .and_then(|_| self.out.flush())
            .map_err(|e| OutputError::new(&self.path, e))?;
        self.len += s.len() as u64 + 1;
        Ok(())
    }
}
