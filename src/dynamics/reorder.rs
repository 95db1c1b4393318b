//! A grain state copied into another slot order, and its motion copied back.
//!
//! The force engine keeps its own copy of the grains in a spatial order
//! (`backend::engine::order`): a grain's slot there is not its id. These are the two
//! copies between the caller's state (by id) and the engine's (by slot).

use super::GrainState;
use super::clumps::Clumps;

/// `dst` cleared and filled with `src[from[k]]` for every k.
fn gather<T: Copy>(dst: &mut Vec<T>, src: &[T], from: &[u32]) {
    dst.clear();
    dst.extend(from.iter().map(|&o| src[o as usize]));
}

/// `dst[id_of[k]] = src[k]` for every k.
fn scatter<T: Copy>(dst: &mut [T], src: &[T], id_of: &[u32]) {
    for (&t, v) in id_of.iter().zip(src) {
        dst[t as usize] = *v;
    }
}

impl GrainState {
    /// Make this state the grains of `src` in the order `from`: slot k holds grain
    /// `from[k]` of `src`, and `to` is the inverse (`to[from[k]] == k`).
    ///
    /// `from` must keep each clump's spheres together and in their order (the order
    /// `backend::engine::order` makes does), so that a clump's spheres stay the run
    /// `first..first + count` of its slots.
    pub fn gather_from(&mut self, src: &GrainState, from: &[u32], to: &[u32]) {
        // every field named: a field added to the state must be placed here too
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
        *time = src.time;
        *step = src.step;
        gather(radius, &src.radius, from);
        gather(mass, &src.mass, from);
        gather(inertia, &src.inertia, from);
        gather(material, &src.material, from);
        gather(species, &src.species, from);
        gather(rotation_locked, &src.rotation_locked, from);
        gather(x, &src.x, from);
        gather(v, &src.v, from);
        gather(w, &src.w, from);
        gather(q, &src.q, from);
        gather(v_pred, &src.v_pred, from);
        gather(w_pred, &src.w_pred, from);
        gather(f, &src.f, from);
        gather(t, &src.t, from);
        gather(impulse, &src.impulse, from);
        gather(removed, &src.removed, from);
        *removed_count = src.removed_count;
        gather(clump, &src.clump, from);
        gather_clumps(clumps, &src.clumps, from, to);
    }

    /// Copy the motion of every slot k (position, velocities, orientation, forces) back
    /// to grain `id_of[k]` of `dst`, with the time and step.
    pub fn scatter_motion_into(&self, dst: &mut GrainState, id_of: &[u32]) {
        dst.time = self.time;
        dst.step = self.step;
        scatter(&mut dst.x, &self.x, id_of);
        scatter(&mut dst.v, &self.v, id_of);
        scatter(&mut dst.w, &self.w, id_of);
        scatter(&mut dst.q, &self.q, id_of);
        scatter(&mut dst.v_pred, &self.v_pred, id_of);
        scatter(&mut dst.w_pred, &self.w_pred, id_of);
        self.scatter_forces_into(dst, id_of);
    }

    /// Copy the forces, torques and impulses of every slot k back to grain `id_of[k]`.
    pub fn scatter_forces_into(&self, dst: &mut GrainState, id_of: &[u32]) {
        scatter(&mut dst.f, &self.f, id_of);
        scatter(&mut dst.t, &self.t, id_of);
        scatter(&mut dst.impulse, &self.impulse, id_of);
    }
}

/// The clumps of `src` with their spheres in the slots of `from` (inverse `to`): the
/// bodies as they are, each clump's first sphere and the spheres' offsets moved.
fn gather_clumps(dst: &mut Clumps, src: &Clumps, from: &[u32], to: &[u32]) {
    if src.is_empty() {
        *dst = Clumps::default();
        return;
    }
    dst.clone_from(src);
    for f in &mut dst.first {
        *f = to[*f as usize];
    }
    gather(&mut dst.offset, &src.offset, from);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;

    #[test]
    fn a_gathered_state_scatters_back_to_the_original() {
        let m = crate::experiments::build::small_bed(4, 3, 0.01, 0.0, 5);
        let mut s = GrainState::new(&m);
        for (i, (x, v)) in s.x.iter_mut().zip(&mut s.v).enumerate() {
            *x += Vec3::splat(i as f64 * 1e-4);
            *v = Vec3::new(i as f64, 0.5, -1.0);
        }
        s.f.iter_mut()
            .enumerate()
            .for_each(|(i, f)| *f = Vec3::splat(i as f64));
        let n = s.len() as u32;
        // a reversal: every grain changes slot
        let from: Vec<u32> = (0..n).rev().collect();
        let mut to = vec![0u32; from.len()];
        from.iter()
            .enumerate()
            .for_each(|(k, &o)| to[o as usize] = k as u32);
        let mut work = GrainState::new(&m);
        work.gather_from(&s, &from, &to);
        assert_eq!(work.x[0], s.x[(n - 1) as usize]);
        assert_eq!(work.radius[1], s.radius[(n - 2) as usize]);
        let mut back = GrainState::new(&m);
        work.scatter_motion_into(&mut back, &from);
        assert_eq!(back.x, s.x);
        assert_eq!(back.v, s.v);
        assert_eq!(back.f, s.f);
    }
}
