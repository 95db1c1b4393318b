//! Energy conservation of an elastic gas (validation.md §6): 100 frictionless elastic Hertz
//! spheres in a closed box of six static plane walls, no gravity. Velocity Verlet is
//! symplectic: the energy error of each collision is bounded (8.2e-5 of the pair's energy at
//! t_c/dt = 50 for Hertz, §6) and does not accumulate systematically, so the total
//! kinetic energy measured between collisions stays at its initial value.
//!
//! Grains: R = 5 mm, E = 1e7 Pa, ν = 0.25, ρ = 2500 kg/m³, e = 1 (no damping), μ = 0; the
//! walls are of the same material. Box 0.1 m (volume fraction 5%, mean free path
//! ≈ R/(3√2 φ) ≈ 2.4 cm), grains on a 5 × 5 × 4 lattice with velocity components uniform in
//! [−0.5, 0.5] m/s (seeded). dt = t_c/50 of the fastest possible impact (the elastic Hertz
//! t_c = 2.8683 (m*²/(R* E*² v))^{1/5} at twice the largest grain speed for grain pairs,
//! and at the largest speed for a wall): dt ≈ 2e-5 s, 1e5 steps ≈ 2 s.

use crate::contact::PairGeometry;
use crate::contact::normal::hertz::contact_time;
use crate::contact::pair::effective_young;
use crate::math::{Rng, Vec3};
use crate::model::*;
use crate::run::BackendKind;

use super::build::*;

const R: f64 = 0.005;
const RHO: f64 = 2500.0;
const L: f64 = 0.1;

/// What a run of the gas measured.
#[derive(Clone, Debug, PartialEq)]
pub struct GasRun {
    /// Largest |KE − KE₀| / KE₀ at the steps with no active contact.
    pub max_dev: f64,
    /// Grain–grain contacts that started (from the positions, pair by pair).
    pub starts: usize,
    /// Steps with a wall contact.
    pub wall_steps: usize,
    /// Contact-free steps (the samples of `max_dev`) in each tenth of the run.
    pub per_tenth: [usize; 10],
    /// Rotational energy at the end (J): zero for frictionless grains.
    pub ke_rot: f64,
    /// Every grain still inside the box.
    pub in_box: bool,
    /// Time step and the contact time it was taken from (s).
    pub dt: f64,
    /// The shortest contact time (s).
    pub t_c: f64,
}

/// Run the gas for `steps` steps on `backend`.
pub fn elastic_gas(steps: usize, backend: BackendKind) -> GasRun {
    let mat = material("glass", 1e7, 0.25, RHO, 1.0, 0.0, 0.0);
    let mut rng = Rng::new(20240601);
    let mut g = GrainSet::default();
    let (nx, ny, nz) = (5, 5, 4);
    for i in 0..nx {
        for j in 0..ny {
            for k in 0..nz {
                let x = Vec3::new(
                    (i as f64 + 0.5) * L / nx as f64,
                    (j as f64 + 0.5) * L / ny as f64,
                    (k as f64 + 0.5) * L / nz as f64,
                );
                let v = Vec3::new(
                    rng.range(-0.5, 0.5),
                    rng.range(-0.5, 0.5),
                    rng.range(-0.5, 0.5),
                );
                g.push(R, 0, 0, x, v);
            }
        }
    }
    let n = g.len();
    let v_max = g.velocity.iter().map(|v| v.length()).fold(0.0, f64::max);
    let m = sphere_mass(R, RHO);
    let e_star = effective_young(&mat, &mat);
    let pair = PairGeometry {
        r_eff: 0.5 * R,
        m_eff: 0.5 * m,
        i_roll: 0.0,
        radii: (R, R),
    };
    let wall = PairGeometry {
        r_eff: R,
        m_eff: m,
        i_roll: 0.0,
        radii: (R, f64::INFINITY),
    };
    let t_c = contact_time(e_star, &pair, 2.0 * v_max).min(contact_time(e_star, &wall, v_max));
    let dt = t_c / 50.0;

    let walls = vec![
        plane(Vec3::ZERO, Vec3::X, 0),
        plane(Vec3::ZERO, Vec3::Y, 0),
        plane(Vec3::ZERO, Vec3::Z, 0),
        plane(Vec3::splat(L), -Vec3::X, 0),
        plane(Vec3::splat(L), -Vec3::Y, 0),
        plane(Vec3::splat(L), -Vec3::Z, 0),
    ];
    let l = laws(NormalLawKind::Hertz, TangentialLawKind::None, true);
    let md = model(vec![mat], l, g, walls, Vec3::ZERO);
    let mut sim = sim(&md, backend, dt, Some(1), None);
    let e0 = sim.state.ke_trans();

    let mut touching = vec![false; n * n];
    let (mut starts, mut wall_steps) = (0usize, 0usize);
    let mut per_tenth = [0usize; 10];
    let mut max_dev = 0.0f64;
    for _ in 0..steps {
        sim.step();
        // grain–grain contacts that start in this step, from the positions
        let x = &sim.state.x;
        for i in 0..n {
            for j in i + 1..n {
                let now = (x[j] - x[i]).length_squared() < 4.0 * R * R;
                if now && !touching[i * n + j] {
                    starts += 1;
                }
                touching[i * n + j] = now;
            }
        }
        let st = sim.stats();
        wall_steps += (st.wall_contacts > 0) as usize;
        if st.grain_contacts + st.wall_contacts == 0 {
            per_tenth[((sim.state.step - 1) as usize * 10 / steps).min(9)] += 1;
            max_dev = max_dev.max((sim.state.ke_trans() - e0).abs() / e0);
        }
    }
    GasRun {
        max_dev,
        starts,
        wall_steps,
        per_tenth,
        ke_rot: sim.state.ke_rot(),
        in_box: sim
            .state
            .x
            .iter()
            .all(|p| p.min_element() > 0.0 && p.max_element() < L),
        dt,
        t_c,
    }
}
