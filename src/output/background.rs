//! Whole-file outputs written on a thread of their own, so a run does not wait for the
//! disk (each file is still written atomically, fsync included, by [`write_atomic`]).

use std::path::PathBuf;
use std::sync::mpsc::{SyncSender, sync_channel};
use std::thread::JoinHandle;

use super::{OutputError, write_atomic};

/// Files waiting for the writer at most; a run that produces them faster than the disk
/// takes them waits, so memory stays bounded.
const QUEUE: usize = 4;

/// A writer thread for whole files.
pub struct BackgroundWriter {
    tx: Option<SyncSender<(PathBuf, Vec<u8>)>>,
    handle: Option<JoinHandle<Result<(), OutputError>>>,
}

impl BackgroundWriter {
    /// Start the writer thread.
    pub fn new() -> Self {
        let (tx, rx) = sync_channel::<(PathBuf, Vec<u8>)>(QUEUE);
        let handle = std::thread::Builder::new()
            .name("mixdem-writer".into())
            .spawn(move || {
                for (path, bytes) in rx {
                    write_atomic(&path, &bytes)?;
                }
                Ok(())
            });
        match handle {
            Ok(h) => BackgroundWriter {
                tx: Some(tx),
                handle: Some(h),
            },
            // no thread to be had: write in the caller's thread instead
            Err(_) => BackgroundWriter {
                tx: None,
                handle: None,
            },
        }
    }

    /// Queue `bytes` for `path`. Errs with the writer's error if an earlier file failed.
    pub fn write(&mut self, path: PathBuf, bytes: Vec<u8>) -> Result<(), OutputError> {
        let Some(tx) = &self.tx else {
            return write_atomic(&path, &bytes);
        };
        match tx.send((path, bytes)) {
            Ok(()) => Ok(()),
            // the writer stopped: it failed on an earlier file
            Err(e) => {
                self.tx = None;
                let (path, bytes) = e.0;
                match self.join() {
                    Err(err) => Err(err),
                    Ok(()) => write_atomic(&path, &bytes),
                }
            }
        }
    }

    /// Wait until every queued file is written; the first error if one failed.
    pub fn finish(mut self) -> Result<(), OutputError> {
        self.tx = None;
        self.join()
    }

    fn join(&mut self) -> Result<(), OutputError> {
        match self.handle.take().map(JoinHandle::join) {
            None | Some(Ok(Ok(()))) => Ok(()),
            Some(Ok(Err(e))) => Err(e),
            Some(Err(_)) => Err(OutputError::new(
                std::path::Path::new("(output writer)"),
                std::io::Error::other("the output writer thread panicked"),
            )),
        }
    }
}

impl Default for BackgroundWriter {
    fn default() -> Self {
        Self::new()
    }
}

impl Drop for BackgroundWriter {
    /// Files queued before an early return are still written.
    fn drop(&mut self) {
        self.tx = None;
        let _ = self.join();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_every_file_and_reports_a_failure() {
        let dir = std::env::temp_dir().join(format!("mixdem_bg_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut w = BackgroundWriter::new();
        for k in 0..10 {
            w.write(
                dir.join(format!("{k}.txt")),
                format!("file {k}").into_bytes(),
            )
            .unwrap();
        }
        w.finish().unwrap();
        for k in 0..10 {
            let text = std::fs::read_to_string(dir.join(format!("{k}.txt"))).unwrap();
            assert_eq!(text, format!("file {k}"));
        }
        let mut w = BackgroundWriter::new();
        let bad = dir.join("no/such/folder/x.txt");
        // the failure surfaces at a later write or at the end, naming the file
        let later = w
            .write(bad.clone(), b"x".to_vec())
            .and_then(|_| {
                (0..100).try_for_each(|k| w.write(dir.join(format!("late{k}.txt")), vec![]))
            })
            .err();
        let end = w.finish().err();
        let e = later.or(end).expect("the failure is reported");
        assert!(e.to_string().contains("no/such/folder"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
