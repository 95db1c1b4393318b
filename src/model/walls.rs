//! Walls: analytic surfaces and triangle meshes.

use std::sync::Arc;

use crate::geometry::mesh::TriMeshData;
use crate::math::Vec3;
use crate::model::Motion;

/// The shape of a wall.
#[derive(Clone, Debug, serde::Serialize)]
pub enum WallShape {
    /// Infinite plane through `point`; grains live on the side `normal` points to.
    Plane {
        /// A point of the plane (m).
        point: Vec3,
        /// Unit normal pointing into the grains' side.
        normal: Vec3,
    },
    /// Finite cylinder, grains inside; its axis runs from `base` along `axis` for `height`.
    /// With `bottom`, a flat bottom at `base` with a central circular orifice of
    /// `orifice_radius_m` (0 = closed).
    Cylinder {
        /// Centre of the bottom end (m).
        base: Vec3,
        /// Unit axis direction (from the bottom up).
        axis: Vec3,
        /// Inner radius (m).
        radius_m: f64,
        /// Height (m).
        height_m: f64,
        /// Whether there is a flat bottom at `base`.
        bottom: bool,
        /// Orifice radius in the bottom (m), 0 for a closed bottom.
        orifice_radius_m: f64,
        /// Until this time (s) the orifice is shut (the bottom is a full disc): a silo
        /// filled with its gate closed. 0: open from the start.
        orifice_opens_at_s: f64,
        /// Rotation about its own axis (rad/s), right-handed about `axis`.
        angular_velocity_rad_s: f64,
    },
    /// Static triangle mesh (already scaled and placed in world coordinates).
    Mesh {
        /// The triangles.
        #[serde(skip)]
        mesh: Arc<TriMeshData>,
        /// Where it was read from.
        source: String,
    },
}

/// A wall of the scene.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Wall {
    /// Name used in outputs.
    pub name: String,
    /// Material id.
    pub material: u16,
    /// Shape.
    pub shape: WallShape,
    /// Time at which the wall is taken away (s): a gate, e.g. the plate under a silo's
    /// orifice. None: the wall stays for the whole run.
    pub removed_at_s: Option<f64>,
    /// Prescribed motion; None: the wall stays where it is (a cylinder's own
    /// `angular_velocity_rad_s` turns it in place).
    pub motion: Option<super::Motion>,
    /// Moved by the grains, gravity and a joint instead (a body): None for a wall that
    /// stays or moves as prescribed.
    #[serde(skip)]
    pub dynamics: Option<Box<super::Dynamics>>,
}

impl Wall {
    /// Whether the wall moves: a prescribed motion or a body's.
    pub fn moves(&self) -> bool {
        self.motion.is_some() || self.dynamics.is_some()
    }

    /// The wall's angular velocity at `t` (rad/s): its motion's and a cylinder's own spin
    /// (carried round by the motion). The engine's `EngineWall::spin` is the same, from the
    /// pose it has already computed for the step.
    pub fn angular_velocity(&self, t: f64) -> Vec3 {
        let own = match self.shape {
            WallShape::Cylinder {
                axis,
                angular_velocity_rad_s,
                ..
            } => axis * angular_velocity_rad_s,
            _ => Vec3::ZERO,
        };
        match self.motion {
            Some(m) => m.pose(t).dir_to_world(own) + m.angular_velocity(t),
            None => own,
        }
    }

    /// The fixed point the wall's torque is taken about (m): its rotation's point, else a
    /// cylinder's base, else the origin; a body's hinge point, else its centre of mass at
    /// the start.
    pub fn reference_point(&self) -> Vec3 {
        if let Some(d) = &self.dynamics {
            return match d.joint {
                super::JointSpec::Revolute { point_m, .. } => point_m,
                _ => d.mass.com_m,
            };
        }
        match (&self.motion, &self.shape) {
            (Some(Motion::Rotation { point, .. }), _) => *point,
            (_, WallShape::Cylinder { base, .. }) => *base,
            _ => Vec3::ZERO,
        }
    }

    /// The axis (unit) the wall's torque is reported about: its rotation's axis, else a
    /// cylinder's axis, or a body's hinge axis; None otherwise.
    pub fn torque_axis(&self) -> Option<Vec3> {
        if let Some(d) = &self.dynamics {
            return match d.joint {
                super::JointSpec::Revolute { axis, .. } => Some(axis.normalize()),
                _ => None,
            };
        }
        match (&self.motion, &self.shape) {
            (Some(Motion::Rotation { axis, .. }), _) => Some(*axis),
            (_, WallShape::Cylinder { axis, .. }) => Some(*axis),
            _ => None,
        }
    }

    /// Farthest distance (m) of the wall's shape from its rotation's axis (0 without a
    /// rotation; infinite for a plane, which only translates or oscillates).
    pub fn motion_reach(&self) -> f64 {
        let Some(motion) = self.motion else {
            return 0.0;
        };
        match &self.shape {
            WallShape::Mesh { mesh, .. } => mesh
                .vertices
                .iter()
                .map(|v| motion.axis_distance(*v))
                .fold(0.0, f64::max),
            WallShape::Cylinder {
                base,
                axis,
                radius_m,
                height_m,
                ..
            } => {
                let top = *base + *height_m * *axis;
                motion.axis_distance(*base).max(motion.axis_distance(top)) + radius_m
            }
            WallShape::Plane { .. } => f64::INFINITY,
        }
    }

    /// The fastest a point of the wall's surface moves (m/s): its motion, and a
    /// cylinder's own spin.
    pub fn max_surface_speed(&self) -> f64 {
        let own = match self.shape {
            WallShape::Cylinder {
                radius_m,
                angular_velocity_rad_s,
                ..
            } => angular_velocity_rad_s.abs() * radius_m,
            _ => 0.0,
        };
        let moving = self
            .motion
            .map_or(0.0, |m| m.max_speed(self.motion_reach()));
        own + moving
    }
}
