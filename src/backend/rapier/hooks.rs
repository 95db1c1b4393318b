//! The physics hook that replaces Rapier's contact response by ours.

use rapier3d_f64::prelude::{PairFilterContext, PhysicsHooks, SolverFlags};

/// Answers `None` for every candidate pair: Rapier computes no manifold and applies no
/// impulse; the pair remains in the narrow phase's graph, where the backend finds it.
#[derive(Clone, Copy, Debug, Default)]
pub struct DemHooks;

impl PhysicsHooks for DemHooks {
    fn filter_contact_pair(&self, _context: &PairFilterContext) -> Option<SolverFlags> {
        None
    }
}
