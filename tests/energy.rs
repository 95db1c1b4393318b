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

mod common;

use common::*;
use mixdem::contact::PairGeometry;
use mixdem::contact::normal::hertz::contact_time;
use mixdem::contact::pair::effective_young;
use mixdem::math::{Rng, Vec3};
use mixdem::model::*;

const R: f64 = 0.005;
const RHO: f64 = 2500.0;
const L: f64 = 0.1;

/// 1e5 steps of the gas: the largest relative deviation of the kinetic energy, sampled at
/// the steps at which no contact (grain or wall) is active, stays ≤ 1e-3; and collisions
/// happen: at least 300 grain–grain contacts start during the run (counted from the
/// positions, pair by pair), as well as wall contacts. Some contact is active most of the
/// time (a wall contact lasts ≈ 1.3 t_c and each grain meets a wall every ≈ 0.2 s), so only
/// a few % of the steps are contact-free: each tenth of the run must hold ≥ 50 of them, so
/// the bound covers the whole run.
#[test]
fn elastic_gas_in_a_box_conserves_kinetic_energy() {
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
    assert_eq!(n, 100);
    let v_max = g.velocity.iter().map(|v| v.length()).fold(0.0, f64::max);
    let m = sphere_mass(R, RHO);
    let e_star = effective_young(&mat, &mat);
    let pair = PairGeometry {
        r_eff: 0.5 * R,
        m_eff: 0.5 * m,
        i_roll: 0.0,
    };
    let wall = PairGeometry {
        r_eff: R,
        m_eff: m,
        i_roll: 0.0,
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
    let mut sim = rapier_sim(&md, dt);
    let e0 = sim.state.ke_trans();

    let steps = 100_000;
    let mut touching = vec![false; n * n];
    let (mut starts, mut wall_steps, mut samples) = (0usize, 0usize, 0usize);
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
            samples += 1;
            per_tenth[((sim.state.step - 1) as usize * 10 / steps).min(9)] += 1;
            max_dev = max_dev.max((sim.state.ke_trans() - e0).abs() / e0);
        }
    }
    assert!(
        sim.state.ke_rot() == 0.0,
        "frictionless grains spin: {}",
        sim.state.ke_rot()
    );
    // every grain is still in the box
    assert!(
        sim.state
            .x
            .iter()
            .all(|p| p.min_element() > 0.0 && p.max_element() < L),
        "a grain left the box"
    );
    println!(
        "dt = {dt:.3e} s (t_c = {t_c:.3e} s), {steps} steps = {:.3} s: {starts} grain–grain contacts started, \
         {wall_steps} steps with a wall contact, {samples} contact-free samples {per_tenth:?}, max |ΔE|/E0 = {max_dev:.3e}",
        sim.state.time
    );
    assert!(starts >= 300, "only {starts} grain–grain collisions");
    assert!(
        wall_steps > 1000,
        "only {wall_steps} steps with wall contacts"
    );
    assert!(
        per_tenth.iter().all(|&k| k >= 50),
        "contact-free samples per tenth of the run: {per_tenth:?}"
    );
    // the brief's bound: 1e-3 relative over 1e5 steps
    assert!(max_dev <= 1e-3, "max |ΔE|/E0 = {max_dev}");
}
