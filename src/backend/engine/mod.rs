//! The soft-sphere force loop both backends share: a Verlet list of grain pairs with their
//! histories, each grain's wall contacts, and their evaluation on a team of threads.
//!
//! A backend is this engine with a [`Search`]: the part that finds which grains may touch
//! which (the reference kernel's linked cells, or Rapier's BVH broad phase) and which
//! triangles of a mesh may touch a sphere. Everything after that (the list's skin and
//! rebuild rule, the contact laws, the summation order) is this one code, so comparing
//! the backends isolates contact detection.
//!
//! Each listed pair is evaluated into its own entry (which also holds its history), each
//! grain's wall contacts into its own slot, and each grain sums its terms in a fixed order
//! (`chunked.rs`). No floating-point sum depends on how the work was split, so results are
//! bit-identical for any number of threads.
//!
//! The engine keeps its grains in its own slots, along a space-filling curve
//! (`order.rs`): neighbours in space are near in memory, and a chunk of slots is a compact
//! region, however the scenario listed the grains.
//!
//! There is one step, on a team (`team.rs`, `team_step.rs`): the threads enter the work
//! once for a run of steps and wait for each other at spinning barriers between the
//! phases of each step; one thread is a team of one. A force evaluation alone
//! ([`Backend::compute_forces`]) is the same phases without the drift and the kicks.

mod chunked;
mod moving;
mod near;
mod neighbours;
mod order;
mod team;
mod team_step;
mod walls;

pub use moving::Moving;
pub use near::NearWalls;
pub use neighbours::{Entry, NeighbourList};
pub use team_step::StopTest;
pub use walls::{EngineWall, WallGeom, WallSlot, engine_walls};

use std::sync::Arc;

use crate::backend::{Backend, BodyKinematics};
use crate::contact::ContactState;
use crate::dynamics::ledger::{Ledger, LossSum};
use crate::dynamics::{GrainState, Interactions, VelocityVerlet};
use crate::math::Vec3;
use crate::model::Model;
use crate::model::Pose;
use order::Order;
use walls::poses_at;

/// How a backend finds candidate contacts.
pub trait Search: Send + Sync {
    /// Short name used in outputs (`rapier`, `kernel`).
    fn name(&self) -> &'static str;

    /// Append every grain pair `[i, j]`, i < j, whose centres are closer than
    /// r_i + r_j + `skin` at the positions `s.x`, each once. Extra pairs are allowed (the
    /// engine drops them by distance).
    fn grain_pairs(&mut self, s: &GrainState, skin: f64, out: &mut Vec<[u32; 2]>);

    /// Whether grain `i` may be near mesh wall `w` at all (a cheap first filter before
    /// the triangles are searched; default: yes).
    fn may_touch_mesh(&self, w: usize, i: usize) -> bool {
        let _ = (w, i);
        true
    }

    /// Into `out`: the triangles of mesh wall `w` whose bounding boxes meet the box
    /// around the sphere (`c`, `r`; in the wall's own frame, where its triangles were
    /// given), sorted, without duplicates.
    fn triangles(&self, w: usize, c: Vec3, r: f64, out: &mut Vec<u32>);

    /// Place the walls at `poses` (one per wall, from their motion; called before the
    /// pairs of a rebuild are asked for, only when some wall moves).
    fn place_walls(&mut self, poses: &[Pose]) {
        let _ = poses;
    }

    /// The engine moved its grains to other slots: slot k now holds the grain that was
    /// in slot `from[k]` (`to` is the inverse). A search that keeps anything by slot
    /// moves it along (default: nothing kept).
    fn reorder(&mut self, from: &[u32], to: &[u32]) {
        let _ = (from, to);
    }
}

/// What a checkpoint keeps of an engine: every contact history, so that a resumed run
/// goes on bit-identically.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Histories {
    /// Force evaluations so far (the wall contacts' liveness counter).
    pub evaluations: u64,
    /// The touching grain pairs (i < j), increasing, with their histories.
    pub pairs: Vec<(Entry, ContactState)>,
    /// The grains near some wall, increasing, with their wall-contact histories.
    pub walls: Vec<(u32, Vec<WallSlot>)>,
    /// The energy ledger so far.
    pub ledger: Ledger,
    /// The grain id in each of the engine's slots (`order.rs`; empty where none was
    /// kept: the engine then keeps the order it has).
    #[serde(default)]
    pub order: Vec<u32>,
}

/// Settings of the engine.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EngineOptions {
    /// Worker threads (None: all cores).
    pub threads: Option<usize>,
    /// Neighbour-list skin (m); None: [`default_skin`].
    pub skin_m: Option<f64>,
}

/// Default skin: 0.2 × the largest grain diameter. A thicker skin lists more pairs that
/// are not touching; a thinner one rebuilds more often (every ~skin/(2 v dt) steps).
pub fn default_skin(model: &Model) -> f64 {
    0.4 * model.grains.radius.iter().copied().fold(0.0, f64::max)
}

/// A backend: the shared force loop over the candidates of a [`Search`].
pub struct Engine<S: Search> {
    search: S,
    list: NeighbourList,
    walls: Vec<EngineWall>,
    near: NearWalls,
    pool: Arc<rayon::ThreadPool>,
    step: u64,
    /// Energy the contacts took since the start of the run.
    loss: LossSum,
    /// Which grain is in which of the engine's slots (`order.rs`): the engine takes the
    /// caller's grains into its slots on entry and gives them back on exit.
    order: Order,
}

impl<S: Search> Engine<S> {
    /// The engine for `model` over `search`.
    pub fn new(model: &Model, search: S, opts: EngineOptions) -> Self {
        let mut pool = rayon::ThreadPoolBuilder::new();
        if let Some(n) = opts.threads {
            pool = pool.num_threads(n.max(1));
        }
        Engine {
            search,
            list: NeighbourList::new(opts.skin_m.unwrap_or_else(|| default_skin(model)))
                .with_reach(crate::contact::pair::cohesion_reach(model)),
            walls: engine_walls(model),
            near: NearWalls::default(),
            // building a pool fails only if the OS refuses threads; fall back to one thread
            pool: Arc::new(pool.build().unwrap_or_else(|_| {
                rayon::ThreadPoolBuilder::new()
                    .num_threads(1)
                    .build()
                    .expect("one thread")
            })),
            step: 0,
            loss: LossSum::default(),
            order: Order::new(model),
        }
    }

    /// Threads in use.
    pub fn threads(&self) -> usize {
        self.pool.current_num_threads()
    }

    /// Neighbour-list builds so far.
    pub fn list_builds(&self) -> u64 {
        self.list.builds
    }

    /// Listed pairs.
    pub fn listed_pairs(&self) -> usize {
        self.list.entries.len()
    }
}

impl<S: Search> Backend for Engine<S> {
    fn name(&self) -> &'static str {
        self.search.name()
    }

    fn pool(&self) -> Option<Arc<rayon::ThreadPool>> {
        Some(Arc::clone(&self.pool))
    }

    fn compute_forces(&mut self, s: &mut GrainState, ia: &mut Interactions) {
        self.enter(s);
        self.evaluate(s, ia);
        self.leave(s);
    }

    fn wall_features(&self, i: usize) -> Vec<(u32, u32)> {
        match self.order.slot_of.get(i) {
            Some(&k) => self.near.features(k as usize),
            None => Vec::new(),
        }
    }

    fn histories(&self) -> Histories {
        Histories {
            evaluations: self.step,
            pairs: self.order.pairs_to_ids(self.list.touching()),
            walls: self.order.walls_to_ids(self.near.histories()),
            ledger: self.ledger(),
            order: self.order.id_of.clone(),
        }
    }

    fn ledger(&self) -> Ledger {
        Ledger {
            loss: self.loss,
            walls: self.near.wall_loads(self.walls.len()),
        }
    }

    fn restore(&mut self, h: Histories, s: &GrainState) {
        self.step = h.evaluations;
        // the slots of the stopped run (a checkpoint without them: keep these)
        let before = self.order.clone();
        if self.order.set(&h.order) {
            let (from, to) = before.moves_to(&self.order.id_of);
            self.search.reorder(&from, &to);
        }
        let mut work = s.clone();
        work.reorder(&self.order.id_of, &self.order.slot_of);
        self.list.carry(self.order.pairs_to_slots(h.pairs));
        self.near.carry(self.order.walls_to_slots(h.walls));
        self.near.set_wall_loads(h.ledger.walls);
        self.loss = h.ledger.loss;
        // a build at the saved positions carries them over: which pairs and walls are
        // listed beyond the touching ones changes no force, so the build need not happen
        // where the stopped run had its last one
        self.rebuild_on_pool(&work, s.time);
    }

    fn drive_wall(&mut self, wall: usize, k: BodyKinematics) {
        if let Some(d) = self.walls.get_mut(wall).and_then(|w| w.driven.as_mut()) {
            d.place(k.pose, k.com, k.velocity, k.spin);
        }
    }

    fn advance(
        &mut self,
        s: &mut GrainState,
        ia: &mut Interactions,
        integ: &VelocityVerlet,
        n: u64,
        stop: Option<StopTest<'_>>,
    ) -> Option<u64> {
        // the team fuses the grains' kick and drift into its force pass; a clump's
        // spheres move with their clump, which the step-by-step path integrates
        if !s.clumps.is_empty() {
            return None;
        }
        self.enter(s);
        let taken = self.advance_team(s, ia, integ, n, stop);
        self.leave(s);
        Some(taken)
    }
}

impl<S: Search> Engine<S> {
    /// The caller's grains `s`, by id, put in this engine's slots.
    fn enter(&self, s: &mut GrainState) {
        if !self.order.is_identity() {
            s.reorder(&self.order.id_of, &self.order.slot_of);
        }
    }

    /// The grains `s`, in this engine's slots, put back by id.
    fn leave(&self, s: &mut GrainState) {
        if !self.order.is_identity() {
            s.reorder(&self.order.slot_of, &self.order.id_of);
        }
    }

    /// Put the grains of `work` in the spatial order of their positions, with every
    /// history and the search; then the list and the near walls are stale until rebuilt.
    /// Returns false, and changes nothing, where the order is already that one (a bed at
    /// rest).
    fn resort(&mut self, work: &mut GrainState) -> bool {
        let next = self.order.spatial(work);
        if next == self.order.id_of {
            return false;
        }
        let (from, to) = self.order.moves_to(&next);
        work.reorder(&from, &to);
        self.list
            .carry(order::remap_pairs(self.list.touching(), &to));
        let loads = self.near.wall_loads(self.walls.len());
        self.near
            .carry(order::remap_walls(self.near.histories(), &to));
        self.near.set_wall_loads(loads);
        self.search.reorder(&from, &to);
        self.order.set(&next);
        true
    }
}

impl<S: Search> Engine<S> {
    /// Rebuild the list and the near walls if some grain or wall moved half the skin (the
    /// positions `s` are those of `s.time`; the staleness test on the current pool if
    /// `parallel`).
    fn refresh(&mut self, s: &GrainState, parallel: bool) {
        if self.list.stale(s, parallel)
            || self.near.walls_moved(&self.walls, s.time, self.list.skin)
        {
            self.rebuild(s, s.time);
        }
    }

    /// Rebuild the list and the near walls at the positions `s`, of time `time` (s).
    fn rebuild(&mut self, s: &GrainState, time: f64) {
        let mut poses = Vec::new();
        poses_at(&self.walls, time, &mut poses);
        if !poses.is_empty() {
            self.search.place_walls(&poses);
        }
        self.list.rebuild(s, &mut self.search);
        let skin = self.list.skin + self.list.reach;
        self.near
            .rebuild(&self.walls, &poses, &self.search, s, skin, time);
        for d in self.walls.iter_mut().filter_map(|w| w.driven.as_mut()) {
            d.ref_travel = d.travel();
        }
    }

    /// [`Self::rebuild`] on the engine's threads (the kernel's search is parallel).
    fn rebuild_on_pool(&mut self, s: &GrainState, time: f64) {
        let pool = Arc::clone(&self.pool);
        pool.install(|| self.rebuild(s, time));
    }
}
