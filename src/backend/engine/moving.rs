//! Moving walls in the engine. A wall keeps its shape in its own frame (where the
//! scenario gave it, at t = 0); each evaluation maps the grain into that frame with the
//! wall's pose at the positions' time, finds the contact there (the same analytic and
//! mesh code as for a fixed wall, the same triangle ids, so a contact's tangential
//! history follows it across triangles as on a fixed mesh), and maps the normal back.
//! The wall's velocity at the contact point enters the relative velocity.
//!
//! The lists of near walls stay valid while no grain has moved half the skin and no wall
//! has moved half the skin: [`Moving::moved`] bounds the second (a rotation's angle
//! times the farthest reach of the wall's shape from the axis).

use crate::math::Vec3;
use crate::model::{Motion, Pose, Wall, WallShape};

/// A wall's motion as the engine uses it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Moving {
    /// The motion.
    pub motion: Motion,
    /// Farthest distance (m) of the wall's shape from a rotation's axis.
    pub reach: f64,
    /// A cylinder turning about its own axis: its surface stays where it is, only its
    /// velocity is felt (no change of frame, no rebuilds).
    pub in_place: bool,
}

impl Moving {
    /// The engine's view of `wall`'s motion, if it moves.
    pub fn of(wall: &Wall) -> Option<Moving> {
        let motion = wall.motion?;
        let reach = wall.motion_reach();
        let in_place = match (&wall.shape, motion) {
            (WallShape::Cylinder { base, axis: a, .. }, Motion::Rotation { axis, .. }) => {
                a.cross(axis).length() < 1e-12 && motion.axis_distance(*base) < 1e-12
            }
            _ => false,
        };
        Some(Moving {
            motion,
            reach,
            in_place,
        })
    }

    /// The frame the wall's shape is evaluated in at `t`.
    #[inline]
    pub fn pose(&self, t: f64) -> Pose {
        if self.in_place {
            Pose::IDENTITY
        } else {
            self.motion.pose(t)
        }
    }

    /// A bound on how far the wall's surface has moved between `t0` and `t1` (m).
    pub fn moved(&self, t0: f64, t1: f64) -> f64 {
        if self.in_place {
            0.0
        } else {
            self.motion.moved(t0, t1, self.reach)
        }
    }

    /// The fastest a point of the wall moves (m/s).
    pub fn max_speed(&self) -> f64 {
        self.motion.max_speed(self.reach)
    }
}

/// A body's kinematics as the engine uses them, set before each step by the caller that
/// moves the body (`run::bodies`): its pose at the positions' time, its velocity and
/// spin there, and a bound on how far its surface has travelled, for the lists.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Driven {
    /// The frame the wall's shape is evaluated in.
    pub pose: Pose,
    /// Its centre of mass (m).
    pub com: Vec3,
    /// The centre of mass's velocity (m/s).
    pub velocity: Vec3,
    /// Angular velocity (rad/s).
    pub spin: Vec3,
    /// Farthest distance of the wall's shape from its centre of mass (m).
    reach: f64,
    /// A bound on the distance any point of the surface has travelled since the start
    /// (m): the sum over steps of the centre's move plus the turn times `reach`.
    travel: f64,
    /// `travel` at the last rebuild of the lists.
    pub(super) ref_travel: f64,
}

impl Driven {
    /// A body at its start: identity pose, centre `com`, the shape's farthest point from
    /// it at `reach`.
    pub fn start(com: Vec3, reach: f64, velocity: Vec3, spin: Vec3) -> Self {
        Driven {
            pose: Pose::IDENTITY,
            com,
            velocity,
            spin,
            reach,
            travel: 0.0,
            ref_travel: 0.0,
        }
    }

    /// Move to `pose` with centre `com`, velocity and spin; the travel bound grows by
    /// the centre's move plus the turn's angle times the reach.
    pub fn place(&mut self, pose: Pose, com: Vec3, velocity: Vec3, spin: Vec3) {
        let turn = (pose.rot * self.pose.rot.inverse()).to_axis_angle().1;
        let angle = if turn > std::f64::consts::PI {
            std::f64::consts::TAU - turn
        } else {
            turn
        };
        self.travel += (com - self.com).length() + angle * self.reach;
        *self = Driven {
            pose,
            com,
            velocity,
            spin,
            ..*self
        };
    }

    /// The travel bound since the start (m).
    pub(super) fn travel(&self) -> f64 {
        self.travel
    }

    /// How far the surface may have moved since the last rebuild (m).
    pub fn moved(&self) -> f64 {
        self.travel - self.ref_travel
    }

    /// The body's velocity at world point `p` (m/s).
    #[inline]
    pub fn velocity_at(&self, p: Vec3) -> Vec3 {
        self.velocity + self.spin.cross(p - self.com)
    }
}

/// A moving wall's velocity (m/s) at world point `p` at `t`: its motion's, plus a
/// cylinder's own spin `own_spin` (its surface velocity there, in the wall's frame).
#[inline]
pub fn wall_velocity(m: &Moving, pose: &Pose, t: f64, p: Vec3, own_spin: Vec3) -> Vec3 {
    pose.dir_to_world(own_spin) + m.motion.velocity_at(t, p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Arc;

    #[test]
    fn a_drum_turning_about_its_own_axis_stays_in_place_and_a_blade_does_not() {
        let drum = Wall {
            name: "drum".into(),
            material: 0,
            shape: WallShape::Cylinder {
                base: Vec3::new(0.0, 0.1, 0.2),
                axis: Vec3::Y,
                radius_m: 0.1,
                height_m: 0.05,
                bottom: false,
                orifice_radius_m: 0.0,
                orifice_opens_at_s: 0.0,
                angular_velocity_rad_s: 0.0,
            },
            dynamics: None,
            removed_at_s: None,
            motion: Some(Motion::Rotation {
                point: Vec3::new(0.0, 0.0, 0.2),
                axis: -Vec3::Y,
                omega_rad_s: 3.0,
                start_s: 0.0,
                ramp_s: 0.0,
            }),
        };
        let m = Moving::of(&drum).unwrap();
        assert!(m.in_place);
        assert_eq!(m.pose(1.3), Pose::IDENTITY);
        assert_eq!(m.moved(0.0, 1.0), 0.0);
        // the wall's speed at its radius is ω R
        let p = Vec3::new(0.1, 0.12, 0.2);
        let v = wall_velocity(&m, &m.pose(0.5), 0.5, p, Vec3::ZERO);
        assert!((v.length() - 0.3).abs() < 1e-12);
        // a blade: a mesh off the axis
        let blade = Wall {
            shape: WallShape::Mesh {
                mesh: Arc::new(crate::geometry::mesh::TriMeshData {
                    vertices: vec![
                        Vec3::new(0.0, 0.0, 0.2),
                        Vec3::new(0.05, 0.0, 0.2),
                        Vec3::new(0.0, 0.01, 0.2),
                    ],
                    triangles: vec![[0, 1, 2]],
                }),
                source: "blade".into(),
            },
            ..drum
        };
        let m = Moving::of(&blade).unwrap();
        assert!(!m.in_place);
        assert!((m.reach - 0.05).abs() < 1e-12);
        assert!((m.moved(0.0, 0.1) - 0.3 * 0.05).abs() < 1e-12);
        assert!((m.max_speed() - 0.15).abs() < 1e-12);
    }
}
