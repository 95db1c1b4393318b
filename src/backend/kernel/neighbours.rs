//! The Verlet neighbour list of grain pairs, with their contact histories.
//!
//! Every pair (i < j) closer than r_i + r_j + skin is an entry, sorted by (i, j); an
//! entry carries the pair's contact state, so histories need no hash table. The list is
//! rebuilt when some grain has moved more than half the skin since the last build (then no
//! pair outside the list can have come into contact); a rebuild carries the states of the
//! pairs that stay listed.

use super::cells::CellGrid;
use super::chunked::CrossOut;
use crate::contact::ContactState;
use crate::dynamics::GrainState;
use crate::math::Vec3;

/// One listed pair.
#[derive(Clone, Copy, Debug, Default)]
pub struct Entry {
    /// First grain (smaller index).
    pub i: u32,
    /// Second grain.
    pub j: u32,
    /// In contact at the last evaluation.
    pub active: bool,
    /// Largest overlap over d of this pair at the last evaluation (0 if apart).
    pub overlap_over_d: f64,
    /// Contact history.
    pub state: ContactState,
}

/// The neighbour list.
#[derive(Clone, Debug, Default)]
pub struct NeighbourList {
    /// Entries sorted by (i, j).
    pub entries: Vec<Entry>,
    /// Outputs of the cross pairs of a chunked evaluation (`chunked.rs`), by entry.
    pub out: Vec<CrossOut>,
    /// `own[i]..own[i+1]`: the entries whose first grain is i.
    pub own: Vec<u32>,
    /// `rev_start[j]..rev_start[j+1]` index `rev`: the entries whose second grain is j,
    /// in increasing entry order.
    pub rev_start: Vec<u32>,
    /// Entry indices grouped by second grain.
    pub rev: Vec<u32>,
    /// Positions at the last build.
    x_ref: Vec<Vec3>,
    /// Skin distance (m).
    pub skin: f64,
    /// Number of builds so far.
    pub builds: u64,
}

impl NeighbourList {
    /// An empty list with the given skin; the first `update` builds it.
    pub fn new(skin: f64) -> Self {
        NeighbourList {
            skin,
            ..Default::default()
        }
    }

    /// Rebuild if needed (checked on the current rayon pool if `parallel`); returns true
    /// if it did.
    pub fn update(&mut self, s: &GrainState, parallel: bool) -> bool {
        use rayon::prelude::*;
        let limit = 0.25 * self.skin * self.skin;
        let moved = |(x, r): (&Vec3, &Vec3)| (*x - *r).length_squared() > limit;
        let stale = self.x_ref.len() != s.len()
            || if parallel {
                s.x.par_iter()
                    .zip(self.x_ref.par_iter())
                    .with_min_len(4096)
                    .any(moved)
            } else {
                s.x.iter().zip(&self.x_ref).any(moved)
            };
        if stale {
            self.rebuild(s);
        }
        stale
    }

    fn rebuild(&mut self, s: &GrainState) {
        let n = s.len();
        let r_max = s.radius.iter().copied().fold(0.0, f64::max);
        let grid = CellGrid::build(&s.x, 2.0 * r_max + self.skin);
        let old = std::mem::take(&mut self.entries);
        let old_own = std::mem::take(&mut self.own);
        let mut entries = Vec::with_capacity(old.len().max(8 * n));
        let mut own = Vec::with_capacity(n + 1);
        let mut near: Vec<u32> = Vec::new();
        for i in 0..n {
            own.push(entries.len() as u32);
            near.clear();
            let (xi, ri) = (s.x[i], s.radius[i]);
            grid.for_each_near(xi, |j| {
                let j = j as usize;
                if j > i {
                    let cut = ri + s.radius[j] + self.skin;
                    if (s.x[j] - xi).length_squared() < cut * cut {
                        near.push(j as u32);
                    }
                }
            });
            near.sort_unstable();
            // carry histories: merge with the old entries of i (both sorted by j)
            let olds: &[Entry] = if i + 1 < old_own.len() {
                &old[old_own[i] as usize..old_own[i + 1] as usize]
            } else {
                &[]
            };
            let mut k = 0;
            for &j in &near {
                while k < olds.len() && olds[k].j < j {
                    k += 1;
                }
                let mut e = Entry {
                    i: i as u32,
                    j,
                    ..Default::default()
                };
                if k < olds.len() && olds[k].j == j {
                    e.active = olds[k].active;
                    e.state = olds[k].state;
                }
                entries.push(e);
            }
        }
        own.push(entries.len() as u32);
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
        self.out = vec![CrossOut::default(); entries.len()];
        self.entries = entries;
        self.own = own;
        self.rev_start = rev_start;
        self.rev = rev;
        self.x_ref = s.x.clone();
        self.builds += 1;
    }
}
