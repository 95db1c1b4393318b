//! Chung & Ooi (2011) tests 5–8: oblique and spinning impacts (validation.md §4), with the
//! rigid-body gross-sliding limits they are checked against.
//!
//! Geometry: the impact is along z, tangential motion and spin about y along x. For a
//! sphere of radius R whose contact point is at −R ẑ, the contact point moves at
//! v_x − R ω_y; in gross sliding the tangential impulse is μ(1+e) m* V_n, which changes
//! v_x by μ(1+e) m* V_n / m and R ω_y by 2.5 times that (I = 2/5 m R²).

use crate::math::Vec3;
use crate::model::*;
use crate::run::BackendKind;

use super::build::*;

/// After one impact: the first sphere's tangential velocity v_x (m/s) and spin ω_y (rad/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rebound {
    /// v_x after (m/s).
    pub v_x: f64,
    /// ω_y after (rad/s).
    pub w_y: f64,
    /// The tangential force was at the Coulomb limit μ F_n at every step the contact was
    /// closed (gross sliding throughout: the regime the rigid-body formulas describe).
    pub slid_throughout: bool,
}

/// What hits what.
#[derive(Clone, Copy, Debug)]
pub enum Partner {
    /// A rigid plane z = 0.
    Plane,
    /// A second sphere of the same size and material above the first, approaching with
    /// the opposite velocity and spin (surfaces sliding past each other at 2 R ω0).
    Twin,
    /// A sphere of 5 R and 1000× the density at rest above the first.
    Heavy,
}

/// Sphere 1 (material `m`, radius `r`) at (v_t, 0, ∓v_n) with spin (0, ω0, 0) against
/// `partner`; Hertz–Mindlin, e and μ of `m`, g = 0, dt at `safety` of the limit.
#[allow(clippy::too_many_arguments)]
pub fn impact(
    m: Material,
    r: f64,
    v_n: f64,
    v_t: f64,
    w0: f64,
    partner: Partner,
    safety: f64,
    backend: BackendKind,
) -> Rebound {
    let mu = m.mu_dynamic;
    let mut heavy = m.clone();
    heavy.density_kg_m3 *= 1000.0;
    heavy.name = "heavy".into();
    // the plane: rigid, with the sphere's e and μ (the pair takes the mean of μ)
    let mut wall = m.clone();
    wall.young_pa = 1e30;
    wall.name = "rigid wall".into();
    let mats = vec![m, wall, heavy];
    let l = laws(
        NormalLawKind::HertzMindlin,
        TangentialLawKind::Mindlin,
        true,
    );
    let mut g = GrainSet::default();
    let mut walls = vec![];
    // sphere 1 above its partner, moving down (−z) into it
    g.push(r, 0, 0, Vec3::new(0.0, 0.0, r), Vec3::new(v_t, 0.0, -v_n));
    g.angular_velocity[0] = Vec3::new(0.0, w0, 0.0);
    match partner {
        Partner::Plane => walls.push(plane(Vec3::ZERO, Vec3::Z, 1)),
        // the point image of sphere 1 through the contact point: the same spin vector
        Partner::Twin => {
            g.push(r, 0, 0, Vec3::new(0.0, 0.0, -r), Vec3::new(-v_t, 0.0, v_n));
            g.angular_velocity[1] = Vec3::new(0.0, w0, 0.0);
        }
        Partner::Heavy => g.push(5.0 * r, 2, 0, Vec3::new(0.0, 0.0, -5.0 * r), Vec3::ZERO),
    }
    let mut model = model(mats, l, g, walls, Vec3::ZERO);
    model.control.expected_speed_m_s = 2.0 * (v_n + v_t.abs() + (w0 * r).abs());
    let dt = auto_dt(&model, safety);
    // start 2.37 steps of approach apart: an arbitrary phase of the step grid
    let closing = if matches!(partner, Partner::Twin) {
        2.0
    } else {
        1.0
    };
    model.grains.position[0].z += closing * 2.37 * v_n * dt;
    let mut s = sim(&model, backend, dt, Some(1), None);
    let touching = |s: &crate::run::Simulation| {
        let st = s.stats();
        st.grain_contacts + st.wall_contacts > 0
    };
    let mut touched = false;
    let mut slid_throughout = true;
    for _ in 0..10_000_000 {
        s.step();
        let t = touching(&s);
        touched |= t;
        if touched && !t {
            break;
        }
        if t {
            // one contact, normal along z: F_n = |f_z|, F_t = the force in the plane
            let f = s.state.f[0];
            let f_t = (f.x * f.x + f.y * f.y).sqrt();
            slid_throughout &= f_t >= (1.0 - 1e-9) * mu * f.z.abs();
        }
    }
    Rebound {
        v_x: s.state.v[0].x,
        w_y: s.state.w[0].y,
        slid_throughout,
    }
}

/// Rigid-body gross sliding: sphere 1's (v_x, ω_y) after the impact, in the module's
/// convention, for partner `p` (Twin: m* = m/2 at twice the approach speed; Heavy, Plane:
/// m* = m). `None` when the contact point would stop sliding (the sticking branch).
pub fn sliding_reference(
    r: f64,
    v_n: f64,
    v_t: f64,
    w0: f64,
    e: f64,
    mu: f64,
    p: Partner,
) -> Option<Rebound> {
    // the contact point's velocity before, relative to the partner's
    let own = v_t - r * w0;
    let (rel, stop_per_dv) = match p {
        Partner::Twin => (2.0 * own, 7.0),
        _ => (own, 3.5),
    };
    // sphere 1's Δv_x per impact in gross sliding: μ(1+e) m* V_rel,n / m, which is
    // μ(1+e) V_n for all three partners
    let dv = mu * (1.0 + e) * v_n;
    if rel.abs() < stop_per_dv * dv {
        return None;
    }
    let sign = rel.signum();
    Some(Rebound {
        v_x: v_t - sign * dv,
        w_y: w0 + sign * 2.5 * dv / r,
        slid_throughout: true,
    })
}
