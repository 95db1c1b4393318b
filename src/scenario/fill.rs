//! Grain creation for fill sources: simple cubic lattices, random sequential insertion,
//! size distributions, species rules, and the cell grid used for every overlap check.

use crate::math::{Rng, Vec3};

use super::grid::CellGrid;
#[cfg(test)]
use super::grid::first_overlap;

/// Most grains a scenario may hold in total (memory and setup time stay reasonable).
pub const MAX_GRAINS: usize = 10_000_000;

/// Relative tolerance of overlap and fit tests: grains that exactly touch each other or a
/// boundary are accepted.
pub(crate) const TOUCH_TOL: f64 = 1e-9;

/// Solid fraction above which random insertion is hopeless (random close packing).
const RANDOM_MAX_FRACTION: f64 = 0.64;

/// Attempts per requested grain before random insertion gives up.
const ATTEMPTS_PER_GRAIN: u64 = 1000;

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
    fn volume(&self) -> f64 {
        match self {
            Region::Cuboid { min, max } => (*max - *min).element_product(),
            Region::Cylinder { radius, height, .. } => {
                std::f64::consts::PI * radius * radius * height
            }
        }
    }
}

/// A validated size distribution (diameters, m).
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum SizeDist {
    /// One diameter.
    Mono(f64),
    /// Uniform by number in `[min, max]`.
    Uniform { min: f64, max: f64 },
    /// Diameters with number fractions summing to 1.
    Discrete {
        diameters: Vec<f64>,
        number_fractions: Vec<f64>,
    },
}

impl SizeDist {
    /// Largest diameter (m).
    pub(crate) fn max_diameter(&self) -> f64 {
        match self {
            SizeDist::Mono(d) => *d,
            SizeDist::Uniform { max, .. } => *max,
            SizeDist::Discrete {
                diameters,
                number_fractions,
            } => diameters
                .iter()
                .zip(number_fractions)
                .filter(|(_, f)| **f > 0.0)
                .map(|(d, _)| *d)
                .fold(0.0, f64::max),
        }
    }

    /// `n` diameters: drawn for a uniform law, exact shuffled counts for a discrete one.
    pub(crate) fn sample(&self, n: usize, rng: &mut Rng) -> Vec<f64> {
        match self {
            SizeDist::Mono(d) => vec![*d; n],
            SizeDist::Uniform { min, max } => (0..n).map(|_| rng.range(*min, *max)).collect(),
            SizeDist::Discrete {
                diameters,
                number_fractions,
            } => {
                let labels = exact_labels(number_fractions, n, rng);
                labels.into_iter().map(|k| diameters[k]).collect()
            }
        }
    }
}

/// Number fractions from mass fractions of spheres of equal density: f_i ∝ m_i / d_i³.
pub(crate) fn mass_to_number_fractions(diameters: &[f64], mass_fractions: &[f64]) -> Vec<f64> {
    let raw: Vec<f64> = diameters
        .iter()
        .zip(mass_fractions)
        .map(|(d, m)| m / d.powi(3))
        .collect();
    let total: f64 = raw.iter().sum();
    if total > 0.0 && total.is_finite() {
        raw.iter().map(|f| f / total).collect()
    } else {
        raw
    }
}

/// `n` labels `0..fractions.len()` in exact proportion (largest remainder), shuffled.
pub(crate) fn exact_labels(fractions: &[f64], n: usize, rng: &mut Rng) -> Vec<usize> {
    let total: f64 = fractions.iter().sum();
    let want: Vec<f64> = fractions.iter().map(|f| f / total * n as f64).collect();
    let mut counts: Vec<usize> = want.iter().map(|w| w.floor() as usize).collect();
    let mut order: Vec<usize> = (0..fractions.len()).collect();
    order.sort_by(|&a, &b| (want[b] - want[b].floor()).total_cmp(&(want[a] - want[a].floor())));
    let missing = n.saturating_sub(counts.iter().sum());
    for &k in order.iter().cycle().take(missing) {
        counts[k] += 1;
    }
    let mut labels: Vec<usize> = counts
        .iter()
        .enumerate()
        .flat_map(|(k, &c)| std::iter::repeat_n(k, c))
        .collect();
    labels.truncate(n);
    shuffle(&mut labels, rng);
    labels
}

/// Fisher–Yates shuffle with the crate's seeded generator.
pub(crate) fn shuffle<T>(items: &mut [T], rng: &mut Rng) {
    for i in (1..items.len()).rev() {
        let j = ((rng.uniform() * (i + 1) as f64) as usize).min(i);
        items.swap(i, j);
    }
}

/// A validated species rule.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum SpeciesRule {
    /// Every grain the same species.
    Fixed(u16),
    /// Species ids with fractions summing to 1 (exact counts, shuffled).
    Fractions(Vec<(u16, f64)>),
    /// By the centre coordinate along `axis`: `< at` → `below`, else `above`.
    Split {
        axis: usize,
        at: f64,
        below: u16,
        above: u16,
    },
}

/// The species of grains at `positions` under `rule`.
pub(crate) fn assign_species(rule: &SpeciesRule, positions: &[Vec3], rng: &mut Rng) -> Vec<u16> {
    match rule {
        SpeciesRule::Fixed(s) => vec![*s; positions.len()],
        SpeciesRule::Fractions(list) => {
            let fractions: Vec<f64> = list.iter().map(|(_, f)| *f).collect();
            exact_labels(&fractions, positions.len(), rng)
                .into_iter()
                .map(|k| list[k].0)
                .collect()
        }
        SpeciesRule::Split {
            axis,
            at,
            below,
            above,
        } => positions
            .iter()
            .map(|p| if p[*axis] < *at { *below } else { *above })
            .collect(),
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
        (free.max(0.0) / spacing + TOUCH_TOL).floor() as u64 + 1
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
/// largest first for best results), uniform in `region`, without overlaps.
pub(crate) fn random(
    region: &Region,
    diameters: &[f64],
    rng: &mut Rng,
) -> Result<Vec<Vec3>, FillError> {
    let wanted = diameters.len();
    let d_max = diameters.iter().copied().fold(0.0, f64::max);
    let solid: f64 = diameters.iter().map(|d| d.powi(3)).sum::<f64>() * std::f64::consts::PI / 6.0;
    let fraction = solid / region.volume();
    if fraction > RANDOM_MAX_FRACTION || !fraction.is_finite() {
        return Err(FillError::TooDense { fraction, wanted });
    }
    let radii: Vec<f64> = diameters.iter().map(|d| 0.5 * d).collect();
    let mut grid = CellGrid::new(d_max);
    let mut positions: Vec<Vec3> = Vec::with_capacity(wanted);
    let mut budget = ATTEMPTS_PER_GRAIN.saturating_mul(wanted as u64);
    let frame = match region {
        Region::Cylinder { axis, .. } => axis.any_orthonormal_pair(),
        Region::Cuboid { .. } => (Vec3::X, Vec3::Y),
    };
    for (k, &r) in radii.iter().enumerate() {
        loop {
            if budget == 0 {
                return Err(FillError::CouldPlaceOnly { placed: k, wanted });
            }
            budget -= 1;
            let p = sample_in(region, frame, r, rng)
                .ok_or(FillError::NothingFits { diameter: 2.0 * r })?;
            if grid.overlapping(p, r, &positions, &radii).is_none() {
                grid.insert(k as u32, p);
                positions.push(p);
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
