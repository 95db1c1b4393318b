//! Clump templates of a scenario (`clumps`), and the clumps of a grain source with
//! `"clump": NAME`.

use crate::math::{Quat, Rng, Vec3};
use crate::model::ClumpTemplate;
use crate::model::clumps::builtin;

use super::ScenarioError;
use super::file::{ClumpSpec, RotationSpec};
use super::validate::{Ctx, num, unique_names};

type Result<T> = std::result::Result<T, ScenarioError>;

/// The templates of `specs`, checked: unique names, exactly one shape each, sizes in range.
pub(crate) fn templates(cx: &Ctx, specs: &[ClumpSpec]) -> Result<Vec<ClumpTemplate>> {
    let names: Vec<&str> = specs.iter().map(|c| c.name.as_str()).collect();
    unique_names(cx, &names, |i| format!("clumps[{i}].name"), "clump")?;
    if specs.len() > u16::MAX as usize {
        return Err(cx.invalid("clumps", "holds too many templates", "use fewer templates"));
    }
    specs
        .iter()
        .enumerate()
        .map(|(k, c)| template(cx, &format!("clumps[{k}]"), c))
        .collect()
}

fn template(cx: &Ctx, base: &str, c: &ClumpSpec) -> Result<ClumpTemplate> {
    let shapes = [
        ("dimer", c.dimer.is_some()),
        ("linear_trimer", c.linear_trimer.is_some()),
        ("triangular_trimer", c.triangular_trimer.is_some()),
        ("tetrahedron", c.tetrahedron.is_some()),
        ("rod", c.rod.is_some()),
        ("spheres", c.spheres.is_some()),
    ];
    let given: Vec<&str> = shapes.iter().filter(|s| s.1).map(|s| s.0).collect();
    if given.len() != 1 {
        let problem = if given.is_empty() {
            "gives no shape".to_string()
        } else {
            format!("gives {} shapes ({})", given.len(), given.join(", "))
        };
        return Err(cx.invalid(
            base,
            problem,
            "give exactly one of \"dimer\", \"linear_trimer\", \"triangular_trimer\", \
             \"tetrahedron\", \"rod\" or \"spheres\"",
        ));
    }
    let shape = given[0];
    let field = format!("{base}.{shape}");
    let spheres = if let Some(list) = &c.spheres {
        if list.is_empty() {
            return Err(cx.invalid(field, "is empty", "list at least one sphere"));
        }
        if list.len() > MAX_SPHERES {
            return Err(too_many(cx, &field, list.len()));
        }
        let mut out = Vec::with_capacity(list.len());
        for (k, s) in list.iter().enumerate() {
            let f = format!("{field}[{k}]");
            let d = cx.positive(&format!("{f}.diameter_m"), s.diameter_m, "the diameter")?;
            let o = Vec3::from_array(s.offset_m);
            if !o.is_finite() {
                return Err(cx.invalid(
                    format!("{f}.offset_m"),
                    "is not finite",
                    "give the sphere's centre in metres",
                ));
            }
            out.push((o, 0.5 * d));
        }
        out
    } else if let Some(rod) = &c.rod {
        if rod.count < 2 {
            return Err(cx.invalid(
                format!("{field}.count"),
                format!(
                    "= {} is out of range: a rod has at least 2 spheres",
                    rod.count
                ),
                "use a count of 2 or more (one sphere is a plain grain)",
            ));
        }
        if rod.count as usize > MAX_SPHERES {
            return Err(too_many(cx, &format!("{field}.count"), rod.count as usize));
        }
        let (r, s) = sizes(cx, &field, rod.diameter_m, rod.spacing_m, rod.overlap)?;
        builtin::rod(rod.count as usize, r, s)
    } else {
        let b = [
            &c.dimer,
            &c.linear_trimer,
            &c.triangular_trimer,
            &c.tetrahedron,
        ]
        .into_iter()
        .flatten()
        .next()
        .expect("one shape given");
        let (r, s) = sizes(cx, &field, b.diameter_m, b.spacing_m, b.overlap)?;
        match shape {
            "dimer" => builtin::dimer(r, s),
            "linear_trimer" => builtin::linear_trimer(r, s),
            "triangular_trimer" => builtin::triangular_trimer(r, s),
            _ => builtin::tetrahedron(r, s),
        }
    };
    ClumpTemplate::new(&c.name, spheres).map_err(|e| {
        cx.invalid(
            field,
            format!("has no computable mass properties: {e}"),
            "check the spheres' sizes and positions",
        )
    })
}

/// Most spheres in one template: the mass-property integration's work grows with the cube
/// of the count (about 0.15 s for 50 overlapping spheres, measured; 8× that for 100).
pub(crate) const MAX_SPHERES: usize = 100;

fn too_many(cx: &Ctx, field: &str, n: usize) -> ScenarioError {
    cx.invalid(
        field,
        format!("asks for {n} spheres in one clump, more than {MAX_SPHERES}"),
        format!("use at most {MAX_SPHERES} spheres per template"),
    )
}

/// Radius and centre spacing of a built-in: spacing given, or from the overlap.
fn sizes(
    cx: &Ctx,
    field: &str,
    diameter: f64,
    spacing: Option<f64>,
    overlap: Option<f64>,
) -> Result<(f64, f64)> {
    let d = cx.positive(&format!("{field}.diameter_m"), diameter, "the diameter")?;
    let s = match (spacing, overlap) {
        (Some(s), None) => {
            let s = cx.positive(&format!("{field}.spacing_m"), s, "the spacing")?;
            if s > d {
                return Err(cx.invalid(
                    format!("{field}.spacing_m"),
                    format!(
                        "= {} is larger than the diameter {}: the spheres would not touch",
                        num(s),
                        num(d)
                    ),
                    "use a spacing ≤ the diameter (a clump's spheres overlap or touch)",
                ));
            }
            s
        }
        (None, Some(o)) => {
            if !(0.0..1.0).contains(&o) {
                return Err(cx.invalid(
                    format!("{field}.overlap"),
                    format!("= {} is out of range [0, 1)", num(o)),
                    "give the overlap as a fraction of the diameter, e.g. 0.25",
                ));
            }
            d * (1.0 - o)
        }
        _ => {
            return Err(cx.invalid(
                field,
                "needs exactly one of \"spacing_m\" and \"overlap\"",
                "give the distance between neighbouring centres, or their overlap as a \
                 fraction of the diameter",
            ));
        }
    };
    Ok((0.5 * d, s))
}

/// A uniformly random orientation (Shoemake's method, Graphics Gems III, 1992).
pub(crate) fn random_orientation(rng: &mut Rng) -> Quat {
    let (u1, u2, u3) = (rng.uniform(), rng.uniform(), rng.uniform());
    let tau = 2.0 * std::f64::consts::PI;
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    Quat::from_xyzw(
        a * (tau * u2).sin(),
        a * (tau * u2).cos(),
        b * (tau * u3).sin(),
        b * (tau * u3).cos(),
    )
    .normalize()
}

/// An explicit clump's orientation.
pub(crate) fn orientation(cx: &Ctx, field: &str, spec: Option<&RotationSpec>) -> Result<Quat> {
    let Some(r) = spec else {
        return Ok(Quat::IDENTITY);
    };
    let axis = cx.direction(&format!("{field}.axis"), r.axis)?;
    if !r.angle_deg.is_finite() {
        return Err(cx.invalid(
            format!("{field}.angle_deg"),
            "is not finite",
            "give the angle in degrees",
        ));
    }
    Ok(Quat::from_axis_angle(axis, r.angle_deg.to_radians()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Random orientations are uniform: the mean of each rotated axis is near zero and the
    /// mean of its squared components is 1/3 (standard error ~ 0.3/√n).
    #[test]
    fn random_orientations_are_uniform() {
        let mut rng = Rng::new(3);
        let n = 40_000;
        let (mut mean, mut sq) = (Vec3::ZERO, Vec3::ZERO);
        for _ in 0..n {
            let v = random_orientation(&mut rng) * Vec3::Z;
            mean += v;
            sq += v * v;
        }
        let (mean, sq) = (mean / n as f64, sq / n as f64);
        // 5 standard errors: 0.58/√n for the mean, 0.3/√n for the squares
        assert!(
            mean.abs().max_element() < 5.0 * 0.58 / (n as f64).sqrt(),
            "{mean}"
        );
        assert!((sq - Vec3::splat(1.0 / 3.0)).abs().max_element() < 5.0 * 0.3 / (n as f64).sqrt());
    }
}
