//! A grain state put in another slot order, in place.
//!
//! The force engine works on the grains in a spatial order (`backend::engine::order`):
//! a grain's slot there is not its id. It puts the caller's state in its slot order on
//! entry and back in id order on exit. Each field is permuted in place along the cycles
//! of the permutation: nothing is allocated but one flag per grain, so a run that enters
//! the engine every few steps neither copies the state nor churns the heap.

use super::GrainState;

/// `v` rearranged so that element k is the old `v[from[k]]`, in place (`seen`: scratch).
fn permute<T: Copy>(v: &mut [T], from: &[u32], seen: &mut Vec<bool>) {
    seen.clear();
    seen.resize(v.len(), false);
    for start in 0..v.len() {
        if seen[start] {
            continue;
        }
        // walk the cycle through `start`: each slot takes the value of the slot it is
        // filled from, and the last takes the first's
        let first = v[start];
        let mut k = start;
        loop {
            seen[k] = true;
            let o = from[k] as usize;
            if o == start {
                v[k] = first;
                break;
            }
            v[k] = v[o];
            k = o;
        }
    }
}

impl GrainState {
    /// Rearrange the grains so that slot k holds the grain that was in slot `from[k]`;
    /// `to` is the inverse (`to[from[k]] == k`). The inverse call puts them back.
    ///
    /// `from` must keep each clump's spheres together and in their order (as the
    /// engine's order does), so that a clump's spheres stay the run `first..first +
    /// count` of their slots.
    pub fn reorder(&mut self, from: &[u32], to: &[u32]) {
        let seen = &mut Vec::new();
        // every field named: a field added to the state must be moved here too
        let GrainState {
            time: _,
            step: _,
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
            removed_count: _,
            clump,
            clumps,
        } = self;
        permute(radius, from, seen);
        permute(mass, from, seen);
        permute(inertia, from, seen);
        permute(material, from, seen);
        permute(species, from, seen);
        permute(rotation_locked, from, seen);
        permute(x, from, seen);
        permute(v, from, seen);
        permute(w, from, seen);
        permute(q, from, seen);
        permute(v_pred, from, seen);
        permute(w_pred, from, seen);
        permute(f, from, seen);
        permute(t, from, seen);
        permute(impulse, from, seen);
        permute(removed, from, seen);
        permute(clump, from, seen);
        if !clumps.is_empty() {
            for f in &mut clumps.first {
                *f = to[*f as usize];
            }
            permute(&mut clumps.offset, from, seen);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;

    #[test]
    fn a_reordered_state_goes_back_to_the_original() {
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
        s.reorder(&from, &to);
        assert_eq!(s.x[0], original.x[5]);
        assert_eq!(s.radius[1], original.radius[6]);
        assert_eq!(s.x[n as usize - 1], original.x[4]);
        let mut back = s.clone();
        back.reorder(&to, &from);
        assert_eq!(back.x, original.x);
        assert_eq!(back.v, original.v);
        assert_eq!(back.f, original.f);
        assert_eq!(back.radius, original.radius);
    }
}
