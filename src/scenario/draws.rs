//! Size and species draws of fill sources: size distributions, mass-to-number fractions,
//! exact-proportion labels and species rules, all from the crate's seeded generator.

use crate::math::{Rng, Vec3};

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

/// Number fractions from mass fractions of spheres of equal density: f_i ∝ m_i / d_i³
/// (computed with logarithms, so extreme diameter ratios cannot overflow).
pub(crate) fn mass_to_number_fractions(diameters: &[f64], mass_fractions: &[f64]) -> Vec<f64> {
    let logs: Vec<f64> = diameters
        .iter()
        .zip(mass_fractions)
        .map(|(d, m)| {
            if *m > 0.0 {
                m.ln() - 3.0 * d.ln()
            } else {
                f64::NEG_INFINITY
            }
        })
        .collect();
    let top = logs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let raw: Vec<f64> = logs.iter().map(|l| (l - top).exp()).collect();
    let total: f64 = raw.iter().sum();
    raw.iter().map(|f| f / total).collect()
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
