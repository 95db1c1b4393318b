//! How mixdem's contact laws and material pairs map onto LIGGGHTS `model hertz` and its
//! `fix property/global` coefficients.

use std::fmt::Write as _;

use super::ExportError;
use crate::contact::damping::{Shape, zeta_for};
use crate::model::{CohesionLawKind, Model, NormalLawKind, RollingLawKind, TangentialLawKind};

/// How one material pair was written.
#[derive(Clone, Debug, PartialEq)]
pub struct PairMapping {
    /// LIGGGHTS atom types (1-based) of the pair.
    pub types: (usize, usize),
    /// mixdem's restitution e for the pair.
    pub restitution: f64,
    /// mixdem's damping ratio ζ for it (0 for undamped Hertz).
    pub zeta: f64,
    /// `coefficientRestitution` written: the e' with ln e'/√(ln²e' + π²) = −ζ.
    pub exported_restitution: f64,
    /// `coefficientFriction` written (μ_s; 0 for a frictionless model).
    pub friction: f64,
    /// `coefficientRollingFriction` written (μ_r), if rolling resistance is exported.
    pub rolling_friction: Option<f64>,
}

/// The `model ... tangential ...` part shared by `pair_style gran` and `fix wall/gran`,
/// the settings that follow it (in a wall fix, after the wall's geometry), and whether
/// rolling resistance is exported (with its LIGGGHTS model name).
pub(crate) struct Laws {
    pub gran: String,
    pub settings: String,
    pub shape_damped: bool,
    pub frictionless: bool,
    pub rolling: Option<(&'static str, Option<f64>)>,
    /// SJKR cohesion is exported (`cohesion sjkr` with `cohesionEnergyDensity`).
    pub sjkr: bool,
}

pub(crate) fn laws(model: &Model, notes: &mut Vec<String>) -> Result<Laws, ExportError> {
    let l = &model.laws;
    let shape_damped = match l.normal {
        NormalLawKind::HertzMindlin => true,
        NormalLawKind::Hertz => {
            notes.push("undamped Hertz: coefficientRestitution 1 (β = 0) for every pair".into());
            false
        }
        ref other => {
            return Err(ExportError::UnsupportedLaw {
                field: "laws.normal",
                found: format!("{other:?}"),
                fix: "only Hertz and Hertz–Mindlin (model hertz) are exported; the linear law (model hooke with \
                      user kn/kt) is not implemented yet, and Walton–Braun / generalized laws have no LIGGGHTS model",
            });
        }
    };
    let frictionless = match l.tangential {
        TangentialLawKind::Mindlin => false,
        TangentialLawKind::None => {
            notes.push("no tangential law: tangential history with coefficientFriction 0 (no tangential force)".into());
            true
        }
        ref other => {
            return Err(ExportError::UnsupportedLaw {
                field: "laws.tangential",
                found: format!("{other:?}"),
                fix: "LIGGGHTS model hertz pairs with the Mindlin tangential stiffness (tangential history); \
                      use tangential Mindlin or none",
            });
        }
    };
    let any_rolling = model.pairs.iter().any(|p| p.mu_rolling > 0.0);
    let rolling = match l.rolling {
        _ if !any_rolling => None,
        RollingLawKind::None => None,
        RollingLawKind::ConstantTorque => Some(("cdt", None)),
        RollingLawKind::SpringDashpot { damping } => {
            notes.push(
                "rolling spring-dashpot → rolling_friction epsd; LIGGGHTS's k_r = 2.25 k_n μ_r² R*² takes \
                 k_n = 4/3 E*√(R*δ), mixdem the tangent stiffness 2 E*√(R*δ), so its rolling spring is 1.5× stiffer"
                    .into(),
            );
            Some(("epsd", Some(damping)))
        }
    };
    if model.pairs.iter().any(|p| p.mu_dynamic != p.mu_static) && !frictionless {
        notes.push(
            "LIGGGHTS has one friction coefficient: coefficientFriction = μ_s of each pair (μ_d and the \
             static/dynamic switch are not exported)"
                .into(),
        );
    }
    let sjkr = match model.laws.cohesion.law {
        CohesionLawKind::None => false,
        CohesionLawKind::Sjkr => {
            notes.push(
                "cohesion sjkr: F = −k A, A the contact circle (LIGGGHTS scales a mesh wall's by the \
                 share of the contact its triangle takes, mixdem takes the plane's); the tangential model \
                 sees F_n − k A in both"
                    .into(),
            );
            true
        }
        other => {
            return Err(ExportError::UnsupportedLaw {
                field: "contact.cohesion.law",
                found: other.name().into(),
                fix: match other {
                    CohesionLawKind::LiquidBridge => {
                        "LIGGGHTS 3.8's liquid bridges (easo, washino) take Soulié's or Rabinovich's capillary \
                         force and move liquid between grains as bridges break; mixdem's bridge is Willett's \
                         with the liquid kept on its grain, which no LIGGGHTS model expresses: compare with \
                         sjkr, or run the bridge in mixdem alone"
                    }
                    _ => {
                        "LIGGGHTS 3.8 has no JKR or DMT cohesion (only sjkr, sjkr2 and the liquid bridges); \
                         export with cohesion sjkr"
                    }
                },
            });
        }
    };
    let mut gran = String::from("model hertz tangential history");
    if sjkr {
        gran.push_str(" cohesion sjkr");
    }
    if let Some((name, _)) = rolling {
        let _ = write!(gran, " rolling_friction {name}");
    }
    let mut settings = String::new();
    if l.clamp_attractive {
        settings.push_str(" limitForce on");
        notes.push("mixdem clamps attractive normal forces: limitForce on".into());
    }
    Ok(Laws {
        gran,
        settings,
        shape_damped,
        frictionless,
        rolling,
        sjkr,
    })
}

/// The e' whose Tsuji β equals −ζ: ln e' = −π ζ/√(1 − ζ²).
pub(crate) fn exported_restitution(zeta: f64) -> Option<f64> {
    (zeta < 1.0).then(|| (-std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp())
}

pub(crate) fn pair_mappings(model: &Model, lw: &Laws) -> Result<Vec<PairMapping>, ExportError> {
    let n = model.materials.len();
    let mut out = Vec::with_capacity(n * (n + 1) / 2);
    for a in 0..n {
        for b in a..n {
            let c = model.pair(a as u16, b as u16);
            let zeta = if lw.shape_damped {
                zeta_for(Shape::Hertz, c.restitution, model.laws.clamp_attractive)
            } else {
                0.0
            };
            let exported = exported_restitution(zeta).ok_or_else(|| ExportError::Restitution {
                a: model.materials[a].name.clone(),
                b: model.materials[b].name.clone(),
                restitution: c.restitution,
                zeta,
            })?;
            out.push(PairMapping {
                types: (a + 1, b + 1),
                restitution: c.restitution,
                zeta,
                exported_restitution: exported,
                friction: if lw.frictionless { 0.0 } else { c.mu_static },
                rolling_friction: lw.rolling.map(|_| c.mu_rolling),
            });
        }
    }
    Ok(out)
}

/// The `peratomtypepair` matrix of `f`, row-major.
pub(crate) fn matrix(n: usize, pairs: &[PairMapping], f: impl Fn(&PairMapping) -> f64) -> String {
    let mut s = format!("{n}");
    for a in 1..=n {
        for b in 1..=n {
            let (i, j) = (a.min(b), a.max(b));
            let v = pairs.iter().find(|p| p.types == (i, j)).map_or(0.0, &f);
            let _ = write!(s, " {v:e}");
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn restitution_mapping_inverts_tsuji_beta() {
        for zeta in [0.0, 0.1, 0.2155, 0.5, 0.9] {
            let e = exported_restitution(zeta).unwrap();
            let beta = e.ln() / (e.ln().powi(2) + std::f64::consts::PI.powi(2)).sqrt();
            assert!((beta + zeta).abs() < 1e-12, "{zeta}: {beta}");
        }
        assert_eq!(exported_restitution(1.0), None);
    }

    #[test]
    fn matrix_is_symmetric_row_major() {
        let p = |i, j, v| PairMapping {
            types: (i, j),
            restitution: v,
            zeta: 0.0,
            exported_restitution: v,
            friction: 0.0,
            rolling_friction: None,
        };
        let pairs = [p(1, 1, 0.1), p(1, 2, 0.2), p(2, 2, 0.3)];
        assert_eq!(
            matrix(2, &pairs, |m| m.restitution),
            "2 1e-1 2e-1 2e-1 3e-1"
        );
    }
}
