//! The runs of a design: one value per parameter for each run.

use serde_json::Value;

use super::spec::{Design, Parameter, Spec};
use crate::math::Rng;

/// Each run's values, in the parameters' order.
pub fn points(spec: &Spec) -> Vec<Vec<Value>> {
    let lists: Vec<Vec<Value>> = spec.parameters.iter().map(values).collect();
    match spec.design {
        Design::Grid => grid(&lists),
        Design::Zip => (0..lists[0].len())
            .map(|i| lists.iter().map(|l| l[i].clone()).collect())
            .collect(),
        Design::LatinHypercube => latin(
            &spec.parameters,
            spec.points.unwrap_or(1),
            spec.seed.unwrap_or(1),
        ),
    }
}

/// A parameter's values as listed (a range's evenly spaced ones).
fn values(p: &Parameter) -> Vec<Value> {
    match (&p.values, &p.range) {
        (Some(v), _) => v.clone(),
        (None, Some(r)) => r.values(),
        (None, None) => Vec::new(),
    }
}

/// The full product, the first list slowest.
fn grid(lists: &[Vec<Value>]) -> Vec<Vec<Value>> {
    let mut out: Vec<Vec<Value>> = vec![Vec::new()];
    for l in lists {
        out = out
            .iter()
            .flat_map(|head| {
                l.iter().map(move |v| {
                    let mut row = head.clone();
                    row.push(v.clone());
                    row
                })
            })
            .collect();
    }
    out
}

/// `n` points, each parameter's strata in its own shuffled order (Fisher–Yates from the
/// seed, the parameters drawn in turn).
fn latin(params: &[Parameter], n: usize, seed: u64) -> Vec<Vec<Value>> {
    let mut rng = Rng::new(seed);
    let columns: Vec<Vec<Value>> = params
        .iter()
        .map(|p| {
            let mut strata: Vec<usize> = (0..n).collect();
            for i in (1..n).rev() {
                let j = ((rng.uniform() * (i + 1) as f64) as usize).min(i);
                strata.swap(i, j);
            }
            strata
                .into_iter()
                .map(|s| match (&p.values, &p.range) {
                    (Some(v), _) => v[(s * v.len() / n).min(v.len() - 1)].clone(),
                    (None, Some(r)) => {
                        let u = (s as f64 + rng.uniform()) / n as f64;
                        r.json(r.from + u * (r.to - r.from))
                    }
                    (None, None) => Value::Null,
                })
                .collect()
        })
        .collect();
    (0..n)
        .map(|i| columns.iter().map(|c| c[i].clone()).collect())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::spec::ValueRange;

    fn param(pointer: &str, range: Option<ValueRange>, values: Option<Vec<Value>>) -> Parameter {
        Parameter {
            pointer: pointer.into(),
            name: None,
            values,
            range,
        }
    }

    fn spec(design: Design, parameters: Vec<Parameter>) -> Spec {
        Spec {
            version: 1,
            base: "b.json".into(),
            design,
            points: Some(10),
            seed: Some(4),
            parameters,
            fixed: Vec::new(),
            checkpoint_every_s: None,
        }
    }

    #[test]
    fn a_grid_is_the_product_first_parameter_slowest_and_a_zip_pairs() {
        let a = param("/a", None, Some(vec![1.into(), 2.into()]));
        let b = param(
            "/b",
            Some(ValueRange {
                from: 300.0,
                to: 600.0,
                steps: 3,
                integer: false,
            }),
            None,
        );
        let g = points(&spec(Design::Grid, vec![a.clone(), b.clone()]));
        let want: Vec<Vec<Value>> = [(1, 300), (1, 450), (1, 600), (2, 300), (2, 450), (2, 600)]
            .iter()
            .map(|&(x, y)| vec![x.into(), y.into()])
            .collect();
        assert_eq!(g, want);
        // whole values are written as integers (a grain count must be one)
        assert!(g[1][1].is_i64());
        let c = param("/c", None, Some(vec!["x".into(), "y".into(), "z".into()]));
        let z = points(&spec(Design::Zip, vec![b, c]));
        assert_eq!(z[2], vec![Value::from(600), Value::from("z")]);
    }

    #[test]
    fn a_latin_hypercube_uses_each_stratum_of_each_parameter_once() {
        let r = |from, to| {
            Some(ValueRange {
                from,
                to,
                steps: 2,
                integer: false,
            })
        };
        let s = spec(
            Design::LatinHypercube,
            vec![
                param("/a", r(0.0, 1.0), None),
                param("/b", r(10.5, 20.5), None),
            ],
        );
        let p = points(&s);
        assert_eq!(p.len(), 10);
        for (k, (lo, hi)) in [(0.0, 1.0), (10.5, 20.5)].into_iter().enumerate() {
            let mut strata: Vec<usize> = p
                .iter()
                .map(|row| ((row[k].as_f64().unwrap() - lo) / (hi - lo) * 10.0) as usize)
                .collect();
            strata.sort();
            assert_eq!(strata, (0..10).collect::<Vec<_>>(), "parameter {k}");
        }
        // the same seed, the same design; another, another
        assert_eq!(points(&s), p);
        let mut other = s.clone();
        other.seed = Some(5);
        assert_ne!(points(&other), p);
        // an integer range draws whole numbers
        let mut counts = s.clone();
        counts.parameters[1].range = Some(ValueRange {
            from: 100.0,
            to: 1000.0,
            steps: 2,
            integer: true,
        });
        assert!(points(&counts).iter().all(|r| r[1].is_i64()));
    }
}
