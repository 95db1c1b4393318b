//! Transition counts over a lag and the cells the chain keeps.
//!
//! C_ij = Σ (volume of a particle in cell i at a start sample and in cell j `lag`
//! samples later), pooled over every particle and every start sample whose transition
//! lies inside the fit window; P_ij = C_ij / Σ_j C_ij (`Chain::from_counts`). No
//! detailed balance is imposed: a mixer's flow circulates.
//!
//! Kept cells: those left at least [`MIN_TRANSITIONS`] times (below that a row's
//! probabilities are mostly binomial noise), then, of those, the largest set in which
//! every cell can reach every other (a strongly connected component of the transition
//! graph): on it the chain is irreducible and has one stationary distribution.
//! Transitions out of the kept set are dropped and their rows renormalised; the share of
//! the weight so dropped is reported.

use std::collections::HashMap;

use super::cells::NONE;

/// A cell must be left at least this many times in the window to be kept.
pub const MIN_TRANSITIONS: usize = 20;

/// One particle's move over the lag: (particle, cube at the start, cube at the end).
pub type Move = (u32, u64, u64);

/// The moves of every particle present at both ends, for start samples `starts`.
pub fn moves(
    keys: &[u64],
    n: usize,
    starts: impl IntoIterator<Item = usize>,
    lag: usize,
) -> Vec<Move> {
    let mut out = Vec::new();
    for k in starts {
        let (a, b) = (
            &keys[k * n..(k + 1) * n],
            &keys[(k + lag) * n..(k + lag + 1) * n],
        );
        for p in 0..n {
            if a[p] != u64::MAX && b[p] != u64::MAX {
                out.push((p as u32, a[p], b[p]));
            }
        }
    }
    out
}

/// The kept cubes, sorted (see the module doc).
pub fn select(moves: &[Move], min_transitions: usize) -> Vec<u64> {
    let mut left: HashMap<u64, usize> = HashMap::new();
    for &(_, a, _) in moves {
        *left.entry(a).or_default() += 1;
    }
    let mut often: Vec<u64> = left
        .iter()
        .filter(|&(_, &c)| c >= min_transitions)
        .map(|(&k, _)| k)
        .collect();
    often.sort_unstable();
    let idx: HashMap<u64, usize> = often.iter().enumerate().map(|(i, &k)| (k, i)).collect();
    let n = often.len();
    let mut edges: Vec<(usize, usize)> = moves
        .iter()
        .filter_map(|&(_, a, b)| Some((*idx.get(&a)?, *idx.get(&b)?)))
        .filter(|(a, b)| a != b)
        .collect();
    edges.sort_unstable();
    edges.dedup();
    let comp = components(n, &edges);
    let mut size = vec![0usize; n];
    let mut first = vec![usize::MAX; n];
    for (i, &c) in comp.iter().enumerate() {
        size[c] += 1;
        first[c] = first[c].min(i);
    }
    // the largest component; of equal ones, the one with the smallest cube
    let Some(best) = (0..n)
        .filter(|&c| size[c] > 0)
        .max_by_key(|&c| (size[c], std::cmp::Reverse(first[c])))
    else {
        return Vec::new();
    };
    (0..n)
        .filter(|&i| comp[i] == best)
        .map(|i| often[i])
        .collect()
}

/// Strongly connected components (Kosaraju, iterative): the component of every node.
fn components(n: usize, edges: &[(usize, usize)]) -> Vec<usize> {
    let adj = |rev: bool| {
        let mut start = vec![0usize; n + 1];
        for &(a, b) in edges {
            start[if rev { b } else { a } + 1] += 1;
        }
        for i in 0..n {
            start[i + 1] += start[i];
        }
        let mut at = start.clone();
        let mut to = vec![0usize; edges.len()];
        for &(a, b) in edges {
            let (f, t) = if rev { (b, a) } else { (a, b) };
            to[at[f]] = t;
            at[f] += 1;
        }
        (start, to)
    };
    let (fs, ft) = adj(false);
    let (rs, rt) = adj(true);
    // finishing order of a depth-first search on the graph
    let mut seen = vec![false; n];
    let mut order = Vec::with_capacity(n);
    for root in 0..n {
        if seen[root] {
            continue;
        }
        seen[root] = true;
        let mut stack = vec![(root, fs[root])];
        while let Some(&mut (v, ref mut e)) = stack.last_mut() {
            if *e < fs[v + 1] {
                let w = ft[*e];
                *e += 1;
                if !seen[w] {
                    seen[w] = true;
                    stack.push((w, fs[w]));
                }
            } else {
                order.push(v);
                stack.pop();
            }
        }
    }
    // components on the reversed graph, in reverse finishing order
    let mut comp = vec![usize::MAX; n];
    let mut next = 0;
    for &root in order.iter().rev() {
        if comp[root] != usize::MAX {
            continue;
        }
        comp[root] = next;
        let mut stack = vec![root];
        while let Some(v) = stack.pop() {
            for &w in &rt[rs[v]..rs[v + 1]] {
                if comp[w] == usize::MAX {
                    comp[w] = next;
                    stack.push(w);
                }
            }
        }
        next += 1;
    }
    comp
}

/// The cube → cell map of the kept cubes (sorted).
pub fn index_of(kept: &[u64]) -> HashMap<u64, u32> {
    kept.iter()
        .enumerate()
        .map(|(i, &k)| (k, i as u32))
        .collect()
}

/// Every key in `keys` as its kept cell ([`NONE`] outside the chain).
pub fn cells_of(keys: &[u64], index: &HashMap<u64, u32>) -> Vec<u32> {
    keys.iter()
        .map(|k| index.get(k).copied().unwrap_or(NONE))
        .collect()
}

/// A move between kept cells: (particle, from, to).
pub type Step = (u32, u32, u32);

/// The moves between kept cells, and the weight share of those that leave the set.
pub fn kept_steps(moves: &[Move], index: &HashMap<u64, u32>, weight: &[f64]) -> (Vec<Step>, f64) {
    let (mut all, mut lost) = (0.0, 0.0);
    let mut out = Vec::with_capacity(moves.len());
    for &(p, a, b) in moves {
        let Some(&i) = index.get(&a) else { continue };
        let w = weight[p as usize];
        all += w;
        match index.get(&b) {
            Some(&j) => out.push((p, i, j)),
            None => lost += w,
        }
    }
    (out, if all > 0.0 { lost / all } else { 0.0 })
}

/// The distinct (from, to) cell pairs of a set of moves, sorted, and each move's pair:
/// the moves' weighted counts are then a sum into one slot per pair, without a hash per
/// move (what the bootstrap does tens of times).
pub struct Pairs {
    /// The distinct pairs, sorted.
    pairs: Vec<(u32, u32)>,
    /// The pair of each move, with its particle.
    of_step: Vec<(u32, u32)>,
    /// Cells.
    n_cells: usize,
}

impl Pairs {
    /// The pairs of `steps` over `n_cells` cells.
    pub fn new(n_cells: usize, steps: &[Step]) -> Self {
        let mut pairs: Vec<(u32, u32)> = steps.iter().map(|&(_, i, j)| (i, j)).collect();
        pairs.sort_unstable();
        pairs.dedup();
        let of_step = steps
            .iter()
            .map(|&(p, i, j)| (p, pairs.binary_search(&(i, j)).unwrap_or(0) as u32))
            .collect();
        Pairs {
            pairs,
            of_step,
            n_cells,
        }
    }

    /// Weighted counts, each particle's moves weighted by `weight[p]`, as sorted rows.
    pub fn counts(&self, weight: &[f64]) -> Vec<Vec<(u32, f64)>> {
        let mut sum = vec![0.0; self.pairs.len()];
        for &(p, k) in &self.of_step {
            sum[k as usize] += weight[p as usize];
        }
        let mut rows = vec![Vec::new(); self.n_cells];
        for (&(i, j), &w) in self.pairs.iter().zip(&sum) {
            if w != 0.0 {
                rows[i as usize].push((j, w));
            }
        }
        rows
    }
}

/// Weighted counts of `steps`, each particle's weight `weight[p]`, as sorted rows.
pub fn counts(n_cells: usize, steps: &[Step], weight: &[f64]) -> Vec<Vec<(u32, f64)>> {
    Pairs::new(n_cells, steps).counts(weight)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_largest_strongly_connected_set_is_kept() {
        // cubes 1→2→3→1 circulate; 4 is entered from 3 but never leaves to them; 9 is
        // left too rarely
        let mut mv = Vec::new();
        for _ in 0..30 {
            mv.extend([(0, 1, 2), (0, 2, 3), (0, 3, 1), (0, 3, 4), (0, 4, 4)]);
        }
        mv.push((0, 9, 1));
        assert_eq!(select(&mv, 20), vec![1, 2, 3]);
    }
}
