//! Rigid-body motion of clumps: the state of each clump and its velocity Verlet step with
//! the full inertia tensor.
//!
//! A clump's spheres are grains of [`GrainState`]; their forces and torques are gathered
//! into the clump's force F = Σ f_k and torque about its centre of mass
//! T = Σ (τ_k + r_k × f_k), r_k = x_k − X. The clump then moves as one rigid body, and its
//! spheres' positions and velocities are set from it (x_k = X + r_k, v_k = V + ω × r_k,
//! ω_k = ω), so the contact code sees ordinary spheres.
//!
//! The step is the kick–drift–kick of `integrator` with the angular momentum L (world
//! frame) in place of ω:
//! 1. kick: V ← V + ½ dt (F/M + g), L ← L + ½ dt T;
//! 2. drift: X ← X + dt V; the orientation follows the free rigid body for dt with L
//!    fixed, by the symmetric splitting of Dullweber, Leimkuhler & McLachlan (J. Chem.
//!    Phys. 107, 5840, 1997; the "NO_SQUISH" rotor of Miller et al., J. Chem. Phys. 116,
//!    8649, 2002): the kinetic energy ½ Σ π_k²/I_k (π = Rᵀ L, principal frame) is split
//!    into its three terms, each an exact rotation about one principal axis by
//!    θ_k = τ π_k / I_k, composed as 1(½dt) 2(½dt) 3(dt) 2(½dt) 1(½dt);
//! 3. forces at the new positions, with ω = R I⁻¹ Rᵀ L and the predicted ω from the
//!    predicted L (as `integrator` predicts the velocities);
//! 4. kick: V and L with the new F and T (and the contacts' impulse corrections).
//!
//! Every sub-step is a rotation, so |L| is kept to rounding in a torque-free motion and the
//! scheme is symplectic and time-reversible: the energy error stays bounded, O(dt²),
//! with no drift. Euler's equations (the gyroscopic term ω × Iω) are solved by the rotor
//! itself, not added as a torque.

use glam::DMat3;
use rayon::prelude::*;

use super::{GrainState, VelocityVerlet};
use crate::math::{Quat, Vec3};
use crate::model::{GrainSet, Material, NO_CLUMP};

/// The rigid-body state of every clump, and the body-frame offset of each of its spheres.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Clumps {
    /// First grain of each clump; its spheres are `first..first + count`.
    pub first: Vec<u32>,
    /// Number of spheres of each clump.
    pub count: Vec<u32>,
    /// Mass (kg).
    pub mass: Vec<f64>,
    /// Principal moments of inertia (kg m²).
    pub moments: Vec<Vec3>,
    /// Volume of the union of the spheres (m³).
    pub volume: Vec<f64>,
    /// Centre of mass (m).
    pub x: Vec<Vec3>,
    /// Velocity of the centre of mass (m/s): v(n+½) during a force evaluation, v_n between
    /// steps, as for the grains.
    pub v: Vec<Vec3>,
    /// Angular momentum about the centre of mass, world frame (kg m²/s); L(n+½) during a
    /// force evaluation.
    pub l: Vec<Vec3>,
    /// Orientation: the rotation from the principal frame to the world.
    pub q: Vec<Quat>,
    /// The rotation from the principal frame to the template's frame (the orientation
    /// written out is `q · axes⁻¹`, the template frame's).
    pub axes: Vec<Quat>,
    /// Each grain's centre relative to its clump's centre of mass, principal frame (m);
    /// zero for free spheres.
    pub offset: Vec<Vec3>,
    /// Scratch of the step: each clump's new state (not part of the state: every step
    /// fills it anew).
    #[serde(skip)]
    pub steps: Vec<BodyStep>,
}

impl Clumps {
    /// The clumps of `g` with the densities of `materials`.
    pub fn new(g: &GrainSet, materials: &[Material]) -> Self {
        let cl = &g.clumps;
        let mut out = Clumps {
            offset: vec![Vec3::ZERO; g.len()],
            ..Default::default()
        };
        for c in 0..cl.len() {
            let t = cl.template_of(c);
            let first = cl.first[c] as usize;
            let rho = materials[g.material[first] as usize].density_kg_m3;
            let moments = rho * t.mass.principal_m5;
            let q = (cl.orientation[c] * t.mass.axes).normalize();
            for (k, o) in t.body_offsets().into_iter().enumerate() {
                out.offset[first + k] = o;
            }
            out.first.push(first as u32);
            out.count.push(t.spheres.len() as u32);
            out.mass.push(rho * t.mass.volume_m3);
            out.moments.push(moments);
            out.volume.push(t.mass.volume_m3);
            out.x.push(cl.position[c]);
            out.v.push(cl.velocity[c]);
            // L = R I Rᵀ ω
            out.l
                .push(q * (moments * (q.inverse() * cl.angular_velocity[c])));
            out.q.push(q);
            out.axes.push(t.mass.axes);
        }
        out
    }

    /// Number of clumps.
    pub fn len(&self) -> usize {
        self.first.len()
    }

    /// True when there are no clumps.
    pub fn is_empty(&self) -> bool {
        self.first.is_empty()
    }

    /// The grains of clump `c`.
    #[inline]
    pub fn members(&self, c: usize) -> std::ops::Range<usize> {
        let f = self.first[c] as usize;
        f..f + self.count[c] as usize
    }

    /// Angular velocity ω = R I⁻¹ Rᵀ L of clump `c` for the angular momentum `l`.
    #[inline]
    pub fn omega(&self, c: usize, l: Vec3) -> Vec3 {
        let q = self.q[c];
        q * ((q.inverse() * l) / self.moments[c])
    }

    /// The orientation of clump `c`'s template frame (what outputs show).
    #[inline]
    pub fn template_orientation(&self, c: usize) -> Quat {
        (self.q[c] * self.axes[c].inverse()).normalize()
    }

    /// Kinetic energy of clump `c`'s rotation, ½ ω·L (J).
    pub fn ke_rot(&self, c: usize) -> f64 {
        0.5 * self.omega(c, self.l[c]).dot(self.l[c])
    }
}

/// Turn `q` (principal frame → world) by the free rigid body's motion over `dt` at the
/// angular momentum `l` (world frame, constant over the motion), moments `moments`: the
/// symmetric splitting of the module's step 2.
pub fn free_rotation(q: Quat, l: Vec3, moments: Vec3, dt: f64) -> Quat {
    let h = 0.5 * dt;
    let mut q = q;
    let mut pi = q.inverse() * l;
    for (k, tau) in [(0, h), (1, h), (2, dt), (1, h), (0, h)] {
        let theta = tau * pi[k] / moments[k];
        if theta != 0.0 {
            let axis = Vec3::AXES[k];
            let turn = Quat::from_axis_angle(axis, theta);
            q *= turn;
            pi = turn.inverse() * pi;
        }
    }
    q.normalize()
}

/// Force, torque about the centre of mass, impulse and angular impulse of one clump,
/// gathered from its spheres.
#[derive(Clone, Copy, Debug, Default)]
struct Load {
    f: Vec3,
    t: Vec3,
    j: Vec3,
    h: Vec3,
}

/// The load on clump `c` from its spheres' forces, with the lever arms of its current
/// pose `rot` (the grains' own loops may have moved its spheres already).
fn gather(s: &GrainState, c: usize, rot: &DMat3) -> Load {
    let mut load = Load::default();
    for k in s.clumps.members(c) {
        let r = *rot * s.clumps.offset[k];
        load.f += s.f[k];
        load.t += s.t[k] + r.cross(s.f[k]);
        load.j += s.impulse[k];
        load.h += r.cross(s.impulse[k]);
    }
    load
}

/// One clump's new state in a step, computed from the old (in parallel over clumps),
/// then written back and handed to its spheres (in parallel over grains).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BodyStep {
    /// Centre of mass (m).
    x: Vec3,
    /// Velocity (m/s).
    v: Vec3,
    /// Predicted velocity at the force time (m/s).
    v_pred: Vec3,
    /// Angular momentum (kg m²/s).
    l: Vec3,
    /// Orientation, principal frame → world.
    q: Quat,
    /// Its rotation matrix.
    rot: DMat3,
    /// Angular velocity (rad/s).
    w: Vec3,
    /// Predicted angular velocity (rad/s).
    w_pred: Vec3,
    /// The template frame's orientation (written to the spheres).
    shown: Quat,
    /// The clump is in the scene.
    present: bool,
}

/// The step of clump `c` for one of its spheres, if the grain is in a clump that is in
/// the scene.
#[inline]
fn moving(steps: &[BodyStep], c: u32) -> Option<&BodyStep> {
    (c != NO_CLUMP)
        .then(|| &steps[c as usize])
        .filter(|b| b.present)
}

/// Clumps per rayon piece: below this the loops run on one thread.
const CLUMP_PIECE: usize = 256;

impl VelocityVerlet {
    /// Steps 1–2 for the clumps (after the grains' own, which the clumps' spheres then
    /// overwrite): half kicks of V and L, the drift, the free rotation, and the spheres'
    /// positions, velocities and predicted velocities from the rigid body.
    pub fn clumps_kick_drift(&self, s: &mut GrainState) {
        if s.clumps.is_empty() {
            return;
        }
        let (h, dt, g) = (0.5 * self.dt, self.dt, self.gravity);
        let mut steps = std::mem::take(&mut s.clumps.steps);
        let st: &GrainState = s;
        let cl = &st.clumps;
        (0..cl.len())
            .into_par_iter()
            .with_min_len(CLUMP_PIECE)
            .map(|c| {
                let (q0, present) = (cl.q[c], st.present(cl.first[c] as usize));
                if !present {
                    let rot = DMat3::from_quat(q0);
                    let (x, v, l) = (cl.x[c], cl.v[c], cl.l[c]);
                    let shown = cl.template_orientation(c);
                    let (w, w_pred, v_pred) = (Vec3::ZERO, Vec3::ZERO, v);
                    return BodyStep {
                        x,
                        v,
                        v_pred,
                        l,
                        q: q0,
                        rot,
                        w,
                        w_pred,
                        shown,
                        present,
                    };
                }
                let load = gather(st, c, &DMat3::from_quat(q0));
                let a = load.f / cl.mass[c] + g;
                let v = cl.v[c] + h * a;
                let l = cl.l[c] + h * load.t;
                let l_pred = l + h * load.t;
                let q = free_rotation(q0, l, cl.moments[c], dt);
                let rot = DMat3::from_quat(q);
                let omega = |l: Vec3| rot * ((rot.transpose() * l) / cl.moments[c]);
                BodyStep {
                    x: cl.x[c] + dt * v,
                    v,
                    v_pred: v + h * a,
                    l,
                    q,
                    rot,
                    w: omega(l),
                    w_pred: omega(l_pred),
                    shown: (q * cl.axes[c].inverse()).normalize(),
                    present,
                }
            })
            .collect_into_vec(&mut steps);
        let cl = &mut s.clumps;
        for (c, b) in steps.iter().enumerate() {
            (cl.x[c], cl.v[c], cl.l[c], cl.q[c]) = (b.x, b.v, b.l, b.q);
        }
        let offset = &s.clumps.offset;
        s.x.par_iter_mut()
            .zip(s.v.par_iter_mut())
            .zip(s.v_pred.par_iter_mut())
            .zip(s.w.par_iter_mut())
            .zip(s.w_pred.par_iter_mut())
            .zip(s.q.par_iter_mut())
            .zip(s.clump.par_iter().zip(offset.par_iter()))
            .with_min_len(4 * CLUMP_PIECE)
            .for_each(|((((((x, v), vp), w), wp), q), (c, o))| {
                let Some(b) = moving(&steps, *c) else {
                    return;
                };
                let r = b.rot * *o;
                *x = b.x + r;
                *v = b.v + b.w.cross(r);
                *vp = b.v_pred + b.w_pred.cross(r);
                *w = b.w;
                *wp = b.w_pred;
                *q = b.shown;
            });
        s.clumps.steps = steps;
    }

    /// Step 4 for the clumps: the second half kicks of V and L with the new forces (and
    /// the contacts' impulse corrections), and the spheres' velocities.
    pub fn clumps_kick(&self, s: &mut GrainState) {
        if s.clumps.is_empty() {
            return;
        }
        let (h, g) = (0.5 * self.dt, self.gravity);
        let mut steps = std::mem::take(&mut s.clumps.steps);
        let st: &GrainState = s;
        let cl = &st.clumps;
        (0..cl.len())
            .into_par_iter()
            .with_min_len(CLUMP_PIECE)
            .map(|c| {
                let (q, present) = (cl.q[c], st.present(cl.first[c] as usize));
                let rot = DMat3::from_quat(q);
                let (x, mut v, mut l) = (cl.x[c], cl.v[c], cl.l[c]);
                let mut w = Vec3::ZERO;
                if present {
                    let load = gather(st, c, &rot);
                    v += h * (load.f / cl.mass[c] + g) + load.j / cl.mass[c];
                    l += h * load.t + load.h;
                    w = rot * ((rot.transpose() * l) / cl.moments[c]);
                }
                let shown = Quat::IDENTITY;
                BodyStep {
                    x,
                    v,
                    v_pred: v,
                    l,
                    q,
                    rot,
                    w,
                    w_pred: w,
                    shown,
                    present,
                }
            })
            .collect_into_vec(&mut steps);
        let cl = &mut s.clumps;
        for (c, b) in steps.iter().enumerate() {
            (cl.v[c], cl.l[c]) = (b.v, b.l);
        }
        let offset = &s.clumps.offset;
        s.v.par_iter_mut()
            .zip(s.w.par_iter_mut())
            .zip(s.clump.par_iter().zip(offset.par_iter()))
            .with_min_len(4 * CLUMP_PIECE)
            .for_each(|((v, w), (c, o))| {
                let Some(b) = moving(&steps, *c) else {
                    return;
                };
                *v = b.v + b.w.cross(b.rot * *o);
                *w = b.w;
            });
        s.clumps.steps = steps;
    }
}

#[cfg(test)]
#[path = "clumps_tests.rs"]
mod tests;
