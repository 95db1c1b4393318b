//! Atomic file writes.

use std::io::Write;
use std::path::{Path, PathBuf};

/// An output file could not be written.
#[derive(Debug, thiserror::Error)]
#[error(
    "cannot write {path}: {source}. Check that the output folder exists, is writable and that the disk is not full"
)]
pub struct OutputError {
    /// The file.
    pub path: PathBuf,
    /// The cause.
    #[source]
    pub source: std::io::Error,
}

impl OutputError {
    /// Wrap an io error for `path`.
    pub fn new(path: &Path, source: std::io::Error) -> Self {
        OutputError {
            path: path.to_path_buf(),
            source,
        }
    }
}

/// Write `bytes` to `path` through `path.part`, fsync and rename: readers never see a
/// partial file, and a failure leaves no file that looks complete.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".part");
    let tmp = PathBuf::from(tmp);
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        OutputError::new(path, e)
    })
}
