//! Parts by index, and sets of them: one encoding for every layer (blocking graphs,
//! planners, sequences), a fixed-width bit set ordered as the sorted list of its
//! members is.

use fixedbitset::FixedBitSet;
use std::cmp::Ordering;

/// A part's index in its assembly (names are for reports only).
pub type PartId = u32;

/// A set of the parts of one assembly of `capacity` parts.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct PartSet(FixedBitSet);

impl PartSet {
    /// No part of `n`.
    pub fn empty(n: usize) -> PartSet {
        PartSet(FixedBitSet::with_capacity(n))
    }

    /// Every part of `n`.
    pub fn full(n: usize) -> PartSet {
        let mut s = FixedBitSet::with_capacity(n);
        s.insert_range(..);
        PartSet(s)
    }

    /// The parts `members` of `n`.
    pub fn of(n: usize, members: impl IntoIterator<Item = PartId>) -> PartSet {
        let mut s = PartSet::empty(n);
        for p in members {
            s.insert(p);
        }
        s
    }

    /// The set from its bit blocks (as [`PartSet::blocks`] gives them).
    pub fn from_blocks(n: usize, blocks: Vec<usize>) -> PartSet {
        PartSet(FixedBitSet::with_capacity_and_blocks(n, blocks))
    }

    /// The membership bits, `usize::BITS` parts a block.
    pub fn blocks(&self) -> &[usize] {
        self.0.as_slice()
    }

    /// How many parts the assembly has (not how many are in the set).
    pub fn capacity(&self) -> usize {
        self.0.len()
    }

    pub fn contains(&self, p: PartId) -> bool {
        self.0.contains(p as usize)
    }

    /// Adds `p`; says whether it was new.
    pub fn insert(&mut self, p: PartId) -> bool {
        !self.0.put(p as usize)
    }

    /// Takes `p` out; says whether it was in.
    pub fn remove(&mut self, p: PartId) -> bool {
        let was = self.contains(p);
        self.0.set(p as usize, false);
        was
    }

    pub fn len(&self) -> usize {
        self.0.count_ones(..)
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_clear()
    }

    /// The members, ascending.
    pub fn iter(&self) -> impl Iterator<Item = PartId> + '_ {
        self.0.ones().map(|p| p as PartId)
    }

    /// The members, ascending, as a list.
    pub fn to_vec(&self) -> Vec<PartId> {
        self.iter().collect()
    }

    pub fn is_subset(&self, other: &PartSet) -> bool {
        self.0.is_subset(&other.0)
    }

    /// The members of `self` not in `other`.
    pub fn minus(&self, other: &PartSet) -> PartSet {
        let mut s = self.clone();
        s.0.difference_with(&other.0);
        s
    }
}

/// Sets compare as the ascending lists of their members: the order reports and
/// tie-breaks use. Word by word: the lists agree below the least part `x` in one set
/// only; the set holding `x` comes first unless the other has nothing above `x` (it
/// is then a prefix of the first).
impl Ord for PartSet {
    fn cmp(&self, other: &PartSet) -> Ordering {
        let (a, b) = (self.blocks(), other.blocks());
        let Some(i) = (0..a.len().max(b.len())).find(|&i| a.get(i) != b.get(i)) else {
            return Ordering::Equal;
        };
        let (x, y) = (
            a.get(i).copied().unwrap_or(0),
            b.get(i).copied().unwrap_or(0),
        );
        let low = (x ^ y) & (x ^ y).wrapping_neg();
        // Whether `bits` (holding the word `i` given) has a part above `low`'s.
        let above = |bits: &[usize], word: usize| {
            word & !(low | (low - 1)) != 0 || bits.iter().skip(i + 1).any(|&w| w != 0)
        };
        match (x & low != 0, above(a, x), above(b, y)) {
            (true, _, true) | (false, false, _) => Ordering::Less,
            _ => Ordering::Greater,
        }
    }
}

impl PartialOrd for PartSet {
    fn partial_cmp(&self, other: &PartSet) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sets_order_as_their_sorted_member_lists() {
        let lists: Vec<Vec<PartId>> = vec![
            vec![],
            vec![0],
            vec![0, 5],
            vec![1],
            vec![1, 2, 70],
            vec![70],
        ];
        let sets: Vec<PartSet> = lists
            .iter()
            .map(|l| PartSet::of(80, l.iter().copied()))
            .collect();
        for (a, la) in sets.iter().zip(&lists) {
            assert_eq!(&a.to_vec(), la);
            for (b, lb) in sets.iter().zip(&lists) {
                assert_eq!(a.cmp(b), la.cmp(lb), "{la:?} vs {lb:?}");
            }
        }
        // Random sets over three words, sparse and dense, many sharing a prefix.
        let mut random = crate::geom::uniform(7);
        let lists: Vec<Vec<PartId>> = (0..300)
            .map(|k| {
                let keep = [0.02, 0.3, 0.9][k % 3];
                let upto = (random() * 150.0) as PartId;
                (0..upto).filter(|&p| p < 20 || random() < keep).collect()
            })
            .collect();
        for la in &lists {
            for lb in &lists {
                let (a, b) = (PartSet::of(150, la.clone()), PartSet::of(150, lb.clone()));
                assert_eq!(a.cmp(&b), la.cmp(lb), "{la:?} vs {lb:?}");
            }
        }
    }

    #[test]
    fn membership_and_differences() {
        let all = PartSet::full(130);
        assert_eq!(all.len(), 130);
        let some = PartSet::of(130, [3, 64, 129]);
        assert!(some.is_subset(&all) && !all.is_subset(&some));
        let rest = all.minus(&some);
        assert_eq!(rest.len(), 127);
        assert!(!rest.contains(64) && rest.contains(65));
        let mut s = PartSet::empty(130);
        assert!(s.is_empty() && s.insert(7) && !s.insert(7));
    }
}
