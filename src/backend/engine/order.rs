//! The engine's memory order: its grains in slots along a Morton (Z-order) curve.
//!
//! Grains listed in a random order (a random fill, a flow that has mixed) make every
//! pair's second grain a random read, and every chunk of a parallel evaluation a random
//! set of grains, so that almost every pair crosses chunks. The engine therefore keeps
//! its own copy of the grains (`Engine::work`) in slots sorted by the Morton code of
//! their cell, as LAMMPS and LIGGGHTS sort their atoms: neighbours in space are near in
//! memory, and a chunk of slots is a compact region.
//!
//! A grain's id (its index in the caller's [`GrainState`], the scenario's order) is not
//! its slot: [`Order`] maps between the two. The engine copies the caller's state into
//! its slots on entry and the motion back on exit; histories, checkpoints and every
//! output speak of ids.
//!
//! The order is made anew every [`SORT_EVERY`] force evaluations, counted from the
//! start of the run, from the positions of that evaluation alone: the same for any
//! number of threads and across a resume (a checkpoint keeps the order in force).

use super::neighbours::Entry;
use super::walls::WallSlot;
use crate::contact::ContactState;
use crate::dynamics::interact::WALL;
use crate::dynamics::{GrainState, StepStats};
use crate::math::Vec3;
use crate::model::{Model, NO_CLUMP};

/// Force evaluations between two sorts. LAMMPS and LIGGGHTS sort every 1,000 steps by
/// default; a grain moves a few diameters in that time in a fast flow, and a sort costs
/// about one list rebuild.
pub const SORT_EVERY: u64 = 1000;

/// Whether evaluation `e` (the first is 1) starts with a sort.
pub fn sort_due(e: u64) -> bool {
    e % SORT_EVERY == 1
}

/// Cells per axis of the Morton code (21 bits each fill 63 bits).
const CELLS: f64 = ((1u32 << 21) - 1) as f64;

/// Where each grain sits in the engine's slots.
#[derive(Clone, Debug, Default)]
pub struct Order {
    /// The grain id in each slot.
    pub id_of: Vec<u32>,
    /// The slot of each grain id.
    pub slot_of: Vec<u32>,
    /// Each grain's representative: itself, or its clump's first sphere (a clump's
    /// spheres sort as one, at the place of that sphere).
    rep: Vec<u32>,
    /// The ids stay in their own order: a scene with clumps, which steps one force
    /// evaluation at a time (`Backend::advance` takes no clumps), would move its whole
    /// state into the slots and back at every evaluation, more than the order saves
    /// (`scenarios/clump_pile.json`: 29% of its run time in the moves).
    fixed: bool,
    /// `id_of` is the identity: nothing to move on entry and exit.
    identity: bool,
}

impl Order {
    /// Ids in their own order, for `model`'s grains.
    pub fn new(model: &Model) -> Self {
        let n = model.grains.len();
        let clump = |i: usize| model.grains.clump.get(i).copied().unwrap_or(NO_CLUMP);
        let mut first = Vec::new();
        let rep = (0..n)
            .map(|i| match clump(i) {
                NO_CLUMP => i as u32,
                c => {
                    let c = c as usize;
                    if first.len() <= c {
                        first.resize(c + 1, u32::MAX);
                    }
                    if first[c] == u32::MAX {
                        first[c] = i as u32;
                    }
                    first[c]
                }
            })
            .collect();
        let id: Vec<u32> = (0..n as u32).collect();
        Order {
            id_of: id.clone(),
            slot_of: id,
            fixed: model.grains.clump.iter().any(|&c| c != NO_CLUMP),
            rep,
            identity: true,
        }
    }

    /// Whether slot k holds grain k for every k.
    pub fn is_identity(&self) -> bool {
        self.identity
    }

    /// Grains in the order.
    pub fn len(&self) -> usize {
        self.id_of.len()
    }

    /// Slot k's id is `id_of[k]`: take `id_of` as the order, if it is one of every id
    /// (a checkpoint's; false, and nothing changed, if not).
    pub fn set(&mut self, id_of: &[u32]) -> bool {
        let n = self.len();
        if id_of.len() != n {
            return false;
        }
        let mut slot_of = vec![u32::MAX; n];
        for (k, &id) in id_of.iter().enumerate() {
            match slot_of.get_mut(id as usize) {
                Some(s) if *s == u32::MAX => *s = k as u32,
                _ => return false,
            }
        }
        self.identity = id_of.iter().enumerate().all(|(k, &id)| id as usize == k);
        self.id_of = id_of.to_vec();
        self.slot_of = slot_of;
        true
    }

    /// The spatial order of the grains in `work` (by slot of this order): ids sorted by
    /// the Morton code of their representative's cell, then by representative and id, so
    /// that a clump's spheres stay together and in order. Grains gone through a sink go
    /// last. Cells are the largest grain diameter. A scene with clumps keeps its order
    /// (see `fixed`).
    pub fn spatial(&self, work: &GrainState) -> Vec<u32> {
        if self.fixed {
            return self.id_of.clone();
        }
        let present = |k: usize| work.present(k) && work.x[k].is_finite();
        let (mut lo, mut hi) = (Vec3::splat(f64::INFINITY), Vec3::splat(f64::NEG_INFINITY));
        for k in (0..work.len()).filter(|&k| present(k)) {
            lo = lo.min(work.x[k]);
            hi = hi.max(work.x[k]);
        }
        let d_max = 2.0 * work.radius.iter().copied().fold(0.0, f64::max);
        let cell = d_max.max((hi - lo).max_element() / CELLS);
        let code = |k: usize| -> u64 {
            if !present(k) {
                return u64::MAX;
            }
            let c = ((work.x[k] - lo) / cell).clamp(Vec3::ZERO, Vec3::splat(CELLS));
            morton(c.x as u32, c.y as u32, c.z as u32)
        };
        let mut keys: Vec<(u64, u32, u32)> = (0..self.len() as u32)
            .map(|id| {
                let r = self.rep[id as usize];
                (code(self.slot_of[r as usize] as usize), r, id)
            })
            .collect();
        keys.sort_unstable();
        keys.into_iter().map(|(_, _, id)| id).collect()
    }

    /// The move from this order to `next` (ids by slot): slot k of the new order is slot
    /// `from[k]` of this one, and slot k of this one becomes slot `to[k]`.
    pub fn moves_to(&self, next: &[u32]) -> (Vec<u32>, Vec<u32>) {
        let from: Vec<u32> = next.iter().map(|&id| self.slot_of[id as usize]).collect();
        let to = inverse(&from);
        (from, to)
    }

    /// Pairs of slots (increasing, with histories) as pairs of ids, increasing.
    pub fn pairs_to_ids(&self, pairs: Vec<(Entry, ContactState)>) -> Vec<(Entry, ContactState)> {
        remap_pairs(pairs, &self.id_of)
    }

    /// Pairs of ids (increasing, with histories) as pairs of slots, increasing.
    pub fn pairs_to_slots(&self, pairs: Vec<(Entry, ContactState)>) -> Vec<(Entry, ContactState)> {
        remap_pairs(pairs, &self.slot_of)
    }

    /// `st` with its deepest contact named by ids.
    pub fn stats_to_ids(&self, mut st: StepStats) -> StepStats {
        if let Some([a, b]) = st.deepest {
            let a = self.id_of[a as usize];
            st.deepest = Some(if b == WALL {
                [a, WALL]
            } else {
                let b = self.id_of[b as usize];
                [a.min(b), a.max(b)]
            });
        }
        st
    }

    /// Wall histories by slot as by id, increasing.
    pub fn walls_to_ids(&self, near: Vec<(u32, Vec<WallSlot>)>) -> Vec<(u32, Vec<WallSlot>)> {
        remap_walls(near, &self.id_of)
    }

    /// Wall histories by id as by slot, increasing.
    pub fn walls_to_slots(&self, near: Vec<(u32, Vec<WallSlot>)>) -> Vec<(u32, Vec<WallSlot>)> {
        remap_walls(near, &self.slot_of)
    }
}

/// The inverse of a permutation.
pub fn inverse(p: &[u32]) -> Vec<u32> {
    let mut inv = vec![0u32; p.len()];
    for (k, &o) in p.iter().enumerate() {
        inv[o as usize] = k as u32;
    }
    inv
}

/// `pairs` with each grain `g` renamed `map[g]`, each pair turned to keep its smaller
/// grain first (its history seen from that grain), sorted.
pub fn remap_pairs(pairs: Vec<(Entry, ContactState)>, map: &[u32]) -> Vec<(Entry, ContactState)> {
    let mut out: Vec<(Entry, ContactState)> = pairs
        .into_iter()
        .map(|(e, st)| {
            let (i, j) = (map[e.i as usize], map[e.j as usize]);
            if i < j {
                (Entry { i, j }, st)
            } else {
                (Entry { i: j, j: i }, st.swapped())
            }
        })
        .collect();
    out.sort_unstable_by_key(|p| p.0);
    out
}

/// `near` with each grain `g` renamed `map[g]`, sorted by grain.
pub fn remap_walls(near: Vec<(u32, Vec<WallSlot>)>, map: &[u32]) -> Vec<(u32, Vec<WallSlot>)> {
    let mut out: Vec<_> = near
        .into_iter()
        .map(|(g, sl)| (map[g as usize], sl))
        .collect();
    out.sort_unstable_by_key(|p| p.0);
    out
}

/// The Morton code of a cell: the bits of `x`, `y`, `z` (21 each) interleaved.
fn morton(x: u32, y: u32, z: u32) -> u64 {
    spread(x) | spread(y) << 1 | spread(z) << 2
}

/// The low 21 bits of `v` spread to every third bit.
fn spread(v: u32) -> u64 {
    let mut x = u64::from(v) & 0x1f_ffff;
    x = (x | x << 32) & 0x001f_0000_0000_ffff;
    x = (x | x << 16) & 0x001f_0000_ff00_00ff;
    x = (x | x << 8) & 0x100f_00f0_0f00_f00f;
    x = (x | x << 4) & 0x10c3_0c30_c30c_30c3;
    x = (x | x << 2) & 0x1249_2492_4924_9249;
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn morton_interleaves_the_bits_of_the_three_axes() {
        assert_eq!(morton(1, 0, 0), 0b001);
        assert_eq!(morton(0, 1, 0), 0b010);
        assert_eq!(morton(0, 0, 1), 0b100);
        assert_eq!(morton(3, 0, 0), 0b001_001);
        let all = (1u32 << 21) - 1;
        assert_eq!(morton(all, all, all), (1u64 << 63) - 1);
        // bit b of each axis lands at 3b, 3b + 1, 3b + 2
        for b in 0..21 {
            assert_eq!(morton(1 << b, 0, 0), 1u64 << (3 * b));
            assert_eq!(morton(0, 0, 1 << b), 1u64 << (3 * b + 2));
        }
    }

    #[test]
    fn a_shuffled_bed_sorts_into_near_neighbours() {
        let mut m = crate::experiments::build::small_bed(8, 6, 0.01, 0.0, 3);
        // shuffle the grains' listing
        let mut rng = crate::math::Rng::new(4);
        let n = m.grains.len();
        for i in (1..n).rev() {
            let j = (rng.range(0.0, (i + 1) as f64) as usize).min(i);
            m.grains.position.swap(i, j);
        }
        let s = GrainState::new(&m);
        let o = Order::new(&m);
        let next = o.spatial(&s);
        let mut seen = next.clone();
        seen.sort_unstable();
        assert_eq!(seen, (0..n as u32).collect::<Vec<_>>(), "a permutation");
        // successive slots are near: a Z-curve over a lattice steps about one and a half
        // spacings on average (its jumps between blocks included), where the shuffled
        // listing steps a third of the bed (this bed: 0.09 m by 0.07 m)
        let step = |ids: &[u32]| {
            let d: f64 = ids
                .windows(2)
                .map(|w| (s.x[w[1] as usize] - s.x[w[0] as usize]).length())
                .sum();
            d / (ids.len() - 1) as f64
        };
        let (sorted, listed) = (step(&next), step(&(0..n as u32).collect::<Vec<_>>()));
        assert!(
            sorted < 0.4 * listed && sorted < 2.0 * 0.011,
            "sorted {sorted} m, listed {listed} m"
        );
    }

    #[test]
    fn remapped_pairs_keep_the_smaller_grain_first_with_its_history() {
        let st = ContactState {
            xi: Vec3::new(1.0, 2.0, 3.0),
            m_roll: Vec3::X,
            delta_max: 0.5,
            sliding: true,
            bonded: true,
        };
        let pairs = vec![(Entry { i: 0, j: 1 }, st), (Entry { i: 1, j: 2 }, st)];
        let out = remap_pairs(pairs, &[2, 0, 1]);
        assert_eq!(out[0].0, Entry { i: 0, j: 1 });
        assert_eq!(out[0].1, st, "1 → 0 and 2 → 1 keep their order");
        assert_eq!(out[1].0, Entry { i: 0, j: 2 });
        assert_eq!(out[1].1.xi, -st.xi, "0 → 2 and 1 → 0 turn the pair");
        assert_eq!(out[1].1.m_roll, -st.m_roll);
        assert_eq!(out[1].1.delta_max, 0.5);
        assert!(out[1].1.sliding);
    }

    /// The swap rule is the contact laws' own symmetry: the pair (j, i) evaluated from
    /// the swapped history gives the opposite forces and the swapped history, through
    /// sticking, sliding and a rolling spring.
    #[test]
    fn a_pair_seen_from_its_other_grain_has_the_swapped_history() {
        use crate::contact::PairTable;
        use crate::dynamics::{evaluate_pair, grain_pair_close};
        use crate::model::RollingLawKind;
        let mut m = crate::experiments::build::small_bed(2, 1, 0.01, 0.0, 1);
        m.laws.rolling = RollingLawKind::SpringDashpot { damping: 0.3 };
        m.pairs.iter_mut().for_each(|p| p.mu_rolling = 0.2);
        let laws = PairTable::new(&m);
        let mut s = GrainState::new(&m);
        let dt = 1e-5;
        let (mut a, mut b) = (ContactState::default(), ContactState::default());
        // equal but for rounding: within 1e-9 of the larger vector
        let close = |x: Vec3, y: Vec3| (x - y).length() <= 1e-9 * x.length().max(y.length());
        for step in 0..400 {
            // the second grain presses in and rubs past the first, spinning
            let t = step as f64 * dt;
            s.x[0] = Vec3::ZERO;
            let reach = s.radius[0] + s.radius[1] - 2e-4;
            s.x[1] = Vec3::new(reach, 2e-3 * (300.0 * t).sin(), 1e-4);
            for v in [&mut s.v, &mut s.v_pred] {
                v[0] = Vec3::new(0.01, -0.02, 0.0);
                v[1] = Vec3::new(-0.05, 0.6 * (300.0 * t).cos(), 0.1);
            }
            for w in [&mut s.w, &mut s.w_pred] {
                w[0] = Vec3::new(3.0, -1.0, 8.0);
                w[1] = Vec3::new(-2.0, 5.0 * (200.0 * t).cos(), 1.0);
            }
            let law = laws.get(s.material[0], s.material[1]);
            let d = s.x[1] - s.x[0];
            let cij = grain_pair_close(&s, 0, 1, d, dt, laws.uses_roll_inertia()).unwrap();
            let cji = grain_pair_close(&s, 1, 0, -d, dt, laws.uses_roll_inertia()).unwrap();
            let pij = evaluate_pair(&cij, law, &mut a, step == 0, dt, true);
            let pji = evaluate_pair(&cji, law, &mut b, step == 0, dt, true);
            let sw = a.swapped();
            assert!(close(pij.force_i, -pji.force_i), "step {step}: force");
            assert!(close(pij.torque_i, pji.torque_j), "step {step}: torque");
            assert!(close(sw.xi, b.xi), "step {step}: ξ {:?} {:?}", sw.xi, b.xi);
            assert!(close(sw.m_roll, b.m_roll), "step {step}: rolling torque");
            assert_eq!(a.sliding, b.sliding, "step {step}");
        }
        assert!(
            a.m_roll.length() > 0.0 && a.xi.length() > 0.0,
            "the springs were loaded"
        );
    }

    #[test]
    fn a_scene_with_clumps_keeps_its_order() {
        let mut m = crate::experiments::build::small_bed(6, 4, 0.01, 0.0, 3);
        let n = m.grains.len();
        m.grains.position.reverse();
        let s = GrainState::new(&m);
        let free = Order::new(&m);
        assert_ne!(free.spatial(&s), free.id_of, "free spheres are sorted");
        m.grains.clump[0] = 0;
        m.grains.clump[1] = 0;
        let clumped = Order::new(&m);
        assert_eq!(clumped.spatial(&s), (0..n as u32).collect::<Vec<_>>());
        assert!(clumped.is_identity());
    }

    #[test]
    fn only_a_permutation_of_every_id_is_taken_as_an_order() {
        let m = crate::experiments::build::small_bed(2, 2, 0.01, 0.0, 1);
        let n = m.grains.len() as u32;
        let mut o = Order::new(&m);
        assert!(!o.set(&vec![0; n as usize]));
        assert!(!o.set(&(0..n - 1).collect::<Vec<_>>()));
        let rev: Vec<u32> = (0..n).rev().collect();
        assert!(o.set(&rev));
        assert_eq!(o.slot_of[0], n - 1);
        assert!(!o.is_identity());
        assert!(o.set(&(0..n).collect::<Vec<_>>()));
        assert!(o.is_identity());
    }
}
