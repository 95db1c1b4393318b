//! The body world against closed forms: a compound pendulum's period, a sprung piston's
//! frequency, a motor holding its speed or accelerating against a load.

use super::{BodyWorld, JointSpec, Motor};
use crate::dynamics::bodies::BodyMass;
use crate::math::{Quat, Vec3};

/// A solid sphere's mass properties at `c`.
fn ball(m: f64, r: f64, c: Vec3) -> BodyMass {
    let i = 0.4 * m * r * r;
    BodyMass {
        mass_kg: m,
        com_m: c,
        inertia_kg_m2: [[i, 0.0, 0.0], [0.0, i, 0.0], [0.0, 0.0, i]],
    }
}

/// Times at which `x(t)` crosses zero upwards, interpolated.
fn upward_crossings(xs: &[(f64, f64)]) -> Vec<f64> {
    xs.windows(2)
        .filter(|w| w[0].1 < 0.0 && w[1].1 >= 0.0)
        .map(|w| w[0].0 + (w[1].0 - w[0].0) * w[0].1 / (w[0].1 - w[1].1))
        .collect()
}

/// The mean period from the first to the last upward crossing.
fn period(xs: &[(f64, f64)]) -> f64 {
    let c = upward_crossings(xs);
    assert!(c.len() >= 3, "too few swings: {c:?}");
    (c[c.len() - 1] - c[0]) / (c.len() - 1) as f64
}

#[test]
fn a_hinged_pendulum_swings_with_its_closed_form_period_and_keeps_its_energy() {
    // a 2 kg ball of 5 cm radius 0.3 m below a hinge about y; gravity −z
    let (m, r, l, g) = (2.0, 0.05, 0.3, 9.81);
    let dt = 1e-4;
    let mut w = BodyWorld::new(Vec3::new(0.0, 0.0, -g), dt);
    let theta0: f64 = 0.02;
    let c = Vec3::new(l * theta0.sin(), 0.0, -l * theta0.cos());
    let id = w.add(
        &ball(m, r, c),
        Quat::IDENTITY,
        (Vec3::ZERO, Vec3::ZERO),
        true,
        JointSpec::Revolute {
            point_m: Vec3::ZERO,
            axis: Vec3::Y,
            limits: None,
            spring: None,
            motor: None,
        },
    );
    // I about the hinge: 2/5 m r² + m l²; T = 2π √(I / (m g l)) (1 + θ0²/16 + …)
    let i_pivot = 0.4 * m * r * r + m * l * l;
    let t_closed =
        std::f64::consts::TAU * (i_pivot / (m * g * l)).sqrt() * (1.0 + theta0 * theta0 / 16.0);
    let energy = |w: &BodyWorld| {
        let (p, _) = w.pose(id);
        let (v, s) = w.velocity(id);
        0.5 * m * v.length_squared() + 0.5 * 0.4 * m * r * r * s.length_squared() + m * g * p.z
    };
    let e0 = energy(&w);
    let swing = m * g * l * (1.0 - theta0.cos());
    let mut xs = Vec::new();
    let steps = (10.0 * t_closed / dt) as usize;
    let mut worst: f64 = 0.0;
    for k in 0..steps {
        w.step(&[]);
        xs.push(((k + 1) as f64 * dt, w.pose(id).0.x));
        worst = worst.max((energy(&w) - e0).abs());
    }
    let t = period(&xs);
    assert!(
        (t / t_closed - 1.0).abs() < 1e-3,
        "period {t} s against {t_closed} s"
    );
    // the hinge holds: the ball stays at l from it
    let (p, _) = w.pose(id);
    assert!((p.length() / l - 1.0).abs() < 1e-4, "{p}");
    // energy: within 1% of the swing's, no drift over ten periods
    assert!(
        worst < 0.01 * swing,
        "energy off by {worst} J of a {swing} J swing"
    );
}

#[test]
fn a_sprung_piston_oscillates_at_root_k_over_m() {
    let (m, k) = (0.5, 200.0);
    let dt = 1e-4;
    let mut w = BodyWorld::new(Vec3::ZERO, dt);
    let id = w.add(
        &ball(m, 0.02, Vec3::new(0.0, 0.0, 0.01)),
        Quat::IDENTITY,
        (Vec3::ZERO, Vec3::ZERO),
        false,
        JointSpec::Prismatic {
            axis: Vec3::Z,
            limits: None,
            spring: Some((k, 0.0, -0.01)),
            motor: None,
        },
    );
    let t_closed = std::f64::consts::TAU * (m / k).sqrt();
    let mut xs = Vec::new();
    for s in 0..(8.0 * t_closed / dt) as usize {
        w.step(&[]);
        xs.push(((s + 1) as f64 * dt, w.pose(id).0.z));
    }
    let t = period(&xs);
    assert!(
        (t / t_closed - 1.0).abs() < 1e-3,
        "period {t} s against {t_closed} s"
    );
    // it slides on its axis only
    let (p, _) = w.pose(id);
    assert!(p.x.abs() < 1e-9 && p.y.abs() < 1e-9, "{p}");
}

/// A disc on a hinge about z driven by `motor` against a resisting torque `load` (N m);
/// the spin after `secs`, and the motor's torque then.
fn driven(motor: Motor, load: f64, secs: f64) -> (f64, f64, f64) {
    let dt = 1e-4;
    let mut w = BodyWorld::new(Vec3::ZERO, dt);
    let (m, r) = (3.0, 0.1);
    let i_axis = 0.5 * m * r * r;
    let disc = BodyMass {
        mass_kg: m,
        com_m: Vec3::ZERO,
        inertia_kg_m2: [
            [0.25 * m * r * r, 0.0, 0.0],
            [0.0, 0.25 * m * r * r, 0.0],
            [0.0, 0.0, i_axis],
        ],
    };
    let id = w.add(
        &disc,
        Quat::IDENTITY,
        (Vec3::ZERO, Vec3::ZERO),
        false,
        JointSpec::Revolute {
            point_m: Vec3::ZERO,
            axis: Vec3::Z,
            limits: None,
            spring: None,
            motor: Some(motor),
        },
    );
    for _ in 0..(secs / dt).round() as usize {
        w.step(&[(Vec3::ZERO, Vec3::new(0.0, 0.0, -load))]);
    }
    (w.velocity(id).1.z, w.motor_torque(id).unwrap(), i_axis)
}

#[test]
fn a_motor_holds_its_speed_under_a_load_it_can_carry_and_accelerates_at_t_minus_load_over_i_when_it_cannot_reach_it()
 {
    let load = 0.4;
    // 2 N m against 0.4: at 10 rad/s after 0.5 s (it gets there in 0.1 s), giving the load
    let (spin, torque, _) = driven(
        Motor::Speed {
            target: 10.0,
            max: 2.0,
        },
        load,
        0.5,
    );
    assert!((spin / 10.0 - 1.0).abs() < 5e-3, "spin {spin}");
    assert!(
        (torque / load - 1.0).abs() < 5e-3,
        "shaft torque {torque} against {load}"
    );
    // an unreachable target: full torque, α = (T − load)/I
    let (spin, torque, i) = driven(
        Motor::Speed {
            target: 1e6,
            max: 2.0,
        },
        load,
        0.2,
    );
    let want = (2.0 - load) / i * 0.2;
    assert!(
        (spin / want - 1.0).abs() < 5e-3,
        "spin {spin} against {want}"
    );
    assert!((torque / 2.0 - 1.0).abs() < 5e-3, "torque {torque}");
    // a prescribed torque is what it says
    let (spin, torque, i) = driven(Motor::Torque(1.0), load, 0.2);
    assert!(
        (spin / ((1.0 - load) / i * 0.2) - 1.0).abs() < 5e-3,
        "spin {spin}"
    );
    assert_eq!(torque, 1.0);
}

/// A world with gravity `g` over a fixed floor (its top at z = 0) and the pair
/// coefficients of one material.
fn over_floor(g: Vec3, k: crate::dynamics::bodies::PairCoefficients) -> BodyWorld {
    use crate::dynamics::bodies::BodyShape;
    let mut w = BodyWorld::new(g, 1e-4);
    w.set_pairs(1, vec![k]);
    let floor =
        crate::geometry::generate::cuboid(Vec3::new(-2.0, -2.0, -0.1), Vec3::new(2.0, 2.0, 0.0));
    w.add_collider(None, &BodyShape::Mesh(floor), 0).unwrap();
    w
}

#[test]
fn a_ball_bounces_off_a_body_with_the_pairs_restitution() {
    use crate::dynamics::bodies::{BodyShape, PairCoefficients};
    let (g, h, r, e) = (9.81, 0.2, 0.05, 0.5);
    let k = PairCoefficients {
        restitution: e,
        mu_static: 0.3,
        mu_dynamic: 0.3,
    };
    let mut w = over_floor(Vec3::new(0.0, 0.0, -g), k);
    let id = w.add(
        &ball(1.0, r, Vec3::new(0.0, 0.0, r + h)),
        Quat::IDENTITY,
        (Vec3::ZERO, Vec3::ZERO),
        true,
        JointSpec::Free,
    );
    w.add_collider(Some(id), &BodyShape::Ball(r), 0).unwrap();
    // the fastest it rises after the first impact, against e √(2 g h)
    let mut up: f64 = 0.0;
    for _ in 0..(0.35 / 1e-4) as usize {
        w.step(&[]);
        up = up.max(w.velocity(id).0.z);
    }
    let want = e * (2.0 * g * h).sqrt();
    assert!(
        (up / want - 1.0).abs() < 0.01,
        "rebound {up} m/s against {want}"
    );
}

#[test]
fn a_block_sticks_below_the_static_angle_and_slides_at_g_sin_minus_mu_dynamic_cos_above_it() {
    use crate::dynamics::bodies::{BodyShape, PairCoefficients};
    let k = PairCoefficients {
        restitution: 0.0,
        mu_static: 0.5,
        mu_dynamic: 0.3,
    };
    let (g, m, a) = (9.81, 1.0, 0.05);
    let cube = BodyMass {
        mass_kg: m,
        com_m: Vec3::new(0.0, 0.0, a),
        inertia_kg_m2: [
            [m * a * a * 8.0 / 12.0, 0.0, 0.0],
            [0.0, m * a * a * 8.0 / 12.0, 0.0],
            [0.0, 0.0, m * a * a * 8.0 / 12.0],
        ],
    };
    // the incline as gravity tilted by θ from the floor's normal
    let slide = |theta_deg: f64, secs: f64| {
        let t = theta_deg.to_radians();
        let mut w = over_floor(Vec3::new(g * t.sin(), 0.0, -g * t.cos()), k);
        let id = w.add(
            &cube,
            Quat::IDENTITY,
            (Vec3::ZERO, Vec3::ZERO),
            true,
            JointSpec::Free,
        );
        w.add_collider(Some(id), &BodyShape::Cuboid(Vec3::splat(a)), 0)
            .unwrap();
        for _ in 0..(secs / 1e-4) as usize {
            w.step(&[]);
        }
        (w.velocity(id).0.x, t)
    };
    // tan 20° = 0.36: above μ_d, below μ_s: it sticks (it would slide on μ_d alone)
    let (v, _) = slide(20.0, 0.3);
    assert!(v.abs() < 1e-3, "slid at {v} m/s");
    // tan 35° = 0.70: above μ_s, it slides, on μ_d
    let (v, t) = slide(35.0, 0.3);
    let want = g * (t.sin() - 0.3 * t.cos()) * 0.3;
    assert!((v / want - 1.0).abs() < 0.01, "{v} m/s against {want}");
}

#[test]
fn a_saved_world_goes_on_bit_identically() {
    use crate::dynamics::bodies::{BodyShape, PairCoefficients};
    let k = PairCoefficients {
        restitution: 0.5,
        mu_static: 0.5,
        mu_dynamic: 0.3,
    };
    // a ball bouncing on the floor (contacts in the narrow phase) and a motor-driven
    // hinged arm with a spring-loaded slider (joints with motor impulses to warm-start)
    let mut w = over_floor(Vec3::new(0.5, 0.0, -9.81), k);
    let b = w.add(
        &ball(1.0, 0.05, Vec3::new(0.0, 0.0, 0.2)),
        Quat::IDENTITY,
        (Vec3::new(0.3, 0.1, 0.0), Vec3::new(0.0, 2.0, 0.0)),
        true,
        JointSpec::Free,
    );
    w.add_collider(Some(b), &BodyShape::Ball(0.05), 0).unwrap();
    let arm = w.add(
        &ball(2.0, 0.05, Vec3::new(0.3, 1.0, 0.5)),
        Quat::IDENTITY,
        (Vec3::ZERO, Vec3::ZERO),
        true,
        JointSpec::Revolute {
            point_m: Vec3::new(0.0, 1.0, 0.5),
            axis: Vec3::Y,
            limits: None,
            spring: Some((5.0, 0.1, 0.0)),
            motor: None,
        },
    );
    let slider = w.add(
        &ball(0.5, 0.02, Vec3::new(0.0, -1.0, 0.5)),
        Quat::IDENTITY,
        (Vec3::ZERO, Vec3::ZERO),
        false,
        JointSpec::Prismatic {
            axis: Vec3::X,
            limits: Some([-0.1, 0.1]),
            spring: None,
            motor: Some(Motor::Speed {
                target: 0.5,
                max: 0.2,
            }),
        },
    );
    let load = [
        (Vec3::ZERO, Vec3::ZERO),
        (Vec3::ZERO, Vec3::new(0.0, 0.3, 0.0)),
    ];
    for _ in 0..3000 {
        w.step(&load);
    }
    let saved = w.save();
    let state = |w: &BodyWorld| -> Vec<u64> {
        [b, arm, slider]
            .iter()
            .flat_map(|&id| {
                let ((p, q), (v, s)) = (w.pose(id), w.velocity(id));
                let mut x = p.to_array().to_vec();
                x.extend(q.to_array());
                x.extend(v.to_array());
                x.extend(s.to_array());
                x.push(w.motor_torque(id).unwrap_or(0.0));
                x
            })
            .map(f64::to_bits)
            .collect()
    };
    for _ in 0..3000 {
        w.step(&load);
    }
    let mut r = BodyWorld::restore(&saved).unwrap();
    for _ in 0..3000 {
        r.step(&load);
    }
    assert_eq!(state(&w), state(&r));
    // the state was not trivial: the slider moved under its motor's 0.2 N (0.4 m/s²:
    // 0.072 m in 0.6 s) and the ball left where it started
    assert!(
        (w.pose(slider).0.x - 0.072).abs() < 1e-3,
        "{:?}",
        w.pose(slider)
    );
    assert!(w.pose(b).0.x > 0.1, "{:?}", w.pose(b));
    assert!(BodyWorld::restore(&saved[..saved.len() / 2]).is_err());
}

#[test]
fn a_torque_between_two_hinged_bodies_turns_them_apart_and_keeps_their_angular_momentum() {
    // two discs on one axis in zero gravity, the second hinged to the first (which is
    // free) with a prescribed torque T: α₂ = T/I₂, α₁ = −T/I₁, total spin zero throughout
    const TQ: f64 = 0.05;
    let dt = 1e-4;
    let mut w = BodyWorld::new(Vec3::ZERO, dt);
    let disc = |m: f64, r: f64, z: f64| BodyMass {
        mass_kg: m,
        com_m: Vec3::new(0.0, 0.0, z),
        inertia_kg_m2: [
            [0.25 * m * r * r, 0.0, 0.0],
            [0.0, 0.25 * m * r * r, 0.0],
            [0.0, 0.0, 0.5 * m * r * r],
        ],
    };
    let (d1, d2) = (disc(3.0, 0.1, 0.0), disc(1.0, 0.05, 0.02));
    let still = (Vec3::ZERO, Vec3::ZERO);
    let a = w.add(&d1, Quat::IDENTITY, still, false, JointSpec::Free);
    let b = w.add_to(
        &d2,
        Quat::IDENTITY,
        still,
        false,
        JointSpec::Revolute {
            point_m: Vec3::new(0.0, 0.0, 0.01),
            axis: Vec3::Z,
            limits: None,
            spring: None,
            motor: Some(Motor::Torque(TQ)),
        },
        Some(a),
    );
    let secs = 0.1;
    for _ in 0..(secs / dt).round() as usize {
        w.step(&[]);
    }
    let (i1, i2) = (d1.inertia_kg_m2[2][2], d2.inertia_kg_m2[2][2]);
    let (w1, w2) = (w.velocity(a).1.z, w.velocity(b).1.z);
    assert!((w2 / (TQ / i2 * secs) - 1.0).abs() < 5e-3, "ω₂ {w2}");
    assert!((w1 / (-TQ / i1 * secs) - 1.0).abs() < 5e-3, "ω₁ {w1}");
    assert!(
        (i1 * w1 + i2 * w2).abs() < 1e-9 * i2 * w2.abs(),
        "{}",
        i1 * w1 + i2 * w2
    );
    // the joint's rate is the spin of the one relative to the other
    assert!((w.joint_rate(b).unwrap() - (w2 - w1)).abs() < 1e-12);
    let (p1, p2) = (w.velocity(a).0, w.velocity(b).0);
    assert!((d1.mass_kg * p1 + d2.mass_kg * p2).length() < 1e-12);
}
