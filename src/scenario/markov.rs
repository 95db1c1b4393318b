//! The `measures.markov` section: the frame (a turning vessel that is not symmetric about
//! its axis turns the cells with it), cell size, lag and windows, checked.

use crate::geometry::symmetry::looks_the_same_in_turn;
use crate::measure::markov::{CELL_DIAMETERS, Frame};
use crate::model::{GrainSet, MarkovSpec, Motion, Wall, WallShape};

use super::ScenarioError;
use super::file_measures::MarkovFileSpec;
use super::validate::{Ctx, num, quoted_list};

type Result<T> = std::result::Result<T, ScenarioError>;

/// A vessel counts as symmetric about its axis when its mesh, turned about it, stays
/// within this fraction of its reach of itself (a 32-sided drum: 0.5%).
const SYMMETRY_TOL: f64 = 0.02;

/// The first turning wall: its index, whether it is a vessel whose flow only repeats
/// with its own turn, and its period at full speed (s).
///
/// Such a vessel is a turning mesh that is neither a body of revolution nor N-fold
/// symmetric for N ≥ 4 (`geometry::symmetry`), in a scene where no other wall stays
/// put: with a fixed wall (the vessel of an impeller, a ribbon's trough) the turning
/// mesh is an impeller, and the lab is the frame.
fn vessel(walls: &[Wall]) -> Option<(usize, bool, f64)> {
    let (k, point, axis, omega) = walls.iter().enumerate().find_map(|(k, w)| match w.motion {
        Some(Motion::Rotation {
            point,
            axis,
            omega_rad_s,
            ..
        }) if omega_rad_s != 0.0 => Some((k, point, axis, omega_rad_s)),
        _ => None,
    })?;
    let fixed_wall = walls.iter().any(|w| w.motion.is_none());
    let w = &walls[k];
    let lopsided = match &w.shape {
        WallShape::Mesh { mesh, .. } => {
            !fixed_wall
                && !looks_the_same_in_turn(mesh, point, axis, SYMMETRY_TOL * w.motion_reach())
        }
        _ => false,
    };
    Some((k, lopsided, 2.0 * std::f64::consts::PI / omega.abs()))
}

/// The section, checked, with its defaults; None when absent.
pub(crate) fn build(
    cx: &Ctx,
    spec: Option<&MarkovFileSpec>,
    grains: &GrainSet,
    walls: &[Wall],
) -> Result<Option<MarkovSpec>> {
    let Some(m) = spec else { return Ok(None) };
    let f = |k: &str| format!("measures.markov.{k}");
    let turning = vessel(walls);
    let frame = match m.frame.as_deref() {
        None => match turning {
            Some((_, true, _)) => Frame::Vessel,
            _ => Frame::Lab,
        },
        Some("lab") => Frame::Lab,
        Some("vessel") if turning.is_some() => Frame::Vessel,
        Some("vessel") => {
            return Err(cx.invalid(
                f("frame"),
                "= \"vessel\" but no wall turns (a rotation motion): there is no vessel frame",
                "use \"lab\", or give the vessel a rotation",
            ));
        }
        Some(other) => {
            return Err(cx.invalid(
                f("frame"),
                format!("= \"{other}\" is not a frame"),
                format!("use one of {}", quoted_list(&["lab", "vessel"])),
            ));
        }
    };
    let cell_m = match m.cell_m {
        Some(c) => cx.positive(&f("cell_m"), c, "the cell side")?,
        None => CELL_DIAMETERS * grains.mean_particle_diameter(),
    };
    let tau_s = match m.tau_s {
        Some(t) => Some(cx.positive(&f("tau_s"), t, "the lag")?),
        None => None,
    };
    let fit_window_s = match m.fit_window_s {
        Some([a, b]) => {
            cx.non_negative(
                &format!("{}[0]", f("fit_window_s")),
                a,
                "the window's start",
            )?;
            cx.positive(&format!("{}[1]", f("fit_window_s")), b, "the window's end")?;
            if b <= a {
                return Err(cx.invalid(
                    f("fit_window_s"),
                    format!("= [{}, {}] is empty", num(a), num(b)),
                    "give [from, to] with from < to (s)",
                ));
            }
            Some((a, b))
        }
        None => None,
    };
    let predict_until_s = match m.predict_until_s {
        Some(t) => Some(cx.positive(&f("predict_until_s"), t, "the prediction's end")?),
        None => None,
    };
    Ok(Some(MarkovSpec {
        frame,
        vessel: turning.map(|v| v.0),
        period_s: turning.map(|v| v.2),
        cell_m,
        tau_s,
        fit_window_s,
        predict_until_s,
        record: m.record.unwrap_or(true),
    }))
}
