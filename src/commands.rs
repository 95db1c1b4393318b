//! Handlers of the commands that run simulations and report how they ended.

use std::process::ExitCode;

use anyhow::Context;
use mixdem::experiments::validate;
use mixdem::run::{self, BackendKind, RunError};

/// Report how a run ended: exit 3 if the guard stopped it, 2 for a refused time step,
/// 130 or 143 if SIGINT or SIGTERM stopped it; a run that failed once started (an output
/// that could not be written) gets run.json status `failed` with its `error`.
pub fn finish(
    result: Result<run::RunReport, RunError>,
    model: &mixdem::model::Model,
    out_dir: &std::path::Path,
    quiet: bool,
    path: &std::path::Path,
) -> anyhow::Result<ExitCode> {
    match result {
        Ok(report) => {
            if let Some(bad) = &report.instability {
                eprintln!(
                    "error: run stopped at step {} (t = {:e} s): {}. Outputs so far are in {}",
                    bad.step,
                    bad.time_s,
                    bad.cause,
                    out_dir.display()
                );
                return Ok(ExitCode::from(3));
            }
            if let Some(sig) = report.interrupted_by {
                let ck = out_dir.join(run::checkpoint::FILE);
                let next = if ck.exists() {
                    format!("`mixdem resume {}` goes on", out_dir.display())
                } else {
                    "no checkpoint to resume from (give --checkpoint-every for one)".to_string()
                };
                let name = match sig {
                    2 => "SIGINT".to_string(),
                    15 => "SIGTERM".to_string(),
                    s => format!("signal {s}"),
                };
                eprintln!(
                    "{}: stopped by {name} at step {} (t = {} s); outputs so far are in \
                     {}; {next}",
                    model.name,
                    report.steps,
                    run::seconds(report.time_s),
                    out_dir.display()
                );
                return Ok(ExitCode::from(crate::lifecycle::exit_code(sig)));
            }
            if !quiet {
                eprintln!(
                    "{}: {}, {} steps of dt = {:e} s ({}), t = {} s in {:.1} s; outputs in {}",
                    model.name,
                    model.grains.describe(),
                    report.steps,
                    report.dt.dt_s,
                    report.dt.how,
                    run::seconds(report.time_s),
                    report.wall_s,
                    out_dir.display()
                );
            }
            Ok(ExitCode::SUCCESS)
        }
        Err(RunError::TimeStep(e)) => {
            eprintln!("error: {}: {e}", path.display());
            Ok(ExitCode::from(2))
        }
        Err(e) => {
            crate::lifecycle::set_status(out_dir, "failed", Some(&e.to_string()));
            Err(e).context("run failed")
        }
    }
}

/// `mixdem validate` (`silo`: with the silo case; no `backends`: both): the table on
/// stdout, validation.csv in `out`; exit 5 on a failure.
pub fn validate(
    quick: bool,
    silo: bool,
    backends: &[BackendKind],
    out: &std::path::Path,
) -> anyhow::Result<ExitCode> {
    let progress = |c: &validate::Check| {
        eprintln!(
            "{} {} {}: {}",
            c.case,
            c.backend.name(),
            c.quantity,
            if c.pass() { "pass" } else { "FAIL" }
        )
    };
    let both = [BackendKind::Kernel, BackendKind::Rapier];
    let backends = if backends.is_empty() { &both } else { backends };
    let mut rows = validate::suite(quick, backends, progress);
    if silo {
        rows.extend(validate::silo_suite(backends, progress));
    }
    print!("{}", validate::table(&rows));
    validate::write_csv(&rows, out)?;
    validate::write_png(&rows, out)?;
    let failed = rows.iter().filter(|c| !c.pass()).count();
    println!(
        "{} of {} checks pass; {} and validation.png",
        rows.len() - failed,
        rows.len(),
        out.join("validation.csv").display()
    );
    Ok(if failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(5)
    })
}

/// `mixdem compare`: the backends against each other, or one against another kernel's
/// frames in `against` (`external`: its looser tolerances); exit 4 if they disagree.
pub fn compare(
    model: &mixdem::model::Model,
    path: &std::path::Path,
    out_dir: std::path::PathBuf,
    against: Option<std::path::PathBuf>,
    external: bool,
    (duration, backend, threads): (Option<f64>, BackendKind, Option<usize>),
) -> anyhow::Result<ExitCode> {
    use mixdem::compare;
    let tol = if external {
        compare::Tolerances::against_external()
    } else {
        compare::Tolerances::default()
    };
    let result = match &against {
        None => compare::compare_backends(model, duration, tol, threads),
        Some(dir) => compare::external::load_frames(dir)
            .map_err(compare::CompareError::from)
            .and_then(|frames| {
                compare::compare_external(model, duration, tol, backend, threads, &frames)
            }),
    };
    let report = match result {
        Ok(r) => r,
        Err(
            e @ (compare::CompareError::External(_) | compare::CompareError::GrainCount { .. }),
        ) => {
            eprintln!("error: --against: {e}");
            return Ok(ExitCode::from(2));
        }
        Err(e) => {
            eprintln!("error: {}: {e}", path.display());
            return Ok(ExitCode::from(2));
        }
    };
    compare::write_report(&report, &out_dir).context("writing the comparison")?;
    compare::write_png(&report, &out_dir).context("writing compare.png")?;
    println!("{}\n  outputs in {}", report.verdict(), out_dir.display());
    Ok(if report.pass {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(4)
    })
}
