//! The Rapier backend: Rapier owns the colliders, the broad phase and the mesh geometry;
//! the shared engine evaluates the contacts.
//!
//! Every grain is a parentless ball collider and every triangle-mesh wall a trimesh
//! collider in one `ColliderSet`, driven through Rapier's `BroadPhaseBvh` directly. When
//! the engine rebuilds its pair list (some grain moved more than half the skin), the
//! grains' positions are written to their colliders and `BroadPhaseBvh::update` reports
//! the pairs whose boxes start or stop overlapping; each ball's box is grown by half the
//! skin (its `contact_skin`), so every pair closer than r_i + r_j + skin is reported. A
//! mesh's candidate triangles come from its trimesh's own BVH. Analytic planes and
//! cylinders, which need no search, are evaluated as in the kernel.
//!
//! Why not `PhysicsPipeline` with a contact hook: Rapier's pipeline runs its generic
//! per-pair narrow phase and solver bookkeeping for every candidate pair even when a hook
//! removes the impulse response. Measured on a 9,261-grain bed (rapier-notes.md) that is
//! 7.2 µs per particle-step with a zero-length pipeline step and 2.4 µs with the force
//! computed in `filter_contact_pair`, against ~0.1 µs for the broad phase alone; this
//! backend's earlier pipeline version ran the 14,079-grain bench bed at 6.8 µs per
//! particle-step. The broad phase alone, on the skin schedule, costs a small fraction of
//! the contact evaluation, and the contacts (hence the results) are the kernel's to the
//! bit, so `mixdem compare` checks the two searches against each other.
//!
//! There is no one-step force lag: forces come from the positions at t_{n+1} and reach
//! the velocities in the same step (see `dynamics::integrator`).

mod world;

pub use world::{RapierBackend, RapierSearch, rapier_backend};
