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

/// An n-point Gauss–Legendre rule on t ∈ [0, 1] composed with x = 3t² − 2t³: the points
/// (in [0, 1]) and weights (summing to 1) for a panel scaled to [0, 1].
struct Rule {
    points: Vec<(f64, f64)>,
}

impl Rule {
    fn new(n: usize) -> Self {
        let points = gauss_legendre(n)
            .into_iter()
            .map(|(t, w)| (t * t * (3.0 - 2.0 * t), w * 6.0 * t * (1.0 - t)))
            .collect();
        Rule { points }
    }

    /// Points and weights on [a, b].
    fn on(&self, a: f64, b: f64) -> impl Iterator<Item = (f64, f64)> + '_ {
        let h = b - a;
        self.points.iter().map(move |&(s, w)| (a + h * s, h * w))
    }
}

/// Gauss–Legendre nodes and weights on [0, 1] (Newton's method on the Legendre recurrence).
fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(n);
    for i in 0..n.div_ceil(2) {
        let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p1, mut p2) = (1.0, 0.0);
            for j in 0..n {
                let p3 = p2;
                p2 = p1;
                p1 = ((2 * j + 1) as f64 * z * p2 - j as f64 * p3) / (j + 1) as f64;
            }
            dp = n as f64 * (z * p1 - p2) / (z * z - 1.0);
            let step = p1 / dp;
            z -= step;
            if step.abs() < 1e-16 {
                break;
            }
        }
        let w = 1.0 / ((1.0 - z * z) * dp * dp); // half of the weight on [-1, 1]
        out.push((0.5 * (1.0 - z), w));
        if 2 * i + 1 != n {
            out.push((0.5 * (1.0 + z), w));
        }
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

/// Spheres (relative to the reference point), their overlapping pairs and the x-breakpoints.
struct Setup {
    spheres: Vec<(Vec3, f64)>,
    pairs: Vec<(usize, usize)>,
    x_breaks: Vec<f64>,
}

impl Setup {
    fn new(spheres: Vec<(Vec3, f64)>, pairs: Vec<(usize, usize)>) -> Self {
        let mut x_breaks: Vec<f64> = spheres
            .iter()
            .flat_map(|&(c, r)| [c.x - r, c.x + r])
            .collect();
        for &(i, j) in &pairs {
            let circle = Circle::of(spheres[i], spheres[j]);
            let half = circle.radius * (1.0 - circle.normal.x * circle.normal.x).max(0.0).sqrt();
            x_breaks.extend([circle.centre.x - half, circle.centre.x + half]);
            for (k, &third) in spheres.iter().enumerate().skip(j + 1) {
                if is_pair(&pairs, i, k) && is_pair(&pairs, j, k) {
                    x_breaks.extend(circle.points_on(third).iter().map(|p| p.x));
                }
            }
        }
        let (lo, hi) = bounding_box(&spheres);
        let x_breaks = clean_breaks(x_breaks, lo.x, hi.x);
        Setup {
            spheres,
            pairs,
            x_breaks,
        }
    }

    /// The product rule's moments.
    fn integrate(&self, rule: &Rule) -> Moments {
        let mut m = Moments::default();
        let mut active: Vec<usize> = Vec::new();
        let mut slot = vec![usize::MAX; self.spheres.len()];
        let mut active_pairs: Vec<(usize, usize)> = Vec::new();
        let mut discs: Vec<Disc> = Vec::new();
        let mut y_breaks: Vec<f64> = Vec::new();
        let mut chords: Vec<(f64, f64)> = Vec::new();
        for w in self.x_breaks.windows(2) {
            let (a, b) = (w[0], w[1]);
            let mid = 0.5 * (a + b);
            // spheres whose x-range covers the panel (its ends are breakpoints)
            active.clear();
            for (k, &(c, r)) in self.spheres.iter().enumerate() {
                slot[k] = usize::MAX;
                if (mid - c.x).abs() < r {
                    slot[k] = active.len();
                    active.push(k);
                }
            }
            if active.is_empty() {
                continue;
            }
            active_pairs.clear();
            active_pairs.extend(
                self.pairs
                    .iter()
                    .filter(|&&(i, j)| slot[i] != usize::MAX && slot[j] != usize::MAX)
                    .map(|&(i, j)| (slot[i], slot[j])),
            );
            for (x, wx) in rule.on(a, b) {
                discs.clear();
                discs.extend(active.iter().map(|&k| {
                    let (c, r) = self.spheres[k];
                    let r2 = (r * r - (x - c.x) * (x - c.x)).max(0.0);
                    Disc {
                        y: c.y,
                        z: c.z,
                        r2,
                        r: r2.sqrt(),
                    }
                }));
                y_breaks.clear();
                y_breaks.extend(discs.iter().flat_map(|d| [d.y - d.r, d.y + d.r]));
                for &(p, q) in &active_pairs {
                    discs[p].crossings_y(&discs[q], &mut y_breaks);
                }
                let (ylo, yhi) = y_breaks
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &y| {
                        (l.min(y), h.max(y))
                    });
                let y_breaks_clean = clean_breaks(std::mem::take(&mut y_breaks), ylo, yhi);
                let mut col = [0.0f64; 6]; // ∫m0, ∫y m0, ∫m1, ∫y² m0, ∫y m1, ∫m2 over y
                for wy in y_breaks_clean.windows(2) {
                    for (y, wt) in rule.on(wy[0], wy[1]) {
                        let [m0, m1, m2] = line(&discs, y, &mut chords);
                        col[0] += wt * m0;
                        col[1] += wt * y * m0;
                        col[2] += wt * m1;
                        col[3] += wt * y * y * m0;
                        col[4] += wt * y * m1;
                        col[5] += wt * m2;
                    }
                }
                y_breaks = y_breaks_clean;
                m.v += wx * col[0];
                m.s[0] += wx * x * col[0];
                m.s[1] += wx * col[1];
                m.s[2] += wx * col[2];
                m.ss[0][0] += wx * x * x * col[0];
                m.ss[0][1] += wx * x * col[1];
                m.ss[0][2] += wx * x * col[2];
                m.ss[1][1] += wx * col[3];
                m.ss[1][2] += wx * col[4];
                m.ss[2][2] += wx * col[5];
            }
        }
        m
    }
}

/// Whether spheres a and b overlap (`pairs` is sorted, as [`overlapping_pairs`] makes it).
fn is_pair(pairs: &[(usize, usize)], a: usize, b: usize) -> bool {
    let key = (a.min(b), a.max(b));
    pairs.binary_search(&key).is_ok()
}

/// Breakpoints sorted, clipped to [lo, hi], with near-duplicates merged; empty if lo ≥ hi.
fn clean_breaks(mut breaks: Vec<f64>, lo: f64, hi: f64) -> Vec<f64> {
    if lo.is_nan() || hi.is_nan() || lo >= hi {
        breaks.clear();
        return breaks;
    }
    let tiny = 1e-12 * (hi - lo);
    breaks.retain(|b| b.is_finite());
    for b in breaks.iter_mut() {
        *b = b.clamp(lo, hi);
    }
    breaks.push(lo);
    breaks.push(hi);
    breaks.sort_by(f64::total_cmp);
    breaks.dedup_by(|later, earlier| *later - *earlier <= tiny);
    // the last kept may sit within `tiny` below hi: make the end exact
    if let Some(last) = breaks.last_mut() {
        *last = hi;
    }
    breaks
}

/// A sphere's section by a plane x = const: centre (y, z), radius² and radius (m², m).
#[derive(Clone, Copy, Debug)]
struct Disc {
    y: f64,
    z: f64,
    r2: f64,
    r: f64,
}

impl Disc {
    /// Push the y of the points where this disc's circle crosses the other's.
    fn crossings_y(&self, other: &Disc, out: &mut Vec<f64>) {
        let (dy, dz) = (other.y - self.y, other.z - self.z);
        let d2 = dy * dy + dz * dz;
        let d = d2.sqrt();
        if d.is_nan() || d <= 0.0 || d >= self.r + other.r || d <= (self.r - other.r).abs() {
            return;
        }
        let along = (d2 + self.r2 - other.r2) / (2.0 * d);
        let h = (self.r2 - along * along).max(0.0).sqrt();
        let (uy, uz) = (dy / d, dz / d);
        let y0 = self.y + along * uy;
        // the perpendicular to (uy, uz) in the (y, z) plane is (−uz, uy)
        out.push(y0 - h * uz);
        out.push(y0 + h * uz);
    }
}

/// ∫dz, ∫z dz, ∫z² dz over the union of the discs' chords on the line at `y`.
fn line(discs: &[Disc], y: f64, chords: &mut Vec<(f64, f64)>) -> [f64; 3] {
    chords.clear();
    for d in discs {
        let h2 = d.r2 - (y - d.y) * (y - d.y);
        if h2 > 0.0 {
            let h = h2.sqrt();
            chords.push((d.z - h, d.z + h));
        }
    }
    if chords.is_empty() {
        return [0.0; 3];
    }
    chords.sort_unstable_by(|p, q| p.0.total_cmp(&q.0));
    let mut m = [0.0; 3];
    let mut add = |a: f64, b: f64| {
        let l = b - a;
        m[0] += l;
        m[1] += 0.5 * l * (a + b);
        m[2] += l * (a * a + a * b + b * b) / 3.0;
    };
    let (mut a, mut b) = chords[0];
    for &(p, q) in &chords[1..] {
        if p > b {
            add(a, b);
            (a, b) = (p, q);
        } else if q > b {
            b = q;
        }
    }
    add(a, b);
    m
}

/// The circle where two overlapping spheres' surfaces meet (neither inside the other).
struct Circle {
    centre: Vec3,
    normal: Vec3,
    radius: f64,
}

impl Circle {
    fn of((ci, ri): (Vec3, f64), (cj, rj): (Vec3, f64)) -> Self {
        let d = (cj - ci).length();
        let normal = (cj - ci) / d;
        let along = (d * d + ri * ri - rj * rj) / (2.0 * d);
        Circle {
            centre: ci + along * normal,
            normal,
            radius: (ri * ri - along * along).max(0.0).sqrt(),
        }
    }

    /// The (up to two) points of the circle on the surface of sphere (c, r).
    fn points_on(&self, (c, r): (Vec3, f64)) -> Vec<Vec3> {
        let u = self.normal.any_orthonormal_vector();
        let v = self.normal.cross(u);
        let p = self.centre - c;
        // |p + ρ(cos φ u + sin φ v)|² = r²  ⇔  A cos φ + B sin φ = C
        let a = 2.0 * self.radius * u.dot(p);
        let b = 2.0 * self.radius * v.dot(p);
        let rhs = r * r - p.length_squared() - self.radius * self.radius;
        let amp = (a * a + b * b).sqrt();
        if amp.is_nan() || amp <= 0.0 || rhs.abs() > amp {
            return Vec::new();
        }
        let base = b.atan2(a);
        let spread = (rhs / amp).acos();
        [base - spread, base + spread]
            .iter()
            .map(|phi| self.centre + self.radius * (phi.cos() * u + phi.sin() * v))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Plain midpoint rule on an n×n grid of lines over the bounding box: an independent,
    /// slow check of the fast rule.
    fn brute(spheres: &[(Vec3, f64)], n: usize) -> (f64, Vec3, [[f64; 3]; 3]) {
        let (lo, hi) = bounding_box(spheres);
        let (hx, hy) = ((hi.x - lo.x) / n as f64, (hi.y - lo.y) / n as f64);
        let discs_at = |x: f64| -> Vec<Disc> {
            spheres
                .iter()
                .filter_map(|&(c, r)| {
                    let r2 = r * r - (x - c.x) * (x - c.x);
                    (r2 > 0.0).then(|| Disc {
                        y: c.y,
                        z: c.z,
                        r2,
                        r: r2.sqrt(),
                    })
                })
                .collect()
        };
        let mut m = Moments::default();
        let mut chords = Vec::new();
        for i in 0..n {
            let x = lo.x + (i as f64 + 0.5) * hx;
            let discs = discs_at(x);
            for j in 0..n {
                let y = lo.y + (j as f64 + 0.5) * hy;
                let [m0, m1, m2] = line(&discs, y, &mut chords);
                let w = hx * hy;
                m.v += w * m0;
                m.s[0] += w * x * m0;
                m.s[1] += w * y * m0;
                m.s[2] += w * m1;
                m.ss[0][0] += w * x * x * m0;
                m.ss[0][1] += w * x * y * m0;
                m.ss[0][2] += w * x * m1;
                m.ss[1][1] += w * y * y * m0;
                m.ss[1][2] += w * y * m1;
                m.ss[2][2] += w * m2;
            }
        }
        finish(&m)
    }

    /// 4/3 π r³ (m³).
    fn ball(r: f64) -> f64 {
        4.0 / 3.0 * PI * r * r * r
    }

    /// Largest |a_ij − b_ij| over largest |b_ij| (dimensionless).
    fn tensor_error(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> f64 {
        let mut diff = 0.0f64;
        let mut largest = 0.0f64;
        for x in 0..3 {
            for y in 0..3 {
                diff = diff.max((a[x][y] - b[x][y]).abs());
                largest = largest.max(b[x][y].abs());
            }
        }
        diff / largest
    }

    /// Inertia tensor of a body symmetric about the unit axis n: I_perp 𝟙 + (I_axis − I_perp) n nᵀ.
    fn axial_tensor(n: Vec3, axis: f64, perp: f64) -> [[f64; 3]; 3] {
        let n = n.to_array();
        let mut t = [[0.0; 3]; 3];
        for a in 0..3 {
            for b in 0..3 {
                t[a][b] = if a == b { perp } else { 0.0 } + (axis - perp) * n[a] * n[b];
            }
        }
        t
    }

    /// Slice integrals of one sphere's discs, radius r centred at z = c on the axis, over
    /// z ∈ [a, b]: [∫πρ² dz, ∫πρ² z dz, ∫πρ² z² dz, ∫πρ⁴ dz] with ρ² = r² − (z − c)², from the
    /// closed-form antiderivatives of the polynomials ρ² = p0 + p1 z − z² (p0 = r² − c²,
    /// p1 = 2c) and ρ⁴ = p0² + 2 p0 p1 z + (p1² − 2 p0) z² − 2 p1 z³ + z⁴.
    fn slab(r: f64, c: f64, a: f64, b: f64) -> [f64; 4] {
        let (p0, p1) = (r * r - c * c, 2.0 * c);
        // ∫_a^b Σ coef_k z^k dz = Σ coef_k (b^{k+1} − a^{k+1}) / (k + 1)
        let int = |coef: &[f64]| -> f64 {
            coef.iter()
                .enumerate()
                .map(|(k, ck)| {
                    let e = k as i32 + 1;
                    ck * (b.powi(e) - a.powi(e)) / e as f64
                })
                .sum::<f64>()
        };
        [
            PI * int(&[p0, p1, -1.0]),
            PI * int(&[0.0, p0, p1, -1.0]),
            PI * int(&[0.0, 0.0, p0, p1, -1.0]),
            PI * int(&[p0 * p0, 2.0 * p0 * p1, p1 * p1 - 2.0 * p0, -2.0 * p1, 1.0]),
        ]
    }

    /// Volume, centre (along the axis) and I_axis, I_perp (about the centre) of a solid of
    /// revolution made of disc slabs (sum of [`slab`]s).
    fn revolution(slabs: &[[f64; 4]]) -> (f64, f64, f64, f64) {
        let sum = |k: usize| slabs.iter().map(|s| s[k]).sum::<f64>();
        let (v, first, second, quartic) = (sum(0), sum(1), sum(2), sum(3));
        let zc = first / v;
        // disc of radius ρ: ∫ ρ'² dA = π ρ⁴ / 2 about its axis, π ρ⁴ / 4 about a diameter
        (v, zc, 0.5 * quartic, 0.25 * quartic + second - v * zc * zc)
    }

    #[test]
    fn single_sphere_is_exact() {
        let (c, r) = (Vec3::new(0.3, -0.2, 1.7), 2.5e-3);
        let u = union_mass(&[(c, r)], DEFAULT_REL_TOL).unwrap();
        let v = ball(r);
        // exact formula: equal to rounding (1e-14 relative covers a handful of operations)
        assert!((u.volume_m3 - v).abs() <= 1e-14 * v);
        assert_eq!(u.centre_m, c);
        let i = 0.4 * v * r * r;
        for a in 0..3 {
            for b in 0..3 {
                let want = if a == b { i } else { 0.0 };
                assert!((u.inertia_m5[a][b] - want).abs() <= 1e-14 * i, "{a}{b}");
            }
            assert!((u.principal_m5[a] - i).abs() <= 1e-14 * i);
        }
        assert_eq!(u.rel_error, 0.0);
        assert!((u.axes.length() - 1.0).abs() < 1e-14);
    }

    #[test]
    fn disjoint_spheres_are_exact_parallel_axis() {
        // radii 1 and 0.5 with centres 3 apart along x: disjoint
        let s = [
            (Vec3::new(1.0, 2.0, 3.0), 1.0),
            (Vec3::new(4.0, 2.0, 3.0), 0.5),
        ];
        let u = union_mass(&s, DEFAULT_REL_TOL).unwrap();
        let (v1, v2) = (ball(1.0), ball(0.5));
        let v = v1 + v2;
        let cx = (v1 * 1.0 + v2 * 4.0) / v;
        let (d1, d2) = (1.0 - cx, 4.0 - cx);
        let own = 0.4 * v1 + 0.4 * v2 * 0.25;
        let i_xx = own;
        let i_perp = own + v1 * d1 * d1 + v2 * d2 * d2;
        let want = [[i_xx, 0.0, 0.0], [0.0, i_perp, 0.0], [0.0, 0.0, i_perp]];
        // exact formulas: equal to rounding
        assert!((u.volume_m3 - v).abs() <= 1e-14 * v);
        assert!((u.centre_m - Vec3::new(cx, 2.0, 3.0)).length() <= 1e-14 * 4.0);
        assert!(tensor_error(&u.inertia_m5, &want) <= 1e-13);
        assert_eq!(u.rel_error, 0.0);
        assert!(
            (u.principal_m5 - Vec3::new(i_xx, i_perp, i_perp))
                .abs()
                .max_element()
                <= 1e-13 * i_perp
        );
        // touching spheres (distance = sum of radii) share no volume: still exact
        let t = [(Vec3::ZERO, 1.0), (Vec3::new(0.0, 1.5, 0.0), 0.5)];
        let u = union_mass(&t, DEFAULT_REL_TOL).unwrap();
        assert_eq!(u.rel_error, 0.0);
        assert!((u.volume_m3 - v).abs() <= 1e-14 * v);
    }

    #[test]
    fn contained_and_repeated_spheres_add_nothing() {
        let big = (Vec3::new(0.1, 0.2, 0.3), 1.0);
        let alone = union_mass(&[big], DEFAULT_REL_TOL).unwrap();
        // a sphere inside the big one, one touching it from inside, and a duplicate
        let s = [
            (Vec3::new(0.3, 0.2, 0.3), 0.5),
            big,
            (Vec3::new(0.1, 0.2, -0.2), 0.5),
            big,
        ];
        assert_eq!(union_mass(&s, DEFAULT_REL_TOL).unwrap(), alone);
    }

    #[test]
    fn equal_dimer_half_overlap_matches_disc_slices() {
        let r = 1.0;
        let d = r; // 50 % overlap
        // union along its axis (centres at ±d/2): the section at z is the disc of the nearer
        // centre, ρ² = r² − (|z| − d/2)²
        let (v, zc, i_axis, i_perp) = revolution(&[
            slab(r, -0.5 * d, -0.5 * d - r, 0.0),
            slab(r, 0.5 * d, 0.0, 0.5 * d + r),
        ]);
        assert!((v - 9.0 * PI / 4.0 * r * r * r).abs() < 1e-13 * v);
        assert!(zc.abs() < 1e-14);

        // oblique axis and an offset so every tensor entry and the principal frame are used
        let n = Vec3::new(1.0, 2.0, 0.7).normalize();
        let o = Vec3::new(0.4, -1.1, 2.3);
        let s = [(o - 0.5 * d * n, r), (o + 0.5 * d * n, r)];
        let tol = DEFAULT_REL_TOL;
        let t0 = std::time::Instant::now();
        let u = union_mass(&s, tol).unwrap();
        let took = t0.elapsed();
        let want = axial_tensor(n, i_axis, i_perp);
        let err_v = (u.volume_m3 - v).abs() / v;
        let err_i = tensor_error(&u.inertia_m5, &want);
        let err_c = (u.centre_m - o).length() / r;
        println!(
            "equal dimer: V err {err_v:.2e}, I err {err_i:.2e}, centre err {err_c:.2e} r, \
             estimate {:.2e}, {took:?}",
            u.rel_error
        );
        // the issue's limit is 0.5 %; the tolerance is honest if the achieved error is below
        // 10 × rel_tol, and the estimate conservative if it bounds the achieved error (a floor
        // of 1e-13 for rounding of sums of ~1e5 terms)
        for err in [err_v, err_i, err_c] {
            assert!(err < 5e-3);
            assert!(err < 10.0 * tol);
            assert!(err <= u.rel_error.max(1e-13), "{err:e} > {:e}", u.rel_error);
        }
        assert!(u.rel_error > 0.0 && u.rel_error < tol);
        // principal moments: the axis one is the smallest (a dimer is prolate)
        let p = u.principal_m5;
        assert!((p.x - i_axis).abs() <= 10.0 * tol * i_perp);
        assert!((p.y - i_perp).abs() <= 10.0 * tol * i_perp);
        assert!((p.z - i_perp).abs() <= 10.0 * tol * i_perp);
        // the smallest moment's axis is the dimer's axis (to 1e-6: the frame is found from a
        // tensor good to ~rel_error, and the axial/perpendicular gap is 40 % of I_perp)
        let e0 = u.axes * Vec3::X;
        assert!(1.0 - e0.dot(n).abs() < 1e-6, "{e0} vs {n}");
        assert!((u.axes.length() - 1.0).abs() < 1e-12);
        // the frame reproduces the tensor: axes · diag(p) · axesᵀ = I
        let m = DMat3::from_quat(u.axes);
        let back = m * DMat3::from_diagonal(p) * m.transpose();
        let back = [0, 1, 2].map(|a| [0, 1, 2].map(|b| back.col(b)[a]));
        assert!(tensor_error(&back, &u.inertia_m5) < 1e-12);
        assert!(m.determinant() > 0.0);
    }

    #[test]
    fn unequal_dimer_matches_disc_slices() {
        // DEM-sized: radii r and 0.6 r, centres 0.9 r apart (overlapping, neither inside)
        let r = 2.0e-3;
        let (r1, r2, d) = (r, 0.6 * r, 0.9 * r);
        // along the axis (big centre at 0, small at d) the section is the larger disc; the
        // two are equal on the plane of the intersection circle z* = (r1² − r2² + d²) / (2d)
        let zs = (r1 * r1 - r2 * r2 + d * d) / (2.0 * d);
        assert!(zs > d - r2 && zs < r1);
        let (v, zc, i_axis, i_perp) =
            revolution(&[slab(r1, 0.0, -r1, zs), slab(r2, d, zs, d + r2)]);
        assert!(zc > 0.0 && zc < d);

        let n = Vec3::new(-0.3, 0.5, 0.8).normalize();
        let c1 = Vec3::new(0.05, 0.02, -0.01);
        let s = [(c1, r1), (c1 + d * n, r2)];
        let tol = DEFAULT_REL_TOL;
        let u = union_mass(&s, tol).unwrap();
        let err_v = (u.volume_m3 - v).abs() / v;
        let err_i = tensor_error(&u.inertia_m5, &axial_tensor(n, i_axis, i_perp));
        let err_c = (u.centre_m - (c1 + zc * n)).length() / r;
        println!(
            "unequal dimer: V err {err_v:.2e}, I err {err_i:.2e}, centre err {err_c:.2e} r, \
             estimate {:.2e}",
            u.rel_error
        );
        // same limits as the equal dimer (issue's 0.5 %, 10 × rel_tol, estimate bounds error)
        for err in [err_v, err_i, err_c] {
            assert!(err < 5e-3);
            assert!(err < 10.0 * tol);
            assert!(err <= u.rel_error.max(1e-13), "{err:e} > {:e}", u.rel_error);
        }
        // the centre is on the axis, between the centres (to 10 × tol of r)
        let along = (u.centre_m - c1).dot(n);
        let off = (u.centre_m - c1 - along * n).length();
        assert!(off < 10.0 * tol * r);
        assert!(along > 0.0 && along < d);
        // the union counts the lens once: below the naive sum
        assert!(u.volume_m3 < ball(r1) + ball(r2));
    }

    /// Four spheres of radius r on a regular tetrahedron of edge `edge`, turned and shifted.
    fn tetra(r: f64, edge: f64, turn: Quat, shift: Vec3) -> Vec<(Vec3, f64)> {
        let k = edge / (2.0 * 2f64.sqrt());
        [
            Vec3::new(1.0, 1.0, 1.0),
            Vec3::new(1.0, -1.0, -1.0),
            Vec3::new(-1.0, 1.0, -1.0),
            Vec3::new(-1.0, -1.0, 1.0),
        ]
        .map(|p| (turn * (k * p) + shift, r))
        .to_vec()
    }

    #[test]
    fn tetrahedron_with_triple_overlaps() {
        let r = 1.0;
        let edge = 0.75 * 2.0 * r;
        // triple overlaps: the face's circumradius edge/√3 is below r (and so is the
        // tetrahedron's, edge·√6/4: all four share the centre)
        assert!(edge / 3f64.sqrt() < r && edge * 6f64.sqrt() / 4.0 < r);
        let turn = Quat::from_euler(glam::EulerRot::ZYX, 0.3, -0.7, 1.1);
        let shift = Vec3::new(0.2, 0.1, -0.4);
        let s = tetra(r, edge, turn, shift);
        let tol = DEFAULT_REL_TOL;
        let t0 = std::time::Instant::now();
        let u = union_mass(&s, tol).unwrap();
        let took = t0.elapsed();

        // bounds: below the naive sum, above the Bonferroni bound Σ V_i − Σ V_ij with the
        // lens of two equal spheres at distance d, V_lens = π (4r + d)(2r − d)² / 12
        let lens = PI * (4.0 * r + edge) * (2.0 * r - edge).powi(2) / 12.0;
        let naive = 4.0 * ball(r);
        let lower = naive - 6.0 * lens;
        println!(
            "tetra: V {:.6} (naive {naive:.6}, lens bound {lower:.6}), moments {}, \
             estimate {:.2e}, {took:?}",
            u.volume_m3, u.principal_m5, u.rel_error
        );
        assert!(u.volume_m3 < naive && u.volume_m3 > lower);

        // tetrahedral symmetry: isotropic inertia, centre at the centroid (each within the
        // estimate of the largest entry; 10 × tol leaves room for the difference of two)
        let p = u.principal_m5;
        assert!((p.z - p.x) < 10.0 * tol * p.z, "{p}");
        assert!((u.centre_m - shift).length() < 10.0 * tol * r);
        assert!(u.rel_error < tol);

        // an independent check: the plain midpoint rule on 1024² lines (its own error is
        // ~1e-6 here; 1e-4 bounds both)
        let (v, c, i) = brute(&s, 1024);
        assert!((u.volume_m3 - v).abs() / v < 1e-4);
        assert!((u.centre_m - c).length() / r < 1e-4);
        assert!(tensor_error(&u.inertia_m5, &i) < 1e-4);
    }

    #[test]
    fn random_clumps_agree_with_the_midpoint_rule() {
        // a small LCG, so the test draws the same clumps every run
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut unit = move || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for case in 0..6 {
            let count = 2 + case;
            let s: Vec<(Vec3, f64)> = (0..count)
                .map(|_| {
                    let c = Vec3::new(unit(), unit(), unit()) * 2.0 - 1.0;
                    (c, 0.4 + 0.6 * unit())
                })
                .collect();
            let u = union_mass(&s, 1e-6).unwrap();
            let (v, c, i) = brute(&s, 1024);
            let scale = (u.inertia_m5[0][0] / u.volume_m3).sqrt();
            // the midpoint rule's own error on 1024² lines is ~1e-6 to 1e-5; 1e-4 bounds it
            assert!((u.volume_m3 - v).abs() / v < 1e-4, "case {case}");
            assert!((u.centre_m - c).length() / scale < 1e-4, "case {case}");
            assert!(tensor_error(&u.inertia_m5, &i) < 1e-4, "case {case}");
            assert!(u.volume_m3 <= s.iter().map(|&(_, r)| ball(r)).sum::<f64>());
        }
    }

    #[test]
    fn tiny_and_huge_clumps_scale() {
        // the quadrature works in units of the largest radius: V / r³ and I / r⁵ of the 50 %
        // dimer do not depend on r (to the tolerance; 10 × tol as in the dimer test)
        let reference = union_mass(&[(Vec3::ZERO, 1.0), (Vec3::X, 1.0)], DEFAULT_REL_TOL).unwrap();
        for r in [1e-30, 1e-3, 1e30] {
            let shift = Vec3::new(3.0, -2.0, 1.0) * r;
            let u = union_mass(&[(shift, r), (shift + Vec3::X * r, r)], DEFAULT_REL_TOL).unwrap();
            let v = 9.0 * PI / 4.0 * r.powi(3);
            assert!((u.volume_m3 - v).abs() < 10.0 * DEFAULT_REL_TOL * v, "{r}");
            let scaled = u.inertia_m5.map(|row| row.map(|e| e / r.powi(5)));
            assert!(tensor_error(&scaled, &reference.inertia_m5) < 10.0 * DEFAULT_REL_TOL);
            assert!((u.centre_m - shift - 0.5 * Vec3::X * r).length() < 10.0 * DEFAULT_REL_TOL * r);
        }
    }

    #[test]
    fn bad_input_is_refused() {
        let ok = (Vec3::ZERO, 1.0);
        assert_eq!(union_mass(&[], DEFAULT_REL_TOL), Err(UnionMassError::Empty));
        assert_eq!(
            union_mass(&[ok, (Vec3::X, 0.0)], DEFAULT_REL_TOL),
            Err(UnionMassError::BadRadius {
                index: 1,
                radius: 0.0
            })
        );
        assert_eq!(
            union_mass(&[(Vec3::X, -1.0)], DEFAULT_REL_TOL),
            Err(UnionMassError::BadRadius {
                index: 0,
                radius: -1.0
            })
        );
        assert!(matches!(
            union_mass(&[(Vec3::X, f64::NAN)], DEFAULT_REL_TOL),
            Err(UnionMassError::BadRadius { index: 0, .. })
        ));
        assert!(matches!(
            union_mass(&[ok, (Vec3::new(0.0, f64::NAN, 0.0), 1.0)], DEFAULT_REL_TOL),
            Err(UnionMassError::BadCentre { index: 1, .. })
        ));
        assert!(matches!(
            union_mass(
                &[(Vec3::new(f64::INFINITY, 0.0, 0.0), 1.0)],
                DEFAULT_REL_TOL
            ),
            Err(UnionMassError::BadCentre { index: 0, .. })
        ));
        assert_eq!(
            union_mass(&[ok], 0.0),
            Err(UnionMassError::BadTolerance(0.0))
        );
        assert_eq!(
            union_mass(&[(Vec3::ZERO, 1e100)], DEFAULT_REL_TOL),
            Err(UnionMassError::Overflow)
        );
        // a tolerance below rounding cannot be met: the error carries what was reached
        let dimer = [(Vec3::ZERO, 1.0), (Vec3::X, 1.0)];
        match union_mass(&dimer, f64::MIN_POSITIVE) {
            Err(UnionMassError::NotConverged { nodes, reached, .. }) => {
                assert_eq!(nodes, MAX_NODES);
                let v = 9.0 * PI / 4.0;
                assert!((reached.volume_m3 - v).abs() < 1e-12 * v);
            }
            other => panic!("{other:?}"),
        }
    }
}
