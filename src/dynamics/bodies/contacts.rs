//! Body–body and body–wall contacts: Rapier's narrow phase and rigid solver, with the
//! coefficients of mixdem's materials set per contact by a `PhysicsHooks` implementation.
//!
//! Each collider carries its material's index (`user_data`). For a contact manifold the
//! hook sets the pair's restitution and its Coulomb friction: the static coefficient μ_s
//! while the surfaces do not slide (relative tangential speed at the contact below
//! [`SLIDING_M_S`]), the dynamic μ_d while they do — Rapier's solver itself knows one
//! coefficient. A rigid solver is the right tool here: bodies are stiff and few, and
//! their contacts are resolved by impulses with the bodies' own mass.

use rapier3d_f64::prelude::*;

use crate::math::Vec3;

/// Below this relative tangential speed (m/s) two bodies in contact stick: μ_s holds.
pub const SLIDING_M_S: f64 = 1e-4;

/// A pair of materials' contact coefficients.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairCoefficients {
    /// Coefficient of restitution.
    pub restitution: f64,
    /// Static friction coefficient.
    pub mu_static: f64,
    /// Dynamic friction coefficient.
    pub mu_dynamic: f64,
}

/// The pair table, materials × materials.
pub struct MaterialHook {
    /// Coefficients of materials i and j at `i * n + j`.
    pub table: Vec<PairCoefficients>,
    /// Materials.
    pub n: usize,
}

impl MaterialHook {
    fn pair(&self, a: u128, b: u128) -> Option<PairCoefficients> {
        let (a, b) = (a as usize, b as usize);
        (a < self.n && b < self.n).then(|| self.table[a * self.n + b])
    }
}

/// The velocity of `body`'s material point at world point `p` (m/s); zero without a body.
fn point_velocity(bodies: &RigidBodySet, body: Option<RigidBodyHandle>, p: Vec3) -> Vec3 {
    body.and_then(|h| bodies.get(h)).map_or(Vec3::ZERO, |rb| {
        rb.linvel() + rb.angvel().cross(p - rb.center_of_mass())
    })
}

impl PhysicsHooks for MaterialHook {
    fn modify_solver_contacts(&self, cx: &mut ContactModificationContext) {
        let (c1, c2) = (&cx.colliders[cx.collider1], &cx.colliders[cx.collider2]);
        let Some(k) = self.pair(c1.user_data, c2.user_data) else {
            return;
        };
        let ModifiableContacts::Rigid(m) = &mut cx.contacts else {
            return;
        };
        let n = *m.normal;
        let sliding = m.solver_contacts.iter().any(|c| {
            let v = point_velocity(cx.bodies, cx.rigid_body1, c.anchor1)
                - point_velocity(cx.bodies, cx.rigid_body2, c.anchor2);
            (v - v.dot(n) * n).length() > SLIDING_M_S
        });
        *m.restitution = k.restitution;
        *m.friction = if sliding { k.mu_dynamic } else { k.mu_static };
    }
}
