//! Profile the backends on a settled bed: `cargo run --release --example bed_profile -- kernel 1`.
use mixdem::experiments::build::{auto_dt, sim, small_bed};
use mixdem::run::BackendKind;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let backend = if args.get(1).map(String::as_str) == Some("rapier") {
        BackendKind::Rapier
    } else {
        BackendKind::Kernel
    };
    let threads = args.get(2).and_then(|t| t.parse().ok());
    let m = small_bed(20, 20, 0.01, 0.0, 3);
    let dt = auto_dt(&m, 0.2);
    let mut s = sim(&m, backend, dt, threads, None);
    for _ in 0..3000 {
        s.step();
    }
    let t = Instant::now();
    let steps = 1000;
    for _ in 0..steps {
        s.step();
    }
    let us = t.elapsed().as_secs_f64() * 1e6 / (steps as f64 * m.grains.len() as f64);
    println!(
        "{backend:?} threads={threads:?} grains={} contacts={} us/particle-step={us:.3}",
        m.grains.len(),
        s.stats().grain_contacts
    );
}
