//! Damping ratio ζ that makes a collision come out with the requested restitution e.
//!
//! Both damped laws share one dimensionless collision (m* = 1, stiffness 1, approach
//! speed 1):
//! - linear: ẍ = −x − 2ζ ẋ (F = k δ + c δ̇, c = 2ζ√(m* k));
//! - Hertz with Tsuji damping: ẍ = −x^{3/2} − 2√(5/6) ζ √(3/2) x^{1/4} ẋ, i.e.
//!   F = K δ^{3/2} + 2√(5/6) ζ √(S_n m*) δ̇ with S_n = (3/2) K δ^{1/2} = 2E*√(R*δ).
//!
//! Without a clamp, the linear law has the closed form ζ = −ln e/√(π² + ln²e)
//! (validation.md §1), which is what Tsuji et al. (1992) use as β for Hertz. With a clamp
//! (the grains separate when F reaches 0) the realised e is larger than that closed form
//! predicts (validation.md §1 table), and for Hertz the closed form is only close. So ζ is
//! found by bisection on the realised e of this one collision, integrated with RK4 to
//! 1e-9 — once per material pair at setup. Hertz with Tsuji damping gives an e independent
//! of the impact speed, so one dimensionless collision serves all speeds.

/// Shape of the elastic part of a damped normal law.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// F = k δ.
    Linear,
    /// F = K δ^{3/2}.
    Hertz,
}

/// Closed-form ζ of the unclamped linear spring-dashpot (validation.md §1).
pub fn zeta_linear_unclamped(e: f64) -> f64 {
    let l = e.ln();
    -l / (std::f64::consts::PI.powi(2) + l * l).sqrt()
}

/// Restitution of the dimensionless collision with damping ratio `zeta`.
pub fn restitution(shape: Shape, zeta: f64, clamp: bool) -> f64 {
    collision(shape, zeta, clamp).0
}

/// Restitution and duration of the dimensionless collision (m* = 1, unit stiffness,
/// unit approach speed). For the linear law the time unit is 1/ω₀ = √(m*/k); for Hertz
/// it is (m*/K)^{2/5} v^{-1/5} with K = (4/3)E*√R*.
pub fn collision(shape: Shape, zeta: f64, clamp: bool) -> (f64, f64) {
    let c = match shape {
        Shape::Linear => 2.0 * zeta,
        Shape::Hertz => 2.0 * (5.0f64 / 6.0).sqrt() * zeta * 1.5f64.sqrt(),
    };
    let accel = |x: f64, v: f64| -> (f64, f64) {
        // returns (acceleration, force) with force = elastic + damping (>0 repulsive)
        let xp = x.max(0.0);
        let f = match shape {
            Shape::Linear => x + c * v,
            Shape::Hertz => xp * xp.sqrt() + c * xp.sqrt().sqrt() * v,
        };
        (-f, f)
    };
    let h = 5e-4;
    let (mut x, mut v) = (0.0f64, 1.0f64);
    let mut t = 0.0;
    while t < 1e3 {
        let (a1, _) = accel(x, v);
        let (x2, v2) = (x + 0.5 * h * v, v + 0.5 * h * a1);
        let (a2, _) = accel(x2, v2);
        let (x3, v3) = (x + 0.5 * h * v2, v + 0.5 * h * a2);
        let (a3, _) = accel(x3, v3);
        let (x4, v4) = (x + h * v3, v + h * a3);
        let (a4, _) = accel(x4, v4);
        let xn = x + h / 6.0 * (v + 2.0 * v2 + 2.0 * v3 + v4);
        let vn = v + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
        t += h;
        if xn <= 0.0 {
            // left contact at x = 0: interpolate v linearly to the crossing
            let s = x / (x - xn);
            return (-(v + s * (vn - v)), t - h + s * h);
        }
        if clamp && t > h {
            let (_, f_new) = accel(xn, vn);
            if f_new <= 0.0 {
                let (_, f_old) = accel(x, v);
                let s = f_old / (f_old - f_new);
                return (-(v + s * (vn - v)), t - h + s * h);
            }
        }
        x = xn;
        v = vn;
    }
    (0.0, t)
}

/// ζ that gives restitution `e` (0 < e ≤ 1) for the law shape and clamp convention
/// (solved once per distinct (shape, e, clamp) in a process, then remembered).
pub fn zeta_for(shape: Shape, e: f64, clamp: bool) -> f64 {
    use std::collections::HashMap;
    use std::sync::{Mutex, OnceLock};
    type Cache = Mutex<HashMap<(bool, u64, bool), f64>>;
    static CACHE: OnceLock<Cache> = OnceLock::new();
    let key = (shape == Shape::Hertz, e.to_bits(), clamp);
    let cache = CACHE.get_or_init(|| Mutex::new(HashMap::new()));
    if let Some(z) = cache.lock().ok().and_then(|c| c.get(&key).copied()) {
        return z;
    }
    let z = solve_zeta(shape, e, clamp);
    if let Ok(mut c) = cache.lock() {
        c.insert(key, z);
    }
    z
}

fn solve_zeta(shape: Shape, e: f64, clamp: bool) -> f64 {
    if e >= 1.0 {
        return 0.0;
    }
    // restitution falls monotonically with ζ; bracket then bisect
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    while restitution(shape, hi, clamp) > e && hi < 1e3 {
        hi *= 2.0;
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if restitution(shape, mid, clamp) > e {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-9 * hi {
            break;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_unclamped_matches_closed_form() {
        for e in [0.1, 0.3, 0.5, 0.7, 0.9] {
            let z = zeta_for(Shape::Linear, e, false);
            assert!((z - zeta_linear_unclamped(e)).abs() < 1e-6, "e={e} z={z}");
        }
    }

    #[test]
    fn linear_clamped_matches_validation_table() {
        // validation.md §1: (target e, ζ without clamp -> e realised with clamp, ζ with clamp)
        let table = [
            (0.1, 0.59116, 0.25273, 1.2432),
            (0.3, 0.35786, 0.39714, 0.4972),
            (0.5, 0.21545, 0.55028, 0.2553),
            (0.7, 0.11281, 0.71820, 0.1222),
            (0.9, 0.03352, 0.90203, 0.0343),
        ];
        for (e, z_free, e_clamped, z_clamp) in table {
            let got = restitution(Shape::Linear, z_free, true);
            assert!(
                (got - e_clamped).abs() < 1e-4,
                "e={e}: {got} vs {e_clamped}"
            );
            let z = zeta_for(Shape::Linear, e, true);
            // table values are given to 4–5 significant digits
            assert!(
                (z - z_clamp).abs() < 1e-3 * z_clamp.max(0.1),
                "e={e}: {z} vs {z_clamp}"
            );
        }
    }
}
