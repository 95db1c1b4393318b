//! The bulk trends of cohesion (`experiments::cohesive_bulk`), printed:
//! `cargo run --release --example cohesive_bulk -- heap` (the shipped wet heap, dry and
//! wet) or `-- drum` (the shipped cohesive drum at Bo = 0, 1, 10), on the kernel backend.
//! `compare/cohesion/bulk.txt` holds a run of each.

use mixdem::experiments::cohesive_bulk::{drum_angle, heap};
use mixdem::run::BackendKind;

fn main() {
    let what = std::env::args().nth(1).unwrap_or_else(|| "heap".into());
    if what == "drum" {
        for bo in [0.0, 1.0, 10.0] {
            let t = std::time::Instant::now();
            let a = drum_angle(bo, BackendKind::Kernel);
            let s = t.elapsed().as_secs_f64();
            println!("drum Bo = {bo}: mean angle over the last second {a:.3} deg ({s:.0} s)");
        }
    } else {
        for wet in [false, true] {
            let t = std::time::Instant::now();
            let h = heap(wet, BackendKind::Kernel);
            let s = t.elapsed().as_secs_f64();
            println!(
                "heap {}: angle {:.3} deg, centre height {:.4} m, {} grains on the plate, \
                 {:.2e} J per grain at the end ({s:.0} s)",
                if wet { "wet" } else { "dry" },
                h.angle_deg,
                h.height_m,
                h.on_plate,
                h.ke_per_grain_j
            );
        }
    }
}
