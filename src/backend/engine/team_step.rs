//! Runs of whole steps on a [`team`](super::team): the integrator's kicks and drift, the
//! wall pass and the chunked pair evaluation as phases of one team, with one entry into
//! the thread pool per run of steps instead of several per step.
//!
//! Each step, every member, on the work it claims (blocks of grains, chunks of pairs):
//! 1. drifts grains (`VelocityVerlet::drift`, `drift_spin`) and notes whether one has
//!    moved more than half the skin; if any has, the run of steps ends there and the
//!    caller rebuilds the list (on the pool), then starts a new run at the force
//!    evaluation; the run also ends before an evaluation that starts with a sort
//!    (`order::sort_due`), and the caller rebuilds only if the sort moved grains;
//! 2. zeroes grains' forces and evaluates their wall contacts, and
//! 3. evaluates the cross pairs of chunks (`chunked::cross_chunk`): no barrier between
//!    the two, which write different arrays;
//! 4. gathers chunks (`chunked::gather_chunk`), pooling the step's statistics and whether
//!    a grain is not finite, so that every member knows before the kick if the run ends;
//! 5. gives grains the final kick — in one pass with the next step's drift (1.) unless
//!    the run ends with this step.
//!
//! Three barriers a step: after the drift, after the cross pairs, after the gather; each
//! orders the writes before it ahead of the reads after it. Every grain and every pair receives exactly the
//! arithmetic of the per-step path (the same functions, in the same order per grain), so
//! the results are bit-identical to it and do not depend on the number of members; the
//! chunks are claimed dynamically, which changes who computes a chunk, never what.

use std::ops::Range;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use super::chunked::{Chunk, Eval, Layout, ListParts, Loads, cross_chunk, gather_chunk, parts};
use super::near::Entries;
use super::neighbours::Hist;
use super::order::sort_due;
use super::team::{self, Member, Parts, Pooled};
use super::walls::{EngineWall, Scratch, WallPass, poses_at, walls_moved};
use super::{Engine, Search};
use crate::dynamics::integrator::PARALLEL_MIN_GRAINS;
use crate::dynamics::ledger::LossSum;
use crate::dynamics::{GrainState, Interactions, StepStats, VelocityVerlet};
use crate::math::Vec3;

/// A stop test on each step's statistics.
pub type StopTest<'a> = &'a (dyn Fn(&StepStats) -> bool + Sync);

/// A run of steps as the team takes it.
#[derive(Clone, Copy)]
struct Steps<'a> {
    integ: &'a VelocityVerlet,
    /// At most this many force evaluations.
    max: u64,
    /// Start with a drift (else with the force evaluation of positions already drifted).
    drift_first: bool,
    /// End with the final kick (without: forces only).
    kick_last: bool,
    stop: Option<StopTest<'a>>,
    /// The time of the positions of the first evaluation (s).
    t_first: f64,
}

/// How a run of steps ended.
#[derive(Clone, Copy, Debug, PartialEq)]
enum End {
    /// All steps taken, or stopped by the test or by a non-finite grain.
    Done,
    /// A grain moved past half the skin after a drift: rebuild, then evaluate the forces.
    Rebuild,
    /// The next evaluation starts with a sort (`order::sort_due`), and nothing else asks
    /// for a rebuild: sort, rebuild if the order changed, then evaluate the forces.
    Sort,
}

/// The grain state, shared by the members (see the safety notes where it is read).
struct Shared(*mut GrainState);
// SAFETY: members read it only in phases where no member writes the fields they read
unsafe impl Sync for Shared {}

impl Shared {
    /// The state.
    ///
    /// # Safety
    /// Nobody writes the fields the caller reads while the reference lives.
    unsafe fn get(&self) -> &GrainState {
        // SAFETY: the pointer is valid for the team's run (the caller keeps `s` alive)
        unsafe { &*self.0 }
    }
}

impl<S: Search> Engine<S> {
    /// Up to `n` steps of `integ` on the team; stops after a step that `stop` flags or
    /// that leaves a non-finite position or velocity (only when `stop` is given). Returns
    /// the steps taken.
    pub(super) fn advance_team(
        &mut self,
        s: &mut GrainState,
        ia: &mut Interactions,
        integ: &VelocityVerlet,
        n: u64,
        stop: Option<StopTest<'_>>,
    ) -> u64 {
        let mut taken = 0;
        let mut drift = true;
        while taken < n {
            let run = Steps {
                integ,
                max: n - taken,
                drift_first: drift,
                kick_last: true,
                stop,
                t_first: (s.step + 1) as f64 * integ.dt,
            };
            let (steps, end, stats, loss) = self.segment(s, ia, &run);
            self.loss = self.loss.merge(loss);
            taken += steps;
            s.step += steps;
            s.time = s.step as f64 * integ.dt;
            self.step += steps;
            if steps > 0 {
                ia.stats = self.order.stats_to_ids(stats);
            }
            if end == End::Done {
                break;
            }
            drift = false;
            // the run ended after a drift: the positions are those of the next step,
            // the next evaluation's (which may start with a sort)
            let sorted = sort_due(self.step + 1) && self.resort(s);
            if end == End::Sort && !sorted {
                continue;
            }
            self.rebuild_on_pool(s, (s.step + 1) as f64 * integ.dt);
        }
        taken
    }

    /// One force evaluation at the positions of `s` (in slots; of time `s.time`), by the
    /// same team and phases as the steps, without their drift and kicks: what
    /// `Backend::compute_forces` does.
    pub(super) fn evaluate(&mut self, s: &mut GrainState, ia: &mut Interactions) {
        if sort_due(self.step + 1) {
            self.resort(s);
        }
        // one thread: no hand-off to the pool (a wake-up per evaluation)
        if self.threads() > 1 && s.len() >= PARALLEL_MIN_GRAINS {
            let pool = Arc::clone(&self.pool);
            pool.install(|| self.refresh(s, true));
        } else {
            self.refresh(s, false);
        }
        // no drift or kick is taken: the integrator gives only the time step
        let integ = VelocityVerlet {
            dt: ia.dt,
            gravity: Vec3::ZERO,
            track_orientation: false,
            rotation: false,
        };
        let run = Steps {
            integ: &integ,
            max: 1,
            drift_first: false,
            kick_last: false,
            stop: None,
            t_first: s.time,
        };
        let (_, _, stats, loss) = self.segment(s, ia, &run);
        self.step += 1;
        self.loss = self.loss.merge(loss);
        ia.stats = self.order.stats_to_ids(stats);
    }

    /// One run of steps without a rebuild.
    fn segment(
        &mut self,
        s: &mut GrainState,
        ia: &Interactions,
        run: &Steps<'_>,
    ) -> (u64, End, StepStats, LossSum) {
        let Steps {
            integ,
            max: max_steps,
            drift_first,
            kick_last,
            stop,
            t_first,
        } = *run;
        // a team of one walks the list as one chunk: no cross pairs, as the serial path
        let solo = self.threads() == 1 || s.len() < PARALLEL_MIN_GRAINS;
        let n_chunks = if solo {
            1
        } else {
            CHUNKS_PER_MEMBER * self.threads()
        };
        let lay = Layout::new(&mut self.list, n_chunks);
        let Engine {
            list,
            walls,
            near,
            pool,
            step: base_step,
            ..
        } = self;
        // the state's step count at the start: the positions evaluated after `k` steps
        // of this run are those of step s.step + k + 1
        let (step0, skin_now) = (s.step, list.skin);
        let time_of = |k: u64| {
            if k == 0 {
                t_first
            } else {
                (step0 + k + 1) as f64 * integ.dt
            }
        };
        let any_moving = walls.iter().any(EngineWall::moves);
        let ListParts {
            entries,
            hist,
            out,
            idx,
            slot_cuts,
            x_ref,
            skin,
        } = parts(list);
        let half_skin2 = 0.25 * skin * skin;
        let n_entries = entries.len();
        let n_out = out.len();
        let out_range = |c: usize| {
            let lo = if c == 0 { 0 } else { slot_cuts[c - 1] };
            lo..slot_cuts.get(c).copied().unwrap_or(n_out)
        };
        let (active, states) = (Parts::new(hist.active), Parts::new(hist.state));
        // SAFETY: the histories of the entries `r`, claimed once in the phase
        let hist = |r: Range<usize>| unsafe {
            Hist {
                active: active.get(r.clone()),
                state: states.get(r),
            }
        };
        let out = Parts::new(out);
        let ref_time = near.ref_time();
        let near_moved = |t: f64| walls_moved(walls, ref_time, t, skin_now);
        let near = near.split();
        let (near_grains, near_start, near_walls) = (near.grains, near.start, near.walls);
        let (near_tri_start, near_tris) = (near.tri_start, near.tris);
        let near_slots = Parts::new(near.slots);
        let near_loads = Parts::new(near.loads);
        let cx = Eval {
            laws: &ia.laws,
            dt: ia.dt,
            correct: ia.correct_edges,
            losses: ia.losses,
            reach: ia.reach,
            cohesive: ia.cohesive,
        };
        let base_step = *base_step;
        let n = s.len();
        let mut f = std::mem::take(&mut s.f);
        let mut t = std::mem::take(&mut s.t);
        let mut imp = std::mem::take(&mut s.impulse);
        let (fp, tp, ip) = (Parts::new(&mut f), Parts::new(&mut t), Parts::new(&mut imp));
        let sp: *mut GrainState = s;
        // SAFETY: `s` outlives the team and none of its vectors is resized meanwhile; the
        // members write x, v, v_pred, w, w_pred, q through these parts only in the
        // integrator phases, each the grain blocks it claimed
        let (xp, vp, vpp, wp, wpp, qp) = unsafe {
            (
                Parts::new(&mut (*sp).x),
                Parts::new(&mut (*sp).v),
                Parts::new(&mut (*sp).v_pred),
                Parts::new(&mut (*sp).w),
                Parts::new(&mut (*sp).w_pred),
                Parts::new(&mut (*sp).q),
            )
        };
        let shared = Shared(sp);
        let spins = integ.spins();
        let grain_blocks = n.div_ceil(GRAIN_BLOCK);
        let block = |b: usize| (b * GRAIN_BLOCK)..((b + 1) * GRAIN_BLOCK).min(n);
        let [drift_claims, wall_claims, kick_claims] = [(); 3].map(|_| Claims::new(grain_blocks));
        let [cross_claims, gather_claims] = [(); 2].map(|_| Claims::new(lay.len()));
        // SAFETY (read-only fields): mass, inertia, rotation_locked, radius and material
        // are never written during the run
        let st0 = unsafe { shared.get() };
        let (mass, inertia, locked) = (&st0.mass, &st0.inertia, &st0.rotation_locked);

        // 1. the final kick of the previous step if `kick`, then the drift of grains `r`;
        // whether one moved past half the skin. Kick and drift together are the arithmetic
        // of the two separate calls (`kick_then_drift`): one pass over the grains saves a
        // barrier, a second read of their state and the second division by the mass.
        let drift_block = |r: Range<usize>, kick: bool| -> bool {
            // SAFETY: a claimed block; f, t and impulse are only read in this phase
            let (x, v, vpr, f, im) = unsafe {
                (
                    xp.get(r.clone()),
                    vp.get(r.clone()),
                    vpp.get(r.clone()),
                    fp.get(r.clone()),
                    ip.get(r.clone()),
                )
            };
            let m = &mass[r.clone()];
            if kick {
                for k in 0..r.len() {
                    integ.kick_then_drift(&mut x[k], &mut v[k], &mut vpr[k], f[k], im[k], m[k]);
                }
            } else {
                for k in 0..r.len() {
                    integ.drift(&mut x[k], &mut v[k], &mut vpr[k], f[k], m[k]);
                }
            }
            // no positions of a build for these grains: a first build is due
            let moved = x_ref.get(r.clone()).is_none_or(|x0| {
                x.iter()
                    .zip(x0)
                    .any(|(x, x0)| (*x - *x0).length_squared() > half_skin2)
            });
            if spins {
                // SAFETY: as above
                let (w, wpr, q, t) = unsafe {
                    (
                        wp.get(r.clone()),
                        wpp.get(r.clone()),
                        qp.get(r.clone()),
                        tp.get(r.clone()),
                    )
                };
                let (inertia, locked) = (&inertia[r.clone()], &locked[r.clone()]);
                for k in 0..r.len() {
                    let (w, wpr, q) = (&mut w[k], &mut wpr[k], &mut q[k]);
                    if kick {
                        integ.kick_then_drift_spin(w, wpr, q, t[k], inertia[k], locked[k]);
                    } else {
                        integ.drift_spin(w, wpr, q, t[k], inertia[k], locked[k]);
                    }
                }
            }
            moved
        };
        // 2. zero grains `r` and add their wall contacts
        let wall_block =
            |r: Range<usize>, st: &GrainState, pass: &WallPass<'_>, scr: &mut Scratch| {
                let k_lo = near_grains.partition_point(|&g| (g as usize) < r.start);
                let k_hi = near_grains.partition_point(|&g| (g as usize) < r.end);
                // SAFETY: a claimed block of grains and its near grains
                let (e_lo, e_hi) = (near_start[k_lo] as usize, near_start[k_hi] as usize);
                let (f, t, im, slots, loads) = unsafe {
                    (
                        fp.get(r.clone()),
                        tp.get(r.clone()),
                        ip.get(r.clone()),
                        near_slots.get(k_lo..k_hi),
                        near_loads.get(e_lo..e_hi),
                    )
                };
                f.fill(Vec3::ZERO);
                t.fill(Vec3::ZERO);
                im.fill(Vec3::ZERO);
                let mut mine = StepStats::default();
                for (k, sl) in (k_lo..k_hi).zip(slots.iter_mut()) {
                    let i = near_grains[k] as usize;
                    let e = near_start[k] as usize..near_start[k + 1] as usize;
                    let ld = &mut loads[e.start - e_lo..e.end - e_lo];
                    let entries = Entries {
                        walls: &near_walls[e.clone()],
                        tri_start: &near_tri_start[e.start..=e.end],
                        tris: near_tris,
                    };
                    let (g, gs) = pass.grain(st, i, entries, sl, ld, scr);
                    let l = i - r.start;
                    f[l] = g.force;
                    t[l] = g.torque;
                    im[l] = g.impulse;
                    mine = mine.merge(gs);
                }
                mine
            };
        // whether grains `g` (forces `f`, `t`, `im`) have a non-finite value before their
        // final kick. The kick adds finite terms to finite values, so this flags the same
        // steps as a check after the kick, except a velocity that overflows to infinity
        // from finite forces: that is flagged one step later.
        // A finite value times 0 is ±0, an infinite or NaN one NaN: one sum over the
        // grains tells, without a branch per value.
        let not_finite = |g: Range<usize>, st: &GrainState, f: &[Vec3], t: &[Vec3], im: &[Vec3]| {
            let mut z = Vec3::ZERO;
            for (l, i) in g.clone().enumerate() {
                for u in [st.x[i], st.v[i], st.w[i], f[l], t[l], im[l]] {
                    z += u * 0.0;
                }
            }
            !z.is_finite()
        };
        // 5. the final kick of grains `r`, when the run ends after it
        let kick_block = |r: Range<usize>| {
            // SAFETY: a claimed block
            let (v, w, f, t, im) = unsafe {
                (
                    vp.get(r.clone()),
                    wp.get(r.clone()),
                    fp.get(r.clone()),
                    tp.get(r.clone()),
                    ip.get(r.clone()),
                )
            };
            for k in 0..r.len() {
                integ.kick_one(&mut v[k], f[k], im[k], mass[r.start + k]);
            }
            if spins {
                for k in 0..r.len() {
                    let i = r.start + k;
                    integ.kick_spin(&mut w[k], t[k], inertia[i], locked[i]);
                }
            }
        };

        let near_ref = &near_moved;
        let body = |m: &Member<'_>| -> (u64, End, StepStats, LossSum) {
            let mut scratch = Scratch::default();
            let mut poses = Vec::new();
            let [mut drifts, mut wall_turns, mut kicks] =
                [&drift_claims, &wall_claims, &kick_claims].map(|c| c.turn(m.count));
            let [mut crosses, mut gathers] =
                [&cross_claims, &gather_claims].map(|c| c.turn(m.count));
            let mut steps = 0u64;
            // every member sees the same pooled statistics, so every sum is the same
            let mut loss = LossSum::default();
            if drift_first {
                let mut moved = false;
                while let Some(b) = drifts.take() {
                    moved |= drift_block(block(b), false);
                }
                let p = m.barrier.pool(Pooled {
                    flag: moved,
                    ..Default::default()
                });
                if p.flag || (any_moving && near_ref(time_of(0))) {
                    return (0, End::Rebuild, StepStats::default(), LossSum::default());
                }
                if sort_due(base_step + 1) {
                    return (0, End::Sort, StepStats::default(), LossSum::default());
                }
            }
            loop {
                let mut mine = StepStats::default();
                let mut bad = false;
                {
                    // SAFETY: until the final kick nobody writes the state's vectors
                    // (f, t and impulse are taken out of it)
                    let st = unsafe { shared.get() };
                    let time = time_of(steps);
                    poses_at(walls, time, &mut poses);
                    let pass = WallPass {
                        walls,
                        poses: &poses,
                        time,
                        wall_material: &ia.wall_material,
                        eval: cx,
                        step: base_step + steps + 1,
                    };
                    // 2. and 3.: the wall pass writes grains' forces and the cross pairs
                    // their own outputs, so members go from one to the other unhindered
                    while let Some(b) = wall_turns.take() {
                        mine = mine.merge(wall_block(block(b), st, &pass, &mut scratch));
                    }
                    while let Some(c) = crosses.take() {
                        let r = lay.entries(c, n_entries);
                        // SAFETY: a chunk's cross outputs, claimed once
                        let os = unsafe { out.get(out_range(c)) };
                        let chunk = Chunk {
                            es: &entries[r.clone()],
                            h: hist(r),
                            g: lay.bounds[c]..lay.bounds[c + 1],
                        };
                        mine = mine.merge(cross_chunk(chunk, os, st, cx));
                    }
                    m.barrier.wait();
                    // 4. gather the claimed chunks
                    // SAFETY: the cross outputs are only read in this phase
                    let outs = unsafe { out.all() };
                    while let Some(c) = gathers.take() {
                        let g = lay.bounds[c]..lay.bounds[c + 1];
                        // SAFETY: a chunk's grains, claimed once
                        let (f, t, imp) =
                            unsafe { (fp.get(g.clone()), tp.get(g.clone()), ip.get(g.clone())) };
                        let r = lay.entries(c, n_entries);
                        let chunk = Chunk {
                            es: &entries[r.clone()],
                            h: hist(r),
                            g: g.clone(),
                        };
                        let mut loads = Loads { f, t, imp };
                        mine = mine.merge(gather_chunk(chunk, &mut loads, idx, outs, st, cx));
                        bad |= stop.is_some() && not_finite(g, st, loads.f, loads.t, loads.imp);
                    }
                }
                let p = m.barrier.pool(Pooled {
                    flag: bad,
                    stats: mine,
                });
                steps += 1;
                loss = loss.merge(p.stats.loss);
                if steps == max_steps || p.flag || stop.is_some_and(|test| test(&p.stats)) {
                    while kick_last && let Some(b) = kicks.take() {
                        kick_block(block(b));
                    }
                    return (steps, End::Done, p.stats, loss);
                }
                // 5. and 1.: this step's final kick and the next step's drift
                let mut moved = false;
                while let Some(b) = drifts.take() {
                    moved |= drift_block(block(b), true);
                }
                let q = m.barrier.pool(Pooled {
                    flag: moved,
                    ..Default::default()
                });
                if q.flag || (any_moving && near_ref(time_of(steps))) {
                    return (steps, End::Rebuild, p.stats, loss);
                }
                if sort_due(base_step + steps + 1) {
                    return (steps, End::Sort, p.stats, loss);
                }
            }
        };
        let result = team::run(pool, solo, body);
        s.f = f;
        s.t = t;
        s.impulse = imp;
        result
    }
}

/// Pair chunks per member: enough that a member slowed down by the machine leaves
/// chunks to the others; each chunk boundary makes a few more cross pairs (more outputs).
const CHUNKS_PER_MEMBER: usize = 16;

/// Grains per block of the per-grain phases: small enough that a member slowed down by
/// the machine (a shared host takes cores away for milliseconds) leaves its share to the
/// others, large enough that a claim (one atomic add) costs nothing beside it.
const GRAIN_BLOCK: usize = 256;

/// Work items of a phase handed out one at a time: every member takes items until none
/// is left. Every member passes the phase the same number of times, each pass moving the
/// counter by the items plus one failed take per member, so it needs no reset.
struct Claims {
    next: AtomicUsize,
    items: usize,
}

impl Claims {
    fn new(items: usize) -> Self {
        Claims {
            next: AtomicUsize::new(0),
            items,
        }
    }

    /// A member's view, `members` in the team.
    fn turn(&self, members: usize) -> Turn<'_> {
        Turn {
            claims: self,
            pass: 0,
            members,
        }
    }
}

/// One member's passes through a phase's [`Claims`].
struct Turn<'c> {
    claims: &'c Claims,
    pass: usize,
    members: usize,
}

impl Turn<'_> {
    /// The next unclaimed item of this pass; `None` ends the pass.
    fn take(&mut self) -> Option<usize> {
        let c = &self.claims;
        let k = c.next.fetch_add(1, Ordering::Relaxed) - self.pass * (c.items + self.members);
        if k < c.items {
            Some(k)
        } else {
            self.pass += 1;
            None
        }
    }
}
