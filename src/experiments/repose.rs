//! The angle of repose of a heap poured from a funnel onto a plate.
//!
//! A flat-bottomed funnel (a cylinder of radius 5 d with a central orifice of 6 d, its
//! outlet 14 d above the plate) drains `count` grains onto a circular plate of radius 10 d
//! (a triangle-mesh disc). Grains that run off the plate's edge fall to a sink and leave.
//! Once the heap has come to rest its surface is read in radial bins one diameter wide,
//! the highest grain top in each of 8 sectors averaged per bin, and the angle is the
//! slope of a least-squares line through the bins on the flank (from 2 d off the axis to
//! 1 d inside the rim: the apex is rounded by the stream's last grains and the rim by
//! the plate's edge). The plate holds a heap up to 45° (a full cone of 45° holds about
//! 1,200 grains of this size at a packing of 0.6), so a heap of any lower angle sheds its
//! excess over the rim and the flank is set by the grains' friction, not by the count.
//!
//! Grains: d = 5 mm (0.9–1.0 d, seeded, so they do not crystallise), ρ = 2500 kg/m³,
//! E = 5 MPa, ν = 0.3, e = 0.5, μ_d = 0.8 μ_s; Hertz–Mindlin with Mindlin's tangential
//! spring and the elastic-plastic spring-dashpot rolling law (Ai et al. 2011; damping
//! ratio 0.3), the law made for static heaps. The plate and funnel have the grains'
//! coefficients.

use std::sync::Arc;

use crate::geometry::mesh::TriMeshData;
use crate::math::{Rng, Vec3};
use crate::model::*;
use crate::run::BackendKind;

use super::build::{auto_dt, laws, material, model, sim};

/// Grain diameter (m).
pub const D_M: f64 = 0.005;

/// Plate radius (m): 10 d.
pub const PLATE_RADIUS_M: f64 = 10.0 * D_M;

/// Grains poured: enough for a full cone of 45° on the plate.
pub const GRAINS: usize = 1400;

/// A heap at rest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Heap {
    /// The angle of repose (degrees).
    pub angle_deg: f64,
    /// Height of the surface at the axis bin (m).
    pub height_m: f64,
    /// Grains left on the plate.
    pub on_plate: usize,
    /// Kinetic energy per grain at the end (J): how far the heap is from rest.
    pub ke_per_grain_j: f64,
    /// When it was measured (s).
    pub t_s: f64,
}

/// The funnel and plate with `count` grains of static friction `mu_s` and rolling
/// friction `mu_r`.
pub fn repose_model(mu_s: f64, mu_r: f64, count: usize, seed: u64) -> Model {
    let d = D_M;
    let (funnel_r, orifice_r, outlet_z) = (5.0 * d, 3.0 * d, 14.0 * d);
    let mut rng = Rng::new(seed);
    let mut g = GrainSet::default();
    let sp = 1.1 * d;
    let n = (2.0 * (funnel_r - 0.5 * sp) / sp).floor() as i32;
    let mut layer = 0;
    while g.position.len() < count {
        for j in 0..n {
            for i in 0..n {
                let x = -funnel_r + 0.5 * sp + (f64::from(i) + 0.5) * sp;
                let y = -funnel_r + 0.5 * sp + (f64::from(j) + 0.5) * sp;
                if (x * x + y * y).sqrt() > funnel_r - 0.6 * d || g.position.len() == count {
                    continue;
                }
                let jitter = 0.02 * d;
                let p = Vec3::new(
                    x + rng.range(-jitter, jitter),
                    y + rng.range(-jitter, jitter),
                    outlet_z + (f64::from(layer) + 0.5) * sp,
                );
                g.push(0.5 * d * rng.range(0.9, 1.0), 0, 0, p, Vec3::ZERO);
            }
        }
        layer += 1;
    }
    let funnel = Wall {
        dynamics: None,
        removed_at_s: None,
        motion: None,
        name: "funnel".into(),
        material: 0,
        shape: WallShape::Cylinder {
            base: Vec3::new(0.0, 0.0, outlet_z),
            axis: Vec3::Z,
            radius_m: funnel_r,
            height_m: f64::from(layer + 2) * sp,
            bottom: true,
            orifice_radius_m: orifice_r,
            orifice_opens_at_s: 0.0,
            angular_velocity_rad_s: 0.0,
        },
    };
    let plate = Wall {
        dynamics: None,
        removed_at_s: None,
        motion: None,
        name: "plate".into(),
        material: 0,
        shape: WallShape::Mesh {
            mesh: Arc::new(disc(PLATE_RADIUS_M, 64)),
            source: "disc".into(),
        },
    };
    let mut mat = material("grain", 5e6, 0.3, 2500.0, 0.5, mu_s, 0.8 * mu_s);
    mat.mu_rolling = mu_r;
    let mut l = laws(
        NormalLawKind::HertzMindlin,
        TangentialLawKind::Mindlin,
        true,
    );
    l.rolling = RollingLawKind::SpringDashpot { damping: 0.3 };
    let mut m = model(
        vec![mat],
        l,
        g,
        vec![funnel, plate],
        Vec3::new(0.0, 0.0, -9.81),
    );
    // the stream's speed at the plate: a fall from the top of the fill
    m.control.expected_speed_m_s = (2.0 * 9.81 * (outlet_z + f64::from(layer) * sp)).sqrt();
    m
}

/// A disc of radius `r` in the plane z = 0, facing +z, as a fan of `n` triangles.
pub fn disc(r: f64, n: u32) -> TriMeshData {
    let mut vertices = vec![Vec3::ZERO];
    for k in 0..n {
        let a = std::f64::consts::TAU * f64::from(k) / f64::from(n);
        vertices.push(Vec3::new(r * a.cos(), r * a.sin(), 0.0));
    }
    let triangles = (0..n).map(|k| [0, 1 + k, 1 + (k + 1) % n]).collect();
    TriMeshData {
        vertices,
        triangles,
    }
}

/// Kinetic energy per grain (J) below which the heap is taken to be at rest: a grain of
/// the mean mass at 3.5 mm/s.
pub const REST_KE_PER_GRAIN_J: f64 = 1e-9;

/// Pour the heap of [`repose_model`] (`seed`: the fill's jitter and sizes; dt at `safety` of the limit): at least 1 s, then
/// until the grains on the plate are at rest ([`REST_KE_PER_GRAIN_J`], looked at every
/// 0.05 s) or `max_t_s`; the heap is measured where it stops.
pub fn pour(
    mu_s: f64,
    mu_r: f64,
    count: usize,
    seed: u64,
    max_t_s: f64,
    safety: f64,
    b: BackendKind,
) -> Heap {
    let m = repose_model(mu_s, mu_r, count, seed);
    let mut s = sim(&m, b, auto_dt(&m, safety), None, None);
    let sink_z = -2.0 * D_M;
    let mut next_look = 1.0;
    loop {
        for _ in 0..10 {
            s.step();
        }
        s.state.remove_below(sink_z);
        if s.state.time >= next_look {
            next_look += 0.05;
            let heap = measure(&s.state);
            if heap.ke_per_grain_j < REST_KE_PER_GRAIN_J || s.state.time >= max_t_s {
                return heap;
            }
        }
    }
}

/// The heap's surface angle, height and rest (see the module's doc).
pub fn measure(s: &crate::dynamics::GrainState) -> Heap {
    let (d, sectors) = (D_M, 8usize);
    let bins = (PLATE_RADIUS_M / d).round() as usize;
    let mut top = vec![vec![0.0f64; sectors]; bins];
    let (mut on_plate, mut ke) = (0usize, 0.0);
    for i in s.present_grains() {
        let x = s.x[i];
        let r = (x.x * x.x + x.y * x.y).sqrt();
        if x.z < 0.0 || r >= PLATE_RADIUS_M || x.z > 12.0 * d {
            continue;
        }
        on_plate += 1;
        ke += 0.5 * s.mass[i] * s.v[i].length_squared();
        let bin = ((r / d) as usize).min(bins - 1);
        let a = x.y.atan2(x.x) + std::f64::consts::PI;
        let sector = ((a / std::f64::consts::TAU * sectors as f64) as usize).min(sectors - 1);
        top[bin][sector] = top[bin][sector].max(x.z + s.radius[i]);
    }
    let surface: Vec<(f64, f64)> = top
        .iter()
        .enumerate()
        .map(|(k, t)| ((k as f64 + 0.5) * d, t.iter().sum::<f64>() / sectors as f64))
        .collect();
    let flank: Vec<(f64, f64)> = surface
        .iter()
        .copied()
        .filter(|&(r, _)| r > 2.0 * d && r < PLATE_RADIUS_M - d)
        .collect();
    let slope = -least_squares_slope(&flank);
    Heap {
        angle_deg: slope.atan().to_degrees(),
        height_m: surface[0].1,
        on_plate,
        ke_per_grain_j: ke / on_plate.max(1) as f64,
        t_s: s.time,
    }
}

/// The slope of the least-squares line through `points`.
fn least_squares_slope(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (mx, my) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), &(x, y)| (a + x / n, b + y / n));
    let (sxy, sxx) = points.iter().fold((0.0, 0.0), |(a, b), &(x, y)| {
        (a + (x - mx) * (y - my), b + (x - mx) * (x - mx))
    });
    sxy / sxx
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_slope_of_a_line_is_found() {
        let pts: Vec<(f64, f64)> = (0..6).map(|k| (k as f64, 3.0 - 0.5 * k as f64)).collect();
        assert!((least_squares_slope(&pts) + 0.5).abs() < 1e-12);
    }

    #[test]
    fn the_disc_faces_up_and_has_its_area() {
        let m = disc(1.0, 64);
        let mut area = 0.0;
        for t in &m.triangles {
            let [a, b, c] = t.map(|k| m.vertices[k as usize]);
            let n = (b - a).cross(c - a);
            assert!(n.z > 0.0);
            area += 0.5 * n.length();
        }
        // a regular 64-gon inscribed in the unit circle: 32 sin(2π/64)
        let want = 32.0 * (std::f64::consts::TAU / 64.0).sin();
        assert!((area - want).abs() < 1e-12);
    }
}
