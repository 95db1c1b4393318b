//! The panelled Gauss–Legendre line quadrature of `union_mass` (see its module doc).

use super::*;

/// An n-point Gauss–Legendre rule on t ∈ [0, 1] composed with x = 3t² − 2t³: the points
/// (in [0, 1]) and weights (summing to 1) for a panel scaled to [0, 1].
pub(super) struct Rule {
    points: Vec<(f64, f64)>,
}

impl Rule {
    pub(super) fn new(n: usize) -> Self {
        let points = gauss_legendre(n)
            .into_iter()
            .map(|(t, w)| (t * t * (3.0 - 2.0 * t), w * 6.0 * t * (1.0 - t)))
            .collect();
        Rule { points }
    }

    /// Points and weights on [a, b].
    pub(super) fn on(&self, a: f64, b: f64) -> impl Iterator<Item = (f64, f64)> + '_ {
        let h = b - a;
        self.points.iter().map(move |&(s, w)| (a + h * s, h * w))
    }
}

/// Gauss–Legendre nodes and weights on [0, 1] (Newton's method on the Legendre recurrence).
pub(super) fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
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
pub(super) struct Setup {
    spheres: Vec<(Vec3, f64)>,
    pairs: Vec<(usize, usize)>,
    x_breaks: Vec<f64>,
}

impl Setup {
    pub(super) fn new(spheres: Vec<(Vec3, f64)>, pairs: Vec<(usize, usize)>) -> Self {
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
    pub(super) fn integrate(&self, rule: &Rule) -> Moments {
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
pub(super) fn is_pair(pairs: &[(usize, usize)], a: usize, b: usize) -> bool {
    let key = (a.min(b), a.max(b));
    pairs.binary_search(&key).is_ok()
}

/// Breakpoints sorted, clipped to [lo, hi], with near-duplicates merged; empty if lo ≥ hi.
pub(super) fn clean_breaks(mut breaks: Vec<f64>, lo: f64, hi: f64) -> Vec<f64> {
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
pub(super) struct Disc {
    pub(super) y: f64,
    pub(super) z: f64,
    pub(super) r2: f64,
    pub(super) r: f64,
}

impl Disc {
    /// Push the y of the points where this disc's circle crosses the other's.
    pub(super) fn crossings_y(&self, other: &Disc, out: &mut Vec<f64>) {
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
pub(super) fn line(discs: &[Disc], y: f64, chords: &mut Vec<(f64, f64)>) -> [f64; 3] {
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
pub(super) struct Circle {
    centre: Vec3,
    normal: Vec3,
    radius: f64,
}

impl Circle {
    pub(super) fn of((ci, ri): (Vec3, f64), (cj, rj): (Vec3, f64)) -> Self {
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
    pub(super) fn points_on(&self, (c, r): (Vec3, f64)) -> Vec<Vec3> {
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
