//! Mass properties of a rigid clump made of overlapping spheres: volume, centre of volume,
//! inertia tensor and principal frame of the *union* of the spheres, per unit density
//! (multiply by the density ρ for kg and kg m²). The naive sum of the spheres, which counts
//! every overlap twice or more, is never used where spheres overlap.
//!
//! # Method
//!
//! A sphere lying wholly inside another (|c_i − c_j| + r_i ≤ r_j) adds nothing to the union
//! and is dropped first (of two identical spheres, the later one).
//!
//! **No overlaps: exact.** If no two of the remaining spheres overlap
//! (|c_i − c_j| ≥ r_i + r_j for every pair, touching allowed), the union is the sum of solid
//! spheres:
//!
//! ```text
//! V_i = 4/3 π r_i³,   V = Σ V_i,   c = Σ V_i c_i / V,
//! I = Σ_i [ 2/5 V_i r_i² 𝟙 + V_i (|d_i|² 𝟙 − d_i d_iᵀ) ],   d_i = c_i − c
//! ```
//!
//! (own-centre inertia of a ball plus the parallel-axis theorem), and `rel_error` is 0.
//!
//! **Overlaps: quadrature converged to a tolerance.** Every moment is written as an integral
//! over lines parallel to z, `∫ f dV = ∬ g_f(x, y) dx dy`, `g_f(x, y) = ∫_{U(x,y)} f dz`, where
//! U(x, y) is the union of the spheres' chords on the line,
//! `[z_i − h_i, z_i + h_i]`, `h_i² = r_i² − (x − x_i)² − (y − y_i)²`. The chords are sorted and
//! merged into disjoint intervals [a_k, b_k], on which, exactly,
//!
//! ```text
//! m0 = Σ (b_k − a_k),   m1 = Σ (b_k² − a_k²)/2,   m2 = Σ (b_k³ − a_k³)/3,
//! ```
//!
//! and since x and y are constant on the line, exactly per line: `g_1 = m0`, `g_x = x m0`,
//! `g_y = y m0`, `g_z = m1`, `g_xx = x² m0`, `g_yy = y² m0`, `g_zz = m2`, `g_xy = x y m0`,
//! `g_xz = x m1`, `g_yz = y m1`. Only the 2D integral over (x, y) is numerical.
//!
//! The 2D rule is not the plain midpoint rule on a uniform grid (its error, about N⁻² but
//! oscillating with how the grid falls on the silhouettes, makes the change between two grids
//! an unreliable error estimate: on a 50 % dimer it underestimated the error threefold). Instead
//! the integrand is split where it is not smooth, which is known in closed form:
//!
//! - in x, at `x_i ± r_i` (a sphere enters the section x = const), at the x-extent
//!   `p_x ± ρ (1 − n_x²)^½` of each pair's intersection circle (centre p, radius ρ, normal n:
//!   two section circles start to cross) and at the x of each point where three sphere
//!   surfaces meet;
//! - in y, for each column x, at the silhouettes `y_i ± R_i`, `R_i² = r_i² − (x − x_i)²`, and
//!   at the y of the crossings of two section circles (where the order of chord ends changes).
//!
//! Between breakpoints the integrand is analytic; at one it behaves like s, s^½ or s^{3/2}
//! (s the distance to it). On each panel [a, b] the substitution
//! `x = a + (b − a)(3t² − 2t³)`, `dx = 6 (b − a) t (1 − t) dt` turns s^½ into a function
//! analytic in t, and the n-point Gauss–Legendre rule in t ∈ [0, 1] is applied: a product rule
//! with n nodes on every x-panel and n on every y-panel of each column. Breakpoints only
//! affect how fast the rule converges, never what it converges to.
//!
//! n starts at 4 and doubles (up to [`MAX_NODES`]) until the change between successive n,
//!
//! ```text
//! ε = max( |ΔV| / V,  max_ab |ΔI_ab| / max_ab |I_ab|,  |Δc| / (tr I / V)^½ ),
//! ```
//!
//! is below the tolerance; `rel_error` is that last ε. The rule converges much faster than
//! geometrically in n, so the accepted (finer) result is far more accurate than ε: the
//! estimate is conservative (the tests compare it with exact dimers).
//!
//! The quadrature works in coordinates relative to a reference point o (the centre of the
//! bounding box) and in units of the largest radius, so its numbers are of order one whatever
//! the clump's size. Second moments are accumulated about o,
//! `S_ab = ∫ (x − o)_a (x − o)_b dV`; about the centre, `C_ab = S_ab − V c_a c_b` (c relative
//! to o) and `I = tr(C) 𝟙 − C`.
//!
//! **Principal frame.** Symmetric eigen-decomposition of I (nalgebra), eigenvalues sorted
//! ascending; the eigenvectors, as columns in that order, are re-orthonormalised and the third
//! is taken as the cross product of the first two, so the frame is a right-handed rotation, then turned into a unit
//! quaternion. Equal moments leave the axes arbitrary within their eigenspace.

use glam::DMat3;
use nalgebra::{Matrix3, SymmetricEigen};

use crate::math::{Quat, Vec3};

/// Mass properties of a union of spheres per unit density (multiply by ρ for kg, kg m²).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct UnionMass {
    /// Volume of the union (m³; mass in kg is ρ times this).
    pub volume_m3: f64,
    /// centre of volume in the frame the spheres were given in (m)
    pub centre_m: Vec3,
    /// inertia tensor about centre_m per unit density (m^5), symmetric, rows
    pub inertia_m5: [[f64; 3]; 3],
    /// principal moments (m^5 per unit density), ascending
    pub principal_m5: Vec3,
    /// rotation taking the principal frame to the given frame: principal axis k is axes * e_k; right-handed, unit
    pub axes: Quat,
    /// estimated relative error of volume and inertia (0 where exact; dimensionless)
    pub rel_error: f64,
}

/// Why [`union_mass`] gave no result.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum UnionMassError {
    /// The list of spheres is empty.
    #[error("a union of spheres needs at least one sphere")]
    Empty,
    /// A radius that is not a finite positive number.
    #[error("sphere {index}: radius {radius} m is not a finite positive number")]
    BadRadius {
        /// Index of the sphere in the list.
        index: usize,
        /// Its radius (m).
        radius: f64,
    },
    /// A centre with a non-finite coordinate.
    #[error("sphere {index}: centre {centre} m is not finite")]
    BadCentre {
        /// Index of the sphere in the list.
        index: usize,
        /// Its centre (m).
        centre: Vec3,
    },
    /// A tolerance that is not a finite positive number (it could never be met).
    #[error("relative tolerance {0} is not a finite positive number")]
    BadTolerance(f64),
    /// The clump is too large for its moments to be held in f64 (the inertia grows as the
    /// fifth power of the size: radii or distances beyond about 1e60 m).
    #[error("the clump's mass properties overflow f64")]
    Overflow,
    /// The quadrature did not reach the tolerance with [`MAX_NODES`] nodes per panel.
    #[error(
        "mass properties did not converge to relative tolerance {rel_tol:e}: \
         last relative change {reached_rel_change:e} with {nodes} nodes per panel"
    )]
    NotConverged {
        /// The tolerance asked for (dimensionless).
        rel_tol: f64,
        /// Gauss nodes per panel and direction of the finest rule tried.
        nodes: usize,
        /// Relative change between the two finest rules (dimensionless).
        reached_rel_change: f64,
        /// What the finest rule gave (its `rel_error` is `reached_rel_change`).
        reached: Box<UnionMass>,
    },
}

/// Default tolerance: 1e-4 relative (dimensionless).
///
/// Why this value: it is well below the 0.5 % that the clump checks ask of volume and inertia,
/// so the mass properties' error is negligible next to the model's own, and it is cheap: in
/// release, about 0.1 ms for a dimer and a few ms for a four-sphere tetrahedron with triple
/// overlaps (the rule converges so fast that 1e-8 usually costs one more doubling, and the
/// accepted result is typically far more accurate than the tolerance).
pub const DEFAULT_REL_TOL: f64 = 1e-4;

/// Largest number of Gauss nodes per panel and direction before [`union_mass`] gives up
/// with [`UnionMassError::NotConverged`].
pub const MAX_NODES: usize = 128;

/// Nodes per panel and direction of the first rule.
const FIRST_NODES: usize = 4;

/// Mass properties of the union of `spheres` (centre in m, radius in m) per unit density.
///
/// Exact where no two spheres overlap; otherwise converged until the relative change between
/// successive rules is below `rel_tol` (dimensionless, e.g. [`DEFAULT_REL_TOL`]). See the
/// module documentation for the method.
pub fn union_mass(spheres: &[(Vec3, f64)], rel_tol: f64) -> Result<UnionMass, UnionMassError> {
    if spheres.is_empty() {
        return Err(UnionMassError::Empty);
    }
    for (index, &(centre, radius)) in spheres.iter().enumerate() {
        if !(radius.is_finite() && radius > 0.0) {
            return Err(UnionMassError::BadRadius { index, radius });
        }
        if !centre.is_finite() {
            return Err(UnionMassError::BadCentre { index, centre });
        }
    }
    if !(rel_tol.is_finite() && rel_tol > 0.0) {
        return Err(UnionMassError::BadTolerance(rel_tol));
    }

    let kept = drop_contained(spheres);
    let pairs = overlapping_pairs(&kept);
    if pairs.is_empty() {
        return representable(disjoint(&kept));
    }

    // work relative to the bounding box's centre and in units of the largest radius, so the
    // quadrature sees numbers of order one whatever the clump's size
    let (lo, hi) = bounding_box(&kept);
    let origin = 0.5 * (lo + hi);
    let unit = kept.iter().map(|&(_, r)| r).fold(0.0, f64::max);
    let scaled: Vec<(Vec3, f64)> = kept
        .iter()
        .map(|&(c, r)| ((c - origin) / unit, r / unit))
        .collect();
    let setup = Setup::new(scaled, pairs);
    let (u3, u5) = (unit.powi(3), unit.powi(5));

    let mut previous: Option<(f64, Vec3, [[f64; 3]; 3])> = None;
    let mut nodes = FIRST_NODES;
    loop {
        let now = finish(&setup.integrate(&Rule::new(nodes)));
        if let Some(prev) = previous {
            let change = relative_change(&prev, &now);
            let (v, c, i) = now;
            let result = with_principal(
                v * u3,
                origin + c * unit,
                i.map(|row| row.map(|e| e * u5)),
                change,
            );
            if change < rel_tol {
                return representable(result);
            }
            if nodes >= MAX_NODES {
                return Err(UnionMassError::NotConverged {
                    rel_tol,
                    nodes,
                    reached_rel_change: change,
                    reached: Box::new(result),
                });
            }
        }
        previous = Some(now);
        nodes *= 2;
    }
}

/// `u`, or [`UnionMassError::Overflow`] where a property is not finite.
fn representable(u: UnionMass) -> Result<UnionMass, UnionMassError> {
    let finite = u.volume_m3.is_finite()
        && u.centre_m.is_finite()
        && u.inertia_m5.iter().flatten().all(|e| e.is_finite())
        && u.principal_m5.is_finite();
    if finite {
        Ok(u)
    } else {
        Err(UnionMassError::Overflow)
    }
}

/// The spheres less those wholly inside another (of identical ones, the first is kept).
fn drop_contained(spheres: &[(Vec3, f64)]) -> Vec<(Vec3, f64)> {
    let inside = |i: usize, j: usize| {
        let (ci, ri) = spheres[i];
        let (cj, rj) = spheres[j];
        (ci - cj).length() + ri <= rj
    };
    (0..spheres.len())
        .filter(|&i| {
            !(0..spheres.len()).any(|j| j != i && inside(i, j) && (j < i || !inside(j, i)))
        })
        .map(|i| spheres[i])
        .collect()
}

/// Pairs (i < j) whose spheres overlap (centre distance below the sum of radii).
fn overlapping_pairs(spheres: &[(Vec3, f64)]) -> Vec<(usize, usize)> {
    let mut pairs = Vec::new();
    for i in 0..spheres.len() {
        for j in i + 1..spheres.len() {
            let (ci, ri) = spheres[i];
            let (cj, rj) = spheres[j];
            if (ci - cj).length() < ri + rj {
                pairs.push((i, j));
            }
        }
    }
    pairs
}

fn bounding_box(spheres: &[(Vec3, f64)]) -> (Vec3, Vec3) {
    spheres.iter().fold(
        (Vec3::splat(f64::INFINITY), Vec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), &(c, r)| (lo.min(c - r), hi.max(c + r)),
    )
}

/// Exact mass properties of disjoint (at most touching) spheres.
fn disjoint(spheres: &[(Vec3, f64)]) -> UnionMass {
    let vol = |r: f64| 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
    let v: f64 = spheres.iter().map(|&(_, r)| vol(r)).sum();
    let c = spheres
        .iter()
        .fold(Vec3::ZERO, |acc, &(ci, r)| acc + vol(r) * ci)
        / v;
    let mut i = [[0.0; 3]; 3];
    for &(ci, r) in spheres {
        let vi = vol(r);
        let d = (ci - c).to_array();
        let d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        for (a, row) in i.iter_mut().enumerate() {
            for (b, entry) in row.iter_mut().enumerate() {
                let own = if a == b {
                    0.4 * vi * r * r + vi * d2
                } else {
                    0.0
                };
                *entry += own - vi * d[a] * d[b];
            }
        }
    }
    with_principal(v, c, i, 0.0)
}

/// A [`UnionMass`] from volume, centre and inertia, with its principal frame.
fn with_principal(v: f64, c: Vec3, i: [[f64; 3]; 3], rel_error: f64) -> UnionMass {
    let (principal_m5, axes) = principal(&i);
    UnionMass {
        volume_m3: v,
        centre_m: c,
        inertia_m5: i,
        principal_m5,
        axes,
        rel_error,
    }
}

/// Principal moments (ascending) and the rotation from the principal frame (NaN moments
/// and the identity where the tensor is not finite).
fn principal(i: &[[f64; 3]; 3]) -> (Vec3, Quat) {
    // decompose the tensor scaled to a largest entry of 1 (the axes do not change, the
    // moments scale back), so that neither tiny nor huge clumps reach the eigen-solver
    let largest = i.iter().flatten().fold(0.0f64, |m, e| m.max(e.abs()));
    if !largest.is_finite() {
        return (Vec3::NAN, Quat::IDENTITY);
    }
    if largest == 0.0 {
        return (Vec3::ZERO, Quat::IDENTITY);
    }
    let m = Matrix3::from_fn(|a, b| 0.5 * (i[a][b] + i[b][a]) / largest);
    let eig = SymmetricEigen::new(m);
    let mut order = [0usize, 1, 2];
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let col = |k: usize| {
        let c = eig.eigenvectors.column(order[k]);
        Vec3::new(c[0], c[1], c[2])
    };
    // re-orthonormalise (the eigenvectors are orthonormal to rounding), then right-handed:
    // e2 = e0 × e1 is the third eigenvector up to sign, the flip where det < 0
    let e0 = col(0).normalize();
    let e1 = (col(1) - e0 * e0.dot(col(1))).normalize();
    let e2 = e0.cross(e1);
    let moments = Vec3::from_array(order.map(|k| eig.eigenvalues[k] * largest));
    let q = Quat::from_mat3(&DMat3::from_cols(e0, e1, e2)).normalize();
    (moments, q)
}

/// Relative change between two (volume, centre, inertia) results, the second the finer.
fn relative_change(a: &(f64, Vec3, [[f64; 3]; 3]), b: &(f64, Vec3, [[f64; 3]; 3])) -> f64 {
    let (va, ca, ia) = a;
    let (vb, cb, ib) = b;
    let mut largest = 0.0f64;
    let mut diff = 0.0f64;
    for x in 0..3 {
        for y in 0..3 {
            largest = largest.max(ib[x][y].abs());
            diff = diff.max((ib[x][y] - ia[x][y]).abs());
        }
    }
    let gyration = ((ib[0][0] + ib[1][1] + ib[2][2]) / vb).sqrt();
    ((vb - va).abs() / vb)
        .max(diff / largest)
        .max((*cb - *ca).length() / gyration)
}

/// Volume integrals about the reference point: ∫dV, ∫x dV, ∫x xᵀ dV.
#[derive(Clone, Copy, Debug, Default)]
struct Moments {
    v: f64,
    s: [f64; 3],
    ss: [[f64; 3]; 3],
}

/// Volume, centre (relative to the reference) and inertia about the centre.
fn finish(m: &Moments) -> (f64, Vec3, [[f64; 3]; 3]) {
    let v = m.v;
    let c = m.s.map(|s| s / v);
    let mut cm = [[0.0; 3]; 3];
    for a in 0..3 {
        for b in 0..3 {
            let s = if a <= b { m.ss[a][b] } else { m.ss[b][a] };
            cm[a][b] = s - v * c[a] * c[b];
        }
    }
    let tr = cm[0][0] + cm[1][1] + cm[2][2];
    let mut i = [[0.0; 3]; 3];
    for a in 0..3 {
        for b in 0..3 {
            i[a][b] = if a == b { tr } else { 0.0 } - cm[a][b];
        }
    }
    (v, Vec3::from_array(c), i)
}

#[path = "union_quadrature.rs"]
mod quadrature;
use quadrature::*;

#[cfg(test)]
#[path = "union_mass_tests.rs"]
mod tests;
