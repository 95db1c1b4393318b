//! Closest point on a triangle to a point, with the Voronoi region (face, edge or vertex) it
//! lies in (Ericson, *Real-Time Collision Detection*, §5.1.5).
//!
//! The region tells the mesh contact code which feature of a triangle a sphere touches, so that
//! contacts on edges and vertices shared by several triangles are counted once.

use crate::math::Vec3;

/// The feature of a triangle `(a, b, c)` = local vertices `(0, 1, 2)` on which a closest point lies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Feature {
    /// The interior of the triangle.
    Face,
    /// Edge `k`: from local vertex `k` to local vertex `(k + 1) % 3` (0 = ab, 1 = bc, 2 = ca).
    Edge(u8),
    /// Local vertex `k` (0 = a, 1 = b, 2 = c).
    Vertex(u8),
}

/// A triangle is treated as degenerate (a segment or a point) when `|ab × ac|` is below this
/// fraction of its longest edge squared.
const DEGENERATE_REL: f64 = 1e-14;

/// `num / den` clamped to `[0, 1]`, and 0 when `den` is not positive (never NaN for finite input).
#[inline]
fn ratio(num: f64, den: f64) -> f64 {
    if den > 0.0 {
        (num / den).clamp(0.0, 1.0)
    } else {
        0.0
    }
}

/// Closest point to `p` on the triangle `(a, b, c)` and the feature it lies on.
///
/// Works for any winding. A degenerate triangle (collinear or coincident vertices) is treated
/// as its three edges, so the result is an `Edge` or a `Vertex`, never NaN for finite input.
pub fn closest_point(p: Vec3, a: Vec3, b: Vec3, c: Vec3) -> (Vec3, Feature) {
    let ab = b - a;
    let ac = c - a;
    let bc = c - b;
    let longest2 = ab
        .length_squared()
        .max(ac.length_squared())
        .max(bc.length_squared());
    let cross = ab.cross(ac).length();
    if cross <= DEGENERATE_REL * longest2 {
        return closest_on_edges(p, [a, b, c]);
    }

    // Vertex region A.
    let ap = p - a;
    let d1 = ab.dot(ap);
    let d2 = ac.dot(ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return (a, Feature::Vertex(0));
    }
    // Vertex region B.
    let bp = p - b;
    let d3 = ab.dot(bp);
    let d4 = ac.dot(bp);
    if d3 >= 0.0 && d4 <= d3 {
        return (b, Feature::Vertex(1));
    }
    // Edge region AB.
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = ratio(d1, d1 - d3);
        return (a + ab * v, Feature::Edge(0));
    }
    // Vertex region C.
    let cp = p - c;
    let d5 = ab.dot(cp);
    let d6 = ac.dot(cp);
    if d6 >= 0.0 && d5 <= d6 {
        return (c, Feature::Vertex(2));
    }
    // Edge region CA (edge from local vertex 2 to 0).
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = ratio(d2, d2 - d6);
        return (a + ac * w, Feature::Edge(2));
    }
    // Edge region BC.
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = ratio(d4 - d3, (d4 - d3) + (d5 - d6));
        return (b + bc * w, Feature::Edge(1));
    }
    // Face region.
    let sum = va + vb + vc;
    if sum > 0.0 {
        let v = vb / sum;
        let w = vc / sum;
        (a + ab * v + ac * w, Feature::Face)
    } else {
        // Unreachable for a non-degenerate triangle, kept so that no input can give NaN.
        closest_on_edges(p, [a, b, c])
    }
}

/// Closest point on the three edges of a (degenerate) triangle.
fn closest_on_edges(p: Vec3, v: [Vec3; 3]) -> (Vec3, Feature) {
    let mut best = (v[0], Feature::Vertex(0));
    let mut best_d2 = f64::INFINITY;
    for k in 0..3u8 {
        let s = v[k as usize];
        let e = v[(k as usize + 1) % 3];
        let d = e - s;
        let t = ratio((p - s).dot(d), d.length_squared());
        let (q, f) = if t <= 0.0 {
            (s, Feature::Vertex(k))
        } else if t >= 1.0 {
            (e, Feature::Vertex((k + 1) % 3))
        } else {
            (s + d * t, Feature::Edge(k))
        };
        let d2 = (p - q).length_squared();
        if d2 < best_d2 {
            best_d2 = d2;
            best = (q, f);
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    const A: Vec3 = Vec3::new(0.0, 0.0, 0.0);
    const B: Vec3 = Vec3::new(1.0, 0.0, 0.0);
    const C: Vec3 = Vec3::new(0.0, 1.0, 0.0);

    fn check(p: Vec3, want_q: Vec3, want_f: Feature) {
        let (q, f) = closest_point(p, A, B, C);
        assert_eq!(f, want_f, "p = {p}");
        assert!(
            (q - want_q).length() < 1e-14,
            "p = {p}: got {q}, want {want_q}"
        );
    }

    #[test]
    fn face_region() {
        check(
            Vec3::new(0.25, 0.25, 1.0),
            Vec3::new(0.25, 0.25, 0.0),
            Feature::Face,
        );
        check(
            Vec3::new(0.1, 0.2, -3.0),
            Vec3::new(0.1, 0.2, 0.0),
            Feature::Face,
        );
    }

    #[test]
    fn vertex_regions() {
        check(Vec3::new(-1.0, -1.0, 0.5), A, Feature::Vertex(0));
        check(Vec3::new(2.0, -0.5, 0.5), B, Feature::Vertex(1));
        check(Vec3::new(-0.5, 2.0, -0.5), C, Feature::Vertex(2));
    }

    #[test]
    fn edge_regions() {
        check(
            Vec3::new(0.5, -1.0, 0.3),
            Vec3::new(0.5, 0.0, 0.0),
            Feature::Edge(0),
        );
        check(
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(0.5, 0.5, 0.0),
            Feature::Edge(1),
        );
        check(
            Vec3::new(-2.0, 0.5, 1.0),
            Vec3::new(0.0, 0.5, 0.0),
            Feature::Edge(2),
        );
    }

    #[test]
    fn point_on_the_triangle_is_its_own_closest_point() {
        let p = Vec3::new(0.3, 0.3, 0.0);
        check(p, p, Feature::Face);
        check(A, A, Feature::Vertex(0));
    }

    #[test]
    fn winding_does_not_matter() {
        let p = Vec3::new(0.25, 0.25, 1.0);
        let (q, f) = closest_point(p, A, C, B);
        assert_eq!(f, Feature::Face);
        assert!((q - Vec3::new(0.25, 0.25, 0.0)).length() < 1e-14);
    }

    #[test]
    fn degenerate_triangles_give_no_nan() {
        let p = Vec3::new(0.3, 0.7, 0.2);
        // Collinear.
        let (q, f) = closest_point(p, A, B, Vec3::new(2.0, 0.0, 0.0));
        assert!(q.is_finite());
        assert!((q - Vec3::new(0.3, 0.0, 0.0)).length() < 1e-14);
        assert_eq!(f, Feature::Edge(0));
        // Two coincident vertices.
        let (q, f) = closest_point(p, A, A, C);
        assert!(q.is_finite());
        assert!((q - Vec3::new(0.0, 0.7, 0.0)).length() < 1e-14);
        assert!(matches!(f, Feature::Edge(_)));
        // All three coincident.
        let (q, f) = closest_point(p, B, B, B);
        assert_eq!(q, B);
        assert!(matches!(f, Feature::Vertex(_)));
    }

    #[test]
    fn brute_force_agrees() {
        // Compare with a dense sampling of the triangle for a few points around it.
        let tri = [
            Vec3::new(0.1, -0.2, 0.3),
            Vec3::new(1.3, 0.1, -0.2),
            Vec3::new(0.4, 0.9, 0.5),
        ];
        let n = 200;
        for &p in &[
            Vec3::new(0.5, 0.2, 1.0),
            Vec3::new(-1.0, -1.0, 0.0),
            Vec3::new(2.0, 0.5, 0.0),
            Vec3::new(0.7, 1.5, -0.3),
            Vec3::new(0.6, 0.3, -1.0),
        ] {
            let (q, _) = closest_point(p, tri[0], tri[1], tri[2]);
            let mut best = f64::INFINITY;
            for i in 0..=n {
                for j in 0..=(n - i) {
                    let (u, v) = (i as f64 / n as f64, j as f64 / n as f64);
                    let s = tri[0] + (tri[1] - tri[0]) * u + (tri[2] - tri[0]) * v;
                    best = best.min((p - s).length());
                }
            }
            let d = (p - q).length();
            assert!(
                d <= best + 1e-12 && d > best - 1e-2,
                "p = {p}: {d} vs {best}"
            );
        }
    }
}
