//! A floor made of two coplanar triangles behaves like the analytic plane z = 0: a grain
//! rolling across their shared edge, and a grain resting on the shared edge or vertex,
//! give the same motion and forces as on the plane (one contact, not two, on shared
//! features; see `geometry::mesh_contact`).
//!
//! Grain: R = 5 mm, E = 1e7 Pa, ν = 0.25, ρ = 2500 kg/m³, on a rigid floor; Hertz–Mindlin
//! with Mindlin tangential stiffness, e = 0.5, μ = 0.5. Resting overlap δ_eq = 5.5 µm.
//! Contact half-periods at rest: normal π/√(S_n/m) ≈ 1.9 ms, tangential with free rotation
//! π/√(3.5 k_t/m) ≈ 1.1 ms; dt = 1.1 ms/100 (computed in `time_step`).

mod common;

use std::sync::Arc;

use common::*;
use mixdem::geometry::mesh::TriMeshData;
use mixdem::math::Vec3;
use mixdem::model::*;
use mixdem::run::Simulation;

const G: f64 = 9.81;
const R: f64 = 0.005;
const RHO: f64 = 2500.0;
const YOUNG: f64 = 1e7;
const NU: f64 = 0.25;

fn e_star() -> f64 {
    YOUNG / (1.0 - NU * NU)
}

fn overlap_eq() -> f64 {
    (3.0 * sphere_mass(R, RHO) * G / (4.0 * e_star() * R.sqrt())).powf(2.0 / 3.0)
}

fn time_step() -> f64 {
    let m = sphere_mass(R, RHO);
    let a = (R * overlap_eq()).sqrt();
    let g_star = YOUNG / (2.0 * (1.0 + NU)) / (2.0 - NU);
    let w = (2.0 * e_star() * a / m)
        .sqrt()
        .max((3.5 * 8.0 * g_star * a / m).sqrt());
    std::f64::consts::PI / w / 100.0
}

fn mesh(vertices: &[[f64; 2]], triangles: &[[u32; 3]]) -> Arc<TriMeshData> {
    let m = TriMeshData {
        vertices: vertices
            .iter()
            .map(|v| Vec3::new(v[0], v[1], 0.0))
            .collect(),
        triangles: triangles.to_vec(),
    };
    // counter-clockwise seen from above (+z): the grains' side
    for t in &m.triangles {
        let [a, b, c] = t.map(|i| m.vertices[i as usize]);
        assert!((b - a).cross(c - a).z > 0.0, "triangle {t:?} is clockwise");
    }
    Arc::new(m)
}

/// The square [-0.5, 0.5]² split along the diagonal y = x: triangles 0 (below it) and 1.
fn diagonal_square() -> Arc<TriMeshData> {
    mesh(
        &[[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]],
        &[[0, 1, 2], [0, 2, 3]],
    )
}

/// A rhombus whose two triangles share the edge x = 0, |y| ≤ 0.5: triangle 0 is x < 0.
fn rhombus_x0() -> Arc<TriMeshData> {
    mesh(
        &[[0.0, -0.5], [0.0, 0.5], [-0.5, 0.0], [0.5, 0.0]],
        &[[0, 1, 2], [0, 3, 1]],
    )
}

/// The square split along both diagonals: four triangles around the vertex (0, 0).
fn fan_square() -> Arc<TriMeshData> {
    mesh(
        &[
            [0.0, 0.0],
            [-0.5, -0.5],
            [0.5, -0.5],
            [0.5, 0.5],
            [-0.5, 0.5],
        ],
        &[[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 1]],
    )
}

/// A one-grain run on either the plane z = 0 or the given mesh floor.
fn sim_on(floor: Option<Arc<TriMeshData>>, x: Vec3, v: Vec3, w: Vec3, gravity: Vec3) -> Simulation {
    let grain = material("glass", YOUNG, NU, RHO, 0.5, 0.5, 0.5);
    let rigid = material("floor", 1e30, 0.3, 1.0, 0.5, 0.5, 0.5);
    let mut g = GrainSet::default();
    g.push(R, 0, 0, x, v);
    g.angular_velocity[0] = w;
    let wall = match floor {
        None => plane(Vec3::ZERO, Vec3::Z, 1),
        Some(mesh) => Wall {
            dynamics: None,
            removed_at_s: None,
            motion: None,
            name: "mesh".into(),
            material: 1,
            shape: WallShape::Mesh {
                mesh,
                source: "in code".into(),
            },
        },
    };
    let l = laws(
        NormalLawKind::HertzMindlin,
        TangentialLawKind::Mindlin,
        true,
    );
    let md = model(vec![grain, rigid], l, g, vec![wall], gravity);
    rapier_sim(&md, time_step())
}

/// Which triangle of a mesh floor (wall 0) carries grain 0's contact now.
fn contact_triangle(sim: &Simulation, n_tri: u32) -> Option<u32> {
    let features = sim.backend.wall_features(0);
    (0..n_tri).find(|&t| features.contains(&(0, t)))
}

#[derive(Debug)]
struct Comparison {
    /// max |x_mesh − x_plane| over the run (m), all components.
    dx: f64,
    /// max |f_mesh − f_plane| / (m g) over the run.
    df: f64,
    /// Triangles that carried the contact, in order of first use.
    triangles: Vec<u32>,
}

/// Step a mesh run and a plane run from the same start for `steps` steps, side by side.
fn compare(
    floor: Arc<TriMeshData>,
    x: Vec3,
    v: Vec3,
    w: Vec3,
    gravity: Vec3,
    steps: usize,
) -> (Comparison, Simulation) {
    let n_tri = floor.triangles.len() as u32;
    let mut on_mesh = sim_on(Some(floor), x, v, w, gravity);
    let mut on_plane = sim_on(None, x, v, w, gravity);
    let weight = sphere_mass(R, RHO) * G;
    let mut c = Comparison {
        dx: 0.0,
        df: 0.0,
        triangles: Vec::new(),
    };
    for _ in 0..steps {
        on_mesh.step();
        on_plane.step();
        assert_eq!(
            on_mesh.stats().wall_contacts,
            1,
            "t = {}: mesh contacts",
            on_mesh.state.time
        );
        assert_eq!(
            on_plane.stats().wall_contacts,
            1,
            "t = {}: plane contacts",
            on_plane.state.time
        );
        let d = on_mesh.state.x[0] - on_plane.state.x[0];
        c.dx = c.dx.max(d.abs().max_element());
        c.df =
            c.df.max((on_mesh.state.f[0] - on_plane.state.f[0]).length() / weight);
        let t = contact_triangle(&on_mesh, n_tri).expect("a mesh contact");
        if !c.triangles.contains(&t) {
            c.triangles.push(t);
        }
    }
    (c, on_mesh)
}

/// Rolling at v_x = 0.5 m/s with ω_y = v_x/(R − δ) (rolling without slip about the
/// contact point, lever arm R − δ) across the shared edge of (a) the diagonal split of the
/// square, path y = 0.05, crossing the diagonal at x = 0.05 at 45°, and (b) two triangles
/// sharing the edge x = 0, path y = 0.01, crossing it at right angles. Against the same run
/// on the plane: positions within 1e-6 m and the contact force within 1% of the weight at
/// every step (the brief's tolerances; the geometry of a face contact is the plane's
/// exactly, so only the change of contact key at the edge, which restarts the tangential
/// spring, could make a difference; here nothing loads the spring, ξ ≈ 0, and the measured
/// difference is at rounding level — the incline variant below loads it). The crossing is
/// asserted: the contact moves from one
/// triangle to the other and the centre ends on the other side of the edge. (Triangle 0
/// of the diagonal split is the one below y = x; the path starts above it.)
#[test]
fn rolling_across_the_shared_edge_matches_the_plane() {
    let d = overlap_eq();
    let v = 0.5;
    let start_z = R - d;
    // (name, floor, path y, signed side of the edge, triangles from start to end)
    for (name, floor, y, side, tris) in [
        (
            "diagonal",
            diagonal_square(),
            0.05,
            (|p: Vec3| p.x - p.y) as fn(Vec3) -> f64,
            [1, 0],
        ),
        ("x = 0 edge", rhombus_x0(), 0.01, |p: Vec3| p.x, [0, 1]),
    ] {
        let x0 = Vec3::new(-0.05, y, start_z);
        let steps = (0.25 / time_step()) as usize; // 12.5 cm of rolling
        let (c, sim) = compare(
            floor,
            x0,
            Vec3::new(v, 0.0, 0.0),
            Vec3::new(0.0, v / (R - d), 0.0),
            Vec3::new(0.0, 0.0, -G),
            steps,
        );
        println!(
            "{name}: max |Δx| = {:.3e} m, max |ΔF|/mg = {:.3e}, triangles {:?}, end x = {:.4}",
            c.dx, c.df, c.triangles, sim.state.x[0].x
        );
        assert!(
            side(x0) < 0.0 && side(sim.state.x[0]) > 0.0,
            "{name}: did not cross the edge"
        );
        assert_eq!(
            c.triangles, tris,
            "{name}: the contact should move from one triangle to the other"
        );
        assert!(c.dx < 1e-6, "{name}: max |Δx| = {} m", c.dx);
        assert!(c.df < 0.01, "{name}: max |ΔF|/mg = {}", c.df);
    }
}

/// The same comparison under tilted gravity (θ = 20°, μ = 0.5 > tan θ/3.5): the grain
/// rolls down across the x = 0 edge with a static friction force (2/7) m g sin θ held by
/// the tangential spring. Starts at rest at the equilibrium overlap of the tilted load.
/// Same tolerances as the horizontal case.
///
/// Regression test for a lost mesh contact history: contacts were keyed by triangle only,
/// so when the touching point moved onto the neighbouring coplanar triangle the tangential
/// spring restarted at ξ = 0 and the static friction force dropped to 0 for a step
/// (max |ΔF|/mg was 0.098 = (2/7) sin θ). A new mesh contact now inherits the history of
/// the same grain's contact with an adjacent triangle.
#[test]
fn rolling_down_an_incline_across_the_shared_edge_matches_the_plane() {
    let theta = 20f64.to_radians();
    let gravity = G * Vec3::new(theta.sin(), 0.0, -theta.cos());
    let d = overlap_eq() * theta.cos().powf(2.0 / 3.0);
    // from rest at x = −2 cm, a = (5/7) g sin θ = 2.4 m/s²: crosses x = 0 after 0.13 s
    let x0 = Vec3::new(-0.02, 0.01, R - d);
    let steps = (0.2 / time_step()) as usize;
    let (c, sim) = compare(rhombus_x0(), x0, Vec3::ZERO, Vec3::ZERO, gravity, steps);
    println!(
        "incline: max |Δx| = {:.3e} m, max |ΔF|/mg = {:.3e}, triangles {:?}, end x = {:.4}",
        c.dx, c.df, c.triangles, sim.state.x[0].x
    );
    assert!(sim.state.x[0].x > 0.0, "did not cross the edge");
    assert_eq!(c.triangles, vec![0, 1]);
    assert!(c.dx < 1e-6, "max |Δx| = {} m", c.dx);
    assert!(c.df < 0.01, "max |ΔF|/mg = {}", c.df);
}

/// A grain released at rest touching the floor (overlap 0) exactly over a shared edge or a
/// shared vertex settles (e = 0.5 damping, 0.15 s ≫ the 3 ms e-folding time of the normal
/// oscillation) to the same overlap as on the plane, to 1e-9 relative, with one contact at
/// every step. A double contact would carry half the load each and settle at
/// 2^{−2/3} δ_eq, 37% less. The plane's overlap is δ_eq = (3mg/(4E*√R))^{2/3} to 1e-6
/// (what is left of the damped oscillation after 0.15 s is far below that).
#[test]
fn resting_on_a_shared_edge_or_vertex_matches_the_plane() {
    let steps = (0.15 / time_step()) as usize;
    let settle = |floor: Option<Arc<TriMeshData>>, x: f64, y: f64| {
        let mut sim = sim_on(
            floor,
            Vec3::new(x, y, R),
            Vec3::ZERO,
            Vec3::ZERO,
            Vec3::new(0.0, 0.0, -G),
        );
        for _ in 0..steps {
            sim.step();
            if sim.state.time > 1e-3 {
                assert_eq!(
                    sim.stats().wall_contacts,
                    1,
                    "at ({x}, {y}), t = {}",
                    sim.state.time
                );
            }
        }
        R - sim.state.x[0].z
    };
    let plane_overlap = settle(None, 0.1, 0.1);
    let d_eq = overlap_eq();
    println!("plane: δ = {plane_overlap:.9e} m, δ_eq = {d_eq:.9e} m");
    assert!(
        (plane_overlap - d_eq).abs() < 1e-6 * d_eq,
        "plane δ = {plane_overlap} vs {d_eq}"
    );
    for (name, floor, x, y) in [
        ("diagonal edge", diagonal_square(), 0.1, 0.1),
        ("diagonal edge", diagonal_square(), -0.3, -0.3),
        ("diagonal corner vertex", diagonal_square(), 0.5, 0.5),
        ("diagonal corner vertex", diagonal_square(), -0.5, -0.5),
        ("x = 0 edge", rhombus_x0(), 0.0, 0.2),
        ("x = 0 edge end vertex", rhombus_x0(), 0.0, 0.5),
        ("centre of a 4-triangle fan", fan_square(), 0.0, 0.0),
        ("fan diagonal", fan_square(), 0.2, 0.2),
    ] {
        let got = settle(Some(floor), x, y);
        let r = (got - plane_overlap).abs() / plane_overlap;
        println!("{name} ({x}, {y}): δ = {got:.9e} m, rel. diff {r:.1e}");
        assert!(
            r <= 1e-9,
            "{name} at ({x}, {y}): δ = {got} vs plane {plane_overlap}"
        );
    }
}
