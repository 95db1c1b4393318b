//! Tests of the bed benchmark, and the ignored measurement that writes `speed.csv`:
//! `cargo test --release --lib bench::speed::tests::measure_bed_speed -- --ignored --nocapture`
//! (environment: `MIXDEM_BENCH_SETTLE`/`MIXDEM_BENCH_TIMED` steps, default in.bed's run
//! lines (200/400 without it: with LIGGGHTS, mixdem times only in.bed's counts), on both
//! backends; `MIXDEM_BENCH_THREADS`, default `1,2` (empty skips mixdem's rows);
//! `MIXDEM_BENCH_LIGGGHTS=0` skips LIGGGHTS;
//! `MIXDEM_IN_BED`, default `../shared/bench/liggghts/in.bed`; `MIXDEM_BENCH_CSV`, default
//! `target/bench/speed.csv`).

use super::*;

#[test]
fn bed_matches_in_bed() {
    let m = bed_model();
    assert_eq!(m.grains.len(), BED_GRAINS);
    let g = &m.grains;
    let (lo, hi) = g
        .position
        .iter()
        .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(*p), hi.max(*p))
        });
    assert!(
        (lo - Vec3::splat(0.0101)).abs().max_element() < 1e-15,
        "{lo}"
    );
    assert!(
        (hi - Vec3::new(19.0, 19.0, 39.0) * 0.0101)
            .abs()
            .max_element()
            < 1e-15,
        "{hi}"
    );
    assert!(g.radius.iter().all(|&r| r == 0.005));
    assert_eq!(m.walls.len(), 5);
    assert!(m.walls.iter().all(|w| w.material == 0));
    // it is the same scene LIGGGHTS gets: e.g. the export maps it onto in.bed's laws
    let dir = std::env::temp_dir().join(format!("mixdem_bed_export_{}", std::process::id()));
    let r = crate::export::export_liggghts(&m, BED_DT_S, 10, 10, &dir).unwrap();
    let input = std::fs::read_to_string(&r.input).unwrap();
    assert!(
        input.contains("pair_style gran model hertz tangential history\n"),
        "{input}"
    );
    assert!(input.contains("soft_particles yes"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn loop_lines_parse() {
    let log = "Setting up run ...\nLoop time of 1.25 on 1 procs for 4000 steps with 14079 atoms\n\n\
               Pair  time (%) = 1\nLoop time of 5.5 on 1 procs for 4000 steps with 14079 atoms, finish time Mon Dec 14 02:30:11 2026\n";
    let l = parse_loop_times(log);
    assert_eq!(l.len(), 2);
    assert_eq!(
        l[1],
        LoopTime {
            seconds: 5.5,
            procs: 1,
            steps: 4000,
            atoms: 14079
        }
    );
    assert!((l[1].us_per_particle_step() - 5.5 / (4000.0 * 14079.0) * 1e6).abs() < 1e-15);
    assert!(parse_loop_times("Loop time of x on 1 procs for 4000 steps with 1 atoms").is_empty());
}

#[test]
fn csv_columns() {
    let run = BenchRun {
        backend: BackendKind::Kernel,
        threads: Some(2),
        us_per_particle_step: 0.2,
        wall_s: 1.0,
        peak_rss_bytes_per_grain: Some(3000.4),
        peak_heap_bytes_per_grain: Some(700.2),
    };
    let rows = [
        SpeedRow::from_run(&run, Some(0.1)),
        SpeedRow::from_run(
            &BenchRun {
                backend: BackendKind::Rapier,
                threads: None,
                peak_rss_bytes_per_grain: None,
                peak_heap_bytes_per_grain: None,
                ..run.clone()
            },
            None,
        ),
    ];
    let path = std::env::temp_dir()
        .join(format!("mixdem_speed_{}", std::process::id()))
        .join("bench/speed.csv");
    write_speed_csv(&rows, &path).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert_eq!(
        text,
        "backend,threads,us_per_particle_step,ratio_vs_liggghts,peak_bytes_per_grain,peak_heap_bytes_per_grain,runs\n\
         kernel,2,0.2000,2.000,3000,700,1\nrapier,,0.2000,,,,1\n"
    );
    let _ = std::fs::remove_dir_all(path.parent().and_then(Path::parent).unwrap());
    let e = write_speed_csv(&rows, Path::new("/proc/no/such/speed.csv")).unwrap_err();
    assert!(e.to_string().contains("/proc/no/such"), "{e}");
}

#[test]
fn medians_of_odd_and_even_counts() {
    assert_eq!(median([3.0, 1.0, 2.0].into_iter()), 2.0);
    assert_eq!(median([4.0, 1.0, 3.0, 2.0].into_iter()), 2.5);
    assert!(median(std::iter::empty()).is_nan());
}

/// Two rounds of a short plan give one row per backend and thread count, each the median
/// of two runs.
#[test]
fn rounds_give_one_median_row_per_configuration() {
    let plan = SpeedPlan {
        in_bed: None,
        backends: vec![BackendKind::Kernel],
        threads: vec![1],
        settle_steps: 1,
        timed_steps: 2,
        rounds: 2,
        ..SpeedPlan::default()
    };
    let mut lines = 0;
    let rows = measure_speed(&plan, |_| lines += 1).unwrap();
    assert_eq!(rows.len(), 1, "{rows:?}");
    assert_eq!(rows[0].runs, 2);
    assert_eq!(lines, 2, "one log line per run");
}

#[test]
fn a_short_timing_runs() {
    let mut m = bed_model();
    let keep = 361; // the bottom layer
    let g = &mut m.grains;
    g.radius.truncate(keep);
    g.material.truncate(keep);
    g.species.truncate(keep);
    g.position.truncate(keep);
    g.velocity.truncate(keep);
    g.angular_velocity.truncate(keep);
    g.rotation_locked.truncate(keep);
    g.clump.truncate(keep);
    let r = time_model(&m, BackendKind::Kernel, Some(1), 2, 5);
    assert!(r.us_per_particle_step > 0.0 && r.wall_s > 0.0, "{r:?}");
    if std::path::Path::new("/proc/self/status").exists() {
        assert!(r.peak_rss_bytes_per_grain.is_some_and(|b| b > 0.0), "{r:?}");
    }
}

fn env_u64(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

#[test]
#[ignore = "a measurement (about a minute on 2 cores, more with LIGGGHTS); run in release with --ignored --nocapture"]
fn measure_bed_speed() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let threads = std::env::var("MIXDEM_BENCH_THREADS").unwrap_or_else(|_| "1,2".into());
    let in_bed = std::env::var_os("MIXDEM_IN_BED").map_or_else(
        || root.join("../shared/bench/liggghts/in.bed"),
        PathBuf::from,
    );
    // LIGGGHTS times in.bed's steps, so mixdem does too
    let bed_runs = std::fs::read_to_string(&in_bed)
        .ok()
        .and_then(|t| crate::bench::in_bed::run_steps(&t))
        .unwrap_or((200, 400));
    let plan = SpeedPlan {
        scene: Scene::Bed,
        in_bed: (std::env::var("MIXDEM_BENCH_LIGGGHTS").as_deref() != Ok("0")).then_some(in_bed),
        backends: vec![BackendKind::Kernel, BackendKind::Rapier],
        threads: threads
            .split(',')
            .filter_map(|t| t.trim().parse().ok())
            .collect(),
        settle_steps: env_u64("MIXDEM_BENCH_SETTLE", bed_runs.0),
        timed_steps: env_u64("MIXDEM_BENCH_TIMED", bed_runs.1),
        rounds: env_u64("MIXDEM_BENCH_ROUNDS", 1) as usize,
        keep_dirs: false,
    };
    let csv = std::env::var_os("MIXDEM_BENCH_CSV")
        .map_or_else(|| root.join("target/bench/speed.csv"), PathBuf::from);
    println!("peak RSS reset per run: {}", reset_peak_rss());
    let rows = measure_speed(&plan, |l| println!("{l}")).unwrap();
    write_speed_csv(&rows, &csv).unwrap();
    println!(
        "wrote {csv:?}:\n{}",
        std::fs::read_to_string(&csv).unwrap_or_default()
    );
}
