//! A grain state moved into another slot order.
//!
//! The force engine works on the grains in a spatial order (`backend::engine::order`):
//! a grain's slot there is not its id. It takes the caller's state into its slots on
//! entry and gives it back in id order on exit; each is one move of every field, and at
//! no time are there two copies of more than one field.

use super::GrainState;
use super::clumps::Clumps;

/// `v` in the order `from`: element k is `v[from[k]]` (the old vector is freed).
fn gathered<T: Copy>(v: &mut Vec<T>, from: &[u32]) -> Vec<T> {
    let old = std::mem::take(v);
    from.iter().map(|&o| old[o as usize]).collect()
}

impl GrainState {
    /// Take the grains out of this state (left empty but for its time and step) into a
    /// state whose slot k holds grain `from[k]`; `to` is the inverse (`to[from[k]] == k`).
    ///
    /// `from` must keep each clump's spheres together and in their order (as the
    /// engine's order does), so that a clump's spheres stay the run `first..first +
    /// count` of their slots. Moving back is the same call with `to` and `from`.
    pub fn take_reordered(&mut self, from: &[u32], to: &[u32]) -> GrainState {
        // every field named: a field added to the state must be moved here too
        let GrainState {
            time,
            step,
            radius,
            mass,
            inertia,
            material,
            species,
            rotation_locked,
            x,
            v,
            w,
            q,
            v_pred,
            w_pred,
            f,
            t,
            impulse,
            removed,
            removed_count,
            clump,
            clumps,
        } = self;
        GrainState {
            time: *time,
            step: *step,
            radius: gathered(radius, from),
            mass: gathered(mass, from),
            inertia: gathered(inertia, from),
            material: gathered(material, from),
            species: gathered(species, from),
            rotation_locked: gathered(rotation_locked, from),
            x: gathered(x, from),
            v: gathered(v, from),
            w: gathered(w, from),
            q: gathered(q, from),
            v_pred: gathered(v_pred, from),
            w_pred: gathered(w_pred, from),
            f: gathered(f, from),
            t: gathered(t, from),
            impulse: gathered(impulse, from),
            removed: gathered(removed, from),
            removed_count: *removed_count,
            clump: gathered(clump, from),
            clumps: reordered_clumps(std::mem::take(clumps), from, to),
        }
    }
}

/// `c` with its spheres in the slots of `from` (inverse `to`): the bodies as they are,
/// each clump's first sphere and the spheres' offsets moved.
fn reordered_clumps(mut c: Clumps, from: &[u32], to: &[u32]) -> Clumps {
    if c.is_empty() {
        return c;
    }
    for f in &mut c.first {
        *f = to[*f as usize];
    }
    c.offset = gathered(&mut c.offset, from);
    c
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;

    #[test]
    fn a_reordered_state_moves_back_to_the_original() {
        let m = crate::experiments::build::small_bed(4, 3, 0.01, 0.0, 5);
        let mut s = GrainState::new(&m);
        for (i, (x, v)) in s.x.iter_mut().zip(&mut s.v).enumerate() {
            *x += Vec3::splat(i as f64 * 1e-4);
            *v = Vec3::new(i as f64, 0.5, -1.0);
        }
        s.f.iter_mut()
            .enumerate()
            .for_each(|(i, f)| *f = Vec3::splat(i as f64));
        let original = s.clone();
        let n = s.len() as u32;
        // a rotation by 5: every grain changes slot
        let from: Vec<u32> = (0..n).map(|k| (k + 5) % n).collect();
        let to: Vec<u32> = (0..n).map(|i| (i + n - 5) % n).collect();
        let mut work = s.take_reordered(&from, &to);
        assert!(s.x.is_empty(), "taken out");
        assert_eq!(work.x[0], original.x[5]);
        assert_eq!(work.radius[1], original.radius[6]);
        let back = work.take_reordered(&to, &from);
        assert_eq!(back.x, original.x);
        assert_eq!(back.v, original.v);
        assert_eq!(back.f, original.f);
        assert_eq!(back.radius, original.radius);
    }
}
