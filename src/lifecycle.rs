//! The life of a `run` or `resume` in its output folder: the folder's lock, the signal
//! handlers that stop the run cleanly, and run.json's status when the run fails or
//! crashes (a panic: a bug in mixdem, exit 70).

use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The lock file in a run folder; it holds the pid, start time and command of the run
/// that holds it.
pub const LOCK_FILE: &str = ".lock";

/// Exit code of a panic: an internal bug (EX_SOFTWARE).
pub const EXIT_BUG: u8 = 70;

/// What the panic hook names: the scenario and the run folder, once known.
static CONTEXT: Mutex<(Option<PathBuf>, Option<PathBuf>)> = Mutex::new((None, None));

/// Take the lock of the run folder `dir` (created when `create`), held while the returned
/// file is open. Err: the message naming the run that holds it, or why it cannot be taken.
pub fn lock(dir: &Path, create: bool) -> Result<File, String> {
    if create {
        std::fs::create_dir_all(dir)
            .map_err(|e| mixdem::output::OutputError::new(dir, e).to_string())?;
    }
    let path = dir.join(LOCK_FILE);
    let mut f = OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(&path)
        .map_err(|e| format!("cannot open the lock file {}: {e}", path.display()))?;
    match f.try_lock() {
        Ok(()) => {}
        Err(TryLockError::WouldBlock) => {
            let mut who = String::new();
            let _ = f.read_to_string(&mut who);
            let who = who.trim().replace('\n', ", ");
            let who = if who.is_empty() {
                "it is just starting".to_string()
            } else {
                who
            };
            return Err(format!(
                "{} is in use by another mixdem run ({who}): wait for it to end, stop it, or \
                 write into another folder",
                dir.display()
            ));
        }
        Err(TryLockError::Error(e)) => {
            return Err(format!("cannot lock {}: {e}", path.display()));
        }
    }
    let now = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let command: Vec<String> = std::env::args().collect();
    let text = format!(
        "pid {}\nstarted {}\ncommand {}\n",
        std::process::id(),
        utc(now),
        command.join(" ")
    );
    // the details are a courtesy to the next run: the lock holds without them
    let _ = f.set_len(0).and_then(|()| f.write_all(text.as_bytes()));
    Ok(f)
}

/// `secs` after 1970-01-01 as `YYYY-MM-DD HH:MM:SS UTC`.
fn utc(secs: u64) -> String {
    let (days, rest) = ((secs / 86_400) as i64, secs % 86_400);
    // civil date from the day count (H. Hinnant's algorithm)
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02} {:02}:{:02}:{:02} UTC",
        rest / 3600,
        rest % 3600 / 60,
        rest % 60
    )
}

/// Set run.json's `"status"` in `dir` (and `"error"` when given), keeping the rest as it
/// is. False when there is no run.json to change or it cannot be written.
pub fn set_status(dir: &Path, status: &str, error: Option<&str>) -> bool {
    let path = dir.join("run.json");
    let Ok(bytes) = std::fs::read(&path) else {
        return false;
    };
    let Ok(mut doc) = serde_json::from_slice::<serde_json::Value>(&bytes) else {
        return false;
    };
    let Some(obj) = doc.as_object_mut() else {
        return false;
    };
    obj.insert("status".into(), status.into());
    if let Some(e) = error {
        obj.insert("error".into(), e.into());
    }
    let text = serde_json::to_string_pretty(&doc).unwrap_or_default();
    mixdem::output::write_atomic(&path, text.as_bytes()).is_ok()
}

/// Name the scenario and the run folder in the panic hook's report (None: unchanged).
pub fn set_context(scenario: Option<&Path>, dir: Option<&Path>) {
    let mut c = CONTEXT.lock().unwrap_or_else(|p| p.into_inner());
    if let Some(s) = scenario {
        c.0 = Some(s.to_path_buf());
    }
    if let Some(d) = dir {
        c.1 = Some(d.to_path_buf());
    }
}

/// On a panic, in any thread (the rayon workers' included): one line on stderr saying it
/// is a bug in mixdem, with the version, the scenario and where it panicked; run.json's
/// status `crashed`; exit 70 at once (no unwinding into rayon, no abort).
pub fn on_panic() {
    std::panic::set_hook(Box::new(|info| {
        let msg = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "no message".into());
        let thread = std::thread::current();
        let at = info.location().map_or_else(String::new, |l| {
            format!(" at {}:{}:{}", l.file(), l.line(), l.column())
        });
        let at = format!(" in thread {}{at}", thread.name().unwrap_or("(unnamed)"));
        let (scenario, dir) = match CONTEXT.try_lock() {
            Ok(c) => c.clone(),
            Err(_) => (None, None),
        };
        let marked = dir
            .as_deref()
            .is_some_and(|d| set_status(d, "crashed", Some(&format!("panicked{at}: {msg}"))));
        let scenario =
            scenario.map_or_else(String::new, |s| format!(" while running {}", s.display()));
        let note = match (&dir, marked) {
            (Some(d), true) => format!("; {} says \"crashed\"", d.join("run.json").display()),
            _ => String::new(),
        };
        let line = format!(
            "error: this is a bug in mixdem {} (panicked{at}: {msg}){scenario}{note}; \
             please report it with the scenario",
            env!("CARGO_PKG_VERSION")
        );
        eprintln!("{}", line.replace('\n', " "));
        std::process::exit(i32::from(EXIT_BUG));
    }));
}

/// SIGINT and SIGTERM ask the run to stop at its next batch end (`run::stop`); a second
/// one ends the process at once (exit 128 + the signal, run.json `interrupted`; the files
/// written so far are whole, each written atomically).
pub fn catch_signals() -> std::io::Result<()> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM])?;
    std::thread::Builder::new()
        .name("mixdem-signals".into())
        .spawn(move || {
            for sig in signals.forever() {
                if mixdem::run::stop::requested().is_some() {
                    let dir = CONTEXT.try_lock().ok().and_then(|c| c.1.clone());
                    if let Some(d) = dir {
                        let why = "stopped at once by a second signal, between two outputs";
                        set_status(&d, "interrupted", Some(why));
                    }
                    eprintln!("error: stopped at once by a second signal");
                    std::process::exit(128 + sig);
                }
                mixdem::run::stop::request(sig);
            }
        })?;
    Ok(())
}

/// The exit code of a run stopped by `signal`: 130 for SIGINT, 143 for SIGTERM.
pub fn exit_code(signal: i32) -> u8 {
    u8::try_from(128 + signal).unwrap_or(1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn utc_dates() {
        assert_eq!(utc(0), "1970-01-01 00:00:00 UTC");
        assert_eq!(utc(951_782_400), "2000-02-29 00:00:00 UTC");
        assert_eq!(utc(1_700_000_000), "2023-11-14 22:13:20 UTC");
    }
}
