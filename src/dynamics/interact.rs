//! Force evaluation of one contact, given its geometry. Both backends call this; they
//! differ only in how they find the contacts and where the contact histories live.
//!
//! The evaluation is a chain of pure functions (geometry → kinematics → law → forces on
//! both bodies: [`grain_pair`] / [`evaluate_pair`], [`wall_contact`] / [`evaluate_wall`]),
//! which the engine calls from many threads with each contact's own history.

use super::GrainState;
use super::ledger::{Loss, LossSum};
use crate::contact::{ContactOutput, ContactState, Kinematics, PairGeometry, PairLaw, PairTable};
use crate::math::Vec3;

/// Counters of one force evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StepStats {
    /// Grain–grain contacts (overlap > 0).
    pub grain_contacts: usize,
    /// Grain–wall contacts.
    pub wall_contacts: usize,
    /// Largest overlap divided by the smaller diameter of the pair.
    pub max_overlap_over_d: f64,
    /// The contact of that overlap: two grains, or a grain and [`WALL`] (None without
    /// contacts). Of equal overlaps the smaller pair, so the result does not depend on
    /// the order of evaluation.
    pub deepest: Option<[u32; 2]>,
    /// Energy the contacts took from the grains' motion in this step (`ledger`); zero
    /// for an evaluation that is not integrated across a step (the initial one).
    pub loss: LossSum,
}

/// The second member of [`StepStats::deepest`] when the contact is with a wall.
pub const WALL: u32 = u32::MAX;

impl StepStats {
    /// Merge the counters of two parts of an evaluation (order-independent).
    pub fn merge(self, o: StepStats) -> StepStats {
        let mut m = StepStats {
            grain_contacts: self.grain_contacts + o.grain_contacts,
            wall_contacts: self.wall_contacts + o.wall_contacts,
            loss: self.loss.merge(o.loss),
            ..self
        };
        if let Some(pair) = o.deepest {
            m.overlap(o.max_overlap_over_d, pair);
        }
        m
    }

    /// [`Self::overlap`] of a contact's `overlap` (m) over its grains' smaller diameter
    /// `d` (m), divided only where the quotient can reach the maximum: below the test's
    /// bound the rounded quotient is smaller than the maximum (the bound is 1e-12 below it,
    /// far more than the roundings of the product and the quotient), so the result is that
    /// of dividing every time.
    #[inline]
    pub fn overlap_by(&mut self, overlap: f64, d: f64, pair: [u32; 2]) {
        if overlap >= self.max_overlap_over_d * d * (1.0 - 1e-12) {
            self.overlap(overlap / d, pair);
        }
    }

    /// Take a contact's overlap over d into the maximum, with its grains.
    #[inline]
    pub fn overlap(&mut self, over_d: f64, pair: [u32; 2]) {
        let deeper = over_d > self.max_overlap_over_d
            || (over_d == self.max_overlap_over_d && self.deepest.is_none_or(|d| pair < d));
        if deeper {
            self.max_overlap_over_d = over_d;
            self.deepest = Some(pair);
        }
    }
}

/// Geometry of one grain–wall contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallContact {
    /// Wall index.
    pub wall: usize,
    /// Feature of the wall (triangle index, cylinder part), part of the contact's key.
    pub sub: u32,
    /// Unit vector from the grain centre towards the wall.
    pub normal: Vec3,
    /// Overlap (m), > 0.
    pub overlap: f64,
    /// Wall velocity at the contact point (m/s).
    pub wall_velocity: Vec3,
    /// Wall angular velocity (rad/s): the rolling resistance acts on the grain's spin
    /// relative to it.
    pub wall_spin: Vec3,
}

/// A touching grain pair, ready for its law.
#[derive(Clone, Copy, Debug)]
pub struct GrainPair {
    /// Kinematics at the contact.
    pub kin: Kinematics,
    /// Effective quantities; `geo.i_roll` is 0 here and set by [`evaluate_pair`] when the
    /// pair's rolling law uses it (three divisions saved on every other contact).
    pub geo: PairGeometry,
    /// I + m R² of grain i and of grain j (kg m²), for the rolling inertia.
    pub roll_inertia: (f64, f64),
    /// Lever arms from the centres of i and j to the contact point (m).
    pub arms: (f64, f64),
    /// The smaller diameter of the two grains (m), for the overlap statistic.
    pub d_min: f64,
}

/// What a grain pair contact does to both grains.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PairForces {
    /// Force on i (N); j gets −force_i.
    pub force_i: Vec3,
    /// Torque on i (N m).
    pub torque_i: Vec3,
    /// Torque on j (N m).
    pub torque_j: Vec3,
    /// Impulse correction on i (N s); j gets the opposite.
    pub impulse_i: Vec3,
    /// The power the contact takes from the pair's motion (W).
    pub loss: Loss,
}

/// What a wall contact does to its grain.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GrainForces {
    /// Force (N).
    pub force: Vec3,
    /// Torque (N m).
    pub torque: Vec3,
    /// Impulse correction (N s).
    pub impulse: Vec3,
    /// The power the contact takes from the grain's and the wall's motion (W).
    pub loss: Loss,
}

/// The contact of grains i and j, if they overlap.
#[inline]
pub fn grain_pair(s: &GrainState, i: usize, j: usize, dt: f64) -> Option<GrainPair> {
    grain_pair_for(s, i, j, dt, true)
}

/// [`grain_pair`], with `roll_inertia` left at 0 unless `roll` (no rolling law reads it:
/// the grains' moments of inertia are then not loaded at all).
#[inline]
pub fn grain_pair_for(
    s: &GrainState,
    i: usize,
    j: usize,
    dt: f64,
    roll: bool,
) -> Option<GrainPair> {
    let d = s.x[j] - s.x[i];
    let rsum = s.radius[i] + s.radius[j];
    let dist2 = d.length_squared();
    if dist2 >= rsum * rsum {
        return None;
    }
    grain_pair_close(s, i, j, d, dt, roll)
}

/// [`grain_pair_for`] for grains whose centres are closer than the sum of their radii,
/// `d` = x_j − x_i (a caller that has tested the distance already passes it on). None
/// only for coincident centres (no normal).
#[inline(always)]
pub fn grain_pair_close(
    s: &GrainState,
    i: usize,
    j: usize,
    d: Vec3,
    dt: f64,
    roll: bool,
) -> Option<GrainPair> {
    let (ri, rj) = (s.radius[i], s.radius[j]);
    let dist2 = d.length_squared();
    let rsum = ri + rj;
    if dist2 == 0.0 {
        return None;
    }
    let dist = dist2.sqrt();
    // one division for the three components
    let n = d * dist.recip();
    let overlap = rsum - dist;
    let (ai, aj) = (ri - 0.5 * overlap, rj - 0.5 * overlap);
    let rel =
        |vi: Vec3, wi: Vec3, vj: Vec3, wj: Vec3| (vi + wi.cross(ai * n)) - (vj + wj.cross(-aj * n));
    let v_rel = rel(s.v_pred[i], s.w_pred[i], s.v_pred[j], s.w_pred[j]);
    let v_half = rel(s.v[i], s.w[i], s.v[j], s.w[j]);
    let vn = v_rel.dot(n);
    let kin = Kinematics {
        overlap,
        overlap_rate: vn,
        normal: n,
        v_t: v_rel - vn * n,
        dxi_t: (v_half - v_half.dot(n) * n) * dt,
        w_rel: s.w_pred[i] - s.w_pred[j],
        dtheta: (s.w[i] - s.w[j]) * dt,
        grain_speed_sq: s.v_pred[i]
            .length_squared()
            .max(s.v_pred[j].length_squared()),
    };
    let (mi, mj) = (s.mass[i], s.mass[j]);
    let geo = PairGeometry {
        r_eff: ri * rj / rsum,
        m_eff: mi * mj / (mi + mj),
        i_roll: 0.0,
        radii: (ri, rj),
    };
    Some(GrainPair {
        kin,
        geo,
        roll_inertia: if roll {
            (s.inertia[i] + mi * ri * ri, s.inertia[j] + mj * rj * rj)
        } else {
            (0.0, 0.0)
        },
        arms: (ai, aj),
        d_min: 2.0 * ri.min(rj),
    })
}

/// Evaluate a touching grain pair with its law and history (`new`: the contact started in
/// this step); `correct`: apply the edge-impulse correction. Always inlined: the engine's
/// pair loop calls it from two places (touching pairs, bonded pairs apart), and a call
/// would cost the touching pairs ~5% of a step.
#[inline(always)]
pub fn evaluate_pair(
    c: &GrainPair,
    law: &PairLaw,
    state: &mut ContactState,
    new: bool,
    dt: f64,
    correct: bool,
) -> PairForces {
    evaluate_pair_with::<true>(c, law, state, new, dt, correct)
}

/// [`evaluate_pair`], with cohesion looked at only if `COHESION` (a run without any
/// cohesion law takes `false`: the same results, and the loop it had before cohesion).
#[inline(always)]
pub fn evaluate_pair_with<const COHESION: bool>(
    c: &GrainPair,
    law: &PairLaw,
    state: &mut ContactState,
    new: bool,
    dt: f64,
    correct: bool,
) -> PairForces {
    let mut geo = c.geo;
    if law.rolling.uses_inertia() {
        let (a, b) = c.roll_inertia;
        geo.i_roll = 1.0 / (1.0 / a + 1.0 / b);
    }
    let (out, dj) = law_and_impulse::<COHESION>(law, &geo, &c.kin, state, new, dt, correct);
    let n = c.kin.normal;
    PairForces {
        force_i: out.force_on_i(n),
        torque_i: (c.arms.0 * n).cross(out.ft) + out.m_roll,
        torque_j: (c.arms.1 * n).cross(out.ft) - out.m_roll,
        impulse_i: -dj * n,
        loss: Loss::of_with::<COHESION>(&out, &c.kin, dj, dt),
    }
}

/// A grain touching a wall, ready for its law.
#[derive(Clone, Copy, Debug)]
pub struct WallPair {
    /// Kinematics at the contact.
    pub kin: Kinematics,
    /// Effective quantities (the grain's own).
    pub geo: PairGeometry,
    /// Lever arm from the grain centre to the contact point (m).
    pub arm: f64,
}

/// Kinematics of grain i against a wall contact, and its effective quantities and arm.
#[inline]
pub fn wall_contact(s: &GrainState, i: usize, c: &WallContact, dt: f64) -> WallPair {
    let (n, overlap, wall_velocity) = (c.normal, c.overlap, c.wall_velocity);
    let w_rel = s.w_pred[i] - c.wall_spin;
    let r = s.radius[i];
    let a = r - overlap;
    let v_rel = s.v_pred[i] + s.w_pred[i].cross(a * n) - wall_velocity;
    let v_half = s.v[i] + s.w[i].cross(a * n) - wall_velocity;
    let vn = v_rel.dot(n);
    let kin = Kinematics {
        overlap,
        overlap_rate: vn,
        normal: n,
        v_t: v_rel - vn * n,
        dxi_t: (v_half - v_half.dot(n) * n) * dt,
        w_rel,
        dtheta: (s.w[i] - c.wall_spin) * dt,
        grain_speed_sq: s.v_pred[i].length_squared(),
    };
    let m = s.mass[i];
    WallPair {
        kin,
        geo: PairGeometry {
            r_eff: r,
            m_eff: m,
            i_roll: s.inertia[i] + m * r * r,
            radii: (r, f64::INFINITY),
        },
        arm: a,
    }
}

/// Evaluate a wall contact of grain i with its law and history.
#[inline]
pub fn evaluate_wall(
    c: &WallPair,
    law: &PairLaw,
    state: &mut ContactState,
    new: bool,
    dt: f64,
    correct: bool,
) -> GrainForces {
    evaluate_wall_with::<true>(c, law, state, new, dt, correct)
}

/// [`evaluate_wall`], with cohesion looked at only if `COHESION` (see
/// [`evaluate_pair_with`]).
#[inline(always)]
pub fn evaluate_wall_with<const COHESION: bool>(
    c: &WallPair,
    law: &PairLaw,
    state: &mut ContactState,
    new: bool,
    dt: f64,
    correct: bool,
) -> GrainForces {
    let (out, dj) = law_and_impulse::<COHESION>(law, &c.geo, &c.kin, state, new, dt, correct);
    let n = c.kin.normal;
    GrainForces {
        force: out.force_on_i(n),
        torque: (c.arm * n).cross(out.ft) + out.m_roll,
        impulse: -dj * n,
        loss: Loss::of_with::<COHESION>(&out, &c.kin, dj, dt),
    }
}

/// The law's output for a contact and, if `correct`, its edge-impulse correction (N s).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn law_and_impulse<const COHESION: bool>(
    law: &PairLaw,
    geo: &PairGeometry,
    kin: &Kinematics,
    state: &mut ContactState,
    new: bool,
    dt: f64,
    correct: bool,
) -> (ContactOutput, f64) {
    let out = if COHESION {
        law.evaluate(geo, kin, state)
    } else {
        law.evaluate_dry(geo, kin, state)
    };
    let dj = if correct {
        edge_impulse(law, &out, kin, new, dt)
    } else {
        0.0
    };
    (out, dj)
}

/// Impulse correction (N s, along the normal, > 0 repulsive) for a contact that starts
/// or ends inside a step.
///
/// Velocity Verlet gives the force at t_{n+1} a weight ½dt in the step before it, as if
/// it had acted since t_{n+1} − ½dt. A contact that began at t₀ = t_{n+1} − τ, with its
/// force growing as (t − t₀)^p, received ∫F dt = F τ/(p+1) instead. With a dashpot
/// (p = 0: the force jumps to c δ̇ at first touch) this phase error is first order in
/// dt and shifts e by up to several percent at t_c/dt = 50; correcting it leaves the
/// scheme second order. The same applies at the end of contact when an unclamped
/// dashpot force jumps to zero at δ = 0; a clamped one ends with F → 0 continuously.
/// Only the viscous part is corrected: the elastic part is continuous at δ = 0, where
/// Verlet's error is already second order (and correcting it would spoil the
/// symplectic energy behaviour of elastic impacts). τ from the current δ and δ̇.
#[inline]
fn edge_impulse(law: &PairLaw, out: &ContactOutput, k: &Kinematics, new: bool, dt: f64) -> f64 {
    if out.fn_viscous == 0.0 {
        return 0.0;
    }
    let pv = law.normal.onset_exponents().1;
    let weight = |tau: f64| out.fn_viscous * (tau / (pv + 1.0) - 0.5 * dt);
    let mut dj = 0.0;
    if new && k.overlap_rate > 0.0 {
        dj += weight((k.overlap / k.overlap_rate).min(dt));
    }
    let ends_now = k.overlap_rate < 0.0 && k.overlap + k.overlap_rate * dt <= 0.0;
    if ends_now && !law.clamp {
        dj += weight((k.overlap / -k.overlap_rate).min(dt));
    }
    dj
}

/// The contact laws of a world and the counters of its last force evaluation (the
/// histories live with the backend's contact list).
#[derive(Clone, Debug)]
pub struct Interactions {
    /// Pair laws by material.
    pub laws: PairTable,
    /// Wall materials, by wall index.
    pub wall_material: Vec<u16>,
    /// Counters of the current evaluation.
    pub stats: StepStats,
    /// Time step (s), for the spring increments.
    pub dt: f64,
    /// Apply the start/end-of-contact impulse correction (off for the initial
    /// evaluation, whose forces are not integrated across a step).
    pub correct_edges: bool,
    /// Sum the grain–grain contacts' losses into the ledger (`run::Needs::losses`).
    pub losses: bool,
    /// The largest gap at which a cohesive bond holds (m; `contact::pair::cohesion_reach`):
    /// wall contacts are sought out to it. 0 without one.
    pub reach: f64,
    /// Some material pair has a cohesion law (else the laws' cohesion is not looked at).
    pub cohesive: bool,
}
