//! Per-law checks: forces against their potentials and definitions, Coulomb stick/slip
//! transitions, rolling torque caps.

use mixdem::contact::normal::{Hertz, LinearSpringDashpot, NormalLaw, WaltonBraun};
use mixdem::contact::rolling::{ConstantTorque, RollingLaw, SpringDashpot};
use mixdem::contact::tangential::{Coulomb, LinearSpring, TangentialLaw, rotate_into_plane};
use mixdem::contact::{ContactState, Kinematics, PairGeometry};
use mixdem::math::Vec3;
use mixdem::model::FrictionMode;

fn kin(overlap: f64) -> Kinematics {
    Kinematics {
        overlap,
        overlap_rate: 0.0,
        normal: Vec3::Z,
        v_t: Vec3::ZERO,
        dxi_t: Vec3::ZERO,
        w_rel: Vec3::ZERO,
        dtheta: Vec3::ZERO,
        grain_speed_sq: 0.0,
    }
}

const GEO: PairGeometry = PairGeometry {
    r_eff: 0.005,
    m_eff: 1e-3,
    i_roll: 1e-8,
    radii: (0.01, 0.01),
};

/// Hertz force is −dU/dδ of U = (8/15) E* √R* δ^{5/2}, and its stiffness is dF/dδ
/// (central differences, relative error O(h²) ≈ 1e-8).
#[test]
fn hertz_force_is_gradient_of_energy() {
    let law = NormalLaw::Hertz(Hertz { e_star: 1e8 });
    let u = |d: f64| 8.0 / 15.0 * 1e8 * GEO.r_eff.sqrt() * d.powf(2.5);
    let mut s = ContactState::default();
    for d in [1e-6, 1e-5, 1e-4] {
        let h = d * 1e-4;
        let f = law.force(&GEO, &kin(d), &mut s);
        let du = (u(d + h) - u(d - h)) / (2.0 * h);
        assert!((f.total() - du).abs() / du < 1e-6, "δ={d}");
        let df = (law.force(&GEO, &kin(d + h), &mut s).total()
            - law.force(&GEO, &kin(d - h), &mut s).total())
            / (2.0 * h);
        assert!((f.stiffness - df).abs() / df < 1e-6);
    }
}

/// Walton–Braun: loading on k1, unloading on k2 from δ_max, reloading on k2 back to the
/// k1 line, never attractive.
#[test]
fn walton_braun_latches() {
    let law = WaltonBraun {
        k_load: 1.0,
        k_unload: 4.0,
    };
    let mut s = ContactState::default();
    assert_eq!(law.force(&kin(1.0), &mut s).total(), 1.0);
    assert!((law.force(&kin(0.9), &mut s).total() - 4.0 * (0.9 - 0.75)).abs() < 1e-12);
    assert_eq!(law.force(&kin(0.7), &mut s).total(), 0.0);
    // reloading on k2 up to δ_max, then k1 again
    assert!((law.force(&kin(0.95), &mut s).total() - 0.8).abs() < 1e-12);
    assert_eq!(law.force(&kin(1.2), &mut s).total(), 1.2);
    assert_eq!(s.delta_max, 1.2);
}

/// The tangential spring rotated into a new tangent plane keeps its length and lies in
/// the plane.
#[test]
fn spring_rotation_keeps_length_in_plane() {
    let xi = Vec3::new(1e-5, -2e-5, 0.0);
    let n = Vec3::new(0.1, 0.2, 1.0).normalize();
    let r = rotate_into_plane(xi, n);
    assert!((r.length() - xi.length()).abs() < 1e-18);
    assert!(r.dot(n).abs() < 1e-18);
}

/// Coulomb with μ_s = 0.6, μ_d = 0.3: a force below μ_s F_n holds; above it the contact
/// slides at μ_d; it sticks again only once the slip speed is ≤ ε.
#[test]
fn static_dynamic_friction_transitions() {
    let friction = Coulomb::new(0.6, 0.3, &FrictionMode::SlipSpeed { epsilon_m_s: 1e-4 });
    let law = TangentialLaw::Spring(LinearSpring {
        k: 1000.0,
        zeta: 0.0,
    });
    let fn_n = 1.0;
    let mut s = ContactState::default();
    let mut k = kin(1e-5);
    // 0.5 mm of spring: 0.5 N < μ_s F_n = 0.6 N: holds
    k.dxi_t = Vec3::new(5e-4, 0.0, 0.0);
    let f = law.force(&GEO, &k, fn_n, &friction, &mut s);
    assert!((f.x + 0.5).abs() < 1e-12 && !s.sliding);
    // another 0.2 mm: 0.7 N > 0.6 N: slides at μ_d
    k.dxi_t = Vec3::new(2e-4, 0.0, 0.0);
    k.v_t = Vec3::new(0.01, 0.0, 0.0);
    let f = law.force(&GEO, &k, fn_n, &friction, &mut s);
    assert!(s.sliding && (f.length() - 0.3).abs() < 1e-12, "{f:?}");
    // still slipping above ε: stays at μ_d although the spring would allow more
    k.dxi_t = Vec3::new(1e-5, 0.0, 0.0);
    let f = law.force(&GEO, &k, fn_n, &friction, &mut s);
    assert!(s.sliding && (f.length() - 0.3).abs() < 1e-12);
    // slip speed drops to ε: sticks again, μ_s applies
    k.v_t = Vec3::new(5e-5, 0.0, 0.0);
    k.dxi_t = Vec3::new(2.5e-4, 0.0, 0.0);
    let f = law.force(&GEO, &k, fn_n, &friction, &mut s);
    assert!(
        !s.sliding && (f.length() - 0.55).abs() < 1e-9,
        "{f:?} {s:?}"
    );
}

/// The paper's variant: μ_s only while the grains move at ε or less.
#[test]
fn grain_speed_friction_variant() {
    let friction = Coulomb::new(0.6, 0.3, &FrictionMode::GrainSpeed { epsilon_m_s: 1e-3 });
    let law = TangentialLaw::Spring(LinearSpring {
        k: 1000.0,
        zeta: 0.0,
    });
    let mut k = kin(1e-5);
    k.dxi_t = Vec3::new(5e-4, 0.0, 0.0);
    let mut s = ContactState::default();
    k.grain_speed_sq = 1e-8;
    assert!((law.force(&GEO, &k, 1.0, &friction, &mut s).length() - 0.5).abs() < 1e-12);
    let mut s = ContactState::default();
    k.grain_speed_sq = 1.0;
    assert!((law.force(&GEO, &k, 1.0, &friction, &mut s).length() - 0.3).abs() < 1e-12);
}

/// Rolling: the constant torque is μ_r R* F_n against the rolling velocity and ignores
/// twist; the spring-dashpot torque grows with the rotation and is capped at μ_r R* F_n.
#[test]
fn rolling_torques() {
    let law = RollingLaw::ConstantTorque(ConstantTorque { mu_r: 0.1 });
    let mut k = kin(1e-5);
    let mut s = ContactState::default();
    k.w_rel = Vec3::new(0.0, 3.0, 7.0); // the z part is twist about the normal
    let m = law.torque(&GEO, &k, 2.0, 1e4, &mut s);
    assert!(
        (m - Vec3::new(0.0, -0.1 * GEO.r_eff * 2.0, 0.0)).length() < 1e-15,
        "{m:?}"
    );

    let law = RollingLaw::SpringDashpot(SpringDashpot {
        mu_r: 0.1,
        damping: 0.0,
    });
    let kn = 1e4;
    let kr = 2.25 * kn * 0.01 * GEO.r_eff * GEO.r_eff;
    let mut s = ContactState::default();
    k.w_rel = Vec3::ZERO;
    k.dtheta = Vec3::new(1e-4, 0.0, 0.0);
    let m = law.torque(&GEO, &k, 2.0, kn, &mut s);
    assert!((m.x + kr * 1e-4).abs() < 1e-15);
    k.dtheta = Vec3::new(10.0, 0.0, 0.0);
    let m = law.torque(&GEO, &k, 2.0, kn, &mut s);
    assert!((m.length() - 0.1 * GEO.r_eff * 2.0).abs() < 1e-15);
}

/// Linear spring-dashpot damping coefficient c = 2ζ√(m* k).
#[test]
fn linear_dashpot_coefficient() {
    let law = NormalLaw::Linear(LinearSpringDashpot { k: 1e4, zeta: 0.3 });
    let mut k = kin(0.0);
    k.overlap_rate = 1.0;
    let f = law.force(&GEO, &k, &mut ContactState::default());
    assert!((f.viscous - 2.0 * 0.3 * (GEO.m_eff * 1e4f64).sqrt()).abs() < 1e-12);
}
