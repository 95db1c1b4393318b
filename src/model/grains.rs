//! The grains of a run: one struct of arrays, indexed by grain id.

use crate::math::Vec3;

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
    }
}
