//! Cohesion in a scenario: the law (`contact.cohesion`) and each material pair's
//! coefficients, mixed from the materials' values or given in `pairs`.
//!
//! Mixing rules: the work of adhesion and the cohesion energy density of two materials are
//! the geometric mean of theirs (w₁₂ = √(w₁w₂), the Berthelot rule, exact for like
//! materials); the liquid's surface tension, contact angle and viscosity the arithmetic
//! mean (one liquid wets both).

use super::ScenarioError;
use super::file::{CohesionSpec, MaterialSpec, PairSpec};
use super::validate::{Ctx, num};
use crate::model::{Cohesion, CohesionCoefficients, CohesionLawKind};

type Result<T> = std::result::Result<T, ScenarioError>;

/// The cohesion of a run: its law and coefficient tables.
pub(super) fn build(
    cx: &Ctx,
    spec: &CohesionSpec,
    materials: &[MaterialSpec],
    pairs: &[PairSpec],
) -> Result<Cohesion> {
    let law = match spec {
        CohesionSpec::None => CohesionLawKind::None,
        CohesionSpec::Jkr {} => CohesionLawKind::Jkr,
        CohesionSpec::Dmt {} => CohesionLawKind::Dmt,
        CohesionSpec::Sjkr {} => CohesionLawKind::Sjkr,
        CohesionSpec::LiquidBridge { .. } => CohesionLawKind::LiquidBridge,
    };
    let bridge_volume_m3 = match spec {
        CohesionSpec::LiquidBridge {
            bridge_volume_m3: Some(v),
        } => Some(cx.positive("contact.cohesion.bridge_volume_m3", *v, "a bridge's volume")?),
        _ => None,
    };
    let own: Vec<CohesionCoefficients> = materials
        .iter()
        .enumerate()
        .map(|(i, m)| {
            values(
                cx,
                &format!("materials[{i}]."),
                [
                    m.work_of_adhesion_j_m2,
                    m.cohesion_energy_density_j_m3,
                    m.surface_tension_n_m,
                    m.contact_angle_deg,
                    m.viscosity_pa_s,
                ],
                &CohesionCoefficients::default(),
            )
        })
        .collect::<Result<_>>()?;
    let mut liquid_fraction = Vec::with_capacity(materials.len());
    for (i, m) in materials.iter().enumerate() {
        let f = m.liquid_fraction.unwrap_or(0.0);
        if !(0.0..1.0).contains(&f) {
            return Err(cx.invalid(
                format!("materials[{i}].liquid_fraction"),
                format!(
                    "= {} is out of range: the liquid content must be in [0, 1)",
                    num(f)
                ),
                "give the liquid volume over the grain volume, e.g. 0.01 for 1%",
            ));
        }
        liquid_fraction.push(f);
    }
    let n = materials.len();
    let mut table = Vec::with_capacity(n * n);
    for a in &own {
        for b in &own {
            table.push(mix(a, b));
        }
    }
    let names: Vec<&str> = materials.iter().map(|m| m.name.as_str()).collect();
    for (i, p) in pairs.iter().enumerate() {
        let a = cx.lookup(
            &format!("pairs[{i}].materials[0]"),
            &p.materials[0],
            &names,
            "material",
        )?;
        let b = cx.lookup(
            &format!("pairs[{i}].materials[1]"),
            &p.materials[1],
            &names,
            "material",
        )?;
        let (a, b) = (a as usize, b as usize);
        let c = values(
            cx,
            &format!("pairs[{i}]."),
            [
                p.work_of_adhesion_j_m2,
                p.cohesion_energy_density_j_m3,
                p.surface_tension_n_m,
                p.contact_angle_deg,
                p.viscosity_pa_s,
            ],
            &table[a * n + b],
        )?;
        table[a * n + b] = c;
        table[b * n + a] = c;
    }
    consistent(
        cx,
        law,
        bridge_volume_m3,
        &table,
        &liquid_fraction,
        materials,
        pairs,
    )?;
    if law == CohesionLawKind::None {
        return Ok(Cohesion::default());
    }
    Ok(Cohesion {
        law,
        pairs: table,
        liquid_fraction,
        bridge_volume_m3,
    })
}

/// One material's or pair's values, range-checked, over `base` where a value is absent.
fn values(
    cx: &Ctx,
    at: &str,
    [w, k, gamma, theta, eta]: [Option<f64>; 5],
    base: &CohesionCoefficients,
) -> Result<CohesionCoefficients> {
    let check = |v: Option<f64>, field: &str, what: &str, or: f64| -> Result<f64> {
        match v {
            Some(v) => cx.non_negative(&format!("{at}{field}"), v, what),
            None => Ok(or),
        }
    };
    let theta_deg = check(
        theta,
        "contact_angle_deg",
        "the contact angle",
        base.contact_angle_rad.to_degrees(),
    )?;
    if theta_deg >= 90.0 {
        return Err(cx.invalid(
            format!("{at}contact_angle_deg"),
            format!("= {} is out of range: a liquid that does not wet (θ ≥ 90°) forms no pulling bridge", num(theta_deg)),
            "give an angle in [0, 90), e.g. 0 for water on clean glass",
        ));
    }
    Ok(CohesionCoefficients {
        work_of_adhesion_j_m2: check(
            w,
            "work_of_adhesion_j_m2",
            "the work of adhesion",
            base.work_of_adhesion_j_m2,
        )?,
        cohesion_energy_density_j_m3: check(
            k,
            "cohesion_energy_density_j_m3",
            "the cohesion energy density",
            base.cohesion_energy_density_j_m3,
        )?,
        surface_tension_n_m: check(
            gamma,
            "surface_tension_n_m",
            "the surface tension",
            base.surface_tension_n_m,
        )?,
        contact_angle_rad: match theta {
            Some(_) => theta_deg.to_radians(),
            None => base.contact_angle_rad,
        },
        viscosity_pa_s: check(eta, "viscosity_pa_s", "the viscosity", base.viscosity_pa_s)?,
    })
}

/// The mixing rules of the module doc.
fn mix(a: &CohesionCoefficients, b: &CohesionCoefficients) -> CohesionCoefficients {
    CohesionCoefficients {
        work_of_adhesion_j_m2: (a.work_of_adhesion_j_m2 * b.work_of_adhesion_j_m2).sqrt(),
        cohesion_energy_density_j_m3: (a.cohesion_energy_density_j_m3
            * b.cohesion_energy_density_j_m3)
            .sqrt(),
        surface_tension_n_m: 0.5 * (a.surface_tension_n_m + b.surface_tension_n_m),
        contact_angle_rad: 0.5 * (a.contact_angle_rad + b.contact_angle_rad),
        viscosity_pa_s: 0.5 * (a.viscosity_pa_s + b.viscosity_pa_s),
    }
}

/// A law without any coefficient to act with, or coefficients without their law, are
/// refused: either is a scenario that does not do what its author meant.
fn consistent(
    cx: &Ctx,
    law: CohesionLawKind,
    bridge_volume: Option<f64>,
    table: &[CohesionCoefficients],
    liquid: &[f64],
    materials: &[MaterialSpec],
    pairs: &[PairSpec],
) -> Result<()> {
    // (the field a law needs, whether some pair has it)
    let field_of = |law: CohesionLawKind| match law {
        CohesionLawKind::Jkr | CohesionLawKind::Dmt => "work_of_adhesion_j_m2",
        CohesionLawKind::Sjkr => "cohesion_energy_density_j_m3",
        _ => "surface_tension_n_m",
    };
    let has = |law: CohesionLawKind| {
        table.iter().any(|c| match law {
            CohesionLawKind::Jkr | CohesionLawKind::Dmt => c.work_of_adhesion_j_m2 > 0.0,
            CohesionLawKind::Sjkr => c.cohesion_energy_density_j_m3 > 0.0,
            _ => c.surface_tension_n_m > 0.0,
        })
    };
    if law == CohesionLawKind::None {
        let given = materials.iter().enumerate().find_map(|(i, m)| {
            let f = [
                ("work_of_adhesion_j_m2", m.work_of_adhesion_j_m2),
                (
                    "cohesion_energy_density_j_m3",
                    m.cohesion_energy_density_j_m3,
                ),
                ("surface_tension_n_m", m.surface_tension_n_m),
                ("liquid_fraction", m.liquid_fraction),
            ];
            f.iter()
                .find(|(_, v)| v.is_some_and(|v| v > 0.0))
                .map(|(n, _)| format!("materials[{i}].{n}"))
        });
        let given = given.or_else(|| {
            pairs.iter().enumerate().find_map(|(i, p)| {
                let f = [
                    ("work_of_adhesion_j_m2", p.work_of_adhesion_j_m2),
                    (
                        "cohesion_energy_density_j_m3",
                        p.cohesion_energy_density_j_m3,
                    ),
                    ("surface_tension_n_m", p.surface_tension_n_m),
                ];
                f.iter()
                    .find(|(_, v)| v.is_some_and(|v| v > 0.0))
                    .map(|(n, _)| format!("pairs[{i}].{n}"))
            })
        });
        if let Some(field) = given {
            return Err(cx.invalid(
                field,
                "is a cohesion coefficient, but contact.cohesion names no law: it would have no effect",
                "choose the law, e.g. \"contact\": {\"cohesion\": {\"law\": \"jkr\"}}, or remove the value",
            ));
        }
        return Ok(());
    }
    if !has(law) {
        return Err(cx.invalid(
            "contact.cohesion.law",
            format!(
                "= \"{}\" but no material or pair gives {} > 0: the law would have no effect",
                law.name(),
                field_of(law)
            ),
            format!("give {} on the materials that cohere", field_of(law)),
        ));
    }
    if law == CohesionLawKind::LiquidBridge
        && bridge_volume.is_none()
        && !liquid.iter().any(|&f| f > 0.0)
    {
        return Err(cx.invalid(
            "contact.cohesion",
            "is a liquid bridge law, but no material has a liquid_fraction > 0 and no bridge_volume_m3 is given: every bridge would be empty",
            "give the grains' liquid content (materials[k].liquid_fraction, e.g. 0.01) or a fixed contact.cohesion.bridge_volume_m3",
        ));
    }
    Ok(())
}
