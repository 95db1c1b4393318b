//! A Markov chain on cells: the row-stochastic matrix P (sparse rows), its action on
//! row vectors s ↦ s P, its stationary distribution and |λ₂|.

/// A row-stochastic matrix in compressed rows.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    /// Row `i`'s entries are `start[i]..start[i + 1]`.
    pub start: Vec<usize>,
    /// Their columns.
    pub col: Vec<u32>,
    /// Their probabilities (each row sums to 1).
    pub p: Vec<f64>,
}

/// Above this many cells |λ₂| comes from a subspace iteration instead of the dense Schur
/// form, whose cost grows as n³ (1,300 cells: seconds per call, and a fit makes several).
const DENSE_MAX: usize = 200;

/// From this many entries a step of [`Chain::gather4_into`] is spread over the threads
/// (below it the hand-over costs more than the sums: a step of 10⁵ entries is ~0.1 ms).
const PARALLEL_ENTRIES: usize = 100_000;

/// Vectors of the subspace iteration: enough that the Ritz values of a complex pair and
/// of close eigenvalues separate (the error falls as |λ_{b+2}/λ₂|^k).
const BLOCK: usize = 8;

impl Chain {
    /// P_ij = C_ij / Σ_j C_ij from weighted counts, given as sorted rows of
    /// (column, weight); a row without counts stays where it is (P_ii = 1).
    pub fn from_counts(rows: &[Vec<(u32, f64)>]) -> Chain {
        let mut c = Chain {
            start: vec![0],
            col: Vec::new(),
            p: Vec::new(),
        };
        for (i, r) in rows.iter().enumerate() {
            let sum: f64 = r.iter().map(|e| e.1).sum();
            if sum > 0.0 {
                for &(j, w) in r {
                    c.col.push(j);
                    c.p.push(w / sum);
                }
            } else {
                c.col.push(i as u32);
                c.p.push(1.0);
            }
            c.start.push(c.col.len());
        }
        c
    }

    /// Cells.
    pub fn len(&self) -> usize {
        self.start.len() - 1
    }

    /// Whether the chain has no cells.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// s P.
    pub fn step(&self, s: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; s.len()];
        self.step_into(s, &mut out);
        out
    }

    /// s P into `out` (overwritten).
    pub fn step_into(&self, s: &[f64], out: &mut [f64]) {
        out.fill(0.0);
        for (i, &si) in s.iter().enumerate() {
            if si == 0.0 {
                continue;
            }
            for e in self.start[i]..self.start[i + 1] {
                out[self.col[e] as usize] += si * self.p[e];
            }
        }
    }

    /// Pᵀ in the same layout: row j of the result lists column j of P (its rows i and
    /// P_ij), for [`Chain::gather4_into`].
    pub fn transposed(&self) -> Chain {
        let n = self.len();
        let mut start = vec![0usize; n + 1];
        for &j in &self.col {
            start[j as usize + 1] += 1;
        }
        for j in 0..n {
            start[j + 1] += start[j];
        }
        let mut at = start.clone();
        let (mut col, mut p) = (vec![0u32; self.col.len()], vec![0.0; self.p.len()]);
        for i in 0..n {
            for e in self.start[i]..self.start[i + 1] {
                let j = self.col[e] as usize;
                col[at[j]] = i as u32;
                p[at[j]] = self.p[e];
                at[j] += 1;
            }
        }
        Chain { start, col, p }
    }

    /// s P for four vectors at once, each cell's four values side by side, into `out`
    /// (overwritten), with `self` the transpose of P ([`Chain::transposed`]): each cell
    /// of the result gathered in one pass, where four scatters of s P would pass over P
    /// four times (the long tail of a prediction whose chain is dense: a lag of whole
    /// turns).
    pub fn gather4_into(&self, s: &[[f64; 4]], out: &mut [[f64; 4]]) {
        use rayon::prelude::*;
        // a dense chain's step is spread over the threads (each cell's sum is one
        // thread's, in the same order: the result does not depend on their number)
        if self.p.len() >= PARALLEL_ENTRIES {
            out.par_iter_mut()
                .enumerate()
                .with_min_len(64)
                .for_each(|(j, o)| *o = self.gather4_one(s, j));
        } else {
            for (j, o) in out.iter_mut().enumerate() {
                *o = self.gather4_one(s, j);
            }
        }
    }

    /// Cell j of [`Chain::gather4_into`].
    #[inline]
    fn gather4_one(&self, s: &[[f64; 4]], j: usize) -> [f64; 4] {
        // four partial sums a cell, so that the additions do not wait on each other
        const LANES: usize = 4;
        let (col, p) = (
            &self.col[self.start[j]..self.start[j + 1]],
            &self.p[self.start[j]..self.start[j + 1]],
        );
        let mut acc = [[0.0; 4]; LANES];
        let (cols, rest_c) = col.split_at(col.len() / LANES * LANES);
        let (ps, rest_p) = p.split_at(cols.len());
        for (cc, pp) in cols.chunks_exact(LANES).zip(ps.chunks_exact(LANES)) {
            for l in 0..LANES {
                let x = &s[cc[l] as usize];
                for c in 0..4 {
                    acc[l][c] += x[c] * pp[l];
                }
            }
        }
        for (&i, &pi) in rest_c.iter().zip(rest_p) {
            let x = &s[i as usize];
            for c in 0..4 {
                acc[0][c] += x[c] * pi;
            }
        }
        std::array::from_fn(|c| (acc[0][c] + acc[1][c]) + (acc[2][c] + acc[3][c]))
    }

    /// Row `i` of P^k, dense.
    pub fn row_power(&self, i: usize, k: usize) -> Vec<f64> {
        let mut s = vec![0.0; self.len()];
        s[i] = 1.0;
        for _ in 0..k {
            s = self.step(&s);
        }
        s
    }

    /// The stationary distribution π = π P (power iteration from the uniform vector; for
    /// a periodic chain, the mean of two successive iterates).
    pub fn stationary(&self) -> Vec<f64> {
        let n = self.len();
        let mut s = vec![1.0 / n as f64; n];
        for _ in 0..20_000 {
            let next = self.step(&s);
            let change: f64 = next.iter().zip(&s).map(|(a, b)| (a - b).abs()).sum();
            let mean: Vec<f64> = next.iter().zip(&s).map(|(a, b)| 0.5 * (a + b)).collect();
            s = next;
            if change < 1e-13 {
                return s;
            }
            if change < 1e-9 {
                s = mean;
            }
        }
        s
    }

    /// |λ₂|, the largest modulus of an eigenvalue of P other than the one at 1 (for an
    /// irreducible chain; 0 for one cell).
    pub fn lambda2(&self) -> f64 {
        let n = self.len();
        if n < 2 {
            return 0.0;
        }
        if n <= DENSE_MAX
            && let Some(l) = self.lambda2_dense()
        {
            return l;
        }
        self.lambda2_subspace()
            .unwrap_or_else(|| self.lambda2_power())
    }

    /// By subspace iteration on the zero-sum row vectors (which P keeps zero-sum and on
    /// which it has every eigenvalue but λ₁ = 1) with Rayleigh–Ritz: V ← orth(V P), then
    /// the largest modulus of the eigenvalues of H = V P Vᵀ (b × b), until it changes by
    /// less than 1e-12 between checks.
    fn lambda2_subspace(&self) -> Option<f64> {
        let n = self.len();
        let b = BLOCK.min(n - 1);
        let mut v: Vec<Vec<f64>> = (0..b)
            .map(|r| {
                (0..n)
                    .map(|i| (((i + 1) * (2 * r + 3) * 7919) % 1013) as f64 - 506.0)
                    .collect()
            })
            .collect();
        orthonormal_zero_sum(&mut v);
        let mut last = f64::NAN;
        for it in 1..=5000 {
            let w: Vec<Vec<f64>> = v.iter().map(|r| self.step(r)).collect();
            if it % 25 == 0 {
                let h = nalgebra::DMatrix::from_fn(b, b, |r, c| dot(&w[r], &v[c]));
                let schur = nalgebra::linalg::Schur::try_new(h, 1e-14, 10_000)?;
                let top = schur
                    .complex_eigenvalues()
                    .iter()
                    .map(|z| z.norm())
                    .fold(0.0, f64::max);
                if (top - last).abs() < 1e-12 {
                    return Some(top);
                }
                last = top;
            }
            v = w;
            orthonormal_zero_sum(&mut v);
        }
        last.is_finite().then_some(last)
    }

    /// From the eigenvalues of the dense matrix (real Schur form).
    fn lambda2_dense(&self) -> Option<f64> {
        let n = self.len();
        let mut m = nalgebra::DMatrix::<f64>::zeros(n, n);
        for i in 0..n {
            for e in self.start[i]..self.start[i + 1] {
                m[(i, self.col[e] as usize)] += self.p[e];
            }
        }
        let schur = nalgebra::linalg::Schur::try_new(m, 1e-14, 100_000)?;
        let mut moduli: Vec<f64> = schur
            .complex_eigenvalues()
            .iter()
            .map(|z| z.norm())
            .collect();
        moduli.sort_by(|a, b| b.total_cmp(a));
        Some(moduli[1])
    }

    /// The growth rate of a zero-sum vector under s ↦ s P (the zero-sum vectors are kept
    /// zero-sum by P and hold every eigenvalue but λ₁ = 1), as a geometric mean over many
    /// steps so that a complex pair does not make it oscillate.
    fn lambda2_power(&self) -> f64 {
        let n = self.len();
        let mut s: Vec<f64> = (0..n).map(|i| ((i * 7919) % 1013) as f64 - 506.0).collect();
        let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
        let fix = |v: &mut Vec<f64>| {
            let m = v.iter().sum::<f64>() / n as f64;
            v.iter_mut().for_each(|x| *x -= m);
            let l = norm(v);
            if l > 0.0 {
                v.iter_mut().for_each(|x| *x /= l);
            }
        };
        fix(&mut s);
        for _ in 0..500 {
            s = self.step(&s);
            fix(&mut s);
        }
        let mut log_sum = 0.0;
        let steps = 500;
        for _ in 0..steps {
            s = self.step(&s);
            let sum = s.iter().sum::<f64>() / n as f64;
            s.iter_mut().for_each(|x| *x -= sum);
            let l = norm(&s);
            if l == 0.0 {
                return 0.0;
            }
            log_sum += l.ln();
            s.iter_mut().for_each(|x| *x /= l);
        }
        (log_sum / steps as f64).exp()
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Make the rows zero-sum and orthonormal (modified Gram–Schmidt, twice for accuracy); a
/// row that vanishes is replaced by a fresh direction.
fn orthonormal_zero_sum(v: &mut [Vec<f64>]) {
    let n = v.first().map_or(0, Vec::len);
    for k in 0..v.len() {
        for _ in 0..2 {
            let mean = v[k].iter().sum::<f64>() / n as f64;
            v[k].iter_mut().for_each(|x| *x -= mean);
            for j in 0..k {
                let d = dot(&v[k], &v[j]);
                let (head, tail) = v.split_at_mut(k);
                tail[0]
                    .iter_mut()
                    .zip(&head[j])
                    .for_each(|(x, y)| *x -= d * y);
            }
        }
        let l = dot(&v[k], &v[k]).sqrt();
        if l > 1e-300 {
            v[k].iter_mut().for_each(|x| *x /= l);
        } else {
            v[k] = (0..n).map(|i| if i == k { 1.0 } else { 0.0 }).collect();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A ring of n cells: stay with probability a, move on with 1 − a. Its eigenvalues
    /// are a + (1 − a) e^{2πik/n}.
    fn ring(n: usize, a: f64) -> Chain {
        let rows: Vec<Vec<(u32, f64)>> = (0..n)
            .map(|i| {
                let mut r = vec![(i as u32, a), (((i + 1) % n) as u32, 1.0 - a)];
                r.sort_by_key(|e| e.0);
                r
            })
            .collect();
        Chain::from_counts(&rows)
    }

    #[test]
    fn lambda2_of_a_ring_is_its_closed_form_dense_and_by_power() {
        let (n, a) = (50, 0.7);
        let c = ring(n, a);
        let th = 2.0 * std::f64::consts::PI / n as f64;
        let exact = ((a + (1.0 - a) * th.cos()).powi(2) + ((1.0 - a) * th.sin()).powi(2)).sqrt();
        let dense = c.lambda2();
        assert!((dense - exact).abs() < 1e-9, "{dense} vs {exact}");
        let power = c.lambda2_power();
        // a complex pair of equal modulus: the geometric mean converges slowly
        assert!((power - exact).abs() < 1e-3 * exact, "{power} vs {exact}");
        let sub = c.lambda2_subspace().expect("converges");
        assert!((sub - exact).abs() < 1e-9, "{sub} vs {exact}");
        let pi = c.stationary();
        assert!(pi.iter().all(|&x| (x - 1.0 / n as f64).abs() < 1e-9));
    }

    #[test]
    fn the_subspace_iteration_agrees_with_the_dense_form_on_a_random_chain() {
        let mut rng = crate::math::Rng::new(9);
        let n = 150;
        let rows: Vec<Vec<(u32, f64)>> = (0..n)
            .map(|i| {
                let mut r: Vec<(u32, f64)> = (0..6)
                    .map(|k| {
                        (
                            ((i + k * k * 7 + (rng.uniform() * 3.0) as usize) % n) as u32,
                            rng.uniform(),
                        )
                    })
                    .collect();
                r.push((((i + 1) % n) as u32, 1.0));
                r.sort_by_key(|e| e.0);
                r.dedup_by(|b, a| {
                    if a.0 == b.0 {
                        a.1 += b.1;
                        true
                    } else {
                        false
                    }
                });
                r
            })
            .collect();
        let c = Chain::from_counts(&rows);
        let (dense, sub) = (c.lambda2_dense().unwrap(), c.lambda2_subspace().unwrap());
        assert!((dense - sub).abs() < 1e-9, "{dense} vs {sub}");
    }

    #[test]
    fn four_vectors_gathered_through_the_transpose_step_as_four_scatters() {
        let mut rng = crate::math::Rng::new(3);
        let n = 40;
        // rows of 1 to 9 entries: every remainder of the four-lane sums is met
        let rows: Vec<Vec<(u32, f64)>> = (0..n)
            .map(|i| {
                let mut r: Vec<(u32, f64)> = (0..1 + i % 9)
                    .map(|k| (((i * 7 + k * 5) % n) as u32, 0.1 + rng.uniform()))
                    .collect();
                r.sort_by_key(|e| e.0);
                r.dedup_by_key(|e| e.0);
                r
            })
            .collect();
        let c = Chain::from_counts(&rows);
        let s: Vec<[f64; 4]> = (0..n)
            .map(|_| std::array::from_fn(|_| rng.uniform()))
            .collect();
        let mut out = vec![[0.0; 4]; n];
        c.transposed().gather4_into(&s, &mut out);
        for k in 0..4 {
            let v: Vec<f64> = s.iter().map(|x| x[k]).collect();
            let want = c.step(&v);
            for j in 0..n {
                // the same products summed in another order: rounding only
                assert!((out[j][k] - want[j]).abs() <= 1e-14, "{k} {j}");
            }
        }
    }
}
