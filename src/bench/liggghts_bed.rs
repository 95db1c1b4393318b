//! Timing LIGGGHTS itself on `in.bed`: running it in a scratch folder, reading its
//! `Loop time of ...` lines and sampling its peak RSS.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

use super::speed::peak_rss_bytes;

/// One `Loop time of T on P procs for S steps with N atoms` line of a LIGGGHTS log.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoopTime {
    /// T (s).
    pub seconds: f64,
    /// P.
    pub procs: u64,
    /// S.
    pub steps: u64,
    /// N.
    pub atoms: u64,
}

impl LoopTime {
    /// T/(S · N) in µs.
    pub fn us_per_particle_step(&self) -> f64 {
        self.seconds / (self.steps.max(1) as f64 * self.atoms.max(1) as f64) * 1e6
    }
}

/// Every `Loop time of ...` line of a LIGGGHTS (LAMMPS) log, in order.
pub fn parse_loop_times(log: &str) -> Vec<LoopTime> {
    log.lines()
        .filter_map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            match w.as_slice() {
                [
                    "Loop",
                    "time",
                    "of",
                    t,
                    "on",
                    p,
                    "procs",
                    "for",
                    s,
                    "steps",
                    "with",
                    n,
                    atoms,
                    ..,
                ] if atoms.trim_end_matches(',') == "atoms" => Some(LoopTime {
                    seconds: t.parse().ok()?,
                    procs: p.parse().ok()?,
                    steps: s.parse().ok()?,
                    atoms: n.parse().ok()?,
                }),
                _ => None,
            }
        })
        .collect()
}

/// What [`run_liggghts_bed_detailed`] measured.
#[derive(Clone, Debug, PartialEq)]
pub struct LiggghtsBed {
    /// The timed (second) run's loop line.
    pub timed: LoopTime,
    /// Its cost, µs per particle-step.
    pub us_per_particle_step: f64,
    /// Peak RSS of the LIGGGHTS process (bytes), sampled from `/proc/<pid>/status` every
    /// 50 ms while it ran; None if never read.
    pub peak_rss_bytes: Option<u64>,
    /// The folder it ran in, with `bed.log`: removed after the run unless kept.
    pub dir: PathBuf,
}

/// `liggghts` if it is on PATH.
pub fn liggghts_on_path() -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join("liggghts"))
        .find(|p| p.is_file())
}

/// Run LIGGGHTS on `in_bed` and return the cost of its timed run, µs per particle-step:
/// T/(4000 · 14079) · 1e6 from the SECOND `Loop time of T on 1 procs for 4000 steps with
/// 14079 atoms` line. None if `liggghts` is not on PATH.
pub fn run_liggghts_bed(in_bed: &Path) -> Option<Result<f64, String>> {
    run_liggghts_bed_detailed(in_bed, false).map(|r| r.map(|b| b.us_per_particle_step))
}

/// As [`run_liggghts_bed`], with the loop line, the peak RSS and the run folder: a fresh
/// folder under the temp dir holding a copy of `in_bed`, where
/// `stdbuf -oL liggghts -in in.bed > bed.log` runs (`stdbuf -oL` keeps the real error line
/// when LIGGGHTS aborts through MPI). The folder is removed when the run ends, failed or
/// not, unless `keep`.
pub fn run_liggghts_bed_detailed(in_bed: &Path, keep: bool) -> Option<Result<LiggghtsBed, String>> {
    liggghts_on_path()?;
    Some(liggghts_bed(in_bed, keep))
}

/// A scratch folder, removed when dropped unless kept.
pub(crate) struct Scratch {
    /// The folder.
    pub(crate) dir: PathBuf,
    keep: bool,
}

impl Scratch {
    /// A fresh folder `PREFIX_<pid>_<ns>` under the temp dir.
    pub(crate) fn new(prefix: &str, keep: bool) -> Result<Scratch, String> {
        let stamp = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos());
        let dir = std::env::temp_dir().join(format!("{prefix}_{}_{stamp}", std::process::id()));
        std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {dir:?}: {e}"))?;
        Ok(Scratch { dir, keep })
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        if !self.keep {
            let _ = std::fs::remove_dir_all(&self.dir);
        }
    }
}

fn liggghts_bed(in_bed: &Path, keep: bool) -> Result<LiggghtsBed, String> {
    let scratch = Scratch::new("mixdem_liggghts_bed", keep)?;
    let dir = scratch.dir.clone();
    let gone = if keep {
        ""
    } else {
        " (the folder is removed; --keep-temp keeps it)"
    };
    std::fs::copy(in_bed, dir.join("in.bed"))
        .map_err(|e| format!("cannot copy {in_bed:?} into {dir:?}: {e}; check the path"))?;
    let log_path = dir.join("bed.log");
    let log =
        std::fs::File::create(&log_path).map_err(|e| format!("cannot create {log_path:?}: {e}"))?;
    let mut child = Command::new("stdbuf")
        .args(["-oL", "liggghts", "-in", "in.bed"])
        .current_dir(&dir)
        .stdin(Stdio::null())
        .stdout(log)
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot start `stdbuf -oL liggghts -in in.bed` in {dir:?}: {e} (stdbuf is in coreutils)"))?;
    let mut peak = None;
    let status = loop {
        if let Some(hwm) = peak_rss_bytes(child.id()) {
            peak = Some(hwm);
        }
        match child.try_wait() {
            Ok(Some(s)) => break s,
            Ok(None) => std::thread::sleep(Duration::from_millis(50)),
            Err(e) => return Err(format!("waiting for liggghts failed: {e}")),
        }
    };
    let text =
        std::fs::read_to_string(&log_path).map_err(|e| format!("cannot read {log_path:?}: {e}"))?;
    let tail: String = text
        .lines()
        .rev()
        .take(15)
        .collect::<Vec<_>>()
        .into_iter()
        .rev()
        .collect::<Vec<_>>()
        .join("\n");
    if !status.success() {
        return Err(format!(
            "liggghts exited with {status} in {dir:?}{gone}; end of bed.log:\n{tail}"
        ));
    }
    let loops = parse_loop_times(&text);
    let timed = *loops.get(1).ok_or_else(|| {
        format!("bed.log in {dir:?}{gone} has {} `Loop time of` lines, the timed run is the second; end of log:\n{tail}", loops.len())
    })?;
    Ok(LiggghtsBed {
        timed,
        us_per_particle_step: timed.us_per_particle_step(),
        peak_rss_bytes: peak,
        dir,
    })
}
