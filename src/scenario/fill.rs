//! Grain positions of fill sources: simple cubic lattices and random sequential insertion
//! (sizes and species are drawn in `draws`, overlaps found with `grid`).

use crate::math::{Rng, Vec3};

pub(crate) use super::draws::{SizeDist, SpeciesRule, assign_species, mass_to_number_fractions};
use super::grid::CellGrid;
#[cfg(test)]
use super::{draws::exact_labels, grid::first_overlap};

/// Most grains a scenario may hold in total (memory and setup time stay reasonable).
pub const MAX_GRAINS: usize = 10_000_000;

/// Relative tolerance of overlap and fit tests: grains that exactly touch each other or a
/// boundary are accepted.
pub(crate) const TOUCH_TOL: f64 = 1e-9;

/// Solid fraction above which random insertion is hopeless (random close packing).
const RANDOM_MAX_FRACTION: f64 = 0.64;

/// Attempts per requested grain before random insertion gives up.
const ATTEMPTS_PER_GRAIN: u64 = 1000;

/// Attempts over which random insertion measures its acceptance rate.
const RATE_WINDOW: u64 = 20_000;

/// A validated fill region.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Region {
    /// Axis-aligned box, `min < max` on every axis.
    Cuboid { min: Vec3, max: Vec3 },
    /// Solid cylinder; `axis` is a unit vector.
    Cylinder {
        base: Vec3,
        axis: Vec3,
        radius: f64,
        height: f64,
    },
}

impl Region {
    /// A box holding the region.
    fn bounds(&self) -> (Vec3, Vec3) {
        match self {
            Region::Cuboid { min, max } => (*min, *max),
            Region::Cylinder {
                base,
                axis,
                radius,
                height,
            } => {
                let top = *base + *axis * *height;
                let reach = Vec3::splat(*radius);
                (base.min(top) - reach, base.max(top) + reach)
            }
        }
    }

    fn volume(&self) -> f64 {
        match self {
            Region::Cuboid { min, max } => (*max - *min).element_product(),
            Region::Cylinder { radius, height, .. } => {
                std::f64::consts::PI * radius * radius * height
            }
        }
    }
}

/// Why a fill could not be made.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum FillError {
    /// Not even one grain of this diameter fits in the region.
    NothingFits { diameter: f64 },
    /// A lattice without `count` would have more than [`MAX_GRAINS`] points.
    TooManyPoints,
    /// Fewer lattice points than the requested count.
    TooFewPoints { found: u64, wanted: usize },
    /// The requested grains would occupy this solid fraction of the region.
    TooDense { fraction: f64, wanted: usize },
    /// Random insertion ran out of attempts.
    CouldPlaceOnly { placed: usize, wanted: usize },
}

/// Number of lattice positions in `[0, length]` at `spacing`, with a margin at both ends.
fn points_along(length: f64, margin: f64, spacing: f64) -> u64 {
    let free = length - 2.0 * margin;
    if free < -TOUCH_TOL * spacing.max(margin) {
        0
    } else {
        ((free.max(0.0) / spacing + TOUCH_TOL).floor() as u64).saturating_add(1)
    }
}

/// Simple cubic lattice points whose spheres of radius `margin` lie inside `region`; z (or
/// the cylinder axis) outermost, then y, then x. With `count`, the first `count` points.
pub(crate) fn lattice(
    region: &Region,
    spacing: f64,
    margin: f64,
    count: Option<usize>,
) -> Result<Vec<Vec3>, FillError> {
    let points = match region {
        Region::Cuboid { min, max } => {
            let n = (*max - *min)
                .to_array()
                .map(|l| points_along(l, margin, spacing));
            n.iter().map(|&k| k as f64).product::<f64>()
        }
        Region::Cylinder { radius, height, .. } => {
            let layers = points_along(*height, margin, spacing);
            let rho = radius - margin;
            if rho < -TOUCH_TOL * spacing || layers == 0 {
                0.0
            } else {
                let half = disc_half(rho, spacing);
                if half > 100_000 {
                    // Over 3·10^10 points per layer: far more than MAX_GRAINS.
                    f64::INFINITY
                } else {
                    let per_layer: u64 = (-half..=half)
                        .map(|j| 2 * row_half(rho, spacing, j) as u64 + 1)
                        .sum();
                    layers as f64 * per_layer as f64
                }
            }
        }
    };
    if points < 1.0 {
        return Err(FillError::NothingFits {
            diameter: 2.0 * margin,
        });
    }
    let wanted = match count {
        Some(c) if (c as f64) > points => {
            return Err(FillError::TooFewPoints {
                found: points as u64,
                wanted: c,
            });
        }
        Some(c) => c,
        None if points > MAX_GRAINS as f64 => return Err(FillError::TooManyPoints),
        None => points as usize,
    };
    // Every row visited below holds at least one point, so the loops end after `wanted`
    // points even when the lattice is huge.
    let mut out = Vec::with_capacity(wanted);
    match region {
        Region::Cuboid { min, max } => {
            let n = (*max - *min)
                .to_array()
                .map(|l| points_along(l, margin, spacing));
            let start = *min + Vec3::splat(margin);
            'outer: for k in 0..n[2] {
                for j in 0..n[1] {
                    for i in 0..n[0] {
                        if out.len() == wanted {
                            break 'outer;
                        }
                        out.push(start + Vec3::new(i as f64, j as f64, k as f64) * spacing);
                    }
                }
            }
        }
        Region::Cylinder {
            base,
            axis,
            radius,
            height,
        } => {
            let (u, v) = axis.any_orthonormal_pair();
            let rho = radius - margin;
            let half = disc_half(rho, spacing);
            'layers: for k in 0..points_along(*height, margin, spacing) {
                let centre = *base + *axis * (margin + k as f64 * spacing);
                for j in -half..=half {
                    let w = row_half(rho, spacing, j);
                    for i in -w..=w {
                        if out.len() == wanted {
                            break 'layers;
                        }
                        out.push(centre + (u * i as f64 + v * j as f64) * spacing);
                    }
                }
            }
        }
    }
    Ok(out)
}

/// Largest |j| of a lattice row inside a disc of radius `rho`.
fn disc_half(rho: f64, spacing: f64) -> i64 {
    (rho.max(0.0) / spacing + TOUCH_TOL).floor() as i64
}

/// Largest |i| of a lattice point of row `j` inside a disc of radius `rho`.
fn row_half(rho: f64, spacing: f64, j: i64) -> i64 {
    let rho = rho.max(0.0);
    let y = j as f64 * spacing;
    let w = (rho * rho - y * y).max(0.0).sqrt();
    (w / spacing + TOUCH_TOL).floor() as i64
}

/// Random sequential insertion of spheres of the given diameters (insert in the given order,
/// largest first for best results), uniform in `region`, without overlaps and where
/// `blocked(centre, radius)` is false.
pub(crate) fn random(
    region: &Region,
    diameters: &[f64],
    rng: &mut Rng,
    blocked: &dyn Fn(Vec3, f64) -> bool,
) -> Result<Vec<Vec3>, FillError> {
    let wanted = diameters.len();
    let d_max = diameters.iter().copied().fold(0.0, f64::max);
    let solid: f64 = diameters.iter().map(|d| d.powi(3)).sum::<f64>() * std::f64::consts::PI / 6.0;
    let fraction = solid / region.volume();
    if fraction > RANDOM_MAX_FRACTION || !fraction.is_finite() {
        return Err(FillError::TooDense { fraction, wanted });
    }
    let radii: Vec<f64> = diameters.iter().map(|d| 0.5 * d).collect();
    let (lo, hi) = region.bounds();
    let mut grid = CellGrid::new(d_max, lo, hi);
    let mut positions: Vec<Vec3> = Vec::with_capacity(wanted);
    let mut budget = ATTEMPTS_PER_GRAIN.saturating_mul(wanted as u64);
    let frame = match region {
        Region::Cylinder { axis, .. } => axis.any_orthonormal_pair(),
        Region::Cuboid { .. } => (Vec3::X, Vec3::Y),
    };
    // Acceptance only falls as grains are added, so once the recent acceptance rate says
    // the remaining grains need more attempts than are left, insertion stops early.
    let (mut window_tries, mut window_hits) = (0u64, 0u64);
    for (k, &r) in radii.iter().enumerate() {
        loop {
            if budget == 0 {
                return Err(FillError::CouldPlaceOnly { placed: k, wanted });
            }
            budget -= 1;
            window_tries += 1;
            let p = sample_in(region, frame, r, rng)
                .ok_or(FillError::NothingFits { diameter: 2.0 * r })?;
            let free = !grid.any_overlap(p, r, &positions, &radii) && !blocked(p, r);
            if free {
                grid.insert(k as u32, p);
                positions.push(p);
                window_hits += 1;
            }
            if window_tries == RATE_WINDOW {
                let rate_upper = (window_hits + 3) as f64 / RATE_WINDOW as f64;
                let remaining = (wanted - positions.len()) as f64;
                if remaining / rate_upper > budget as f64 {
                    return Err(FillError::CouldPlaceOnly {
                        placed: positions.len(),
                        wanted,
                    });
                }
                (window_tries, window_hits) = (0, 0);
            }
            if free {
                break;
            }
        }
    }
    Ok(positions)
}

/// A uniform random centre for a sphere of radius `r` entirely inside `region`.
fn sample_in(region: &Region, (u, v): (Vec3, Vec3), r: f64, rng: &mut Rng) -> Option<Vec3> {
    let tol = TOUCH_TOL * r;
    match region {
        Region::Cuboid { min, max } => {
            let lo = *min + Vec3::splat(r);
            let hi = *max - Vec3::splat(r);
            if (hi - lo).min_element() < -tol {
                return None;
            }
            let hi = hi.max(lo);
            Some(Vec3::new(
                rng.range(lo.x, hi.x),
                rng.range(lo.y, hi.y),
                rng.range(lo.z, hi.z),
            ))
        }
        Region::Cylinder {
            base,
            axis,
            radius,
            height,
        } => {
            let rho_max = radius - r;
            let free = height - 2.0 * r;
            if rho_max < -tol || free < -tol {
                return None;
            }
            let t = r + free.max(0.0) * rng.uniform();
            let rho = rho_max.max(0.0) * rng.uniform().sqrt();
            let theta = std::f64::consts::TAU * rng.uniform();
            Some(*base + *axis * t + (u * theta.cos() + v * theta.sin()) * rho)
        }
    }
}

#[cfg(test)]
#[path = "fill_tests.rs"]
mod tests;
