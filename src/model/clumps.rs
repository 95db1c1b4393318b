//! Rigid clumps of overlapping spheres: templates (the spheres in the template's own
//! frame, with the union's mass properties) and the clumps of a run.
//!
//! A clump's spheres are ordinary grains for contact detection and the contact laws (each
//! meets grains and walls through the same laws, with its own contact histories); they are
//! marked with their clump ([`GrainSet::clump`](super::GrainSet)) so that no contact is
//! evaluated between spheres of one clump, and they move as one rigid body
//! (`dynamics::clumps`).

use crate::geometry::union_mass::{DEFAULT_REL_TOL, UnionMass, UnionMassError, union_mass};
use crate::math::{Quat, Vec3};

/// The [`GrainSet::clump`](super::GrainSet) of a grain that belongs to no clump.
pub const NO_CLUMP: u32 = u32::MAX;

/// A clump template: rigidly joined spheres in the template's own frame.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ClumpTemplate {
    /// Name used in the scenario.
    pub name: String,
    /// Centre (m, template frame) and radius (m) of each sphere.
    pub spheres: Vec<(Vec3, f64)>,
    /// Mass properties of the union of the spheres per unit density (exact where no two
    /// spheres overlap, else converged to [`DEFAULT_REL_TOL`]).
    pub mass: UnionMass,
}

impl ClumpTemplate {
    /// The template of `spheres`, with the mass properties of their union.
    pub fn new(name: &str, spheres: Vec<(Vec3, f64)>) -> Result<Self, UnionMassError> {
        let mass = union_mass(&spheres, DEFAULT_REL_TOL)?;
        Ok(ClumpTemplate {
            name: name.into(),
            spheres,
            mass,
        })
    }

    /// Each sphere's centre relative to the centre of mass, in the principal frame (m).
    pub fn body_offsets(&self) -> Vec<Vec3> {
        let inv = self.mass.axes.inverse();
        self.spheres
            .iter()
            .map(|(c, _)| inv * (*c - self.mass.centre_m))
            .collect()
    }

    /// Radius of the smallest sphere about the centre of mass holding every sphere (m).
    pub fn bounding_radius(&self) -> f64 {
        self.spheres
            .iter()
            .map(|(c, r)| (*c - self.mass.centre_m).length() + r)
            .fold(0.0, f64::max)
    }

    /// Volume-equivalent diameter (m): the diameter of a sphere of the same volume.
    pub fn equivalent_diameter(&self) -> f64 {
        (6.0 * self.mass.volume_m3 / std::f64::consts::PI).cbrt()
    }

    /// Where each sphere is for a clump with its centre of mass at `centre` and its
    /// template frame turned by `orientation`.
    pub fn placed(&self, centre: Vec3, orientation: Quat) -> impl Iterator<Item = (Vec3, f64)> {
        let c0 = self.mass.centre_m;
        self.spheres
            .iter()
            .map(move |(c, r)| (centre + orientation * (*c - c0), *r))
    }
}

/// Built-in templates, by their centre spacing (the distance between the centres of
/// neighbouring spheres) and sphere radius `r`: the dimer, trimers, tetrahedron and
/// rod. Each is centred on its centre of mass in its own frame.
pub mod builtin {
    use super::Vec3;

    /// Two spheres along x.
    pub fn dimer(r: f64, spacing: f64) -> Vec<(Vec3, f64)> {
        rod(2, r, spacing)
    }

    /// Three spheres along x.
    pub fn linear_trimer(r: f64, spacing: f64) -> Vec<(Vec3, f64)> {
        rod(3, r, spacing)
    }

    /// Three spheres at the corners of an equilateral triangle of side `spacing` in the
    /// xy plane.
    pub fn triangular_trimer(r: f64, spacing: f64) -> Vec<(Vec3, f64)> {
        let rc = spacing / 3f64.sqrt();
        (0..3)
            .map(|k| {
                let a = 2.0 * std::f64::consts::PI * k as f64 / 3.0;
                (Vec3::new(rc * a.cos(), rc * a.sin(), 0.0), r)
            })
            .collect()
    }

    /// Four spheres at the vertices of a regular tetrahedron of edge `spacing`.
    pub fn tetrahedron(r: f64, spacing: f64) -> Vec<(Vec3, f64)> {
        // alternate corners of a cube of side a have edges a√2
        let a = 0.5 * spacing / 2f64.sqrt();
        [
            [1.0, 1.0, 1.0],
            [1.0, -1.0, -1.0],
            [-1.0, 1.0, -1.0],
            [-1.0, -1.0, 1.0],
        ]
        .into_iter()
        .map(|c| (Vec3::from_array(c) * a, r))
        .collect()
    }

    /// `n` spheres along x.
    pub fn rod(n: usize, r: f64, spacing: f64) -> Vec<(Vec3, f64)> {
        let mid = 0.5 * (n as f64 - 1.0);
        (0..n)
            .map(|k| (Vec3::new((k as f64 - mid) * spacing, 0.0, 0.0), r))
            .collect()
    }
}

/// The clumps of a run: each is a contiguous run of grains of one template.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct ClumpSet {
    /// Templates, indexed by `template`.
    pub templates: Vec<ClumpTemplate>,
    /// Template of each clump.
    pub template: Vec<u16>,
    /// The clump's first grain; its spheres are the grains `first..first + n`, in the
    /// template's order.
    pub first: Vec<u32>,
    /// Centre of mass (m).
    pub position: Vec<Vec3>,
    /// Orientation: the rotation from the template's frame to the world.
    pub orientation: Vec<Quat>,
    /// Velocity of the centre of mass (m/s).
    pub velocity: Vec<Vec3>,
    /// Angular velocity (rad/s).
    pub angular_velocity: Vec<Vec3>,
}

impl ClumpSet {
    /// Number of clumps.
    pub fn len(&self) -> usize {
        self.first.len()
    }

    /// True when there are no clumps.
    pub fn is_empty(&self) -> bool {
        self.first.is_empty()
    }

    /// The template of clump `c`.
    pub fn template_of(&self, c: usize) -> &ClumpTemplate {
        &self.templates[self.template[c] as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Neighbouring centres of every built-in are `spacing` apart, and each is centred.
    #[test]
    fn builtins_have_their_spacing() {
        let (r, s) = (0.004, 0.006);
        for (name, spheres, pairs) in [
            ("dimer", builtin::dimer(r, s), 1),
            ("linear trimer", builtin::linear_trimer(r, s), 2),
            ("triangular trimer", builtin::triangular_trimer(r, s), 3),
            ("tetrahedron", builtin::tetrahedron(r, s), 6),
            ("rod", builtin::rod(5, r, s), 4),
        ] {
            let mut at_spacing = 0;
            for i in 0..spheres.len() {
                for j in i + 1..spheres.len() {
                    let d = (spheres[i].0 - spheres[j].0).length();
                    assert!(d >= s * (1.0 - 1e-12), "{name}: centres {d} apart");
                    if (d - s).abs() < 1e-12 {
                        at_spacing += 1;
                    }
                }
            }
            assert_eq!(at_spacing, pairs, "{name}");
            let c: Vec3 = spheres.iter().map(|p| p.0).sum::<Vec3>() / spheres.len() as f64;
            assert!(c.length() < 1e-15, "{name} centred at {c}");
        }
    }

    /// A placed template keeps its spheres' distances to the centre of mass.
    #[test]
    fn placement_is_rigid() {
        let t = ClumpTemplate::new("t", builtin::triangular_trimer(0.004, 0.006)).unwrap();
        let q = Quat::from_axis_angle(Vec3::new(1.0, 2.0, 3.0).normalize(), 0.7);
        let x = Vec3::new(0.1, -0.2, 0.3);
        for ((p, _), (c, _)) in t.placed(x, q).zip(&t.spheres) {
            let want = (*c - t.mass.centre_m).length();
            assert!(((p - x).length() - want).abs() < 1e-15);
        }
        let offsets = t.body_offsets();
        for (o, (c, _)) in offsets.iter().zip(&t.spheres) {
            let back = t.mass.axes * *o + t.mass.centre_m;
            assert!((back - *c).length() < 1e-15);
        }
    }
}
