//! A simulation: state, laws, integrator and a backend, stepped together.

use crate::backend::Backend;
use crate::contact::PairTable;
use crate::dynamics::{GrainState, Interactions, StepStats, VelocityVerlet};
use crate::model::Model;

/// Everything that advances in time.
pub struct Simulation {
    /// Grain state.
    pub state: GrainState,
    /// Laws and contact histories.
    pub interactions: Interactions,
    /// Integrator.
    pub integrator: VelocityVerlet,
    /// Contact detection.
    pub backend: Box<dyn Backend>,
}

impl Simulation {
    /// Set up from a model with time step `dt`, and evaluate the initial forces.
    pub fn new(model: &Model, backend: Box<dyn Backend>, dt: f64) -> Self {
        let interactions = Interactions {
            laws: PairTable::new(model),
            wall_material: model.walls.iter().map(|w| w.material).collect(),
            stats: StepStats::default(),
            dt,
            correct_edges: false,
        };
        let mut sim = Simulation {
            state: GrainState::new(model),
            interactions,
            integrator: VelocityVerlet {
                dt,
                gravity: model.gravity,
                track_orientation: false,
            },
            backend,
        };
        sim.backend
            .compute_forces(&mut sim.state, &mut sim.interactions);
        sim.interactions.correct_edges = true;
        sim
    }

    /// Advance one time step.
    pub fn step(&mut self) {
        let (integrator, state) = (self.integrator, &mut self.state);
        self.backend.install(&mut || integrator.kick_drift(state));
        self.backend
            .compute_forces(&mut self.state, &mut self.interactions);
        let state = &mut self.state;
        self.backend.install(&mut || integrator.kick(state));
    }

    /// Counters of the last force evaluation.
    pub fn stats(&self) -> StepStats {
        self.interactions.stats
    }
}
