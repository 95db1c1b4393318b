//! Force evaluation of one contact, given its geometry: builds the kinematics, calls the
//! pair's law, and adds the forces and torques to both bodies. Both backends call this;
//! they differ only in how they find the contacts.

use super::GrainState;
use crate::contact::{ContactKey, ContactOutput, ContactTable, Kinematics, PairGeometry, PairLaw, PairTable};
use crate::math::Vec3;

/// Counters of one force evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepStats {
    /// Grain–grain contacts (overlap > 0).
    pub grain_contacts: usize,
    /// Grain–wall contacts.
    pub wall_contacts: usize,
    /// Largest overlap divided by the smaller diameter of the pair.
    pub max_overlap_over_d: f64,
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
}

/// The contact laws and histories of a world.
#[derive(Clone, Debug)]
pub struct Interactions {
    /// Pair laws by material.
    pub laws: PairTable,
    /// Per-contact histories.
    pub history: ContactTable,
    /// Wall materials, by wall index.
    pub wall_material: Vec<u16>,
    /// Counters of the current evaluation.
    pub stats: StepStats,
    /// Time step (s), for the spring increments.
    pub dt: f64,
    /// Apply the start/end-of-contact impulse correction (off for the initial
    /// evaluation, whose forces are not integrated across a step).
    pub correct_edges: bool,
}

impl Interactions {
    /// Start a force evaluation: clear forces and counters.
    pub fn begin(&mut self, s: &mut GrainState) {
        s.f.iter_mut().for_each(|f| *f = Vec3::ZERO);
        s.t.iter_mut().for_each(|t| *t = Vec3::ZERO);
        s.impulse.iter_mut().for_each(|j| *j = Vec3::ZERO);
        self.stats = StepStats::default();
        self.history.begin_step();
    }

    /// Finish a force evaluation: drop the histories of contacts that ended.
    pub fn end(&mut self) {
        self.history.end_step();
    }

    /// Contact between grains `i` and `j` if they overlap.
    #[inline]
    pub fn grain_grain(&mut self, s: &mut GrainState, i: usize, j: usize) {
        let d = s.x[j] - s.x[i];
        let (ri, rj) = (s.radius[i], s.radius[j]);
        let dist2 = d.length_squared();
        let rsum = ri + rj;
        if dist2 >= rsum * rsum || dist2 == 0.0 {
            return;
        }
        let dist = dist2.sqrt();
        let n = d / dist;
        let overlap = rsum - dist;
        let (ai, aj) = (ri - 0.5 * overlap, rj - 0.5 * overlap);
        let rel = |vi: Vec3, wi: Vec3, vj: Vec3, wj: Vec3| (vi + wi.cross(ai * n)) - (vj + wj.cross(-aj * n));
        let v_rel = rel(s.v_pred[i], s.w_pred[i], s.v_pred[j], s.w_pred[j]);
        let v_half = rel(s.v[i], s.w[i], s.v[j], s.w[j]);
        let vn = v_rel.dot(n);
        let kin = Kinematics {
            overlap,
            overlap_rate: vn,
            normal: n,
            v_t: v_rel - vn * n,
            dxi_t: (v_half - v_half.dot(n) * n) * self.dt,
            w_rel: s.w_pred[i] - s.w_pred[j],
            dtheta: (s.w[i] - s.w[j]) * self.dt,
            grain_speed: s.v_pred[i].length().max(s.v_pred[j].length()),
        };
        let (mi, mj) = (s.mass[i], s.mass[j]);
        let geo = PairGeometry {
            r_eff: ri * rj / rsum,
            m_eff: mi * mj / (mi + mj),
            i_roll: 1.0 / (1.0 / (s.inertia[i] + mi * ri * ri) + 1.0 / (s.inertia[j] + mj * rj * rj)),
        };
        let law = self.laws.get(s.material[i], s.material[j]);
        let (state, new) = self.history.touch(ContactKey::grains(i as u32, j as u32));
        let out = law.evaluate(&geo, &kin, state);
        let dj = self.edge_impulse(law, &out, &kin, new) * n;
        s.impulse[i] -= dj;
        s.impulse[j] += dj;
        let f = out.force_on_i(n);
        s.f[i] += f;
        s.f[j] -= f;
        s.t[i] += (ai * n).cross(out.ft) + out.m_roll;
        s.t[j] += (aj * n).cross(out.ft) - out.m_roll;
        self.stats.grain_contacts += 1;
        self.stats.max_overlap_over_d = self.stats.max_overlap_over_d.max(overlap / (2.0 * ri.min(rj)));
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
    fn edge_impulse(&self, law: &PairLaw, out: &ContactOutput, k: &Kinematics, new: bool) -> f64 {
        if !self.correct_edges {
            return 0.0;
        }
        let dt = self.dt;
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

    /// Contact of grain `i` with a wall.
    #[inline]
    pub fn grain_wall(&mut self, s: &mut GrainState, i: usize, c: &WallContact) {
        self.grain_wall_inherit(s, i, c, &[]);
    }

    /// Contact of grain `i` with a wall feature that may inherit the history of the same
    /// grain's contact with one of the features `neighbours` of the same wall (adjacent
    /// triangles of a mesh).
    #[inline]
    pub fn grain_wall_inherit(&mut self, s: &mut GrainState, i: usize, c: &WallContact, neighbours: &[u32]) {
        let (n, overlap, wall_velocity) = (c.normal, c.overlap, c.wall_velocity);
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
            dxi_t: (v_half - v_half.dot(n) * n) * self.dt,
            w_rel: s.w_pred[i],
            dtheta: s.w[i] * self.dt,
            grain_speed: s.v_pred[i].length(),
        };
        let m = s.mass[i];
        let geo = PairGeometry { r_eff: r, m_eff: m, i_roll: s.inertia[i] + m * r * r };
        let law = self.laws.get(s.material[i], self.wall_material[c.wall]);
        let key = ContactKey::wall(i as u32, c.wall as u32, c.sub);
        let preds = neighbours.iter().map(|&t| ContactKey::wall(i as u32, c.wall as u32, t));
        let (state, new) = self.history.touch_or_inherit(key, preds);
        let out = law.evaluate(&geo, &kin, state);
        s.impulse[i] -= self.edge_impulse(law, &out, &kin, new) * n;
        s.f[i] += out.force_on_i(n);
        s.t[i] += (a * n).cross(out.ft) + out.m_roll;
        self.stats.wall_contacts += 1;
        self.stats.max_overlap_over_d = self.stats.max_overlap_over_d.max(overlap / (2.0 * r));
    }
}
