//! Prescribed wall motion: a rigid rotation about an axis through a point (constant ω,
//! with an optional start time and linear ramp-up), a translation at constant velocity,
//! or a sinusoidal oscillation. A moving wall keeps its shape in its own frame (the
//! frame it was given in, at t = 0); [`Pose`] maps that frame to the world at time t.
//!
//! Whole-vessel tumbling (a V-blender or double cone turning about a horizontal axis) is
//! a rotation of the vessel's mesh; an impeller is a rotation of the blade mesh about the
//! shaft; a drum is a cylinder rotating about its own axis.

use crate::math::{Quat, Vec3};

/// How a wall moves.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Motion {
    /// Rotation about the axis through `point` along the unit `axis` (right-handed):
    /// at rest before `start_s`, ω rising linearly from 0 over `ramp_s`, then constant.
    Rotation {
        /// A point of the axis (m).
        point: Vec3,
        /// Unit axis direction.
        axis: Vec3,
        /// Angular velocity once ramped up (rad/s).
        omega_rad_s: f64,
        /// Start time (s).
        start_s: f64,
        /// Ramp-up time (s), 0 for a step to full speed.
        ramp_s: f64,
    },
    /// Translation at `velocity_m_s` from `start_s` on.
    Translation {
        /// Velocity (m/s).
        velocity_m_s: Vec3,
        /// Start time (s).
        start_s: f64,
    },
    /// Oscillation d(t) = A (sin(2π f τ + φ) − sin φ), τ = t − start, from `start_s` on
    /// (no jump in position at the start).
    Oscillation {
        /// Amplitude vector A (m).
        amplitude_m: Vec3,
        /// Frequency f (Hz).
        frequency_hz: f64,
        /// Phase φ (rad).
        phase_rad: f64,
        /// Start time (s).
        start_s: f64,
    },
}

/// A rigid placement: world = `rot` · own + `shift`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Rotation from the wall's own frame to the world.
    pub rot: Quat,
    /// Translation (m).
    pub shift: Vec3,
}

impl Pose {
    /// The identity: the wall where it was given.
    pub const IDENTITY: Pose = Pose {
        rot: Quat::IDENTITY,
        shift: Vec3::ZERO,
    };

    /// A world point in the wall's own frame.
    #[inline]
    pub fn to_own(&self, p: Vec3) -> Vec3 {
        self.rot.inverse() * (p - self.shift)
    }

    /// A point of the wall's own frame in the world.
    #[inline]
    pub fn to_world(&self, p: Vec3) -> Vec3 {
        self.rot * p + self.shift
    }

    /// A direction of the wall's own frame in the world.
    #[inline]
    pub fn dir_to_world(&self, d: Vec3) -> Vec3 {
        self.rot * d
    }
}

impl Motion {
    /// Angular velocity (rad/s) of a rotation at `t`: the ramp is linear.
    fn omega_at(omega: f64, start: f64, ramp: f64, t: f64) -> f64 {
        let tau = t - start;
        if tau <= 0.0 {
            0.0
        } else if tau < ramp {
            omega * tau / ramp
        } else {
            omega
        }
    }

    /// Angle (rad) a rotation has turned by `t`: the integral of [`Self::omega_at`].
    fn angle_at(omega: f64, start: f64, ramp: f64, t: f64) -> f64 {
        let tau = t - start;
        if tau <= 0.0 {
            0.0
        } else if tau < ramp {
            0.5 * omega * tau * tau / ramp
        } else {
            omega * (tau - 0.5 * ramp)
        }
    }

    /// Displacement (m) of a translation or oscillation at `t`.
    fn shift_at(&self, t: f64) -> Vec3 {
        match *self {
            Motion::Rotation { .. } => Vec3::ZERO,
            Motion::Translation {
                velocity_m_s,
                start_s,
            } => velocity_m_s * (t - start_s).max(0.0),
            Motion::Oscillation {
                amplitude_m,
                frequency_hz,
                phase_rad,
                start_s,
            } => {
                let tau = (t - start_s).max(0.0);
                let arg = std::f64::consts::TAU * frequency_hz * tau + phase_rad;
                amplitude_m * (arg.sin() - phase_rad.sin())
            }
        }
    }

    /// The rotation angle (rad) turned by `t` (0 for a translation or oscillation).
    pub fn angle(&self, t: f64) -> f64 {
        match *self {
            Motion::Rotation {
                omega_rad_s,
                start_s,
                ramp_s,
                ..
            } => Self::angle_at(omega_rad_s, start_s, ramp_s, t),
            _ => 0.0,
        }
    }

    /// The wall's pose at `t`.
    pub fn pose(&self, t: f64) -> Pose {
        match *self {
            Motion::Rotation { point, axis, .. } => {
                let rot = Quat::from_axis_angle(axis, self.angle(t));
                // about `point`: world = R (own − p) + p
                Pose {
                    rot,
                    shift: point - rot * point,
                }
            }
            _ => Pose {
                rot: Quat::IDENTITY,
                shift: self.shift_at(t),
            },
        }
    }

    /// Angular velocity vector (rad/s) at `t`.
    pub fn angular_velocity(&self, t: f64) -> Vec3 {
        match *self {
            Motion::Rotation {
                axis,
                omega_rad_s,
                start_s,
                ramp_s,
                ..
            } => axis * Self::omega_at(omega_rad_s, start_s, ramp_s, t),
            _ => Vec3::ZERO,
        }
    }

    /// Velocity (m/s) at `t` of the wall's material point that is at world point `p`.
    pub fn velocity_at(&self, t: f64, p: Vec3) -> Vec3 {
        match *self {
            Motion::Rotation { point, .. } => self.angular_velocity(t).cross(p - point),
            Motion::Translation {
                velocity_m_s,
                start_s,
            } => {
                if t > start_s {
                    velocity_m_s
                } else {
                    Vec3::ZERO
                }
            }
            Motion::Oscillation {
                amplitude_m,
                frequency_hz,
                phase_rad,
                start_s,
            } => {
                if t <= start_s {
                    return Vec3::ZERO;
                }
                let w = std::f64::consts::TAU * frequency_hz;
                amplitude_m * (w * (w * (t - start_s) + phase_rad).cos())
            }
        }
    }

    /// The fastest a point of the wall within `reach` (m) of a rotation's axis moves (m/s).
    pub fn max_speed(&self, reach: f64) -> f64 {
        match *self {
            Motion::Rotation { omega_rad_s, .. } => omega_rad_s.abs() * reach,
            Motion::Translation { velocity_m_s, .. } => velocity_m_s.length(),
            Motion::Oscillation {
                amplitude_m,
                frequency_hz,
                ..
            } => amplitude_m.length() * std::f64::consts::TAU * frequency_hz,
        }
    }

    /// An upper bound (m) on how far any point of the wall within `reach` (m) of a
    /// rotation's axis has moved between `t0` and `t1` (the arc is no shorter than the
    /// chord).
    pub fn moved(&self, t0: f64, t1: f64, reach: f64) -> f64 {
        match self {
            Motion::Rotation { .. } => (self.angle(t1) - self.angle(t0)).abs() * reach,
            _ => (self.shift_at(t1) - self.shift_at(t0)).length(),
        }
    }

    /// Distance (m) of `p` from a rotation's axis (0 for other motions).
    pub fn axis_distance(&self, p: Vec3) -> f64 {
        match *self {
            Motion::Rotation { point, axis, .. } => {
                let r = p - point;
                (r - r.dot(axis) * axis).length()
            }
            _ => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spin() -> Motion {
        Motion::Rotation {
            point: Vec3::new(0.1, -0.2, 0.3),
            axis: Vec3::new(1.0, 2.0, 2.0) / 3.0,
            omega_rad_s: 4.0,
            start_s: 0.5,
            ramp_s: 1.0,
        }
    }

    /// The velocity of a material point is the time derivative of its world position
    /// (central difference, h = 1e-6 s: error ~h² ω³ r, far below 1e-7 m/s).
    fn check_velocity(m: Motion, times: &[f64]) {
        let own = Vec3::new(0.05, 0.02, -0.04);
        let h = 1e-6;
        for &t in times {
            let p = m.pose(t).to_world(own);
            let fd = (m.pose(t + h).to_world(own) - m.pose(t - h).to_world(own)) / (2.0 * h);
            let v = m.velocity_at(t, p);
            assert!((v - fd).length() < 1e-7, "t = {t}: {v} against {fd}");
        }
    }

    #[test]
    fn a_rotation_ramps_up_and_its_velocity_is_the_pose_derivative() {
        let m = spin();
        assert_eq!(m.angle(0.4), 0.0);
        // half-way up the ramp: ω/2, angle ω τ²/(2 ramp)
        assert!((m.angular_velocity(1.0).length() - 2.0).abs() < 1e-12);
        assert!((m.angle(1.0) - 0.5).abs() < 1e-12);
        // after the ramp: ω (τ − ramp/2)
        assert!((m.angle(3.5) - 4.0 * 2.5).abs() < 1e-12);
        check_velocity(m, &[0.2, 0.9, 1.2, 2.0, 3.7]);
        // points on the axis stay put
        let p = Vec3::new(0.1, -0.2, 0.3) + Vec3::new(1.0, 2.0, 2.0);
        assert!((m.pose(2.7).to_world(p) - p).length() < 1e-12);
    }

    #[test]
    fn translation_and_oscillation_velocities_are_the_pose_derivatives() {
        let tr = Motion::Translation {
            velocity_m_s: Vec3::new(10.0, 0.0, -1.0),
            start_s: 0.1,
        };
        check_velocity(tr, &[0.05, 0.2, 1.0]);
        assert!((tr.pose(0.3).shift - Vec3::new(2.0, 0.0, -0.2)).length() < 1e-15);
        let osc = Motion::Oscillation {
            amplitude_m: Vec3::new(0.0, 0.01, 0.002),
            frequency_hz: 3.0,
            phase_rad: 0.7,
            start_s: 0.2,
        };
        check_velocity(osc, &[0.1, 0.25, 0.6, 1.33]);
        assert_eq!(osc.pose(0.2).shift, Vec3::ZERO);
    }

    #[test]
    fn own_and_world_frames_round_trip_and_moved_bounds_the_motion() {
        let m = spin();
        let own = Vec3::new(0.3, 0.1, -0.2);
        let reach = m.axis_distance(own);
        for (t0, t1) in [(0.0, 0.7), (0.9, 1.1), (2.0, 2.01)] {
            let (a, b) = (m.pose(t0), m.pose(t1));
            assert!((b.to_own(b.to_world(own)) - own).length() < 1e-12);
            let moved = (b.to_world(own) - a.to_world(own)).length();
            assert!(moved <= m.moved(t0, t1, reach) + 1e-15);
        }
    }
}
