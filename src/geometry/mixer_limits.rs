//! The ranges of the mixer generators' parameters, and the checks of parameters against
//! each other, made before a single vertex is allocated.
//!
//! - counts (`segments`, `lifters`, `spokes`) are whole numbers in a range;
//! - lengths are finite, positive (zero where a part may be absent) and at most
//!   [`MAX_LENGTH_M`];
//! - the parts fit the vessel (blades clear its wall, lifters fit side by side, ...);
//! - the mesh stays under [`MAX_TRIANGLES`] triangles.

use std::f64::consts::TAU;

use super::mixers::{GenerateError, Params};

/// Most triangles a generated mesh may have. The default mixers have a few hundred to a
/// few thousand; a million is a thousand times that, with facets far finer than any grain
/// (a 1 m drum of 100000 facets has 63 µm ones), and costs about 0.1 GB in memory and in
/// the backends' triangle grids, 0.25 GB as ASCII STL. Above it a generator is asked for
/// more than any run can use, usually by a typing slip (`--segments 1e9`).
pub const MAX_TRIANGLES: f64 = 1e6;
/// Most facets around an axis.
pub const MAX_SEGMENTS: f64 = 1e5;
/// Fewest facets around an axis (coarser is not round).
pub const MIN_SEGMENTS: f64 = 8.0;
/// Most lifter bars or ribbon spokes.
pub const MAX_BARS: f64 = 1000.0;
/// Most turns of a ribbon.
pub const MAX_TURNS: f64 = 100.0;
/// Largest length (m): a mixer larger than a kilometre is a unit slip.
pub const MAX_LENGTH_M: f64 = 1000.0;

/// The range of one parameter: (smallest, smallest allowed?, largest, whole number?).
fn range(param: &str) -> (f64, bool, f64, bool) {
    match param {
        "segments" => (MIN_SEGMENTS, true, MAX_SEGMENTS, true),
        "lifters" | "spokes" => (0.0, true, MAX_BARS, true),
        "turns" => (0.0, false, MAX_TURNS, false),
        "axis_fraction" => (0.0, false, 1.0, false),
        "angle_deg" => (0.0, false, 180.0, false),
        "orifice_radius_m" | "clearance_m" => (0.0, true, MAX_LENGTH_M, false),
        _ => (0.0, false, MAX_LENGTH_M, false),
    }
}

fn describe(lo: f64, lo_ok: bool, hi: f64, whole: bool) -> String {
    let what = if whole { "a whole number" } else { "a number" };
    let open = if lo_ok { "≥" } else { ">" };
    format!("must be {what} {open} {lo} and ≤ {hi}")
}

/// Every parameter of `p` in its range, the parts fitting the vessel, and the triangle
/// budget kept.
pub(super) fn check(p: &Params<'_>) -> Result<(), GenerateError> {
    for &(param, _, _) in p.kind.params {
        let v = p.get(param);
        let (lo, lo_ok, hi, whole) = range(param);
        let in_range = v.is_finite() && (v > lo || (lo_ok && v == lo)) && v <= hi;
        if !in_range || (whole && v.fract() != 0.0) {
            return Err(p.fail(param, &describe(lo, lo_ok, hi, whole)));
        }
    }
    fits(p)?;
    let (triangles, driver) = triangles(p);
    if triangles > MAX_TRIANGLES {
        return Err(p.fail(
            driver,
            &format!(
                "makes about {triangles:.0} triangles, above the limit of {MAX_TRIANGLES:.0}: \
                 make it smaller"
            ),
        ));
    }
    Ok(())
}

/// An upper bound on the triangles of `p`'s mesh (all parts), and the parameter that
/// drives it.
fn triangles(p: &Params<'_>) -> (f64, &'static str) {
    let n = |name| p.values.get(name).copied().unwrap_or(0.0);
    let s = n("segments");
    match p.kind.name {
        "drum" | "mill" => (6.0 * s + 12.0 * n("lifters"), "segments"),
        "double_cone" => (10.0 * s, "segments"),
        // two legs of two bands each, clipped (a clipped quad gives up to three)
        "v_blender" => (12.0 * s, "segments"),
        "tote" => (32.0, "side_m"),
        "flat_blade" => (4.0 * s + 24.0, "segments"),
        "ball" => (s * s, "segments"),
        "block" => (12.0, "size_x_m"),
        "rod" => (4.0 * s, "segments"),
        "ribbon" => {
            let steps = (s * n("turns")).ceil().max(8.0);
            let t = 6.0 * s + 8.0 * steps + 8.0 + 64.0 + 12.0 * n("spokes");
            (
                t,
                if n("turns") > 1.0 {
                    "turns"
                } else {
                    "segments"
                },
            )
        }
        _ => (4.0 * s, "segments"),
    }
}

/// The parts of `p` fit each other and the vessel (the checks the generators themselves
/// do not make).
fn fits(p: &Params<'_>) -> Result<(), GenerateError> {
    let g = |name| p.get(name);
    match p.kind.name {
        "drum" | "mill" if p.get("lifters") > 0.0 => {
            let (r, h, w, n) = (
                g("radius_m"),
                g("lifter_height_m"),
                g("lifter_width_m"),
                g("lifters"),
            );
            if h >= r {
                return Err(p.fail(
                    "lifter_height_m",
                    &format!("reaches the axis: make it smaller than radius_m = {r}"),
                ));
            }
            // the bar's inner corners stay inside the shell
            if (r - h).powi(2) + (0.5 * w).powi(2) >= r * r {
                let most = 2.0 * (r * r - (r - h).powi(2)).sqrt();
                return Err(p.fail(
                    "lifter_width_m",
                    &format!("sticks out of the shell (radius_m = {r}): make it below {most:.4} m"),
                ));
            }
            // side by side round the inner circle, without overlapping
            let fit = (TAU * (r - h) / w).floor();
            if n > fit {
                return Err(p.fail(
                    "lifters",
                    &format!(
                        "bars of lifter_width_m = {w} overlap: at most {fit} fit round the drum"
                    ),
                ));
            }
        }
        "v_blender" => {
            let (r, l, a) = (g("radius_m"), g("leg_m"), 0.5 * g("angle_deg").to_radians());
            // the two legs' open ends must not cut each other
            if r >= l * a.tan() {
                return Err(p.fail(
                    "radius_m",
                    &format!(
                        "is too wide for the legs: the ends of legs leg_m = {l} long at \
                         angle_deg = {} overlap; make it below {:.4} m",
                        g("angle_deg"),
                        l * a.tan()
                    ),
                ));
            }
        }
        "flat_blade" => {
            let (rv, rb, tb, rs) = (
                g("vessel_radius_m"),
                g("blade_radius_m"),
                g("blade_thickness_m"),
                g("shaft_radius_m"),
            );
            if rb < rv && rb.hypot(0.5 * tb) >= rv {
                return Err(p.fail(
                    "blade_thickness_m",
                    &format!(
                        "puts the blade's corners through the vessel wall (vessel_radius_m = {rv})"
                    ),
                ));
            }
            if rs >= rb {
                return Err(p.fail(
                    "shaft_radius_m",
                    &format!("is not below blade_radius_m = {rb}"),
                ));
            }
        }
        "ribbon" => {
            let (rv, rs) = (g("vessel_radius_m"), g("shaft_radius_m"));
            if rs >= rv {
                return Err(p.fail(
                    "shaft_radius_m",
                    &format!("is not below vessel_radius_m = {rv}"),
                ));
            }
        }
        _ => {}
    }
    Ok(())
}
