//! The energy ledger: the power contacts take from the grains' motion, by mechanism, and
//! each wall's load (impulse, angular impulse, work), summed over every step.
//!
//! The sums are kept in fixed point: each contribution of one contact in one step is
//! rounded to an integer multiple of 2⁻⁶⁰ (of J, N s or N m s) and added as an integer.
//! Integer addition is exact and associative, so a sum does not depend on the order the
//! threads add its terms in, nor on when partial sums are folded: the ledger is as
//! bit-reproducible as the grain state (any thread count, resumed or not). Resolution
//! 8.7e-19; one contribution saturates at ±8 (a contact taking 8 J in one step is far
//! past any stable run); the sums are 128-bit and cannot overflow in practice.

use super::interact::WallContact;
use crate::contact::{ContactOutput, Kinematics};
use crate::math::Vec3;

/// Units per 1 (J, N s, N m s) of the fixed-point sums: 2⁶⁰.
const SCALE: f64 = (1u64 << 60) as f64;

/// `x` in fixed point (truncated; saturates, NaN gives 0).
#[inline(always)]
fn fixed(x: f64) -> i128 {
    (x * SCALE) as i64 as i128
}

/// A fixed-point sum back in SI units.
#[inline]
pub fn to_si(u: i128) -> f64 {
    u as f64 / SCALE
}

/// The power one contact takes from the bodies' motion (W), by mechanism; the sum of all
/// four is −F·v_rel − M_r·ω_rel at the contact.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Loss {
    /// Normal dashpot, F_visc δ̇, and the edge-impulse correction's share Δj δ̇ / dt.
    pub damping: f64,
    /// Power into the normal spring, F_el δ̇: zero on average for an elastic law (the
    /// spring gives back what it took), the loss of a hysteretic one (Walton–Braun).
    pub normal_elastic: f64,
    /// Tangential force, −F_t·v_t: Coulomb sliding and the tangential dashpot, plus the
    /// rate of the tangential spring's stored energy (bounded, zero on average).
    pub friction: f64,
    /// Rolling resistance, −M_r·ω_rel.
    pub rolling: f64,
    /// Power into the cohesion law's adhesive force, F_adh δ̇: its stored energy's rate
    /// (zero over a contact's life for DMT and SJKR), and the energy a JKR neck or a
    /// liquid bridge takes when it breaks.
    pub adhesion: f64,
    /// The cohesion law's viscous force, F_visc δ̇ (a bridge's lubrication).
    pub cohesive_viscous: f64,
}

impl Loss {
    /// The loss of a contact with kinematics `k`, law output `out` and edge impulse `dj`
    /// (N s) over a step `dt` (s).
    #[inline(always)]
    pub fn of(out: &ContactOutput, k: &Kinematics, dj: f64, dt: f64) -> Loss {
        Self::of_with::<true>(out, k, dj, dt)
    }

    /// [`Self::of`]; without `COHESION` the cohesion law's parts are 0 (a run without
    /// cohesion has none, and then adds nothing for them).
    #[inline(always)]
    pub fn of_with<const COHESION: bool>(
        out: &ContactOutput,
        k: &Kinematics,
        dj: f64,
        dt: f64,
    ) -> Loss {
        if !COHESION {
            return Loss {
                damping: (out.fn_viscous + dj / dt) * k.overlap_rate,
                normal_elastic: out.fn_elastic * k.overlap_rate,
                friction: -out.ft.dot(k.v_t),
                rolling: -out.m_roll.dot(k.w_rel),
                adhesion: 0.0,
                cohesive_viscous: 0.0,
            };
        }
        Loss {
            damping: (out.fn_viscous + dj / dt) * k.overlap_rate,
            normal_elastic: out.fn_elastic * k.overlap_rate,
            friction: -out.ft.dot(k.v_t),
            rolling: -out.m_roll.dot(k.w_rel),
            adhesion: out.fn_adhesive * k.overlap_rate,
            cohesive_viscous: out.fn_cohesive_viscous * k.overlap_rate,
        }
    }
}

/// Energy taken by contacts (J, fixed point), by mechanism as in [`Loss`]: the four of
/// every contact law, then the cohesion law's two.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct LossSum([i128; 4], [i128; 2]);

impl LossSum {
    /// Add a contact's loss over one step of `dt` (s).
    #[inline(always)]
    pub fn add(&mut self, l: &Loss, dt: f64) {
        let parts = [l.damping, l.normal_elastic, l.friction, l.rolling];
        for (s, p) in self.0.iter_mut().zip(parts) {
            *s += fixed(p * dt);
        }
        // only a cohesive contact has these: the others skip two roundings
        if l.adhesion != 0.0 || l.cohesive_viscous != 0.0 {
            self.1[0] += fixed(l.adhesion * dt);
            self.1[1] += fixed(l.cohesive_viscous * dt);
        }
    }

    /// The sum of two ledgers.
    #[inline]
    pub fn merge(self, o: LossSum) -> LossSum {
        let mut m = self;
        for (a, b) in m.0.iter_mut().zip(o.0) {
            *a += b;
        }
        for (a, b) in m.1.iter_mut().zip(o.1) {
            *a += b;
        }
        m
    }

    /// In joules: damping, normal elastic, friction, rolling, adhesion, cohesive viscous.
    pub fn joules(&self) -> [f64; 6] {
        let [a, b, c, d] = self.0.map(to_si);
        let [e, f] = self.1.map(to_si);
        [a, b, c, d, e, f]
    }
}

/// What one wall gave the grains (fixed point): impulse (N s), angular impulse about the
/// wall's reference point (N m s) and work (J).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct WallLoad {
    impulse: [i128; 3],
    angular: [i128; 3],
    work: i128,
}

/// A wall's kinematics and reference point at one evaluation, for its load.
#[derive(Clone, Copy, Debug)]
pub struct WallFrame {
    /// The point torques are taken about (m), fixed in time.
    pub reference: Vec3,
    /// The wall's angular velocity (rad/s).
    pub spin: Vec3,
}

impl WallLoad {
    /// Add one step (`dt`, s) of a wall contact of a grain at `x`: force `force` and
    /// torque `torque` on the grain (about its centre) and impulse correction `impulse`;
    /// `c` is the contact (its normal, overlap and wall velocity), `arm` the distance from
    /// the grain's centre to the contact point.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn add(
        &mut self,
        x: Vec3,
        arm: f64,
        c: &WallContact,
        frame: &WallFrame,
        (force, torque, impulse): (Vec3, Vec3, Vec3),
        dt: f64,
    ) {
        let j = force * dt + impulse;
        // the torque about the reference is the grain's torque about its centre plus the
        // moment of the force; the rolling couple M = T − (a n) × F does work with ω_wall
        let l = (x - frame.reference).cross(j) + torque * dt;
        let couple = torque - (arm * c.normal).cross(force);
        let work = j.dot(c.wall_velocity) + couple.dot(frame.spin) * dt;
        for (s, v) in self.impulse.iter_mut().zip(j.to_array()) {
            *s += fixed(v);
        }
        for (s, v) in self.angular.iter_mut().zip(l.to_array()) {
            *s += fixed(v);
        }
        self.work += fixed(work);
    }

    /// The sum of two loads.
    #[inline]
    pub fn merge(&mut self, o: &WallLoad) {
        for (a, b) in self.impulse.iter_mut().zip(o.impulse) {
            *a += b;
        }
        for (a, b) in self.angular.iter_mut().zip(o.angular) {
            *a += b;
        }
        self.work += o.work;
    }

    /// What the wall gave the grains since `before` (an earlier value of this load):
    /// impulse (N s) and angular impulse about its reference point (N m s), each the
    /// exact difference of the fixed-point sums.
    pub fn since(&self, before: &WallLoad) -> (Vec3, Vec3) {
        let d = |a: [i128; 3], b: [i128; 3]| {
            Vec3::from_array(std::array::from_fn(|k| to_si(a[k] - b[k])))
        };
        (
            d(self.impulse, before.impulse),
            d(self.angular, before.angular),
        )
    }

    /// Impulse the wall gave the grains (N s).
    pub fn impulse(&self) -> Vec3 {
        Vec3::from_array(self.impulse.map(to_si))
    }

    /// Angular impulse it gave them about its reference point (N m s).
    pub fn angular_impulse(&self) -> Vec3 {
        Vec3::from_array(self.angular.map(to_si))
    }

    /// Work it did on them (J).
    pub fn work(&self) -> f64 {
        to_si(self.work)
    }
}

/// Everything the ledger has summed since the start of the run.
#[derive(Clone, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Ledger {
    /// Energy the contacts took, by mechanism.
    pub loss: LossSum,
    /// Each wall's load, by wall index.
    pub walls: Vec<WallLoad>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sums_do_not_depend_on_the_order_of_their_terms() {
        let terms: Vec<f64> = (0..1000)
            .map(|k| ((k * 7919) % 1013) as f64 * 1e-7 + 1e-12)
            .collect();
        let mut fwd = LossSum::default();
        let mut back = LossSum::default();
        for &t in &terms {
            fwd.add(
                &Loss {
                    damping: t,
                    ..Default::default()
                },
                1e-5,
            );
        }
        for &t in terms.iter().rev() {
            back.add(
                &Loss {
                    damping: t,
                    ..Default::default()
                },
                1e-5,
            );
        }
        assert_eq!(fwd, back);
        let exact: f64 = terms.iter().sum::<f64>() * 1e-5;
        assert!((fwd.joules()[0] - exact).abs() < 1e-15);
    }
}
