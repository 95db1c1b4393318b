//! Checks of a fill source's parts, turned into `fill` types: the region, the size
//! distribution (mass fractions become number fractions) and the species rule.

use crate::math::Vec3;

use super::ScenarioError;
use super::file::{FractionBasis, RegionSpec, SizeSpec, SpeciesChoice, SpeciesRuleSpec};
use super::fill::{self, Region, SizeDist, SpeciesRule};
use super::validate::{Ctx, num, vec};

type Result<T> = std::result::Result<T, ScenarioError>;

/// Tolerance on fractions summing to 1.
const FRACTION_TOL: f64 = 1e-9;

pub(crate) fn region_of(cx: &Ctx, field: &str, r: &RegionSpec) -> Result<Region> {
    match r {
        RegionSpec::Cuboid(b) => {
            let (min, max) = (Vec3::from_array(b.min_m), Vec3::from_array(b.max_m));
            if !(max - min).cmpgt(Vec3::ZERO).all() {
                return Err(cx.invalid(
                    format!("{field}.box.max_m"),
                    format!(
                        "= {} is not above min_m = {} on every axis",
                        vec(b.max_m),
                        vec(b.min_m)
                    ),
                    "make every component of max_m larger than the same component of min_m",
                ));
            }
            Ok(Region::Cuboid { min, max })
        }
        RegionSpec::Cylinder(c) => Ok(Region::Cylinder {
            base: Vec3::from_array(c.base_m),
            axis: cx.direction(&format!("{field}.cylinder.axis"), c.axis)?,
            radius: cx.positive(
                &format!("{field}.cylinder.radius_m"),
                c.radius_m,
                "the radius",
            )?,
            height: cx.positive(
                &format!("{field}.cylinder.height_m"),
                c.height_m,
                "the height",
            )?,
        }),
    }
}

pub(crate) fn size_of(cx: &Ctx, field: &str, s: &SizeSpec) -> Result<SizeDist> {
    match s {
        SizeSpec::Mono { diameter_m } => Ok(SizeDist::Mono(cx.positive(
            &format!("{field}.mono.diameter_m"),
            *diameter_m,
            "the diameter",
        )?)),
        SizeSpec::Uniform { min_m, max_m } => {
            let min = cx.positive(
                &format!("{field}.uniform.min_m"),
                *min_m,
                "the smallest diameter",
            )?;
            let max = cx.positive(
                &format!("{field}.uniform.max_m"),
                *max_m,
                "the largest diameter",
            )?;
            if max < min {
                return Err(cx.invalid(
                    format!("{field}.uniform.max_m"),
                    format!("= {} is below min_m = {}", num(max), num(min)),
                    "swap min_m and max_m",
                ));
            }
            Ok(SizeDist::Uniform { min, max })
        }
        SizeSpec::Discrete {
            diameters_m,
            fractions,
            by,
        } => {
            let f = format!("{field}.discrete");
            if diameters_m.is_empty() {
                return Err(cx.invalid(
                    format!("{f}.diameters_m"),
                    "is empty",
                    "list at least one diameter",
                ));
            }
            if diameters_m.len() != fractions.len() {
                return Err(cx.invalid(
                    format!("{f}.fractions"),
                    format!(
                        "has {} entries but diameters_m has {}",
                        fractions.len(),
                        diameters_m.len()
                    ),
                    "give one fraction per diameter",
                ));
            }
            for (k, d) in diameters_m.iter().enumerate() {
                cx.positive(&format!("{f}.diameters_m[{k}]"), *d, "a diameter")?;
            }
            check_fractions(cx, &format!("{f}.fractions"), fractions, |k| {
                format!("{f}.fractions[{k}]")
            })?;
            let number_fractions = match by {
                FractionBasis::Number => fractions.clone(),
                FractionBasis::Mass => fill::mass_to_number_fractions(diameters_m, fractions),
            };
            Ok(SizeDist::Discrete {
                diameters: diameters_m.clone(),
                number_fractions,
            })
        }
    }
}

/// Fractions are ≥ 0 and sum to 1 within [`FRACTION_TOL`].
fn check_fractions(
    cx: &Ctx,
    field: &str,
    fractions: &[f64],
    entry: impl Fn(usize) -> String,
) -> Result<()> {
    for (k, v) in fractions.iter().enumerate() {
        cx.non_negative(&entry(k), *v, "a fraction")?;
    }
    let sum: f64 = fractions.iter().sum();
    if (sum - 1.0).abs() > FRACTION_TOL {
        return Err(cx.invalid(
            field,
            format!("sum to {}, not 1", num(sum)),
            "make the fractions add up to exactly 1",
        ));
    }
    Ok(())
}

pub(crate) fn species_rule(
    cx: &Ctx,
    field: &str,
    choice: Option<&SpeciesChoice>,
    species: &[&str],
) -> Result<SpeciesRule> {
    Ok(match choice {
        None => SpeciesRule::Fixed(0),
        Some(SpeciesChoice::Name(n)) => {
            SpeciesRule::Fixed(cx.lookup(field, n, species, "species")?)
        }
        Some(SpeciesChoice::Rule(SpeciesRuleSpec::Fractions(map))) => {
            let f = format!("{field}.fractions");
            if map.is_empty() {
                return Err(cx.invalid(
                    f,
                    "is empty",
                    "give each species its fraction, e.g. {\"A\": 0.5, \"B\": 0.5}",
                ));
            }
            let mut list = Vec::with_capacity(map.len());
            for (name, v) in map {
                list.push((
                    cx.lookup(&format!("{f}.{name}"), name, species, "species")?,
                    *v,
                ));
            }
            let values: Vec<f64> = list.iter().map(|(_, v)| *v).collect();
            let names: Vec<&String> = map.keys().collect();
            check_fractions(cx, &f, &values, |k| format!("{f}.{}", names[k]))?;
            SpeciesRule::Fractions(list)
        }
        Some(SpeciesChoice::Rule(SpeciesRuleSpec::Split(s))) => SpeciesRule::Split {
            axis: s.axis.index(),
            at: s.at_m,
            below: cx.lookup(
                &format!("{field}.split.below"),
                &s.below,
                species,
                "species",
            )?,
            above: cx.lookup(
                &format!("{field}.split.above"),
                &s.above,
                species,
                "species",
            )?,
        },
    })
}
