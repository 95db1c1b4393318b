//! Grain sources of a scenario: checks of fill and explicit sources, creating their grains
//! (through `fill`), and the final overlap checks between grains and against walls.

use crate::math::{Rng, Vec3};
use crate::model::{GrainSet, Material, Wall, WallShape};

use super::file::{
    Arrangement, FractionBasis, GrainSourceSpec, RegionSpec, ScenarioFile, SizeSpec,
    SpeciesChoice, SpeciesRuleSpec,
};
use super::fill::{self, FillError, Region, SizeDist, SpeciesRule, MAX_GRAINS, TOUCH_TOL};
use super::validate::{num, vec, Ctx};
use super::ScenarioError;

type Result<T> = std::result::Result<T, ScenarioError>;

/// Tolerance on fractions summing to 1.
const FRACTION_TOL: f64 = 1e-9;

/// Where a grain came from, for messages.
#[derive(Clone, Copy)]
struct Origin {
    source: usize,
    index: usize,
    explicit: bool,
}

impl Origin {
    fn field(self) -> String {
        if self.explicit {
            format!("grains[{}].explicit[{}]", self.source, self.index)
        } else {
            format!("grains[{}].fill", self.source)
        }
    }

    fn describe(self) -> String {
        if self.explicit { self.field() } else { format!("grain {} of {}", self.index, self.field()) }
    }
}

/// Check every source, create all grains, and check they overlap neither each other nor
/// plane and cylinder walls.
pub(crate) fn build(
    cx: &Ctx,
    file: &ScenarioFile,
    materials: &[Material],
    species: &[&str],
    walls: &[Wall],
) -> Result<GrainSet> {
    let material_names: Vec<&str> = materials.iter().map(|m| m.name.as_str()).collect();
    let mut set = GrainSet::default();
    let mut origins: Vec<Origin> = Vec::new();
    for (s, src) in file.grains.iter().enumerate() {
        let base = format!("grains[{s}]");
        let material = cx.lookup(&format!("{base}.material"), &src.material, &material_names, "material")?;
        let first = set.len();
        match (&src.fill, &src.explicit) {
            (Some(_), Some(_)) => {
                return Err(cx.invalid(base, "has both \"fill\" and \"explicit\"", "split it into two sources"));
            }
            (None, None) => {
                return Err(cx.invalid(base, "has neither \"fill\" nor \"explicit\"", "add one of them"));
            }
            (Some(region), None) => {
                let seed = file.run.seed.wrapping_add((s as u64 + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15));
                let made = fill_source(cx, &base, src, region, species, set.len(), &mut Rng::new(seed))?;
                for (k, (p, d, sp)) in made.into_iter().enumerate() {
                    set.push(0.5 * d, material, sp, p, vec3(src.velocity_m_s));
                    set.angular_velocity[first + k] = vec3(src.angular_velocity_rad_s);
                    set.rotation_locked[first + k] = src.rotation_locked.unwrap_or(false);
                    origins.push(Origin { source: s, index: k, explicit: false });
                }
            }
            (None, Some(list)) => {
                explicit_source(cx, &base, src, list, material, species, &mut set)?;
                origins.extend((0..list.len()).map(|index| Origin { source: s, index, explicit: true }));
            }
        }
    }
    if set.is_empty() {
        return Err(cx.invalid("grains", "holds no grain", "add a source with \"fill\" or \"explicit\" grains"));
    }
    if let Some((i, j)) = fill::first_overlap(&set.position, &set.radius) {
        let (a, b) = (origins[i], origins[j]);
        let fix = if a.source == b.source {
            "move the grains apart or make them smaller"
        } else {
            "keep the sources apart (grains may touch but not overlap)"
        };
        return Err(cx.invalid(
            b.field(),
            format!(
                "{} at {} overlaps {} at {}: their centres are {} m apart, less than the sum of their radii {} m",
                if b.explicit { "the grain".to_string() } else { format!("grain {}", b.index) },
                vec(set.position[j].to_array()),
                a.describe(),
                vec(set.position[i].to_array()),
                num(set.position[i].distance(set.position[j])),
                num(set.radius[i] + set.radius[j]),
            ),
            fix,
        ));
    }
    check_walls(cx, &set, &origins, walls)?;
    Ok(set)
}

fn vec3(v: Option<[f64; 3]>) -> Vec3 {
    v.map_or(Vec3::ZERO, Vec3::from_array)
}

fn explicit_source(
    cx: &Ctx,
    base: &str,
    src: &GrainSourceSpec,
    list: &[super::file::ExplicitGrainSpec],
    material: u16,
    species: &[&str],
    set: &mut GrainSet,
) -> Result<()> {
    for (key, given) in [
        ("arrangement", src.arrangement.is_some()),
        ("count", src.count.is_some()),
        ("spacing_m", src.spacing_m.is_some()),
        ("size", src.size.is_some()),
    ] {
        if given {
            return Err(cx.invalid(
                format!("{base}.{key}"),
                "only applies to a \"fill\" source",
                "remove it (explicit grains give their own position_m and diameter_m)",
            ));
        }
    }
    if list.is_empty() {
        return Err(cx.invalid(format!("{base}.explicit"), "is empty", "add grains, or remove the source"));
    }
    let default_species = match &src.species {
        None => 0,
        Some(SpeciesChoice::Name(n)) => cx.lookup(&format!("{base}.species"), n, species, "species")?,
        Some(SpeciesChoice::Rule(_)) => {
            return Err(cx.invalid(
                format!("{base}.species"),
                "is a rule, which only applies to a \"fill\" source",
                "give a species name here, or a \"species\" for each explicit grain",
            ));
        }
    };
    if set.len() + list.len() > MAX_GRAINS {
        return Err(cx.invalid(format!("{base}.explicit"), format!("brings the scenario above {MAX_GRAINS} grains"), "use fewer grains"));
    }
    for (k, g) in list.iter().enumerate() {
        let field = format!("{base}.explicit[{k}]");
        let d = cx.positive(&format!("{field}.diameter_m"), g.diameter_m, "the diameter")?;
        let sp = match &g.species {
            Some(n) => cx.lookup(&format!("{field}.species"), n, species, "species")?,
            None => default_species,
        };
        let velocity = g.velocity_m_s.or(src.velocity_m_s);
        set.push(0.5 * d, material, sp, Vec3::from_array(g.position_m), vec3(velocity));
        if let Some(w) = set.angular_velocity.last_mut() {
            *w = vec3(g.angular_velocity_rad_s.or(src.angular_velocity_rad_s));
        }
        if let Some(locked) = set.rotation_locked.last_mut() {
            *locked = g.rotation_locked.or(src.rotation_locked).unwrap_or(false);
        }
    }
    Ok(())
}

/// The grains `(centre, diameter, species)` of one fill source.
fn fill_source(
    cx: &Ctx,
    base: &str,
    src: &GrainSourceSpec,
    region: &RegionSpec,
    species: &[&str],
    already: usize,
    rng: &mut Rng,
) -> Result<Vec<(Vec3, f64, u16)>> {
    let region = region_of(cx, &format!("{base}.fill"), region)?;
    let Some(size) = &src.size else {
        return Err(cx.invalid(
            format!("{base}.size"),
            "is missing: a fill needs a size distribution",
            "add e.g. \"size\": {\"mono\": {\"diameter_m\": 0.01}}",
        ));
    };
    let size = size_of(cx, &format!("{base}.size"), size)?;
    let rule = species_rule(cx, &format!("{base}.species"), src.species.as_ref(), species)?;
    let count = match src.count {
        Some(0) => return Err(cx.invalid(format!("{base}.count"), "= 0 is out of range: a fill must create at least 1 grain", "use a count of 1 or more, or remove the source")),
        Some(c) if c as u128 + already as u128 > MAX_GRAINS as u128 => {
            return Err(cx.invalid(format!("{base}.count"), format!("= {c} brings the scenario above {MAX_GRAINS} grains"), "lower count"));
        }
        c => c.map(|c| c as usize),
    };
    let d_max = size.max_diameter();
    let fill_err = |e: FillError| fill_error(cx, base, e);
    let (positions, diameters) = match src.arrangement.unwrap_or_default() {
        Arrangement::Lattice => {
            let spacing = match src.spacing_m {
                Some(s) => {
                    let s = cx.positive(&format!("{base}.spacing_m"), s, "the spacing")?;
                    if s < d_max * (1.0 - TOUCH_TOL) {
                        return Err(cx.invalid(
                            format!("{base}.spacing_m"),
                            format!("= {} is smaller than the largest diameter {}, so neighbouring grains would overlap", num(s), num(d_max)),
                            format!("use spacing_m ≥ {} (or leave it out for 1.01 × the largest diameter)", num(d_max)),
                        ));
                    }
                    s
                }
                None => 1.01 * d_max,
            };
            let positions = fill::lattice(&region, spacing, 0.5 * d_max, count).map_err(|e| match e {
                FillError::TooFewPoints { found, wanted } => cx.invalid(
                    format!("{base}.count"),
                    format!("= {wanted} but only {found} lattice points fit in {base}.fill at spacing_m = {}", num(spacing)),
                    "enlarge the region, lower count or reduce spacing_m (not below the largest diameter)",
                ),
                e => fill_err(e),
            })?;
            if already + positions.len() > MAX_GRAINS {
                return Err(fill_err(FillError::TooManyPoints));
            }
            let diameters = size.sample(positions.len(), rng);
            (positions, diameters)
        }
        Arrangement::Random => {
            if src.spacing_m.is_some() {
                return Err(cx.invalid(format!("{base}.spacing_m"), "only applies to the lattice arrangement", "remove it, or use \"arrangement\": \"lattice\""));
            }
            let Some(n) = count else {
                return Err(cx.invalid(format!("{base}.count"), "is missing: a random fill needs the number of grains", "add e.g. \"count\": 1000"));
            };
            let mut diameters = size.sample(n, rng);
            diameters.sort_by(|a, b| b.total_cmp(a));
            (fill::random(&region, &diameters, rng).map_err(fill_err)?, diameters)
        }
    };
    let species = fill::assign_species(&rule, &positions, rng);
    Ok(positions.into_iter().zip(diameters).zip(species).map(|((p, d), s)| (p, d, s)).collect())
}

fn fill_error(cx: &Ctx, base: &str, e: FillError) -> ScenarioError {
    let field = format!("{base}.fill");
    let (problem, fix) = match e {
        FillError::NothingFits { diameter } => (
            format!("is too small for even one grain of diameter {} m", num(diameter)),
            "enlarge the region or use smaller grains".to_string(),
        ),
        FillError::TooManyPoints => (
            format!("would hold more than {MAX_GRAINS} lattice grains"),
            "give a count, enlarge spacing_m or shrink the region".to_string(),
        ),
        FillError::TooFewPoints { found, wanted } => (
            format!("holds only {found} lattice points, fewer than count = {wanted}"),
            "enlarge the region or lower count".to_string(),
        ),
        FillError::TooDense { fraction, wanted } => (
            format!(
                "cannot hold {wanted} grains: they would fill {:.0}% of its volume, more than random insertion can reach (about 35%)",
                100.0 * fraction
            ),
            "enlarge the region, lower count or use the lattice".to_string(),
        ),
        FillError::CouldPlaceOnly { placed, wanted } => (
            format!("could place only {placed} of {wanted} grains by random insertion"),
            "enlarge the region, lower count or use the lattice".to_string(),
        ),
    };
    cx.invalid(field, problem, fix)
}

fn region_of(cx: &Ctx, field: &str, r: &RegionSpec) -> Result<Region> {
    match r {
        RegionSpec::Cuboid(b) => {
            let (min, max) = (Vec3::from_array(b.min_m), Vec3::from_array(b.max_m));
            if !(max - min).cmpgt(Vec3::ZERO).all() {
                return Err(cx.invalid(
                    format!("{field}.box.max_m"),
                    format!("= {} is not above min_m = {} on every axis", vec(b.max_m), vec(b.min_m)),
                    "make every component of max_m larger than the same component of min_m",
                ));
            }
            Ok(Region::Cuboid { min, max })
        }
        RegionSpec::Cylinder(c) => Ok(Region::Cylinder {
            base: Vec3::from_array(c.base_m),
            axis: cx.direction(&format!("{field}.cylinder.axis"), c.axis)?,
            radius: cx.positive(&format!("{field}.cylinder.radius_m"), c.radius_m, "the radius")?,
            height: cx.positive(&format!("{field}.cylinder.height_m"), c.height_m, "the height")?,
        }),
    }
}

fn size_of(cx: &Ctx, field: &str, s: &SizeSpec) -> Result<SizeDist> {
    match s {
        SizeSpec::Mono { diameter_m } => Ok(SizeDist::Mono(cx.positive(&format!("{field}.mono.diameter_m"), *diameter_m, "the diameter")?)),
        SizeSpec::Uniform { min_m, max_m } => {
            let min = cx.positive(&format!("{field}.uniform.min_m"), *min_m, "the smallest diameter")?;
            let max = cx.positive(&format!("{field}.uniform.max_m"), *max_m, "the largest diameter")?;
            if max < min {
                return Err(cx.invalid(format!("{field}.uniform.max_m"), format!("= {} is below min_m = {}", num(max), num(min)), "swap min_m and max_m"));
            }
            Ok(SizeDist::Uniform { min, max })
        }
        SizeSpec::Discrete { diameters_m, fractions, by } => {
            let f = format!("{field}.discrete");
            if diameters_m.is_empty() {
                return Err(cx.invalid(format!("{f}.diameters_m"), "is empty", "list at least one diameter"));
            }
            if diameters_m.len() != fractions.len() {
                return Err(cx.invalid(
                    format!("{f}.fractions"),
                    format!("has {} entries but diameters_m has {}", fractions.len(), diameters_m.len()),
                    "give one fraction per diameter",
                ));
            }
            for (k, d) in diameters_m.iter().enumerate() {
                cx.positive(&format!("{f}.diameters_m[{k}]"), *d, "a diameter")?;
            }
            check_fractions(cx, &format!("{f}.fractions"), fractions, |k| format!("{f}.fractions[{k}]"))?;
            let number_fractions = match by {
                FractionBasis::Number => fractions.clone(),
                FractionBasis::Mass => fill::mass_to_number_fractions(diameters_m, fractions),
            };
            Ok(SizeDist::Discrete { diameters: diameters_m.clone(), number_fractions })
        }
    }
}

/// Fractions are ≥ 0 and sum to 1 within [`FRACTION_TOL`].
fn check_fractions(cx: &Ctx, field: &str, fractions: &[f64], entry: impl Fn(usize) -> String) -> Result<()> {
    for (k, v) in fractions.iter().enumerate() {
        cx.non_negative(&entry(k), *v, "a fraction")?;
    }
    let sum: f64 = fractions.iter().sum();
    if (sum - 1.0).abs() > FRACTION_TOL {
        return Err(cx.invalid(field, format!("sum to {}, not 1", num(sum)), "make the fractions add up to exactly 1"));
    }
    Ok(())
}

fn species_rule(cx: &Ctx, field: &str, choice: Option<&SpeciesChoice>, species: &[&str]) -> Result<SpeciesRule> {
    Ok(match choice {
        None => SpeciesRule::Fixed(0),
        Some(SpeciesChoice::Name(n)) => SpeciesRule::Fixed(cx.lookup(field, n, species, "species")?),
        Some(SpeciesChoice::Rule(SpeciesRuleSpec::Fractions(map))) => {
            let f = format!("{field}.fractions");
            if map.is_empty() {
                return Err(cx.invalid(f, "is empty", "give each species its fraction, e.g. {\"A\": 0.5, \"B\": 0.5}"));
            }
            let mut list = Vec::with_capacity(map.len());
            for (name, v) in map {
                list.push((cx.lookup(&format!("{f}.{name}"), name, species, "species")?, *v));
            }
            let values: Vec<f64> = list.iter().map(|(_, v)| *v).collect();
            let names: Vec<&String> = map.keys().collect();
            check_fractions(cx, &f, &values, |k| format!("{f}.{}", names[k]))?;
            SpeciesRule::Fractions(list)
        }
        Some(SpeciesChoice::Rule(SpeciesRuleSpec::Split(s))) => SpeciesRule::Split {
            axis: s.axis.index(),
            at: s.at_m,
            below: cx.lookup(&format!("{field}.split.below"), &s.below, species, "species")?,
            above: cx.lookup(&format!("{field}.split.above"), &s.above, species, "species")?,
        },
    })
}

/// Grains must not start overlapping (or behind) plane and cylinder walls. Mesh walls are
/// not checked.
fn check_walls(cx: &Ctx, set: &GrainSet, origins: &[Origin], walls: &[Wall]) -> Result<()> {
    for w in walls {
        for (g, (&p, &r)) in set.position.iter().zip(&set.radius).enumerate() {
            let slack = TOUCH_TOL * r;
            let bad = match &w.shape {
                WallShape::Plane { point, normal } => {
                    let gap = (p - *point).dot(*normal);
                    (gap < r - slack).then(|| format!("its centre is {} m from the plane, less than its radius {} m", num(gap), num(r)))
                }
                WallShape::Cylinder { base, axis, radius_m, height_m, bottom, orifice_radius_m } => {
                    let rel = p - *base;
                    let t = rel.dot(*axis);
                    let rho = (rel - *axis * t).length();
                    if (0.0..=*height_m).contains(&t) && rho > radius_m - r + slack {
                        Some(format!("its centre is {} m from the axis: more than radius_m minus its radius", num(rho)))
                    } else if *bottom && t.abs() < r - slack && rho < *radius_m && rho >= *orifice_radius_m {
                        Some(format!("its centre is {} m from the bottom, less than its radius {} m", num(t), num(r)))
                    } else {
                        None
                    }
                }
                WallShape::Mesh { .. } => None,
            };
            if let Some(why) = bad {
                let o = origins[g];
                let who = if o.explicit { "the grain".to_string() } else { format!("grain {}", o.index) };
                return Err(cx.invalid(
                    o.field(),
                    format!("{who} at {} overlaps or lies outside wall \"{}\": {why}", vec(p.to_array()), w.name),
                    "move the grains (or the fill region) inside the walls, at least one radius away",
                ));
            }
        }
    }
    Ok(())
}
