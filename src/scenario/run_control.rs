//! Run section of a scenario (`run`): duration, time step, outputs, and the default expected
//! impact speed.

use crate::dynamics::timestep::DEFAULT_SAFETY;
use crate::math::Vec3;
use crate::model::{GrainSet, RunControl, TimeStepChoice, Wall, WallShape};

use super::ScenarioError;
use super::file::{DtChoice, RunSpec};
use super::validate::{Ctx, num};

/// The checked run control of `run`.
pub(crate) fn run_control(
    cx: &Ctx,
    run: &RunSpec,
    gravity: Vec3,
    grains: &GrainSet,
    walls: &[Wall],
) -> Result<RunControl, ScenarioError> {
    let duration_s = cx.positive("run.duration_s", run.duration_s, "the duration")?;
    let settle_s = cx.non_negative("run.settle_s", run.settle_s, "the settling time")?;
    let dt = match (run.dt_s, run.dt_safety) {
        (DtChoice::Fixed(_), Some(_)) => {
            return Err(cx.invalid(
                "run.dt_safety",
                "only applies when dt_s is \"auto\"",
                "remove dt_safety, or set dt_s to \"auto\"",
            ));
        }
        (DtChoice::Fixed(dt_s), None) => TimeStepChoice::Fixed {
            dt_s: cx.positive("run.dt_s", dt_s, "the time step")?,
        },
        (DtChoice::Auto(_), safety) => {
            let safety = safety.unwrap_or(DEFAULT_SAFETY);
            if !(safety > 0.0 && safety <= 1.0) {
                return Err(cx.invalid(
                    "run.dt_safety",
                    format!(
                        "= {} is out of range: the safety factor must be in (0, 1]",
                        num(safety)
                    ),
                    format!("use a value such as {DEFAULT_SAFETY}"),
                ));
            }
            TimeStepChoice::Auto { safety }
        }
    };
    let expected_speed_m_s = match run.expected_speed_m_s {
        Some(v) => cx.positive("run.expected_speed_m_s", v, "the expected speed")?,
        None => default_expected_speed(gravity, grains, walls),
    };
    let output_interval_s = match run.output_interval_s {
        Some(v) => cx.positive("run.output_interval_s", v, "the output interval")?,
        None => duration_s / 100.0,
    };
    Ok(RunControl {
        duration_s,
        settle_s,
        dt,
        expected_speed_m_s,
        output_interval_s,
        write_particles: run.particles,
        seed: run.seed,
        sink_below_z_m: match run.sink_below_z_m {
            Some(z) if !z.is_finite() => {
                return Err(cx.invalid(
                    "run.sink_below_z_m",
                    "is not a finite height",
                    "give the height in m below which grains leave, e.g. -0.1",
                ));
            }
            z => z,
        },
        max_overlap_over_d: match run.max_overlap_over_d {
            None => crate::run::guard::MAX_OVERLAP_OVER_D,
            Some(f) if f > 0.0 && f <= 0.5 => f,
            Some(f) => {
                return Err(cx.invalid(
                    "run.max_overlap_over_d",
                    format!("= {} is out of range (0, 0.5]", num(f)),
                    "leave it out (default 0.1), or give a fraction such as 0.2",
                ));
            }
        },
    })
}

/// max(√(v² + 2 |g| h), 0.1) with v the largest surface speed of a grain or a wall — see
/// `RunSpec::expected_speed_m_s`.
fn default_expected_speed(gravity: Vec3, grains: &GrainSet, walls: &[Wall]) -> f64 {
    let surface = (0..grains.len())
        .map(|i| {
            grains.velocity[i].length() + grains.angular_velocity[i].length() * grains.radius[i]
        })
        .fold(0.0, f64::max)
        .max(
            walls
                .iter()
                .map(|w| w.max_surface_speed())
                .filter(|v| v.is_finite())
                .fold(0.0, f64::max),
        );
    let g = gravity.length();
    let mut drop = 0.0;
    if g > 0.0 && !grains.is_empty() {
        let down = gravity / g;
        let depth: Vec<f64> = grains.position.iter().map(|p| p.dot(down)).collect();
        let top = depth.iter().copied().fold(f64::INFINITY, f64::min);
        let bottom = depth.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let d_max = 2.0 * grains.radius.iter().copied().fold(0.0, f64::max);
        let floor = walls
            .iter()
            .filter_map(|w| floor_depth(&w.shape, down))
            .fold(f64::NEG_INFINITY, f64::max);
        drop = (bottom - top + d_max).max(floor - top);
    }
    (surface * surface + 2.0 * g * drop).sqrt().max(0.1)
}

/// Depth along `down` of a wall grains can fall onto: a plane facing up, a cylinder bottom
/// with an upward axis, a mesh's lowest vertex.
fn floor_depth(shape: &WallShape, down: Vec3) -> Option<f64> {
    const UPRIGHT: f64 = 0.99;
    match shape {
        WallShape::Plane { point, normal } if normal.dot(-down) > UPRIGHT => Some(point.dot(down)),
        WallShape::Cylinder {
            base,
            axis,
            bottom: true,
            ..
        } if axis.dot(-down) > UPRIGHT => Some(base.dot(down)),
        WallShape::Mesh { mesh, .. } => mesh.vertices.iter().map(|v| v.dot(down)).reduce(f64::max),
        _ => None,
    }
}
