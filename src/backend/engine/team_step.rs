//! Runs of whole steps on a [`team`](super::team): the integrator's kicks and drift, the
//! wall pass and the chunked pair evaluation as phases of one team, with one entry into
//! the thread pool per run of steps instead of several per step.
//!
//! Each step, every member, on the work it claims (blocks of grains, chunks of pairs):
//! 1. kicks and drifts grains (`VelocityVerlet::drift`, `drift_spin`) and notes whether
//!    one has moved more than half the skin; if any has, the run of steps ends there and
//!    the caller rebuilds the list (on the pool, as the per-step path does), then starts
//!    a new run at the force evaluation;
//! 2. zeroes grains' forces and evaluates their wall contacts;
//! 3. evaluates the cross pairs of chunks (`chunked::cross_chunk`);
//! 4. gathers chunks (`chunked::gather_chunk`);
//! 5. gives grains the final kick and checks them for non-finite values.
//!
//! A barrier separates the phases. Every grain and every pair receives exactly the
//! arithmetic of the per-step path (the same functions, in the same order per grain), so
//! the results are bit-identical to it and do not depend on the number of members; the
//! chunks are claimed dynamically, which changes who computes a chunk, never what.

use std::ops::Range;
use std::sync::atomic::{AtomicUsize, Ordering};

use super::chunked::{Layout, ListParts, cross_chunk, gather_chunk, parts};
use super::neighbours::Hist;
use super::team::{self, Member, Parts, Pooled};
use super::walls::{Scratch, WallPass};
use super::{Engine, Search, rebuild};
use crate::dynamics::{GrainState, Interactions, StepStats, VelocityVerlet};
use crate::math::Vec3;

/// A stop test on each step's statistics.
pub type StopTest<'a> = &'a (dyn Fn(&StepStats) -> bool + Sync);

/// How a run of steps ended.
#[derive(Clone, Copy, Debug, PartialEq)]
enum End {
    /// All steps taken, or stopped by the test or by a non-finite grain.
    Done,
    /// A grain moved past half the skin after a drift: rebuild, then evaluate the forces.
    Rebuild,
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
            let (steps, end, stats) = self.segment(s, ia, integ, n - taken, drift, stop);
            taken += steps;
            s.step += steps;
            s.time = s.step as f64 * integ.dt;
            self.step += steps;
            if steps > 0 {
                ia.stats = stats;
            }
            if end == End::Done {
                break;
            }
            let Engine {
                search,
                list,
                walls,
                near,
                pool,
                ..
            } = self;
            pool.install(|| rebuild(list, near, walls, search, s));
            drift = false;
        }
        taken
    }

    /// One run of steps without a rebuild.
    fn segment(
        &mut self,
        s: &mut GrainState,
        ia: &Interactions,
        integ: &VelocityVerlet,
        max_steps: u64,
        drift_first: bool,
        stop: Option<StopTest<'_>>,
    ) -> (u64, End, StepStats) {
        let n_chunks = CHUNKS_PER_MEMBER * self.threads();
        let lay = Layout::new(&mut self.list, n_chunks);
        let Engine {
            search,
            list,
            walls,
            near,
            pool,
            step: base_step,
            ..
        } = self;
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
        let near = near.split();
        let (near_grains, near_start, near_walls) = (near.grains, near.start, near.walls);
        let near_slots = Parts::new(near.slots);
        let (dt, correct, laws) = (ia.dt, ia.correct_edges, &ia.laws);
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

        // 1. kick and drift grains `r`; whether one moved past half the skin
        let drift_block = |r: Range<usize>| -> bool {
            // SAFETY: a claimed block; f and t are only read in this phase
            let (x, v, vpr, f) = unsafe {
                (
                    xp.get(r.clone()),
                    vp.get(r.clone()),
                    vpp.get(r.clone()),
                    fp.get(r.clone()),
                )
            };
            let mut moved = false;
            for k in 0..r.len() {
                let i = r.start + k;
                integ.drift(&mut x[k], &mut v[k], &mut vpr[k], f[k], mass[i]);
                moved |= x_ref
                    .get(i)
                    .is_none_or(|x0| (x[k] - *x0).length_squared() > half_skin2);
            }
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
                for k in 0..r.len() {
                    let i = r.start + k;
                    integ.drift_spin(
                        &mut w[k],
                        &mut wpr[k],
                        &mut q[k],
                        t[k],
                        inertia[i],
                        locked[i],
                    );
                }
            }
            moved
        };
        // 2. zero grains `r` and add their wall contacts
        let wall_block =
            |r: Range<usize>, st: &GrainState, pass: &WallPass<'_, S>, scr: &mut Scratch| {
                let k_lo = near_grains.partition_point(|&g| (g as usize) < r.start);
                let k_hi = near_grains.partition_point(|&g| (g as usize) < r.end);
                // SAFETY: a claimed block of grains and its near grains
                let (f, t, im, slots) = unsafe {
                    (
                        fp.get(r.clone()),
                        tp.get(r.clone()),
                        ip.get(r.clone()),
                        near_slots.get(k_lo..k_hi),
                    )
                };
                for ((a, b), c) in f.iter_mut().zip(t.iter_mut()).zip(im.iter_mut()) {
                    *a = Vec3::ZERO;
                    *b = Vec3::ZERO;
                    *c = Vec3::ZERO;
                }
                let mut mine = StepStats::default();
                for (k, sl) in (k_lo..k_hi).zip(slots.iter_mut()) {
                    let i = near_grains[k] as usize;
                    let ws = &near_walls[near_start[k] as usize..near_start[k + 1] as usize];
                    let (g, gs) = pass.grain(st, i, ws, sl, scr);
                    let l = i - r.start;
                    f[l] = g.force;
                    t[l] = g.torque;
                    im[l] = g.impulse;
                    mine = mine.merge(gs);
                }
                mine
            };
        // 5. final kick of grains `r`; whether one is not finite
        let kick_block = |r: Range<usize>| -> bool {
            // SAFETY: a claimed block
            let (x, v, w, f, t, im) = unsafe {
                (
                    xp.get(r.clone()),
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
            stop.is_some()
                && (0..r.len()).any(|k| !(x[k].is_finite() && v[k].is_finite() && w[k].is_finite()))
        };

        let body = |m: &Member<'_>| -> (u64, End, StepStats) {
            let mut scratch = Scratch::default();
            let [mut drifts, mut wall_turns, mut kicks] =
                [&drift_claims, &wall_claims, &kick_claims].map(|c| c.turn(m.count));
            let [mut crosses, mut gathers] =
                [&cross_claims, &gather_claims].map(|c| c.turn(m.count));
            let mut steps = 0u64;
            let mut drift = drift_first;
            let mut last = StepStats::default();
            loop {
                if drift {
                    let mut moved = false;
                    while let Some(b) = drifts.take() {
                        moved |= drift_block(block(b));
                    }
                    let p = m.barrier.pool(Pooled {
                        flag: moved,
                        ..Default::default()
                    });
                    if p.flag {
                        return (steps, End::Rebuild, last);
                    }
                }
                drift = true;
                let mut mine = StepStats::default();
                {
                    // SAFETY: until the final kick nobody writes the state's vectors
                    // (f, t and impulse are taken out of it)
                    let st = unsafe { shared.get() };
                    let pass = WallPass {
                        walls,
                        search: &*search,
                        wall_material: &ia.wall_material,
                        laws,
                        dt,
                        correct,
                        step: base_step + steps + 1,
                    };
                    while let Some(b) = wall_turns.take() {
                        mine = mine.merge(wall_block(block(b), st, &pass, &mut scratch));
                    }
                    m.barrier.wait();
                    // 3. cross pairs of the claimed chunks
                    while let Some(c) = crosses.take() {
                        let r = lay.entries(c, n_entries);
                        // SAFETY: a chunk's cross outputs, claimed once
                        let os = unsafe { out.get(out_range(c)) };
                        let (es, h, g_hi) = (&entries[r.clone()], hist(r), lay.bounds[c + 1]);
                        mine = mine.merge(cross_chunk(es, h, os, g_hi, st, laws, dt, correct));
                    }
                    m.barrier.wait();
                    // 4. gather the claimed chunks
                    // SAFETY: the cross outputs are only read in this phase
                    let outs = unsafe { out.all() };
                    while let Some(c) = gathers.take() {
                        let g = lay.bounds[c]..lay.bounds[c + 1];
                        // SAFETY: a chunk's grains, claimed once
                        let (fc, tc, ic) =
                            unsafe { (fp.get(g.clone()), tp.get(g.clone()), ip.get(g.clone())) };
                        let r = lay.entries(c, n_entries);
                        let (es, h, g) = (&entries[r.clone()], hist(r), (g.start, g.end));
                        mine = mine.merge(gather_chunk(
                            es, h, fc, tc, ic, g, idx, outs, st, laws, dt, correct,
                        ));
                    }
                    m.barrier.wait();
                }
                let mut bad = false;
                while let Some(b) = kicks.take() {
                    bad |= kick_block(block(b));
                }
                let p = m.barrier.pool(Pooled {
                    flag: bad,
                    stats: mine,
                });
                steps += 1;
                last = p.stats;
                if steps == max_steps || p.flag || stop.is_some_and(|test| test(&p.stats)) {
                    return (steps, End::Done, last);
                }
            }
        };
        let result = team::run(pool, body);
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
