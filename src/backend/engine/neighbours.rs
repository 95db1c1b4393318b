//! The Verlet neighbour list of grain pairs, with their contact histories.
//!
//! Every pair (i < j) closer than r_i + r_j + skin is an entry, sorted by (i, j) (the
//! candidates come from the backend's [`Search`], so both backends list the same pairs); an
//! entry carries the pair's contact state, so histories need no hash table. The list is
//! rebuilt when some grain has moved more than half the skin since the last build (then no
//! pair outside the list can have come into contact); a rebuild carries the states of the
//! pairs that stay listed.

use super::Search;
use super::chunked::CrossOut;
use crate::contact::ContactState;
use crate::dynamics::GrainState;
use crate::math::Vec3;

/// One listed pair. Its history lives apart ([`NeighbourList::active`],
/// [`NeighbourList::states`]): most listed pairs do not touch, and the force loop then
/// reads only these 8 bytes and a flag.
#[derive(
    Clone,
    Copy,
    Debug,
    Default,
    PartialEq,
    Eq,
    PartialOrd,
    Ord,
    serde::Serialize,
    serde::Deserialize,
)]
pub struct Entry {
    /// First grain (smaller index).
    pub i: u32,
    /// Second grain.
    pub j: u32,
}

/// The histories of a run of entries, by position.
pub struct Hist<'a> {
    /// In contact at the last evaluation.
    pub active: &'a mut [bool],
    /// Contact histories (default where not active).
    pub state: &'a mut [ContactState],
}

/// The neighbour list.
#[derive(Clone, Debug, Default)]
pub struct NeighbourList {
    /// Entries sorted by (i, j).
    pub entries: Vec<Entry>,
    /// Whether each entry touched at its last evaluation.
    pub active: Vec<bool>,
    /// Each entry's contact history.
    pub states: Vec<ContactState>,
    /// Outputs of the cross pairs of a chunked evaluation (`chunked.rs`), by cross slot.
    pub out: Vec<CrossOut>,
    /// Cross slot of each entry for the current chunking (`chunked::NOT_CROSS` if none).
    pub slot: Vec<u32>,
    /// First cross slot of every chunk but the first.
    pub slot_cuts: Vec<usize>,
    /// The (build, chunk count) that `slot` and `out` were laid out for.
    pub chunked_for: Option<(u64, usize)>,
    /// `own[i]..own[i+1]`: the entries whose first grain is i.
    pub own: Vec<u32>,
    /// `rev_start[j]..rev_start[j+1]` index `rev`: the entries whose second grain is j,
    /// in increasing entry order.
    pub rev_start: Vec<u32>,
    /// Entry indices grouped by second grain.
    pub rev: Vec<u32>,
    /// Positions at the last build.
    pub(super) x_ref: Vec<Vec3>,
    /// Skin distance (m).
    pub skin: f64,
    /// The largest gap at which a cohesive bond holds (m): pairs are listed out to
    /// r_i + r_j + reach + skin, so a bonded pair stays listed while it can hold.
    pub reach: f64,
    /// Number of builds so far.
    pub builds: u64,
    /// Grains removed at the last build (a removal forces the next one).
    removed: usize,
}

impl NeighbourList {
    /// An empty list with the given skin; the first `update` builds it.
    pub fn new(skin: f64) -> Self {
        NeighbourList {
            skin,
            ..Default::default()
        }
    }

    /// The list with pairs kept out to `reach` (m) beyond contact.
    pub fn with_reach(self, reach: f64) -> Self {
        NeighbourList { reach, ..self }
    }

    /// The touching pairs, in entry order, with their histories.
    pub fn touching(&self) -> Vec<(Entry, ContactState)> {
        let hist = self.active.iter().zip(&self.states);
        self.entries
            .iter()
            .zip(hist)
            .filter(|(_, (a, _))| **a)
            .map(|(e, (_, st))| (*e, *st))
            .collect()
    }

    /// Make `pairs` (increasing, from [`Self::touching`]) the touching entries, for the
    /// next [`Self::rebuild`] to carry; the list is stale until then.
    pub fn carry(&mut self, pairs: Vec<(Entry, ContactState)>) {
        let n = pairs.len();
        self.entries = pairs.iter().map(|p| p.0).collect();
        self.states = pairs.into_iter().map(|p| p.1).collect();
        self.active = vec![true; n];
        self.x_ref.clear();
    }

    /// Whether some grain moved more than half the skin since the last build (checked on
    /// the current rayon pool if `parallel`); then no pair outside the list can touch.
    pub fn stale(&self, s: &GrainState, parallel: bool) -> bool {
        use rayon::prelude::*;
        let limit = 0.25 * self.skin * self.skin;
        let moved = |(x, r): (&Vec3, &Vec3)| (*x - *r).length_squared() > limit;
        if self.x_ref.len() != s.len() || self.removed != s.removed_count {
            return true;
        }
        if s.removed_count > 0 {
            // grains gone through a sink fall on with no contacts: they do not count
            let moved = |((x, r), gone): ((&Vec3, &Vec3), &bool)| !gone && moved((x, r));
            let mut all = s.x.iter().zip(&self.x_ref).zip(&s.removed);
            return all.any(moved);
        }
        if parallel {
            s.x.par_iter()
                .zip(self.x_ref.par_iter())
                .with_min_len(4096)
                .any(moved)
        } else {
            s.x.iter().zip(&self.x_ref).any(moved)
        }
    }

    /// Rebuild from the candidates of `search`: keep the pairs closer than
    /// r_i + r_j + skin (+ reach) that are not two spheres of one clump, sort them by (i, j) and carry the histories of the pairs that
    /// stay listed.
    pub fn rebuild<S: Search>(&mut self, s: &GrainState, search: &mut S) {
        let n = s.len();
        let mut cand = Vec::with_capacity(self.entries.len() + n);
        search.grain_pairs(s, self.skin + self.reach, &mut cand);
        let skin = self.skin + self.reach;
        for p in cand.iter_mut() {
            if p[0] > p[1] {
                p.swap(0, 1);
            }
        }
        cand.retain(|&[i, j]| {
            let (i, j) = (i as usize, j as usize);
            let cut = s.radius[i] + s.radius[j] + skin;
            i < j
                && j < n
                && s.present(i)
                && s.present(j)
                && !s.same_clump(i, j)
                && (s.x[j] - s.x[i]).length_squared() < cut * cut
        });
        self.removed = s.removed_count;
        // counting sort by first grain, then each grain's partners in order
        let mut own = vec![0u32; n + 1];
        for &[i, _] in &cand {
            own[i as usize + 1] += 1;
        }
        for i in 0..n {
            own[i + 1] += own[i];
        }
        let mut partners = vec![0u32; cand.len()];
        let mut fill = own.clone();
        for &[i, j] in &cand {
            partners[fill[i as usize] as usize] = j;
            fill[i as usize] += 1;
        }
        drop(cand);
        drop(fill);
        // the histories to carry: only the touching pairs have one (the others are
        // default), so the old list is freed before the new one is built
        let carried: Vec<(Entry, ContactState)> = self
            .entries
            .iter()
            .zip(&self.active)
            .zip(&self.states)
            .filter(|((_, a), _)| **a)
            .map(|((e, _), st)| (*e, *st))
            .collect();
        self.entries = Vec::new();
        self.active = Vec::new();
        self.states = Vec::new();
        let mut entries = Vec::with_capacity(partners.len());
        let mut active = Vec::with_capacity(partners.len());
        let mut states = Vec::with_capacity(partners.len());
        let mut k = 0;
        for i in 0..n {
            let near = &mut partners[own[i] as usize..own[i + 1] as usize];
            near.sort_unstable();
            for (m, &j) in near.iter().enumerate() {
                // a pair reported twice keeps one entry
                if m > 0 && near[m - 1] == j {
                    continue;
                }
                let e = Entry { i: i as u32, j };
                // both sorted by (i, j): merge
                while k < carried.len() && carried[k].0 < e {
                    k += 1;
                }
                let carry = carried.get(k).filter(|c| c.0 == e);
                entries.push(e);
                active.push(carry.is_some());
                states.push(carry.map(|c| c.1).unwrap_or_default());
            }
        }
        drop(carried);
        drop(partners);
        // offsets again: duplicates may have been dropped
        let mut own = vec![0u32; n + 1];
        for e in &entries {
            own[e.i as usize + 1] += 1;
        }
        for i in 0..n {
            own[i + 1] += own[i];
        }
        // reverse index by second grain (counting sort keeps entry order)
        let mut rev_start = vec![0u32; n + 1];
        for e in &entries {
            rev_start[e.j as usize + 1] += 1;
        }
        for j in 0..n {
            rev_start[j + 1] += rev_start[j];
        }
        let mut fill = rev_start.clone();
        let mut rev = vec![0u32; entries.len()];
        for (k, e) in entries.iter().enumerate() {
            rev[fill[e.j as usize] as usize] = k as u32;
            fill[e.j as usize] += 1;
        }
        // the chunked path sizes its outputs itself; a one-thread run never needs them
        self.out = Vec::new();
        self.slot = Vec::new();
        self.chunked_for = None;
        self.entries = entries;
        self.active = active;
        self.states = states;
        self.own = own;
        self.rev_start = rev_start;
        self.rev = rev;
        self.x_ref.clear();
        self.x_ref.extend_from_slice(&s.x);
        self.builds += 1;
    }
}
