//! What a scene needs, decided from its model before the run, and what it can skip.
//!
//! A part is needed when:
//! - **tangential forces and their history**: the tangential law is not `none` and some
//!   material pair that can touch (two grain materials, or a grain and a wall material) has
//!   μ_s > 0 or μ_d > 0;
//! - **rolling resistance**: the rolling law is not `none` and some pair that can touch has
//!   μ_r > 0;
//! - **rotation**: tangential forces or rolling torques are needed, or the scene has clumps
//!   (whose spheres' normal forces do not pass through the clump's centre of mass). Nothing
//!   else makes a torque: the normal force passes through a sphere's centre, and a wall's motion (a rotating
//!   cylinder's too) reaches a grain's spin only through friction. A grain that starts
//!   spinning without them keeps its spin exactly, so that spin needs no integrating either;
//!   it still enters the contact velocities, as it is;
//! - **loading-history bookkeeping** (the largest overlap δ_max): the normal law is
//!   hysteretic (`walton_braun`); the other laws never keep it;
//! - **mesh contact**: some wall is a mesh;
//! - **particle snapshots**: `run.particles` is true.
//!
//! The first three are pruned from a run ([`crate::contact::PairTable::pruned`] per material
//! pair, [`crate::dynamics::VelocityVerlet::rotation`]) unless pruning is turned off
//! (`mixdem run --no-prune`, [`crate::run::Simulation::with_pruning`]); the last three are
//! never done where not needed. (Pruned or not, a grain pair's rolling inertia is computed
//! only where its rolling law reads it: [`crate::dynamics::evaluate_pair`].) Each pruned part only gave zeros of either sign: with μ = 0
//! the Coulomb cap is 0 · F_n, with μ_r = 0 a rolling law's stiffness, cap and damping are
//! 0, and without both every torque is ±0.
//!
//! The skips are exact (`tests/prune.rs`). The backends sum each grain's forces and
//! torques from +0.0, so a ±0 term leaves every sum bit for bit as it was (a sum from +0.0
//! is never −0.0, and x + ±0 = x otherwise). As a second guard, gravity and the initial
//! spins are read with +0.0 added, so that even a −0.0 force or torque would leave
//! f/m + g = g and ω + ½ dt τ/I = ω (a spin is then never −0.0: x + y is −0.0 only if both
//! are). Positions, velocities, spins, forces and torques are thus bit-identical with and without
//! pruning as long as the unpruned forces are finite; only the histories of the pruned laws
//! (ξ, the sliding flag, the rolling spring) differ, and they enter no force.

use crate::model::{
    CohesionLawKind, Model, NormalLawKind, PairCoefficients, RollingLawKind, TangentialLawKind,
    WallShape,
};

/// The parts of the computation a run does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Needs {
    /// Tangential forces and their spring history.
    pub tangential: bool,
    /// Rolling resistance torques.
    pub rolling: bool,
    /// Integration of the angular velocities.
    pub rotation: bool,
    /// The largest-overlap history of a hysteretic normal law.
    pub hysteresis: bool,
    /// Contact with triangle-mesh walls.
    pub meshes: bool,
    /// Particle snapshots at every output.
    pub particles: bool,
    /// The energy ledger's grain–grain contact losses (the dissipation columns of
    /// `energy.csv`): wanted where walls drive the grains (a power balance to close).
    pub losses: bool,
}

/// One part a run skips, and why (listed in run.json).
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Skipped {
    /// What is not computed.
    pub what: &'static str,
    /// The scenario's reason.
    pub why: String,
}

impl Needs {
    /// What `model` needs (the rules of the module doc).
    pub fn of(model: &Model) -> Self {
        let touching = touching_pairs(model);
        let tangential = model.laws.tangential != TangentialLawKind::None
            && touching
                .iter()
                .any(|c| c.mu_static != 0.0 || c.mu_dynamic != 0.0);
        let rolling = model.laws.rolling != RollingLawKind::None
            && touching.iter().any(|c| c.mu_rolling != 0.0);
        Needs {
            tangential,
            rolling,
            rotation: tangential || rolling || !model.grains.clumps.is_empty(),
            // a cohesive scene books its adhesion (energy.csv)
            losses: model.laws.cohesion.law != CohesionLawKind::None
                || model.walls.iter().any(|w| {
                w.moves()
                    || matches!(w.shape, WallShape::Cylinder { angular_velocity_rad_s, .. } if angular_velocity_rad_s != 0.0)
            }),
            ..Self::unpruned(model)
        }
    }

    /// What a run with pruning off computes: every law the scenario names, and rotation.
    pub fn unpruned(model: &Model) -> Self {
        Needs {
            tangential: model.laws.tangential != TangentialLawKind::None,
            rolling: model.laws.rolling != RollingLawKind::None,
            rotation: true,
            hysteresis: matches!(model.laws.normal, NormalLawKind::WaltonBraun { .. }),
            meshes: model
                .walls
                .iter()
                .any(|w| matches!(w.shape, WallShape::Mesh { .. })),
            particles: model.control.write_particles,
            losses: true,
        }
    }

    /// [`Self::of`] with `prune`, else [`Self::unpruned`].
    pub fn for_run(model: &Model, prune: bool) -> Self {
        if prune {
            Self::of(model)
        } else {
            Self::unpruned(model)
        }
    }

    /// The parts not needed, each with its reason, in a fixed order.
    pub fn skipped(&self, model: &Model) -> Vec<Skipped> {
        let law_none = |none: bool, law: &str, zero: &str| {
            if none {
                format!("{law} law is none")
            } else {
                format!("every material pair that can touch has {zero} = 0")
            }
        };
        let items = [
            (
                self.tangential,
                "tangential forces and history",
                law_none(
                    model.laws.tangential == TangentialLawKind::None,
                    "tangential",
                    "mu_static = mu_dynamic",
                ),
            ),
            (
                self.rolling,
                "rolling resistance",
                law_none(
                    model.laws.rolling == RollingLawKind::None,
                    "rolling",
                    "mu_rolling",
                ),
            ),
            (
                self.rotation,
                "rotation",
                "no tangential force or rolling torque can arise, so no torque: \
                 every grain keeps its initial spin"
                    .to_string(),
            ),
            (
                self.hysteresis,
                "loading-history bookkeeping (largest overlap)",
                format!("normal law {} is not hysteretic", model.laws.normal.name()),
            ),
            (self.meshes, "mesh contact", "no mesh walls".to_string()),
            (
                self.particles,
                "particle snapshots",
                "run.particles is false".to_string(),
            ),
            (
                self.losses,
                "grain–grain contact losses (the dissipation columns of energy.csv)",
                "no wall moves: nothing drives the grains, no power balance to close".to_string(),
            ),
        ];
        items
            .into_iter()
            .filter(|(needed, _, _)| !needed)
            .map(|(_, what, why)| Skipped { what, why })
            .collect()
    }
}

/// The coefficients of every material pair that can touch: two materials of grains, or a
/// grain material and a wall material.
fn touching_pairs(model: &Model) -> Vec<&PairCoefficients> {
    let mut grain = model.grains.material.clone();
    grain.sort_unstable();
    grain.dedup();
    let mut out = Vec::new();
    for &a in &grain {
        for &b in &grain {
            out.push(model.pair(a, b));
        }
        for w in &model.walls {
            out.push(model.pair(a, w.material));
        }
    }
    out
}
