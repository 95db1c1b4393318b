//! Tests of the union mass properties against closed forms and brute force.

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
    // the limit is 0.5 %; the tolerance is honest if the achieved error is below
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
    let (v, zc, i_axis, i_perp) = revolution(&[slab(r1, 0.0, -r1, zs), slab(r2, d, zs, d + r2)]);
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
