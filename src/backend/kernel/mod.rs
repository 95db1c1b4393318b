//! The reference kernel: an independent soft-sphere engine with no Rapier in it.
//!
//! Contacts come from a Verlet neighbour list over a linked-cell grid (`neighbours.rs`,
//! `cells.rs`) and from the walls (`walls.rs`: planes, cylinders, triangle meshes with
//! their own candidate grid). The contact laws and the integrator are the same code as in
//! the Rapier backend (`dynamics::interact`), so comparing the two isolates contact
//! detection.
//!
//! The force loop runs on rayon: each listed pair is evaluated independently into its own
//! entry (which also holds its history), each grain's wall contacts into its own slot, and
//! each grain then sums its entries in a fixed order. No floating-point sum depends on how
//! the work was split, so results are bit-identical for any number of threads.

mod cells;
mod chunked;
mod neighbours;
mod walls;

pub use cells::CellGrid;
pub use neighbours::NeighbourList;

use rayon::prelude::*;

use crate::backend::Backend;
use crate::contact::ContactState;
use crate::dynamics::{GrainState, Interactions, StepStats, evaluate_pair, grain_pair};
use crate::math::Vec3;
use crate::model::Model;
use walls::{KernelWall, NearWalls, Scratch, WallPass, WallSlot, build_walls};

/// Settings of the kernel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KernelOptions {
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

/// The kernel backend.
pub struct KernelBackend {
    list: NeighbourList,
    walls: Vec<KernelWall>,
    wall_slots: Vec<Vec<WallSlot>>,
    pool: rayon::ThreadPool,
    step: u64,
    scratch: Scratch,
    near: NearWalls,
}

impl KernelBackend {
    /// Build the kernel for `model`.
    pub fn new(model: &Model, opts: KernelOptions) -> Self {
        let mut pool = rayon::ThreadPoolBuilder::new();
        if let Some(n) = opts.threads {
            pool = pool.num_threads(n.max(1));
        }
        let n = model.grains.len();
        KernelBackend {
            list: NeighbourList::new(opts.skin_m.unwrap_or_else(|| default_skin(model))),
            walls: build_walls(model),
            wall_slots: vec![Vec::new(); n],
            // building a pool fails only if the OS refuses threads; fall back to one thread
            pool: pool.build().unwrap_or_else(|_| {
                rayon::ThreadPoolBuilder::new()
                    .num_threads(1)
                    .build()
                    .expect("one thread")
            }),
            step: 0,
            scratch: Scratch::default(),
            near: NearWalls::default(),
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

impl Backend for KernelBackend {
    fn name(&self) -> &'static str {
        "kernel"
    }

    fn install(&self, f: &mut (dyn FnMut() + Send)) {
        self.pool.install(f)
    }

    fn compute_forces(&mut self, s: &mut GrainState, ia: &mut Interactions) {
        self.step += 1;
        if self.threads() == 1 {
            self.forces_serial(s, ia);
        } else {
            self.forces_parallel(s, ia);
        }
    }
}

impl KernelBackend {
    /// One thread: each pair's forces are added to both grains as it is evaluated. For
    /// every grain this adds the same terms in the same order as the parallel gather
    /// (its wall force, then the pairs where it is second, then its own), so the results
    /// are bit-identical; it only saves the per-pair output array and the second pass.
    fn forces_serial(&mut self, s: &mut GrainState, ia: &mut Interactions) {
        let (dt, correct, laws) = (ia.dt, ia.correct_edges, &ia.laws);
        if self.list.update(s, false) {
            self.near = NearWalls::build(&self.walls, s, self.list.skin);
        }
        let mut stats = StepStats::default();
        if self.walls.is_empty() {
            s.f.iter_mut().for_each(|f| *f = Vec3::ZERO);
            s.t.iter_mut().for_each(|t| *t = Vec3::ZERO);
            s.impulse.iter_mut().for_each(|j| *j = Vec3::ZERO);
        } else {
            let pass = WallPass {
                walls: &self.walls,
                wall_material: &ia.wall_material,
                laws,
                dt,
                correct,
                step: self.step,
            };
            for i in 0..s.len() {
                let near = self.near.of(i);
                let (g, st) = pass.grain(s, i, near, &mut self.wall_slots[i], &mut self.scratch);
                s.f[i] = g.force;
                s.t[i] = g.torque;
                s.impulse[i] = g.impulse;
                stats = stats.merge(st);
            }
        }
        for e in self.list.entries.iter_mut() {
            let (i, j) = (e.i as usize, e.j as usize);
            match grain_pair(s, i, j, dt) {
                Some(c) => {
                    let law = laws.get(s.material[i], s.material[j]);
                    let p = evaluate_pair(&c, law, &mut e.state, !e.active, dt, correct);
                    e.active = true;
                    e.overlap_over_d = c.overlap_over_d;
                    s.f[i] += p.force_i;
                    s.f[j] -= p.force_i;
                    s.t[i] += p.torque_i;
                    s.t[j] += p.torque_j;
                    s.impulse[i] += p.impulse_i;
                    s.impulse[j] -= p.impulse_i;
                    stats.grain_contacts += 1;
                    stats.max_overlap_over_d = stats.max_overlap_over_d.max(c.overlap_over_d);
                }
                None if e.active => {
                    e.active = false;
                    e.state = ContactState::default();
                    e.overlap_over_d = 0.0;
                }
                None => {}
            }
        }
        ia.stats = stats;
    }

    /// Several threads: walls per grain, then the pairs in grain chunks (`chunked.rs`);
    /// bit-identical to [`Self::forces_serial`].
    fn forces_parallel(&mut self, s: &mut GrainState, ia: &mut Interactions) {
        let (dt, correct, laws) = (ia.dt, ia.correct_edges, &ia.laws);
        let n_chunks = 4 * self.threads();
        let (list, walls, slots, near) = (
            &mut self.list,
            &self.walls,
            &mut self.wall_slots,
            &mut self.near,
        );
        let step = self.step;
        let wall_material = &ia.wall_material;
        let stats = self.pool.install(|| {
            if list.update(s, true) {
                *near = NearWalls::build(walls, s, list.skin);
            }
            let mut f = std::mem::take(&mut s.f);
            let mut t = std::mem::take(&mut s.t);
            let mut imp = std::mem::take(&mut s.impulse);
            let st: &GrainState = s;
            let near_ref: &NearWalls = near;
            let pass = WallPass {
                walls,
                wall_material,
                laws,
                dt,
                correct,
                step,
            };
            let wall_stats = slots
                .par_iter_mut()
                .zip(f.par_iter_mut())
                .zip(t.par_iter_mut())
                .zip(imp.par_iter_mut())
                .enumerate()
                .with_min_len(256)
                .map_init(Scratch::default, |scr, (i, (((sl, fi), ti), ii))| {
                    let (g, w) = pass.grain(st, i, near_ref.of(i), sl, scr);
                    *fi = g.force;
                    *ti = g.torque;
                    *ii = g.impulse;
                    w
                })
                .reduce(StepStats::default, StepStats::merge);
            let pair_stats = chunked::pairs_chunked(
                list, st, &mut f, &mut t, &mut imp, laws, dt, correct, n_chunks,
            );
            s.f = f;
            s.t = t;
            s.impulse = imp;
            wall_stats.merge(pair_stats)
        });
        ia.stats = stats;
    }
}
