//! `mixdem sweep` and `mixdem collect`: prepare a study, run it here a few runs at a
//! time (each run its own `mixdem` process, so a failed run cannot take the others down),
//! and collect its table and plot.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitCode, Stdio};
use std::time::{Duration, Instant};

use anyhow::Context;
use mixdem::sweep::state::{self, RunState};
use mixdem::sweep::{Prepared, SweepError, collect, plot, prepare};

use crate::lifecycle;

/// Exit code of a study in which some run did not complete.
const SOME_RUN_FAILED: u8 = 3;

/// How a bad spec ends: exit 2 with the message; anything else is the machine's.
fn report(e: SweepError) -> anyhow::Result<ExitCode> {
    if e.is_bad_input() {
        eprintln!("error: {e}");
        Ok(ExitCode::from(2))
    } else {
        Err(e.into())
    }
}

/// `mixdem sweep SPEC --out DIR [--run [--jobs J] [--threads T]]`.
pub fn sweep(
    spec: &Path,
    out: &Path,
    run: bool,
    jobs: Option<usize>,
    threads: Option<usize>,
    quiet: bool,
) -> anyhow::Result<ExitCode> {
    let exe = std::env::current_exe().context("finding the mixdem executable")?;
    let study = match prepare(spec, out, &exe) {
        Ok(s) => s,
        Err(e) => return report(e),
    };
    // the folder as the job lines name it (prepare has made it)
    let dir = std::fs::canonicalize(out).unwrap_or_else(|_| out.to_path_buf());
    println!(
        "{}: {} runs prepared in {} (sweep.json, jobs.txt, slurm.sh)",
        spec.display(),
        study.runs.len(),
        dir.display()
    );
    if !run {
        println!(
            "run them with: mixdem sweep {} --out {} --run   (or: parallel -j N < {})",
            spec.display(),
            out.display(),
            dir.join("jobs.txt").display()
        );
        return Ok(ExitCode::SUCCESS);
    }
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let total = threads.unwrap_or(cores).max(1);
    let jobs = jobs.unwrap_or(1).max(1);
    let per_run = (total / jobs).max(1);
    lifecycle::catch_signals().context("installing the SIGINT and SIGTERM handlers")?;
    let code = run_all(&exe, &dir, &study, jobs, per_run, quiet)?;
    if code != ExitCode::from(lifecycle::exit_code(libc::SIGINT))
        && code != ExitCode::from(lifecycle::exit_code(libc::SIGTERM))
    {
        write_table(&dir)?;
    }
    Ok(code)
}

/// A running run.
struct Job {
    id: String,
    child: Child,
}

/// Start run `id` (fresh or resumed) as a child process, its output into its log.
fn start(
    exe: &Path,
    dir: &Path,
    id: &str,
    resume: bool,
    threads: usize,
    ck: Option<f64>,
) -> anyhow::Result<Child> {
    let run = Prepared::run_dir(dir, id);
    // appended to: a resumed run's log keeps the stopped attempt's
    let log = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(run.join("log.txt"))
        .with_context(|| format!("opening {}", run.join("log.txt").display()))?;
    let mut cmd = Command::new(exe);
    if resume {
        cmd.arg("resume").arg(&run);
    } else {
        cmd.arg("run")
            .arg(run.join("scenario.json"))
            .arg("--out")
            .arg(&run);
        if let Some(c) = ck {
            cmd.arg("--checkpoint-every").arg(c.to_string());
        }
    }
    cmd.args(["--quiet", "--threads", &threads.to_string()])
        .stdin(Stdio::null())
        .stdout(log.try_clone()?)
        .stderr(log);
    #[cfg(target_os = "linux")]
    {
        use std::os::unix::process::CommandExt;
        // SAFETY: prctl is async-signal-safe and touches no memory of the parent; it asks
        // the kernel to send SIGTERM to the run if this process dies (even by SIGKILL), so
        // a killed study leaves no run going on without it (the run then stops cleanly,
        // keeping its checkpoint)
        unsafe {
            cmd.pre_exec(|| {
                libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGTERM);
                Ok(())
            });
        }
    }
    cmd.spawn()
        .with_context(|| format!("starting {} for run {id}", exe.display()))
}

/// Run every run not completed yet, `jobs` at a time, with a bar over runs.
fn run_all(
    exe: &Path,
    dir: &Path,
    study: &Prepared,
    jobs: usize,
    threads: usize,
    quiet: bool,
) -> anyhow::Result<ExitCode> {
    let mut todo: Vec<(String, bool)> = Vec::new();
    let (mut done, mut ended) = (0u64, Vec::new());
    for r in &study.runs {
        match state::of(&Prepared::run_dir(dir, &r.id)) {
            RunState::Completed => done += 1,
            RunState::Ended(s) => ended.push(format!("{} ({s})", r.id)),
            RunState::Resumable => todo.push((r.id.clone(), true)),
            RunState::Fresh => todo.push((r.id.clone(), false)),
        }
    }
    let n = study.runs.len() as u64;
    let skipped = done + ended.len() as u64;
    if skipped > 0 {
        println!(
            "{skipped} of {n} runs already ended (skipped), {} to run",
            todo.len()
        );
    }
    let bar = if quiet {
        indicatif::ProgressBar::hidden()
    } else {
        indicatif::ProgressBar::new(n)
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{elapsed_precise} [{bar:30}] {pos}/{len} runs {msg}",
        )
        .expect("a valid template")
        .progress_chars("=> "),
    );
    bar.set_position(skipped);
    let started = Instant::now();
    let mut running: Vec<Job> = Vec::new();
    let mut queue = todo.into_iter();
    let mut stopped = None;
    loop {
        if stopped.is_none()
            && let Some(sig) = mixdem::run::stop::requested()
        {
            // pass the stop on: each run stops cleanly, keeping its checkpoint
            for j in &running {
                // SAFETY: kill with a live child's pid and a valid signal number
                unsafe {
                    libc::kill(j.child.id() as libc::pid_t, libc::SIGTERM);
                }
            }
            stopped = Some(sig);
        }
        while stopped.is_none() && running.len() < jobs {
            let Some((id, resume)) = queue.next() else {
                break;
            };
            let child = start(exe, dir, &id, resume, threads, study.checkpoint_every_s)?;
            running.push(Job { id, child });
        }
        if running.is_empty() {
            break;
        }
        let mut k = 0;
        while k < running.len() {
            if running[k].child.try_wait()?.is_some() {
                let j = running.swap_remove(k);
                match state::of(&Prepared::run_dir(dir, &j.id)) {
                    RunState::Completed => done += 1,
                    RunState::Ended(s) => ended.push(format!("{} ({s})", j.id)),
                    _ if stopped.is_some() => {}
                    _ => ended.push(format!("{} (did not finish: see its log.txt)", j.id)),
                }
                if stopped.is_none() {
                    bar.inc(1);
                }
            } else {
                k += 1;
            }
        }
        bar.set_message(format!(
            "{} running{}",
            running.len(),
            if ended.is_empty() {
                String::new()
            } else {
                format!(", {} failed", ended.len())
            }
        ));
        std::thread::sleep(Duration::from_millis(100));
    }
    bar.finish_and_clear();
    if let Some(sig) = stopped {
        eprintln!(
            "stopped: run the same command again to go on (completed runs are skipped, runs with a checkpoint resume)"
        );
        return Ok(ExitCode::from(lifecycle::exit_code(sig)));
    }
    println!(
        "{done} of {n} runs completed in {:.0} s{}",
        started.elapsed().as_secs_f64(),
        if ended.is_empty() {
            String::new()
        } else {
            format!("; not completed: {}", ended.join(", "))
        }
    );
    Ok(if ended.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(SOME_RUN_FAILED)
    })
}

/// Write `DIR/sweep.csv` and `DIR/sweep.png`.
fn write_table(dir: &Path) -> anyhow::Result<()> {
    let c = collect::collect(dir)?;
    let csv = dir.join("sweep.csv");
    mixdem::output::write_atomic(&csv, c.csv().as_bytes())?;
    let name = Prepared::read(dir)?
        .base
        .file_stem()
        .map_or(String::new(), |s| s.to_string_lossy().into_owned());
    plot::write(&c, &format!("sweep of {name}"), &dir.join("sweep.png"))?;
    println!(
        "wrote {} ({} runs) and {}",
        csv.display(),
        c.rows.len(),
        dir.join("sweep.png").display()
    );
    Ok(())
}

/// `mixdem collect DIR`.
pub fn collect_cmd(dir: &Path) -> anyhow::Result<ExitCode> {
    if !dir.join("sweep.json").exists() {
        eprintln!(
            "error: {}: no sweep.json (prepare the study with mixdem sweep SPEC --out {})",
            dir.display(),
            dir.display()
        );
        return Ok(ExitCode::from(2));
    }
    match write_table(dir) {
        Ok(()) => Ok(ExitCode::SUCCESS),
        Err(e) => match e.downcast::<SweepError>() {
            Ok(e) => report(e),
            Err(e) => Err(e),
        },
    }
}

/// The folder of a study given on the command line.
pub fn out_dir(out: Option<PathBuf>, spec: &Path) -> PathBuf {
    out.unwrap_or_else(|| {
        PathBuf::from("out").join(
            spec.file_stem()
                .map_or("sweep".into(), |s| s.to_string_lossy().into_owned()),
        )
    })
}
