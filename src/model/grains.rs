//! The grains of a run: one struct of arrays, indexed by grain id.

use super::clumps::{ClumpSet, NO_CLUMP};
use crate::math::{Quat, Vec3};

/// A species label (for mixing measures and colouring).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Species {
    /// Name used in the scenario.
    pub name: String,
}

/// Initial state of every grain, struct-of-arrays.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct GrainSet {
    /// Radius (m).
    pub radius: Vec<f64>,
    /// Material id.
    pub material: Vec<u16>,
    /// Species id.
    pub species: Vec<u16>,
    /// Centre position (m).
    pub position: Vec<Vec3>,
    /// Velocity (m/s).
    pub velocity: Vec<Vec3>,
    /// Angular velocity (rad/s).
    pub angular_velocity: Vec<Vec3>,
    /// Rotation held fixed (ω stays at its initial value), e.g. for a block-like test grain.
    pub rotation_locked: Vec<bool>,
    /// The clump each grain belongs to ([`NO_CLUMP`] for a free sphere).
    pub clump: Vec<u32>,
    /// The clumps: their templates and initial rigid-body state.
    pub clumps: ClumpSet,
}

impl GrainSet {
    /// Number of grains.
    pub fn len(&self) -> usize {
        self.radius.len()
    }

    /// True when there are no grains.
    pub fn is_empty(&self) -> bool {
        self.radius.is_empty()
    }

    /// Mean diameter of the particles (m): free spheres' diameters and clumps'
    /// volume-equivalent diameters (0 without grains).
    pub fn mean_particle_diameter(&self) -> f64 {
        let free: Vec<f64> = (0..self.len())
            .filter(|&i| self.clump.get(i).is_none_or(|&c| c == NO_CLUMP))
            .map(|i| 2.0 * self.radius[i])
            .collect();
        let cl = &self.clumps;
        let n = free.len() + cl.len();
        if n == 0 {
            return 0.0;
        }
        let clumps: f64 = (0..cl.len())
            .map(|c| cl.template_of(c).equivalent_diameter())
            .sum();
        (free.iter().sum::<f64>() + clumps) / n as f64
    }

    /// "N grains", with the clumps they make where there are any, for messages.
    pub fn describe(&self) -> String {
        match self.clumps.len() {
            0 => format!("{} grains", self.len()),
            c => format!("{} grains ({c} clumps)", self.len()),
        }
    }

    /// Append one grain.
    pub fn push(
        &mut self,
        radius: f64,
        material: u16,
        species: u16,
        position: Vec3,
        velocity: Vec3,
    ) {
        self.radius.push(radius);
        self.material.push(material);
        self.species.push(species);
        self.position.push(position);
        self.velocity.push(velocity);
        self.angular_velocity.push(Vec3::ZERO);
        self.rotation_locked.push(false);
        self.clump.push(NO_CLUMP);
    }

    /// Append a clump of template `template` (an index into `clumps.templates`) with its
    /// centre of mass at `centre`, turned by `orientation`, moving with `velocity` and
    /// `spin`: its spheres become grains, each with the rigid body's velocity at its centre.
    #[allow(clippy::too_many_arguments)]
    pub fn push_clump(
        &mut self,
        template: u16,
        material: u16,
        species: u16,
        centre: Vec3,
        orientation: Quat,
        velocity: Vec3,
        spin: Vec3,
    ) {
        let c = self.clumps.len() as u32;
        let first = self.len() as u32;
        let t = &self.clumps.templates[template as usize];
        let placed: Vec<(Vec3, f64)> = t.placed(centre, orientation).collect();
        for (p, r) in placed {
            self.push(r, material, species, p, velocity + spin.cross(p - centre));
            let k = self.len() - 1;
            self.angular_velocity[k] = spin;
            self.clump[k] = c;
        }
        let cl = &mut self.clumps;
        cl.template.push(template);
        cl.first.push(first);
        cl.position.push(centre);
        cl.orientation.push(orientation);
        cl.velocity.push(velocity);
        cl.angular_velocity.push(spin);
    }
}
