//! The `mixdem` command line: scenario file in, CSV and JSON out.
//!
//! Exit codes: 0 ok, 1 an output could not be written, 2 bad input (scenario, mesh, or a
//! time step above the stability limit), 3 the run went unstable and was stopped, 70 a bug
//! in mixdem (a panic), 130 and 143 a run stopped by SIGINT and SIGTERM.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::{Parser, Subcommand, ValueEnum};
use mixdem::run::{self, BackendKind, RunError, RunOptions};
use mixdem::scenario;

mod commands;
mod lifecycle;
mod mesh_cmd;
mod silo;
use commands::finish;

/// Counts heap use, for the memory figures of `bench speed` (see `bench::alloc`).
#[global_allocator]
static ALLOC: mixdem::bench::alloc::CountingAlloc = mixdem::bench::alloc::CountingAlloc;

#[derive(Parser)]
#[command(
    name = "mixdem",
    version,
    about = "Soft-sphere DEM for granular mixing, on Rapier"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, ValueEnum)]
enum BackendArg {
    /// Rapier broad phase, our contact geometry and laws.
    Rapier,
    /// The in-house reference kernel (no Rapier): cell list with a Verlet skin, rayon.
    Kernel,
}

/// The scene of `bench speed`.
#[derive(Clone, Copy, Debug, ValueEnum)]
enum SceneArg {
    /// The bed of in.bed.
    Bed,
    /// The bed with a meshed blade.
    Blade,
}

impl From<BackendArg> for BackendKind {
    fn from(b: BackendArg) -> Self {
        match b {
            BackendArg::Rapier => BackendKind::Rapier,
            BackendArg::Kernel => BackendKind::Kernel,
        }
    }
}

#[derive(Subcommand)]
enum Command {
    /// Run a scenario and write run.json, summary.csv and particles/ into the output folder.
    Run {
        /// Scenario file (JSON).
        scenario: PathBuf,
        /// Output folder [default: out/<scenario name>].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Contact detection backend.
        #[arg(long, value_enum, default_value = "rapier")]
        backend: BackendArg,
        /// Simulated time to run (s) after the settle phase, replacing the scenario's
        /// run.duration_s: the run ends at t = run.settle_s + this.
        #[arg(long, conflicts_with = "steps")]
        duration: Option<f64>,
        /// Stop after this many steps, counted from t = 0 with the settle phase included
        /// (for a quick try of a scenario).
        #[arg(long, value_name = "N")]
        steps: Option<u64>,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
        /// Worker threads for the kernel backend [default: all cores].
        #[arg(long)]
        threads: Option<usize>,
        /// Run a fixed dt_s above the stability limit anyway (the guard still stops a run
        /// that blows up).
        #[arg(long)]
        allow_unstable: bool,
        /// Compute every law as the scenario states it, and rotation, even parts that can
        /// only give zero (the results are bit-identical; run.json lists what a pruned run
        /// skips).
        #[arg(long)]
        no_prune: bool,
        /// Write checkpoint.bin into the output folder every this many simulated seconds
        /// (for `mixdem resume`).
        #[arg(long, value_name = "S")]
        checkpoint_every: Option<f64>,
    },
    /// Go on with a stopped run from the checkpoint.bin in its output folder; the result is
    /// bit-identical to a run that was never stopped.
    Resume {
        /// The run's output folder.
        dir: PathBuf,
        /// Worker threads [default: all cores]; any count gives the same result.
        #[arg(long)]
        threads: Option<usize>,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
    },
    /// Run a scenario on both backends (or one backend against another kernel's output)
    /// and write compare.csv and compare.json with the verdict. Exit 4 if they disagree.
    Compare {
        /// Scenario file (JSON).
        scenario: PathBuf,
        /// Output folder [default: out/<scenario name>-compare].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Simulated time (s), replacing the scenario's run.duration_s.
        #[arg(long)]
        duration: Option<f64>,
        /// Compare against another kernel's particle CSVs (mixdem columns) in this folder,
        /// run on --backend.
        #[arg(long)]
        against: Option<PathBuf>,
        /// The mixdem backend compared with --against.
        #[arg(long, value_enum, default_value = "kernel")]
        backend: BackendArg,
        /// Worker threads for the kernel backend [default: all cores].
        #[arg(long)]
        threads: Option<usize>,
        /// Export the scenario to LIGGGHTS, run it (`liggghts` must be on PATH) and compare
        /// --backend against its dumps.
        #[arg(long, conflicts_with = "against")]
        liggghts: bool,
    },
    /// Write a generated mixer mesh as STL (one file per part: NAME_vessel.stl,
    /// NAME_impeller.stl when there are two). Without KIND, list the kinds and parameters.
    Mesh {
        /// drum, mill, double_cone, v_blender, tote, flat_blade, ribbon or silo.
        kind: Option<String>,
        /// The STL file to write (e.g. assets/drum.stl).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Parameters as --name value (e.g. --radius_m 0.1); `mixdem mesh` lists them.
        #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
        params: Vec<String>,
    },
    /// Write an equivalent input for another DEM code.
    Export {
        #[command(subcommand)]
        to: ExportCommand,
    },
    /// Run the validation suite (closed forms and published cases) on each backend:
    /// prints the table, writes validation.csv; exit 5 if a check fails.
    Validate {
        /// Fewer points per curve (what `cargo test` runs).
        #[arg(long)]
        quick: bool,
        /// Also the silo case (3 silo runs per backend: minutes each).
        #[arg(long)]
        silo: bool,
        /// Backends to validate (default: kernel and rapier).
        #[arg(long, value_enum, value_delimiter = ',')]
        backend: Vec<BackendArg>,
        /// Output folder.
        #[arg(long, default_value = "validation")]
        out: PathBuf,
    },
    /// Silo runs: steady discharge rates and Beverloo fits (k at C = 0.58; C and k free).
    Beverloo {
        /// Run folders of silo scenarios (summary.csv and run.json).
        #[arg(required = true)]
        runs: Vec<PathBuf>,
        /// Start of the steady window after the orifice opens (s).
        #[arg(long, default_value_t = 0.3)]
        after_open: f64,
        /// End of the steady window (s of simulated time; default: the run's end).
        #[arg(long, default_value_t = f64::INFINITY)]
        until: f64,
        /// Also write the table as CSV here.
        #[arg(long)]
        csv: Option<PathBuf>,
        /// Also write the plot (W against D0, k against friction) as PNG here.
        #[arg(long)]
        png: Option<PathBuf>,
    },
    /// Check a scenario without running it.
    Check {
        /// Scenario file (JSON).
        scenario: PathBuf,
    },
    /// Print the JSON Schema of scenario files (for editor completion).
    Schema,
    /// Benchmarks: run time against error, and speed against LIGGGHTS.
    Bench {
        #[command(subcommand)]
        which: BenchCommand,
    },
}

#[derive(Subcommand)]
enum ExportCommand {
    /// LIGGGHTS 3.8 input (in.mixdem, grains.data, meshes as ascii STL) for the subset it
    /// can express: Hertz/Hertz–Mindlin, axis-aligned planes, z cylinders, meshes.
    Liggghts {
        /// Scenario file (JSON).
        scenario: PathBuf,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
        /// Simulated time (s), replacing the scenario's run.duration_s.
        #[arg(long)]
        duration: Option<f64>,
    },
}

#[derive(Subcommand)]
enum BenchCommand {
    /// The settled-bed case of ../shared/bench/liggghts/in.bed on each backend (and
    /// LIGGGHTS when installed): prints one line per run and writes speed.csv.
    Speed {
        /// Kernel thread counts to time [default: 1 and 2].
        #[arg(long, value_delimiter = ',')]
        threads: Option<Vec<usize>>,
        /// Output folder.
        #[arg(long, default_value = "bench")]
        out: PathBuf,
        /// The LIGGGHTS input of the bed case.
        #[arg(long, default_value = "../shared/bench/liggghts/in.bed")]
        in_bed: PathBuf,
        /// Settling steps before timing [default: in.bed's first `run` line when LIGGGHTS
        /// runs, else 4000]; with LIGGGHTS it must match in.bed's.
        #[arg(long)]
        settle: Option<u64>,
        /// Timed steps [default: in.bed's second `run` line when LIGGGHTS runs, else
        /// 4000]; with LIGGGHTS it must match in.bed's.
        #[arg(long)]
        timed: Option<u64>,
        /// The scene: `bed` (in.bed, also run in LIGGGHTS) or `blade` (the bed with a
        /// meshed flat blade in its middle; mixdem only).
        #[arg(long, value_enum, default_value_t = SceneArg::Bed)]
        scene: SceneArg,
        /// Backends to time (default: kernel and rapier).
        #[arg(long, value_delimiter = ',')]
        backend: Option<Vec<BackendArg>>,
        /// Do not run LIGGGHTS.
        #[arg(long)]
        no_liggghts: bool,
        /// Rounds of the whole plan, interleaved; each line is the median of its rounds
        /// (this machine is shared and one run can be 30% off; 5 rounds take about 8
        /// minutes with LIGGGHTS).
        #[arg(long, default_value_t = 1)]
        rounds: usize,
        /// Keep LIGGGHTS's scratch folders (in the temp dir, with bed.log); they are
        /// removed otherwise.
        #[arg(long)]
        keep_temp: bool,
    },
    /// Sweep the accuracy knobs (dt, skin) over the reference cases on both backends and
    /// write accuracy.csv and accuracy.png.
    Accuracy {
        /// Output folder.
        #[arg(long, default_value = "bench")]
        out: PathBuf,
        /// A quick subset (impacts, oblique impact, incline; three dt values).
        #[arg(long)]
        quick: bool,
        /// Only redraw accuracy.png (into --out) from an existing accuracy.csv.
        #[arg(long)]
        replot: Option<PathBuf>,
    },
}

fn main() -> ExitCode {
    lifecycle::on_panic();
    match real_main() {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(1)
        }
    }
}

fn real_main() -> anyhow::Result<ExitCode> {
    let cli = Cli::parse();
    match cli.command {
        Command::Schema => {
            println!(
                "{}",
                serde_json::to_string_pretty(&scenario::json_schema())?
            );
            Ok(ExitCode::SUCCESS)
        }
        Command::Compare {
            scenario: path,
            out,
            duration,
            against,
            backend,
            threads,
            liggghts,
        } => {
            if let Err(e) = mixdem::compare::check_duration(duration) {
                eprintln!("error: {e}");
                return Ok(ExitCode::from(2));
            }
            let Some(model) = load(&path) else {
                return Ok(ExitCode::from(2));
            };
            let against = match (liggghts, against) {
                (true, _) => {
                    let out_dir = compare_dir(&out, &model);
                    match run_liggghts(&model, duration, &out_dir.join("liggghts")) {
                        Ok(dumps) => Some(dumps),
                        Err(e) if e.downcast_ref::<mixdem::compare::CompareError>().is_some() => {
                            eprintln!("error: {}: {e:#}", path.display());
                            return Ok(ExitCode::from(2));
                        }
                        Err(e) => return Err(e),
                    }
                }
                (false, a) => a,
            };
            let external = liggghts || against.is_some();
            let args = (duration, backend.into(), threads);
            commands::compare(
                &model,
                &path,
                compare_dir(&out, &model),
                against,
                external,
                args,
            )
        }
        Command::Mesh { kind, out, params } => {
            mesh_cmd::mesh(kind.as_deref(), out.as_deref(), &params)
        }
        Command::Export {
            to:
                ExportCommand::Liggghts {
                    scenario: path,
                    out,
                    duration,
                },
        } => {
            if let Err(e) = mixdem::compare::check_duration(duration) {
                eprintln!("error: {e}");
                return Ok(ExitCode::from(2));
            }
            let Some(model) = load(&path) else {
                return Ok(ExitCode::from(2));
            };
            match export_liggghts(&model, duration, &out) {
                Ok(report) => {
                    for n in &report.notes {
                        eprintln!("note: {n}");
                    }
                    println!(
                        "wrote {} (run it from {} with: liggghts -in in.mixdem)",
                        report.input.display(),
                        out.display()
                    );
                    Ok(ExitCode::SUCCESS)
                }
                Err(e) => {
                    eprintln!("error: {}: {e:#}", path.display());
                    Ok(ExitCode::from(2))
                }
            }
        }
        Command::Bench {
            which:
                BenchCommand::Speed {
                    threads,
                    out,
                    in_bed,
                    settle,
                    timed,
                    backend,
                    scene,
                    no_liggghts,
                    rounds,
                    keep_temp,
                },
        } => {
            // in.bed's run lines, where LIGGGHTS will time it
            let bed_runs = (!no_liggghts && matches!(scene, SceneArg::Bed))
                .then(|| std::fs::read_to_string(&in_bed).ok())
                .flatten()
                .and_then(|t| mixdem::bench::in_bed::run_steps(&t));
            let plan = mixdem::bench::SpeedPlan {
                scene: match scene {
                    SceneArg::Bed => mixdem::bench::Scene::Bed,
                    SceneArg::Blade => mixdem::bench::Scene::Blade,
                },
                in_bed: (!no_liggghts).then_some(in_bed),
                backends: backend.map_or_else(
                    || vec![BackendKind::Kernel, BackendKind::Rapier],
                    |b| b.into_iter().map(BackendKind::from).collect(),
                ),
                threads: threads.unwrap_or_else(|| vec![1, 2]),
                settle_steps: settle.or(bed_runs.map(|r| r.0)).unwrap_or(4000),
                timed_steps: timed.or(bed_runs.map(|r| r.1)).unwrap_or(4000),
                rounds,
                keep_dirs: keep_temp,
            };
            let rows = match mixdem::bench::measure_speed(&plan, |l| eprintln!("{l}")) {
                Ok(rows) => rows,
                Err(e) if e.is_bad_input() => {
                    eprintln!("error: {e}");
                    return Ok(ExitCode::from(2));
                }
                Err(e) => return Err(e.into()),
            };
            for r in &rows {
                let bytes = |b: Option<f64>| b.map_or("n/a".to_string(), |b| format!("{b:.0}"));
                println!(
                    "backend={} threads={} us_per_particle_step={:.4} ratio_vs_liggghts={} \
                     peak_heap_bytes_per_grain={} peak_rss_bytes_per_grain={} runs={}",
                    r.backend,
                    r.threads.map_or("all".to_string(), |t| t.to_string()),
                    r.us_per_particle_step,
                    r.ratio_vs_liggghts
                        .map_or("n/a".to_string(), |x| format!("{x:.3}")),
                    bytes(r.peak_heap_bytes_per_grain),
                    bytes(r.peak_bytes_per_grain),
                    r.runs
                );
            }
            std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
            mixdem::bench::write_speed_csv(&rows, &out.join("speed.csv"))?;
            println!("wrote {}", out.join("speed.csv").display());
            Ok(ExitCode::SUCCESS)
        }
        Command::Bench {
            which: BenchCommand::Accuracy { out, quick, replot },
        } => {
            use mixdem::experiments::accuracy;
            if let Some(csv) = replot {
                let rows = accuracy::read_csv(&csv).map_err(anyhow::Error::msg)?;
                std::fs::create_dir_all(&out)?;
                accuracy::write_png(&rows, &out).context("writing accuracy.png")?;
                println!("wrote {}", out.join("accuracy.png").display());
                return Ok(ExitCode::SUCCESS);
            }
            let sweep = if quick {
                accuracy::Sweep::quick()
            } else {
                accuracy::Sweep::full()
            };
            eprintln!(
                "case                          backend  dt/stable  skin/d   error      wall_s"
            );
            let rows = accuracy::run_sweep(&sweep, |r| {
                eprintln!(
                    "{:<30}{:<9}{:<11}{:<9}{:<11.3e}{:.2}{}",
                    r.case,
                    r.backend,
                    r.safety,
                    if r.skin_over_d.is_nan() {
                        "-".to_string()
                    } else {
                        r.skin_over_d.to_string()
                    },
                    r.error,
                    r.wall_s,
                    if r.default { "  (default)" } else { "" }
                )
            });
            accuracy::write_csv(&rows, &out).context("writing accuracy.csv")?;
            accuracy::write_png(&rows, &out).context("writing accuracy.png")?;
            println!(
                "wrote {} and {}",
                out.join("accuracy.csv").display(),
                out.join("accuracy.png").display()
            );
            Ok(ExitCode::SUCCESS)
        }
        Command::Validate {
            quick,
            silo,
            backend,
            out,
        } => {
            let backends: Vec<BackendKind> = backend.into_iter().map(Into::into).collect();
            commands::validate(quick, silo, &backends, &out)
        }
        Command::Beverloo {
            runs,
            after_open,
            until,
            csv,
            png,
        } => {
            if !(after_open.is_finite() && after_open >= 0.0) {
                eprintln!(
                    "error: --after-open {after_open}: give a finite number of seconds, 0 or more"
                );
                return Ok(ExitCode::from(2));
            }
            if until.is_nan() || until < 0.0 {
                eprintln!(
                    "error: --until {until}: give a number of seconds, 0 or more (leave it out \
                     for the run's end)"
                );
                return Ok(ExitCode::from(2));
            }
            silo::beverloo(&runs, (after_open, until), csv.as_deref(), png.as_deref())?;
            Ok(ExitCode::SUCCESS)
        }
        Command::Check { scenario: path } => match scenario::load_path(&path) {
            Ok(model) => {
                println!(
                    "{}: ok — {}, {} walls, {} materials",
                    path.display(),
                    model.grains.describe(),
                    model.walls.len(),
                    model.materials.len()
                );
                Ok(ExitCode::SUCCESS)
            }
            Err(e) => {
                eprintln!("error: {e}");
                Ok(ExitCode::from(2))
            }
        },
        Command::Run {
            scenario: path,
            out,
            backend,
            duration,
            steps,
            quiet,
            threads,
            allow_unstable,
            no_prune,
            checkpoint_every,
        } => {
            let Some(model) = load(&path) else {
                return Ok(ExitCode::from(2));
            };
            for (flag, v) in [
                ("--duration", duration),
                ("--checkpoint-every", checkpoint_every),
            ] {
                if let Some(d) = v
                    && !(d.is_finite() && d > 0.0)
                {
                    eprintln!("error: {flag} {d} must be a positive number of seconds");
                    return Ok(ExitCode::from(2));
                }
            }
            if steps == Some(0) {
                eprintln!("error: --steps 0: give at least one step");
                return Ok(ExitCode::from(2));
            }
            let out_dir =
                out.unwrap_or_else(|| PathBuf::from("out").join(scenario::slug(&model.name)));
            // the folder's lock, held to the end of the run
            let _lock = match lifecycle::lock(&out_dir, true) {
                Ok(f) => f,
                Err(e) => {
                    eprintln!("error: {e}");
                    return Ok(ExitCode::from(1));
                }
            };
            // stored absolute: `resume` and `beverloo` find it from any folder
            let path = std::fs::canonicalize(&path).unwrap_or(path);
            lifecycle::set_context(Some(&path), Some(&out_dir));
            start_signals()?;
            let opts = RunOptions {
                out_dir: out_dir.clone(),
                backend: backend.into(),
                threads,
                duration_s: duration,
                steps,
                allow_unstable,
                progress: !quiet,
                scenario_path: Some(path.clone()),
                prune: !no_prune,
                checkpoint_every_s: checkpoint_every,
            };
            finish(run::run(&model, &opts), &model, &out_dir, quiet, &path)
        }
        Command::Resume {
            dir,
            threads,
            quiet,
        } => {
            let _lock = match lifecycle::lock(&dir, false) {
                Ok(f) => f,
                Err(e) if dir.is_dir() => {
                    eprintln!("error: {e}");
                    return Ok(ExitCode::from(1));
                }
                Err(_) => {
                    eprintln!("error: {}: no such run folder", dir.display());
                    return Ok(ExitCode::from(2));
                }
            };
            lifecycle::set_context(None, Some(&dir));
            let ck = match run::Checkpoint::read(&dir.join(run::checkpoint::FILE)) {
                Ok(ck) => ck,
                Err(e) => {
                    eprintln!("error: {e}");
                    return Ok(ExitCode::from(2));
                }
            };
            let path = ck.settings.scenario.clone();
            lifecycle::set_context(Some(&path), None);
            if let Err(e) = ck.check_inputs() {
                eprintln!("error: {e}");
                return Ok(ExitCode::from(2));
            }
            let Some(model) = load(&path) else {
                return Ok(ExitCode::from(2));
            };
            start_signals()?;
            let result = run::resume(&model, ck, &dir, threads, !quiet);
            if let Err(RunError::Checkpoint(e)) = &result {
                eprintln!("error: {e}");
                return Ok(ExitCode::from(2));
            }
            finish(result, &model, &dir, quiet, &path)
        }
    }
}

/// Catch SIGINT and SIGTERM for the run that follows (see `lifecycle::catch_signals`).
fn start_signals() -> anyhow::Result<()> {
    lifecycle::catch_signals().context("installing the SIGINT and SIGTERM handlers")
}

/// Export `model` for LIGGGHTS into `dir` with the dt, steps and dump interval of its run.
fn export_liggghts(
    model: &mixdem::model::Model,
    duration: Option<f64>,
    dir: &std::path::Path,
) -> anyhow::Result<mixdem::export::ExportReport> {
    let laws = mixdem::contact::PairTable::new(model);
    let dt = run::timestep::choose(model, &laws, false)?.dt_s;
    let total = model.control.settle_s + duration.unwrap_or(model.control.duration_s);
    let steps = mixdem::compare::steps_for(total, dt)?;
    let every = ((model.control.output_interval_s / dt).round() as u64).max(1);
    Ok(mixdem::export::export_liggghts(
        model, dt, steps, every, dir,
    )?)
}

/// Export, run LIGGGHTS in `dir`, and return the folder of its dumps.
fn run_liggghts(
    model: &mixdem::model::Model,
    duration: Option<f64>,
    dir: &std::path::Path,
) -> anyhow::Result<PathBuf> {
    let report = export_liggghts(model, duration, dir)?;
    eprintln!("running LIGGGHTS in {} ...", dir.display());
    let log = std::fs::File::create(dir.join("log.txt"))?;
    let status = std::process::Command::new("stdbuf")
        .args(["-oL", "liggghts", "-in", "in.mixdem"])
        .current_dir(dir)
        .stdout(log.try_clone()?)
        .stderr(log)
        .status()
        .context("starting liggghts (install it with: apt-get install -y liggghts)")?;
    anyhow::ensure!(
        status.success(),
        "liggghts failed ({status}); see {}",
        dir.join("log.txt").display()
    );
    Ok(report.dump_dir)
}

/// Load and validate a scenario; on bad input print the error (exit code 2 follows).
fn compare_dir(out: &Option<PathBuf>, model: &mixdem::model::Model) -> PathBuf {
    out.clone().unwrap_or_else(|| {
        PathBuf::from("out").join(format!("{}-compare", scenario::slug(&model.name)))
    })
}

fn load(path: &std::path::Path) -> Option<mixdem::model::Model> {
    scenario::load_path(path)
        .map_err(|e| eprintln!("error: {e}"))
        .ok()
}
