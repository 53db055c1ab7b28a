//! Where each contact's force components sit in the stacked force vector `f`, which is also
//! where its columns sit in the grasp matrix `G` and its rows in the null-space basis `N`.
//! Everything that indexes forces by contact goes through a [`Layout`], so a contact model with
//! another number of components changes the layout, not the indexing.

use super::contact::ContactModel;
use std::ops::Range;

/// Force components of a hard-finger contact (point contact with friction): `[fn, ft1, ft2]`.
pub(crate) const HARD: usize = 3;

/// The per-contact offsets into the stacked force vector.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Layout {
    /// `num_contacts + 1` offsets: contact `i` owns `offsets[i]..offsets[i + 1]`.
    offsets: Vec<usize>,
}

impl Layout {
    /// Contact `i` with `models[i]`'s components.
    pub(crate) fn from_models(models: &[ContactModel]) -> Self {
        let mut offsets = Vec::with_capacity(models.len() + 1);
        offsets.push(0);
        for m in models {
            offsets.push(offsets[offsets.len() - 1] + m.components());
        }
        Layout { offsets }
    }

    /// Number of contacts.
    pub fn num_contacts(&self) -> usize {
        self.offsets.len() - 1
    }

    /// Length of the stacked force vector: the sum of every contact's components (the grasp
    /// matrix has this many columns).
    pub fn num_forces(&self) -> usize {
        self.offsets[self.offsets.len() - 1]
    }

    /// Index of contact `i`'s first component in the force vector.
    pub fn offset(&self, i: usize) -> usize {
        self.offsets[i]
    }

    /// Number of force components of contact `i`.
    pub fn components(&self, i: usize) -> usize {
        self.offsets[i + 1] - self.offsets[i]
    }

    /// Every contact's first component, in contact order.
    pub(crate) fn starts(&self) -> &[usize] {
        &self.offsets[..self.offsets.len() - 1]
    }

    /// The number of components every contact has, if they all have the same.
    pub(crate) fn uniform_width(&self) -> Option<usize> {
        let first = self.offsets.get(1)? - self.offsets[0];
        self.offsets.windows(2).all(|w| w[1] - w[0] == first).then_some(first)
    }

    /// Whether every contact has a hard contact's three components.
    pub(crate) fn all_hard(&self) -> bool {
        self.offsets.windows(2).all(|w| w[1] - w[0] == HARD)
    }

    /// A per-component table (forces, or equilibrium columns) of an all-hard layout, split by
    /// contact: where every contact has three components, the contacts' entries are
    /// consecutive triples.
    #[inline(always)]
    pub(crate) fn hard_contacts<T>(values: &[T]) -> &[[T; HARD]] {
        values.as_chunks::<HARD>().0
    }

    /// [`Layout::hard_contacts`], mutable.
    #[inline(always)]
    pub(crate) fn hard_contacts_mut<T>(values: &mut [T]) -> &mut [[T; HARD]] {
        values.as_chunks_mut::<HARD>().0
    }

    /// Contact `i`'s components in the force vector.
    pub fn range(&self, i: usize) -> Range<usize> {
        self.offsets[i]..self.offsets[i + 1]
    }

    /// The three components at `offset` (a hard contact's), as a fixed-size array.
    #[inline(always)]
    pub(crate) fn hard(f: &[f64], offset: usize) -> &[f64; HARD] {
        f[offset..offset + HARD].try_into().expect("three components")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_offsets_components_and_ranges() {
        let l = Layout::from_models(&[ContactModel::Hard; 4]);
        assert_eq!((l.num_contacts(), l.num_forces()), (4, 12));
        assert_eq!((l.offset(2), l.components(2), l.range(3)), (6, 3, 9..12));
        let f: Vec<f64> = (0..12).map(f64::from).collect();
        assert_eq!(Layout::hard(&f, l.offset(1)), &[3.0, 4.0, 5.0]);
        let mixed = Layout::from_models(&[
            ContactModel::Soft { torsion: 0.1 },
            ContactModel::Frictionless,
            ContactModel::Hard,
        ]);
        assert_eq!((mixed.num_forces(), mixed.range(1), mixed.range(2)), (8, 4..5, 5..8));
        assert!(!mixed.all_hard() && l.all_hard());
    }
}
