//! The pair evaluation in grain chunks, the same arithmetic whatever the chunking.
//!
//! The grains are cut into contiguous slot ranges (chunks) with about the same number of
//! listed pairs each. A pair whose second grain lies in a later chunk is a *cross* pair.
//! 1. every grain gets its wall force (per grain);
//! 2. the cross pairs are evaluated into their outputs (per chunk);
//! 3. each chunk first adds to its grains the cross pairs where they are second, in entry
//!    order, then walks its own entries in order: a pair inside the chunk is evaluated
//!    and added to both grains, a cross pair only to its first grain.
//!
//! Every grain thus receives the same terms in the same order (wall, then the pairs where
//! it is second, then its own, each in entry order), whatever the chunking — one chunk on
//! one thread, many on several: the result does not depend on the number of threads.
//! Grains in the engine's spatial order (`order.rs`) make a chunk a compact region, so
//! that cross pairs are few.

use std::ops::Range;

use super::neighbours::{Entry, Hist, NeighbourList};
use crate::contact::{ContactState, PairTable};
use crate::dynamics::{GrainState, PairForces, StepStats, evaluate_pair_with, grain_pair_close};
use crate::math::Vec3;

/// What every pair evaluation of a step reads besides the grains and the pair's history.
#[derive(Clone, Copy)]
pub struct Eval<'a> {
    /// The contact laws of every material pair.
    pub laws: &'a PairTable,
    /// Time step (s).
    pub dt: f64,
    /// Correct contacts that start or end within the step (`Interactions::correct_edges`).
    pub correct: bool,
    /// Book the energy the contacts take (`Interactions::losses`).
    pub losses: bool,
    /// The largest gap of a cohesive bond (m, `Interactions::reach`).
    pub reach: f64,
    /// Some pair has a cohesion law (`Interactions::cohesive`): else the laws' cohesion is
    /// not looked at.
    pub cohesive: bool,
}

impl Eval<'_> {
    /// Count a touching pair `e` (forces `p`, overlap and smaller diameter `ov`) in `st`.
    #[inline]
    fn count(&self, st: &mut StepStats, e: Entry, p: &PairForces, ov: (f64, f64)) {
        st.grain_contacts += 1;
        st.overlap_by(ov.0, ov.1, [e.i, e.j]);
        if self.correct && self.losses {
            st.loss.add(&p.loss, self.dt);
        }
    }
}

/// The output of a cross pair (evaluated before the chunks that use it).
#[derive(Clone, Copy, Debug, Default)]
pub struct CrossOut {
    /// In contact.
    pub active: bool,
    /// Its forces (valid when active).
    pub forces: PairForces,
}

/// Evaluate one listed pair with its history (`active`, `state`, updated); returns its
/// forces, overlap and the pair's smaller diameter (m) if touching.
///
/// Most listed pairs do not touch: their distance test is inlined into the loop, and only
/// a touching pair pays for the call into the contact law.
#[inline(always)]
pub(super) fn eval_entry(
    s: &GrainState,
    e: Entry,
    active: &mut bool,
    state: &mut ContactState,
    cx: Eval<'_>,
) -> Option<(PairForces, (f64, f64))> {
    let (i, j) = (e.i as usize, e.j as usize);
    let (d, rsum) = (s.x[j] - s.x[i], s.radius[i] + s.radius[j]);
    if d.length_squared() >= rsum * rsum {
        if *active && state.bonded {
            return eval_bonded(s, (i, j), d, active, state, cx);
        }
        ended(active, state);
        return None;
    }
    eval_close(s, (i, j), d, active, state, cx)
}

/// [`eval_entry`] for a pair apart that a cohesion law bonds (a JKR neck, a liquid bridge):
/// its law gives the bond's force or breaks it, ending the contact.
#[inline(never)]
fn eval_bonded(
    s: &GrainState,
    (i, j): (usize, usize),
    d: Vec3,
    active: &mut bool,
    state: &mut ContactState,
    cx: Eval<'_>,
) -> Option<(PairForces, (f64, f64))> {
    let c = grain_pair_close(s, i, j, d, cx.dt, cx.laws.uses_roll_inertia())?;
    let law = cx.laws.get(s.material[i], s.material[j]);
    let p = evaluate_pair_with::<true>(&c, law, state, false, cx.dt, cx.correct);
    if !state.bonded {
        ended(active, state);
        return None;
    }
    Some((p, (c.kin.overlap, c.d_min)))
}

/// [`eval_entry`] for a pair whose centres are closer than the sum of the radii.
#[inline(never)]
fn eval_close(
    s: &GrainState,
    (i, j): (usize, usize),
    d: Vec3,
    active: &mut bool,
    state: &mut ContactState,
    cx: Eval<'_>,
) -> Option<(PairForces, (f64, f64))> {
    match grain_pair_close(s, i, j, d, cx.dt, cx.laws.uses_roll_inertia()) {
        Some(c) => {
            let law = cx.laws.get(s.material[i], s.material[j]);
            let p = if cx.cohesive {
                evaluate_pair_with::<true>(&c, law, state, !*active, cx.dt, cx.correct)
            } else {
                evaluate_pair_with::<false>(&c, law, state, !*active, cx.dt, cx.correct)
            };
            *active = true;
            Some((p, (c.kin.overlap, c.d_min)))
        }
        // coincident centres: no normal, no contact
        None => {
            ended(active, state);
            None
        }
    }
}

/// A listed pair that does not touch: its history, if it had one, ends.
#[inline(always)]
fn ended(active: &mut bool, state: &mut ContactState) {
    if *active {
        *active = false;
        *state = ContactState::default();
    }
}

/// The `slot` of an entry that is not a cross pair.
pub const NOT_CROSS: u32 = u32::MAX;

/// Number the cross pairs of the chunking `bounds` in entry order (`list.slot`) and size
/// their outputs (`list.out`): only cross pairs need one, a fraction of the list.
fn assign_cross_slots(list: &mut NeighbourList, bounds: &[usize]) {
    list.slot.clear();
    list.slot_cuts.clear();
    if bounds.len() <= 2 {
        // one chunk: no cross pairs, and the gather reads no slot
        list.slot.shrink_to_fit();
        list.out = Vec::new();
        return;
    }
    list.slot.reserve_exact(list.entries.len());
    list.slot_cuts.clear();
    let mut next = 0u32;
    for (c, w) in bounds.windows(2).enumerate() {
        if c > 0 {
            list.slot_cuts.push(next as usize);
        }
        let (e_lo, e_hi) = (list.own[w[0]] as usize, list.own[w[1]] as usize);
        for e in &list.entries[e_lo..e_hi] {
            if e.j as usize >= w[1] {
                list.slot.push(next);
                next += 1;
            } else {
                list.slot.push(NOT_CROSS);
            }
        }
    }
    list.out = vec![CrossOut::default(); next as usize];
}

/// Grain ranges of `n_chunks` chunks with about equal numbers of listed pairs.
fn chunk_bounds(own: &[u32], n_chunks: usize) -> Vec<usize> {
    let n = own.len() - 1;
    let total = own[n] as usize;
    let mut bounds = vec![0usize];
    let mut g = 0usize;
    for c in 1..n_chunks {
        let target = total * c / n_chunks;
        while g < n && (own[g] as usize) < target {
            g += 1;
        }
        if g > *bounds.last().unwrap_or(&0) {
            bounds.push(g);
        }
    }
    bounds.push(n);
    bounds
}

/// The chunks of the current list build: grain bounds and the entry and cross-slot cuts.
pub(super) struct Layout {
    /// Grain ranges `bounds[c]..bounds[c + 1]`.
    pub bounds: Vec<usize>,
    /// Entry index where each chunk but the first starts.
    pub cuts_e: Vec<usize>,
}

impl Layout {
    /// Cut `list` into `n_chunks` chunks; numbers its cross pairs for that cut once per
    /// build.
    pub fn new(list: &mut NeighbourList, n_chunks: usize) -> Layout {
        let bounds = chunk_bounds(&list.own, n_chunks);
        let cuts_e = bounds[1..bounds.len() - 1]
            .iter()
            .map(|&g| list.own[g] as usize)
            .collect();
        if list.chunked_for != Some((list.builds, n_chunks)) {
            assign_cross_slots(list, &bounds);
            list.chunked_for = Some((list.builds, n_chunks));
        }
        Layout { bounds, cuts_e }
    }

    /// Number of chunks.
    pub fn len(&self) -> usize {
        self.bounds.len() - 1
    }

    /// Entries of chunk `c` (of `total` entries).
    pub fn entries(&self, c: usize, total: usize) -> std::ops::Range<usize> {
        let lo = if c == 0 { 0 } else { self.cuts_e[c - 1] };
        lo..self.cuts_e.get(c).copied().unwrap_or(total)
    }
}

/// The read-only parts of the list a chunk's gather needs.
#[derive(Clone, Copy)]
pub(super) struct Index<'a> {
    own: &'a [u32],
    rev_start: &'a [u32],
    rev: &'a [u32],
    slot: &'a [u32],
}

/// One chunk's share of a step: its entries with their histories, and its grains.
pub(super) struct Chunk<'a> {
    /// The entries whose first grain is in the chunk.
    pub es: &'a [Entry],
    /// Their histories.
    pub h: Hist<'a>,
    /// The chunk's grains (slots).
    pub g: Range<usize>,
}

/// The forces, torques and impulses of a chunk's grains.
pub(super) struct Loads<'a> {
    /// Force (N).
    pub f: &'a mut [Vec3],
    /// Torque (N m).
    pub t: &'a mut [Vec3],
    /// Impulse correction (N s).
    pub imp: &'a mut [Vec3],
}

/// Step 2 for chunk `c`: its cross entries (the second grain past its grains) into their
/// outputs `os`, in order.
pub(super) fn cross_chunk(
    c: Chunk<'_>,
    os: &mut [CrossOut],
    s: &GrainState,
    cx: Eval<'_>,
) -> StepStats {
    let mut st = StepStats::default();
    let mut m = 0;
    for (k, e) in c.es.iter().enumerate() {
        if e.j as usize >= c.g.end {
            let o = &mut os[m];
            m += 1;
            match eval_entry(s, *e, &mut c.h.active[k], &mut c.h.state[k], cx) {
                Some((p, ov)) => {
                    *o = CrossOut {
                        active: true,
                        forces: p,
                    };
                    cx.count(&mut st, *e, &p, ov);
                }
                None => o.active = false,
            }
        }
    }
    st
}

/// Step 3 for chunk `c` with loads `l`: the cross pairs of earlier chunks where its grains
/// are second (from `out`), then its own entries in order.
pub(super) fn gather_chunk(
    c: Chunk<'_>,
    l: &mut Loads<'_>,
    idx: Index<'_>,
    out: &[CrossOut],
    s: &GrainState,
    cx: Eval<'_>,
) -> StepStats {
    let (g_lo, g_hi) = (c.g.start, c.g.end);
    let (fc, tc, ic) = (&mut *l.f, &mut *l.t, &mut *l.imp);
    let e_lo = idx.own[g_lo] as usize;
    let mut st = StepStats::default();
    for g in g_lo..g_hi {
        for &k in &idx.rev[idx.rev_start[g] as usize..idx.rev_start[g + 1] as usize] {
            let k = k as usize;
            if k >= e_lo {
                break; // entries of this chunk come next, in the walk below
            }
            let o = &out[idx.slot[k] as usize];
            if o.active {
                let (l, o) = (g - g_lo, &o.forces);
                fc[l] -= o.force_i;
                tc[l] += o.torque_j;
                ic[l] -= o.impulse_i;
            }
        }
    }
    let h = c.h;
    for (k, e) in c.es.iter().enumerate() {
        let (i, j) = (e.i as usize - g_lo, e.j as usize);
        if j >= g_hi {
            if h.active[k] {
                let o = &out[idx.slot[e_lo + k] as usize].forces;
                fc[i] += o.force_i;
                tc[i] += o.torque_i;
                ic[i] += o.impulse_i;
            }
        } else if let Some((p, ov)) = eval_entry(s, *e, &mut h.active[k], &mut h.state[k], cx) {
            let j = j - g_lo;
            fc[i] += p.force_i;
            fc[j] -= p.force_i;
            tc[i] += p.torque_i;
            tc[j] += p.torque_j;
            ic[i] += p.impulse_i;
            ic[j] -= p.impulse_i;
            cx.count(&mut st, *e, &p, ov);
        }
    }
    st
}

/// The list split for a chunked evaluation.
pub(super) struct ListParts<'a> {
    /// Entries (read-only while forces are evaluated).
    pub entries: &'a [Entry],
    /// Their histories.
    pub hist: Hist<'a>,
    /// Cross outputs.
    pub out: &'a mut [CrossOut],
    /// The read-only index.
    pub idx: Index<'a>,
    /// First cross slot of every chunk but the first.
    pub slot_cuts: &'a [usize],
    /// Positions at the last build.
    pub x_ref: &'a [Vec3],
    /// Skin (m).
    pub skin: f64,
}

/// `list` split into its parts for a chunked evaluation.
pub(super) fn parts(list: &mut NeighbourList) -> ListParts<'_> {
    let NeighbourList {
        entries,
        active,
        states,
        out,
        slot,
        slot_cuts,
        own,
        rev_start,
        rev,
        x_ref,
        skin,
        ..
    } = list;
    ListParts {
        entries,
        hist: Hist {
            active,
            state: states,
        },
        out,
        idx: Index {
            own,
            rev_start,
            rev,
            slot,
        },
        slot_cuts,
        x_ref,
        skin: *skin,
    }
}
