//! Per-contact state and the table that keeps it between steps.
//!
//! A contact is identified by a [`ContactKey`]; its state lives as long as the contact
//! touches and is dropped in the first step it does not (`ContactTable::begin_step` /
//! `end_step` mark and sweep).

use rustc_hash::FxHashMap;

use crate::math::Vec3;

/// Identity of a contact: grain `i`, and either grain `j` or wall feature `j`.
///
/// `kind` separates grain–grain (0) from grain–wall (1 + wall index) contacts; `sub`
/// tells which sphere of a clump or which triangle of a mesh.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub struct ContactKey {
    /// Grain index (the smaller one for grain–grain contacts).
    pub i: u32,
    /// Other grain, or wall index for wall contacts.
    pub j: u32,
    /// 0 for grain–grain; 1 + sub-feature (triangle) for wall contacts.
    pub sub: u32,
    /// 0 for grain–grain, 1 for wall.
    pub kind: u8,
}

impl ContactKey {
    /// Key of a grain–grain contact.
    #[inline]
    pub fn grains(i: u32, j: u32) -> Self {
        ContactKey {
            i: i.min(j),
            j: i.max(j),
            sub: 0,
            kind: 0,
        }
    }

    /// Key of a grain–wall contact on wall `wall`, feature `sub`.
    #[inline]
    pub fn wall(grain: u32, wall: u32, sub: u32) -> Self {
        ContactKey {
            i: grain,
            j: wall,
            sub,
            kind: 1,
        }
    }
}

/// History of one contact.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ContactState {
    /// Tangential spring displacement ξ (m), kept in the current tangent plane.
    pub xi: Vec3,
    /// Rolling spring torque (N m) of the elastic-plastic rolling law.
    pub m_roll: Vec3,
    /// Largest overlap reached (m), for hysteretic normal laws.
    pub delta_max: f64,
    /// The contact slides (dynamic friction applies).
    pub sliding: bool,
}

#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
struct Entry {
    state: ContactState,
    step: u64,
}

/// All contact histories of a world.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct ContactTable {
    map: FxHashMap<ContactKey, Entry>,
    step: u64,
}

impl ContactTable {
    /// Start a step: contacts not touched before `end_step` are dropped.
    pub fn begin_step(&mut self) {
        self.step += 1;
    }

    /// The state of `key`, created empty if the contact is new (then the flag is true);
    /// marks it alive.
    #[inline]
    pub fn touch(&mut self, key: ContactKey) -> (&mut ContactState, bool) {
        let step = self.step;
        match self.map.entry(key) {
            std::collections::hash_map::Entry::Occupied(o) => {
                let e = o.into_mut();
                e.step = step;
                (&mut e.state, false)
            }
            std::collections::hash_map::Entry::Vacant(v) => (
                &mut v
                    .insert(Entry {
                        state: ContactState::default(),
                        step,
                    })
                    .state,
                true,
            ),
        }
    }

    /// Like [`Self::touch`], but a new contact takes over the history of one of
    /// `predecessors` that is alive from the previous step and not yet touched in this
    /// one (a grain rolling from one mesh triangle onto its neighbour keeps its tangential
    /// spring). The flag is true only when no history was inherited.
    #[inline]
    pub fn touch_or_inherit(
        &mut self,
        key: ContactKey,
        predecessors: impl Iterator<Item = ContactKey>,
    ) -> (&mut ContactState, bool) {
        if !self.map.contains_key(&key) {
            let step = self.step;
            let mut found = None;
            for p in predecessors {
                if p != key && self.map.get(&p).is_some_and(|e| e.step + 1 == step) {
                    found = Some(p);
                    break;
                }
            }
            if let Some(p) = found {
                let state = self.map.remove(&p).map(|e| e.state).unwrap_or_default();
                let e = self.map.entry(key).or_insert(Entry { state, step });
                return (&mut e.state, false);
            }
        }
        self.touch(key)
    }

    /// Drop every contact that was not touched in this step.
    pub fn end_step(&mut self) {
        let step = self.step;
        self.map.retain(|_, e| e.step == step);
    }

    /// Number of live contacts.
    pub fn len(&self) -> usize {
        self.map.len()
    }

    /// True when no contact is alive.
    pub fn is_empty(&self) -> bool {
        self.map.is_empty()
    }

    /// The state of a contact, if alive.
    pub fn get(&self, key: &ContactKey) -> Option<&ContactState> {
        self.map.get(key).map(|e| &e.state)
    }
}
