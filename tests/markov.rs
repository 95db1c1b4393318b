//! The Markov-chain mixing model on synthetic trajectories whose chain is known:
//! recovery of P within its binomial errors, predictions equal to c₀Pᵏ, |λ₂|, and the
//! two pitfalls the self-checks exist for (a lag too short, cells too coarse).

use mixdem::math::{Quat, Rng, Vec3};
use mixdem::measure::markov::chain::Chain;
use mixdem::measure::markov::predict::Species;
use mixdem::measure::markov::{Frame, Options, Track, analyse};

/// Rows of a random irreducible chain on `n` cells: each cell moves to itself, the next
/// and up to three random others.
fn random_rows(n: usize, rng: &mut Rng) -> Vec<Vec<(u32, f64)>> {
    (0..n)
        .map(|i| {
            let mut r: Vec<(u32, f64)> = vec![(i as u32, 0.2 + rng.uniform())];
            r.push((((i + 1) % n) as u32, 0.5 + rng.uniform()));
            for _ in 0..3 {
                let j = (rng.uniform() * n as f64) as u32 % n as u32;
                r.push((j, rng.uniform()));
            }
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
        .collect()
}

/// Draw the next cell of row `i`.
fn draw(c: &Chain, i: usize, rng: &mut Rng) -> usize {
    let u = rng.uniform();
    let mut acc = 0.0;
    for e in c.start[i]..c.start[i + 1] {
        acc += c.p[e];
        if u < acc {
            return c.col[e] as usize;
        }
    }
    c.col[c.start[i + 1] - 1] as usize
}

/// Trajectories of `particles` particles under `chain`, one jump every `every` samples,
/// `samples` samples of 1 s; cell i sits at `place(i)`. Tracers: those starting in the
/// cells `tracer(i)`.
fn simulate(
    chain: &Chain,
    particles: usize,
    samples: usize,
    every: usize,
    place: &dyn Fn(usize) -> Vec3,
    tracer: &dyn Fn(usize) -> bool,
    seed: u64,
) -> Track {
    let mut rng = Rng::new(seed);
    let n = chain.len();
    let mut at: Vec<usize> = (0..particles).map(|p| p % n).collect();
    let mut t = Track {
        volume: vec![1e-9; particles],
        tracer: at.iter().map(|&c| tracer(c)).collect(),
        ..Default::default()
    };
    for k in 0..samples {
        if k > 0 && k % every == 0 {
            for c in at.iter_mut() {
                *c = draw(chain, *c, &mut rng);
            }
        }
        t.push(
            k as f64,
            (Quat::IDENTITY, Vec3::ZERO),
            at.iter().map(|&c| Some(place(c))),
        );
    }
    t
}

fn options(tau: f64, cell_m: f64) -> Options {
    Options {
        frame: Frame::Lab,
        cell_m,
        tau_s: Some(tau),
        period_s: None,
        fit_s: None,
        until_s: None,
        threshold: 0.8,
        t_ref: 0.0,
        bootstrap: 10,
        seed: 1,
    }
}

/// Cells on a line, one per unit cube.
fn on_line(i: usize) -> Vec3 {
    Vec3::new(i as f64 + 0.5, 0.5, 0.5)
}

#[test]
fn a_known_chain_is_recovered_within_its_binomial_errors() {
    let mut rng = Rng::new(7);
    let truth = Chain::from_counts(&random_rows(50, &mut rng));
    let track = simulate(&truth, 1000, 120, 1, &on_line, &|i| i < 25, 11);
    let a = analyse(&track, &options(1.0, 1.0)).expect("fit");
    assert_eq!(a.kept.len(), 50, "every cell is kept");
    assert_eq!(a.lag, 1);
    let mut worst: f64 = 0.0;
    for i in 0..50 {
        let row_n: f64 = a.counts[i].iter().map(|e| e.1).sum::<f64>() / 1e-9;
        let got = a.chain.row_power(i, 1);
        let want = truth.row_power(i, 1);
        for j in 0..50 {
            let se = (want[j] * (1.0 - want[j]) / row_n).sqrt().max(1e-12);
            worst = worst.max((got[j] - want[j]).abs() / se);
        }
    }
    eprintln!("largest |P̂ − P| in standard errors: {worst:.2}");
    // 4 standard errors over ~250 nonzero entries: exceeded by chance about 2% of the
    // time (the seed is fixed); a wrong count (a lag off by one, a row mixed up) gives
    // tens of standard errors
    assert!(worst < 4.0, "{worst}");
}

#[test]
fn predictions_are_the_initial_state_times_powers_of_p_with_its_scatter_and_lambda2_is_recovered() {
    let mut rng = Rng::new(3);
    let truth = Chain::from_counts(&random_rows(50, &mut rng));
    let track = simulate(&truth, 2000, 200, 1, &on_line, &|i| i < 25, 5);
    let a = analyse(&track, &options(1.0, 1.0)).expect("fit");
    // c₀ P̂ᵏ, propagated here densely, against the rows
    let n = a.chain.len();
    let p_hat: Vec<Vec<f64>> = (0..n).map(|i| a.chain.row_power(i, 1)).collect();
    let first = &track.sample(0);
    let cells: Vec<u32> = first
        .iter()
        .map(|x| {
            let p = Vec3::new(f64::from(x[0]), f64::from(x[1]), f64::from(x[2]));
            a.kept.binary_search(&a.grid.key(p)).expect("a kept cell") as u32
        })
        .collect();
    let s0 = Species::of_sample(n, &cells, &track.volume, &track.tracer);
    let v = track.volume[0];
    let n_bar = 2000.0 / 50.0;
    // Q = P̂ᵏ, dense; the index of c₀Qᵏ with each particle's own scatter (the module doc
    // of `predict`), written out here from its definition
    let mut q: Vec<Vec<f64>> = (0..n)
        .map(|i| (0..n).map(|j| f64::from(u8::from(i == j))).collect())
        .collect();
    for (k, row) in a.rows.iter().enumerate().take(15) {
        let mean = |s: &[f64], j: usize| (0..n).map(|c| s[c] * q[c][j]).sum::<f64>();
        let var = |s: &[f64], j: usize| {
            (0..n)
                .map(|c| s[c] * v * q[c][j] * (1.0 - q[c][j]))
                .sum::<f64>()
        };
        let (ta, tb): (f64, f64) = (s0.a.iter().sum(), s0.b.iter().sum());
        let p = ta / (ta + tb);
        let (mut spread, mut scatter) = (0.0, 0.0);
        for j in 0..n {
            let (ea, eb) = (mean(&s0.a, j), mean(&s0.b, j));
            let o = ea + eb;
            let x = ea / o;
            spread += o * (x - p).powi(2);
            let occupied = 1.0 - (-o / v).exp();
            scatter += ((1.0 - x).powi(2) * var(&s0.a, j) + x * x * var(&s0.b, j)) / o * occupied;
        }
        let (s2, s02) = ((spread + scatter) / (ta + tb), p * (1.0 - p));
        let want = (s02 - s2) / (s02 - s02 / n_bar);
        let got = row.predicted.unwrap();
        assert!((got - want).abs() < 1e-11, "step {k}: {got} vs {want}");
        let mut next = vec![vec![0.0; n]; n];
        for (c, r) in q.iter().enumerate() {
            for (i, &qi) in r.iter().enumerate() {
                for j in 0..n {
                    next[c][j] += qi * p_hat[i][j];
                }
            }
        }
        q = next;
    }
    // the prediction starts from the DEM's own index of the same cells
    let first = &a.rows[0];
    assert!(
        (first.predicted.unwrap() - first.dem.unwrap()).abs() < 1e-12,
        "{first:?}"
    );
    let (l_true, l_fit) = (truth.lambda2(), a.lambda2);
    eprintln!("|λ₂|: true {l_true:.5}, fitted {l_fit:.5}");
    assert!((l_fit / l_true - 1.0).abs() < 0.01, "{l_fit} vs {l_true}");
    // a Markov chain sampled at its own step passes its self-checks
    assert!(
        a.checks.chapman_kolmogorov.iter().all(|c| c.pass),
        "{:?}",
        a.checks
    );
    assert!(
        a.warnings.iter().all(|w| !w.contains("Chapman")),
        "{:?}",
        a.warnings
    );
}

/// A conveyor: 40 cells round a ring of radius 10 (1.57 apart: one per unit cube), a
/// jump every 4 samples, on by one cell with probability 0.8, else staying.
fn conveyor() -> (Chain, impl Fn(usize) -> Vec3) {
    let n = 40;
    let rows: Vec<Vec<(u32, f64)>> = (0..n)
        .map(|i| {
            let mut r = vec![(i as u32, 0.2), (((i + 1) % n) as u32, 0.8)];
            r.sort_by_key(|e| e.0);
            r
        })
        .collect();
    let place = move |i: usize| {
        let th = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
        Vec3::new(10.0 * th.cos(), 10.0 * th.sin(), 0.5)
    };
    (Chain::from_counts(&rows), place)
}

#[test]
fn a_lag_far_too_short_fails_the_chapman_kolmogorov_test() {
    let (c, place) = conveyor();
    let track = simulate(&c, 2000, 240, 4, &place, &|i| i < 20, 9);
    // the lag of the jumps: Markovian, the checks pass
    let good = analyse(&track, &options(4.0, 1.0)).expect("fit");
    eprintln!("tau = 4: {:?}", good.checks);
    assert!(good.checks.chapman_kolmogorov.iter().all(|c| c.pass));
    // a quarter of it: the chain forgets when the last jump was (numerical diffusion)
    let short = analyse(&track, &options(1.0, 1.0)).expect("fit");
    eprintln!("tau = 1: {:?}", short.checks);
    assert!(short.checks.chapman_kolmogorov.iter().any(|c| !c.pass));
    assert!(
        short.warnings.iter().any(|w| w.contains("Chapman")),
        "{:?}",
        short.warnings
    );
}

#[test]
fn cells_far_too_coarse_fail_the_chapman_kolmogorov_test() {
    let (c, place) = conveyor();
    let track = simulate(&c, 2000, 240, 4, &place, &|i| i < 20, 13);
    // cubes of 8 over the ring's 20 × 20 square: a handful of cells, each holding many
    // places the conveyor carries a particle through in order
    let coarse = analyse(&track, &options(4.0, 8.0)).expect("fit");
    eprintln!("coarse: {} cells, {:?}", coarse.kept.len(), coarse.checks);
    assert!(coarse.kept.len() < 10);
    assert!(coarse.checks.chapman_kolmogorov.iter().any(|c| !c.pass));
    assert!(
        coarse.warnings.iter().any(|w| w.contains("Chapman")),
        "{:?}",
        coarse.warnings
    );
}
