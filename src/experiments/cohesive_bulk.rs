//! Bulk trends of cohesion, on the shipped scenarios (full validation suite):
//! - `scenarios/cohesive_drum.json` (1500 grains of 6 mm in a drum of 75 mm radius at
//!   20 rpm, Fr = 0.034) at granular Bond numbers Bo = F_c/(m g) of 0, 1 and 10, F_c =
//!   (3/2)π w R* the JKR pull-off force of two grains (w = 0, 0.392 and 3.92 J/m²): the
//!   bed's dynamic angle of repose (its mean over the last second, from the bed's centre
//!   of mass, `measure::drum`) rises with Bo;
//! - `scenarios/wet_heap.json` (1400 grains of 4.5–5 mm poured from a funnel onto a plate of
//!   10 d radius, the geometry of `repose.rs`) dry and wet (water bridges from 1% liquid):
//!   the heap's angle (`repose::measure`) is steeper wet.

use crate::contact::PairTable;
use crate::measure::drum::drum_state;
use crate::model::{Model, TimeStepChoice};
use crate::run::driver::make_backend;
use crate::run::{BackendKind, Simulation};

use super::repose::{Heap, measure};

/// The shipped cohesive drum.
pub const DRUM_SCENARIO: &str = include_str!("../../scenarios/cohesive_drum.json");
/// The shipped wet heap.
pub const HEAP_SCENARIO: &str = include_str!("../../scenarios/wet_heap.json");

/// The work of adhesion (J/m²) of the drum's grains for Bond number `bo`: F_c = (3/2)π w R*
/// with R* = R/2 for two grains of 6 mm, against their weight.
pub fn drum_work_of_adhesion(bo: f64) -> f64 {
    let r = 0.003;
    let m = 2500.0 * 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
    bo * m * 9.81 / (1.5 * std::f64::consts::PI * 0.5 * r)
}

fn load(text: &str, name: &str, edit: impl FnOnce(&mut serde_json::Value)) -> Model {
    let mut v: serde_json::Value = serde_json::from_str(text).expect("a shipped scenario");
    edit(&mut v);
    let path = std::path::PathBuf::from(format!("scenarios/{name}.json"));
    crate::scenario::load_str(&v.to_string(), &path).expect("a shipped scenario loads")
}

fn simulation(m: &Model, backend: BackendKind) -> Simulation {
    let laws = PairTable::new(m);
    let dt = match m.control.dt {
        TimeStepChoice::Auto { safety } => {
            safety * crate::dynamics::timestep::limits(m, &laws).min()
        }
        TimeStepChoice::Fixed { dt_s } => dt_s,
    };
    Simulation::new(m, make_backend(backend, m, None), dt)
}

/// The cohesive drum at Bond number `bo` (0: no cohesion): its mean dynamic angle of
/// repose (degrees) over the last second of the run, sampled every 0.02 s.
pub fn drum_angle(bo: f64, backend: BackendKind) -> f64 {
    let w = drum_work_of_adhesion(bo);
    let m = load(DRUM_SCENARIO, "cohesive_drum", |v| {
        v["materials"][0]["work_of_adhesion_j_m2"] = w.into();
        v["materials"][1]["work_of_adhesion_j_m2"] = w.into();
        if bo == 0.0 {
            v["contact"]["cohesion"]["law"] = "none".into();
        }
    });
    let axis = m.measures.axis.expect("the drum's axis");
    let end = m.control.settle_s + m.control.duration_s;
    // the drum's own turning speed once it turns (only the Froude number reads it)
    let omega = m.walls[0]
        .motion
        .as_ref()
        .map_or(0.0, |mo| mo.angular_velocity(end).length());
    let mut s = simulation(&m, backend);
    let (mut sum, mut n) = (0.0, 0usize);
    let mut next = end - 1.0;
    while s.state.time < end - 1e-9 {
        s.step();
        if s.state.time >= next - 1e-9 {
            next += 0.02;
            let st = &s.state;
            let present: Vec<bool> = st.removed.iter().map(|r| !r).collect();
            if let Some(d) = drum_state(&axis, omega, m.gravity, &st.x, &st.mass, &present) {
                sum += d.angle_deg;
                n += 1;
            }
        }
    }
    sum / n.max(1) as f64
}

/// The heap of the shipped wet heap, `wet` or dry (no bridges), measured at the end of
/// its run.
pub fn heap(wet: bool, backend: BackendKind) -> Heap {
    let m = load(HEAP_SCENARIO, "wet_heap", |v| {
        if !wet {
            v["contact"]["cohesion"]["law"] = "none".into();
            let mat = v["materials"][0].as_object_mut().expect("a material");
            for k in ["surface_tension_n_m", "liquid_fraction", "viscosity_pa_s"] {
                mat.remove(k);
            }
        }
    });
    let end = m.control.duration_s;
    let sink = m.control.sink_below_z_m.unwrap_or(f64::NEG_INFINITY);
    let mut s = simulation(&m, backend);
    let mut next = 0.0;
    while s.state.time < end - 1e-9 {
        s.step();
        if s.state.time >= next {
            next += 0.05;
            s.state.remove_below(sink);
        }
    }
    measure(&s.state)
}
