//! Helpers shared by the physics tests: small models built in code.
#![allow(dead_code)]

use mixdem::backend::rapier::RapierBackend;
use mixdem::math::Vec3;
use mixdem::model::*;
use mixdem::run::Simulation;

/// A material with the given elastic constants and contact coefficients.
pub fn material(name: &str, young: f64, poisson: f64, density: f64, e: f64, mu_s: f64, mu_d: f64) -> Material {
    Material {
        name: name.into(),
        young_pa: young,
        poisson,
        density_kg_m3: density,
        restitution: e,
        mu_static: mu_s,
        mu_dynamic: mu_d,
        mu_rolling: 0.0,
    }
}

/// Contact laws with the given normal and tangential laws, slip-speed friction.
pub fn laws(normal: NormalLawKind, tangential: TangentialLawKind, clamp: bool) -> ContactLaws {
    ContactLaws {
        normal,
        tangential,
        friction: FrictionMode::SlipSpeed { epsilon_m_s: 1e-4 },
        rolling: RollingLawKind::None,
        clamp_attractive: clamp,
    }
}

/// A model with the given materials (pair coefficients mixed as min e, mean μ), laws,
/// grains and walls, and gravity.
pub fn model(materials: Vec<Material>, laws: ContactLaws, grains: GrainSet, walls: Vec<Wall>, gravity: Vec3) -> Model {
    let n = materials.len();
    let mut pairs = Vec::new();
    for a in &materials {
        for b in &materials {
            pairs.push(PairCoefficients {
                restitution: a.restitution.min(b.restitution),
                mu_static: 0.5 * (a.mu_static + b.mu_static),
                mu_dynamic: 0.5 * (a.mu_dynamic + b.mu_dynamic),
                mu_rolling: 0.5 * (a.mu_rolling + b.mu_rolling),
            });
        }
    }
    assert_eq!(pairs.len(), n * n);
    Model {
        name: "test".into(),
        gravity,
        materials,
        pairs,
        laws,
        species: vec![Species { name: "default".into() }],
        grains,
        walls,
        control: RunControl {
            duration_s: 1.0,
            settle_s: 0.0,
            dt: TimeStepChoice::Auto { safety: 0.2 },
            expected_speed_m_s: 1.0,
            output_interval_s: 0.1,
            write_particles: false,
            seed: 1,
        },
    }
}

/// A plane wall of material `material`.
pub fn plane(point: Vec3, normal: Vec3, material: u16) -> Wall {
    Wall { name: "plane".into(), material, shape: WallShape::Plane { point, normal } }
}

/// A Rapier-backed simulation of the model at time step dt.
pub fn rapier_sim(m: &Model, dt: f64) -> Simulation {
    Simulation::new(m, Box::new(RapierBackend::new(m)), dt)
}

/// Mass of a sphere.
pub fn sphere_mass(r: f64, rho: f64) -> f64 {
    rho * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3)
}
