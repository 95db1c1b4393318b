//! A sphere on an incline with Coulomb friction (validation.md §5).
//!
//! The incline is modelled by tilting gravity: the floor is the plane z = 0 (normal +z) and
//! gravity is g (sin θ, 0, −cos θ), g = 9.81 m/s². The grain is a 5 mm glass-like sphere
//! (E = 1e7 Pa, ν = 0.25, ρ = 2500 kg/m³) on a rigid floor, Hertz–Mindlin normal law with
//! Mindlin tangential stiffness, e = 0.5 to damp the transients.
//!
//! Parameters: δ_eq = (3 m g/(4 E* √R))^{2/3} = 5.5 µm (δ/R = 1.1e-3); the contact's
//! small-oscillation frequencies are ω_n = √(S_n/m) ≈ 1.6e3 rad/s (normal, S_n = 2E*√(Rδ))
//! and ω_t = √(3.5 k_t/m) ≈ 2.8e3 rad/s (tangential with free rotation, k_t = 8G*√(Rδ)),
//! so the shortest contact half-period is t_c = π/ω_t ≈ 1.1 ms; dt = t_c/100 (computed).
//!
//! The lever arm of the contact force is R − δ, so the rigid-sphere closed forms are off by
//! O(δ/R) = 1e-3, a tenth of the 1% tolerances.

mod common;

use common::*;
use mixdem::math::Vec3;
use mixdem::model::*;
use mixdem::run::Simulation;

const G: f64 = 9.81;
const R: f64 = 0.005;
const RHO: f64 = 2500.0;
const YOUNG: f64 = 1e7;
const NU: f64 = 0.25;

fn e_star() -> f64 {
    // rigid floor: 1/E* = (1 − ν²)/E
    YOUNG / (1.0 - NU * NU)
}

fn g_star() -> f64 {
    // rigid floor: 1/G* = (2 − ν)/G
    YOUNG / (2.0 * (1.0 + NU)) / (2.0 - NU)
}

/// Equilibrium Hertz overlap under the normal load `load` (N).
fn overlap_eq(load: f64) -> f64 {
    (3.0 * load / (4.0 * e_star() * R.sqrt())).powf(2.0 / 3.0)
}

/// dt = t_c/100 with t_c the shortest half-period of the resting contact (normal, or
/// tangential with the rolling effective mass m/3.5).
fn time_step() -> f64 {
    let m = sphere_mass(R, RHO);
    let d = overlap_eq(m * G);
    let s_n = 2.0 * e_star() * (R * d).sqrt();
    let k_t = 8.0 * g_star() * (R * d).sqrt();
    let w = (s_n / m).sqrt().max((3.5 * k_t / m).sqrt());
    std::f64::consts::PI / w / 100.0
}

fn tilted(theta: f64) -> Vec3 {
    G * Vec3::new(theta.sin(), 0.0, -theta.cos())
}

/// A grain resting on the floor at its equilibrium overlap under vertical gravity.
fn resting_grain(mu_s: f64, mu_d: f64, mode: FrictionMode, locked: bool) -> Simulation {
    let m = sphere_mass(R, RHO);
    let grain = material("glass", YOUNG, NU, RHO, 0.5, mu_s, mu_d);
    let floor = material("floor", 1e30, 0.3, 1.0, 0.5, mu_s, mu_d);
    let mut g = GrainSet::default();
    g.push(
        R,
        0,
        0,
        Vec3::new(0.0, 0.0, R - overlap_eq(m * G)),
        Vec3::ZERO,
    );
    g.rotation_locked[0] = locked;
    let mut l = laws(
        NormalLawKind::HertzMindlin,
        TangentialLawKind::Mindlin,
        true,
    );
    l.friction = mode;
    let md = model(
        vec![grain, floor],
        l,
        g,
        vec![plane(Vec3::ZERO, Vec3::Z, 1)],
        Vec3::new(0.0, 0.0, -G),
    );
    let mut sim = rapier_sim(&md, time_step());
    // a short settle with vertical gravity (the start is already the equilibrium)
    for _ in 0..200 {
        sim.step();
    }
    sim
}

/// Least-squares slope of y(t).
fn slope(t: &[f64], y: &[f64]) -> f64 {
    let n = t.len() as f64;
    let (tm, ym) = (t.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = t.iter().zip(y).map(|(a, b)| (a - tm) * (b - ym)).sum();
    let sxx: f64 = t.iter().map(|a| (a - tm) * (a - tm)).sum();
    sxy / sxx
}

/// Run `duration` s and fit dv_x/dt and dω_y/dt over [t_from, end] (relative to now).
fn accelerations(sim: &mut Simulation, t_from: f64, duration: f64) -> (f64, f64) {
    let t0 = sim.state.time;
    let (mut ts, mut vs, mut ws) = (Vec::new(), Vec::new(), Vec::new());
    while sim.state.time - t0 < duration {
        sim.step();
        let t = sim.state.time - t0;
        if t >= t_from {
            ts.push(t);
            vs.push(sim.state.v[0].x);
            ws.push(sim.state.w[0].y);
        }
        // it must stay in contact with the floor throughout
        assert_eq!(sim.stats().wall_contacts, 1, "lost contact at t = {t}");
    }
    (slope(&ts, &vs), slope(&ts, &ws))
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Rolling without slip, tan θ < 3.5 μ (μ_s = μ_d = 0.5; θ = 10°, 20°, 30°): the centre
/// accelerates at a = (5/7) g sin θ and the sphere rolls, R α = a, both within 1% (the
/// O(δ/R) lever-arm correction is 0.1%). Fit over 0.02–0.2 s after tilting: the tangential
/// transient of the sudden tilt decays in a few ms (ζ ≈ 0.2 at ω_t ≈ 2.8e3 rad/s).
#[test]
fn rolling_without_slip_below_the_friction_limit() {
    for deg in [10.0f64, 20.0, 30.0] {
        let theta = deg.to_radians();
        assert!(theta.tan() < 3.5 * 0.5);
        let mut sim = resting_grain(
            0.5,
            0.5,
            FrictionMode::SlipSpeed { epsilon_m_s: 1e-4 },
            false,
        );
        sim.integrator.gravity = tilted(theta);
        let (a, alpha) = accelerations(&mut sim, 0.02, 0.2);
        let a_ref = 5.0 / 7.0 * G * theta.sin();
        println!(
            "rolling θ={deg}°: a = {a:.6} vs {a_ref:.6} ({:.2e}); Rα = {:.6}",
            rel(a, a_ref),
            R * alpha
        );
        assert!(rel(a, a_ref) < 0.01, "θ={deg}°: a = {a} vs {a_ref}");
        assert!(
            rel(R * alpha, a_ref) < 0.01,
            "θ={deg}°: Rα = {} vs {a_ref}",
            R * alpha
        );
        // no slip: the contact point (lever arm R − δ = z, the centre's height) moves at most
        // at ε = 1e-4 m/s, the speed below which the friction law treats a contact as stuck,
        // while the centre moves at ≈ 0.2…0.7 m/s
        let s = &sim.state;
        let slip = s.v[0].x - s.x[0].z * s.w[0].y;
        println!("  v = {:.4} m/s, slip speed {slip:.2e} m/s", s.v[0].x);
        assert!(slip.abs() < 1e-4, "θ={deg}°: slip speed {slip}");
    }
}

/// Sliding, tan θ > 3.5 μ (μ_s = μ_d = 0.1, θ = 30°): a = g(sin θ − μ_d cos θ) and
/// R α = 2.5 μ_d g cos θ, both within 1% (the closed forms hold to O(δ/R) = 0.1%).
/// Fit over 0.02–0.2 s after the tilt.
#[test]
fn sliding_above_the_friction_limit() {
    let (mu, theta) = (0.1f64, 30f64.to_radians());
    assert!(theta.tan() > 3.5 * mu);
    let mut sim = resting_grain(mu, mu, FrictionMode::SlipSpeed { epsilon_m_s: 1e-4 }, false);
    sim.integrator.gravity = tilted(theta);
    let (a, alpha) = accelerations(&mut sim, 0.02, 0.2);
    let a_ref = G * (theta.sin() - mu * theta.cos());
    let ra_ref = 2.5 * mu * G * theta.cos();
    println!(
        "sliding: a = {a:.6} vs {a_ref:.6} ({:.2e}); Rα = {:.6} vs {ra_ref:.6} ({:.2e})",
        rel(a, a_ref),
        R * alpha,
        rel(R * alpha, ra_ref)
    );
    assert!(rel(a, a_ref) < 0.01, "a = {a} vs {a_ref}");
    assert!(
        rel(R * alpha, ra_ref) < 0.01,
        "Rα = {} vs {ra_ref}",
        R * alpha
    );
    // and it does slip: contact-point speed v − Rω grows
    let slip = sim.state.v[0].x - R * sim.state.w[0].y;
    assert!(slip > 0.1, "slip speed {slip}");
}

/// μ_s = 0.6, μ_d = 0.3, rotation locked (a block), tan θ = 0.45 between them.
/// `mode` selects the friction variant.
fn static_dynamic_hysteresis(mode: FrictionMode) {
    let (mu_s, mu_d) = (0.6, 0.3);
    let theta = 0.45f64.atan();
    let m = sphere_mass(R, RHO);

    // At rest: tilt slowly (0.1 s, ≫ the 1.1 ms contact period, so no overshoot of the
    // tangential spring can reach μ_s; a sudden tilt would overshoot to ≈ 1.5 × 0.45 > μ_s
    // and start it sliding — physics, not what is tested), then hold 0.2 s.
    let mut sim = resting_grain(mu_s, mu_d, mode.clone(), true);
    let x0 = sim.state.x[0].x;
    let ramp = 0.1;
    let t0 = sim.state.time;
    while sim.state.time - t0 < ramp {
        let s = ((sim.state.time - t0) / ramp).min(1.0);
        sim.integrator.gravity = tilted(s * theta);
        sim.step();
    }
    sim.integrator.gravity = tilted(theta);
    let t1 = sim.state.time;
    while sim.state.time - t1 < 0.2 {
        sim.step();
    }
    let dx = sim.state.x[0].x - x0;
    // elastic creep of the Mindlin spring: ξ = F_t/k_t at the tilted load
    let d_t = overlap_eq(m * G * theta.cos());
    let creep = m * G * theta.sin() / (8.0 * g_star() * (R * d_t).sqrt());
    println!(
        "{mode:?} at rest: Δx = {dx:.4e} m, creep F_t/k_t = {creep:.4e} m, v = {:.3e}",
        sim.state.v[0].x
    );
    // below 2× the creep (the brief's bound): a sliding block would have moved by
    // ½ a t² ≈ 3 cm in 0.2 s
    assert!(dx.abs() < 2.0 * creep, "Δx = {dx} vs creep {creep}");
    // in equilibrium the displacement is the spring's, exactly F_t/k_t; 5% covers what is
    // left of the transient
    assert!(rel(dx, creep) < 0.05, "Δx = {dx} vs creep {creep}");
    assert!(
        sim.state.v[0].x.abs() < 1e-6,
        "still moving: v = {}",
        sim.state.v[0].x
    );

    // Pushed: the same block given v_x = 0.2 m/s at the tilt keeps sliding, at
    // a = g(sin θ − μ_d cos θ), within 1% (fit 0.02–0.2 s after the push).
    let mut sim = resting_grain(mu_s, mu_d, mode.clone(), true);
    sim.integrator.gravity = tilted(theta);
    sim.state.v[0].x = 0.2;
    let (a, _) = accelerations(&mut sim, 0.02, 0.2);
    let a_ref = G * (theta.sin() - mu_d * theta.cos());
    println!(
        "{mode:?} pushed: a = {a:.6} vs {a_ref:.6} ({:.2e})",
        rel(a, a_ref)
    );
    assert!(rel(a, a_ref) < 0.01, "a = {a} vs {a_ref}");
    assert_eq!(sim.state.w[0], Vec3::ZERO, "rotation is locked");
}

/// Static/dynamic hysteresis, slip-speed friction (ε = 1e-4 m/s): a block at rest on
/// μ_d < tan θ < μ_s stays (Δx = the elastic creep F_t/k_t), a pushed one keeps sliding
/// with a = g(sin θ − μ_d cos θ).
#[test]
fn static_dynamic_hysteresis_slip_speed() {
    static_dynamic_hysteresis(FrictionMode::SlipSpeed { epsilon_m_s: 1e-4 });
}

/// The same with the paper's grain-speed variant (μ_s while the grain moves at ≤ ε):
/// the slow tilt keeps the creep speed (≈ 2e-5 m/s) below ε = 1e-4 m/s.
#[test]
fn static_dynamic_hysteresis_grain_speed() {
    static_dynamic_hysteresis(FrictionMode::GrainSpeed { epsilon_m_s: 1e-4 });
}
