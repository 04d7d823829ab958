//! Which parts of a subassembly can leave it alone: kept up to date as the planner
//! takes parts away one at a time, instead of re-testing every part against every DBG
//! at every step.

use crate::blocking::{Dbg, Ndbg};
use crate::model::{PartId, PartSet};
use std::collections::BTreeSet;

/// Per DBG and part of the tracked set, how many parts of the set block it; a part
/// is free alone where some DBG has none.
pub(super) struct LoneFreedom<'a> {
    dbgs: &'a [Dbg],
    /// Per part, the (DBG, part) pairs it blocks; made on the first part taken away.
    blocks: Vec<Vec<(u32, PartId)>>,
    set: PartSet,
    /// `blockers[g * n + p]`: the parts of the set blocking `p` in DBG `g`.
    blockers: Vec<u32>,
    /// Per part, the DBGs in which no part of the set blocks it.
    free_in: Vec<u32>,
}

impl<'a> LoneFreedom<'a> {
    pub(super) fn new(ndbg: &'a Ndbg) -> LoneFreedom<'a> {
        let n = ndbg.part_count();
        LoneFreedom {
            dbgs: ndbg.dbgs(),
            blocks: Vec::new(),
            set: PartSet::empty(n),
            blockers: vec![0; ndbg.dbgs().len() * n],
            free_in: vec![0; n],
        }
    }

    /// The parts of `set` free alone in some DBG, ascending. Cheap when `set` is the
    /// last set asked about with parts taken away; counted afresh otherwise.
    pub(super) fn free_of(&mut self, set: &PartSet) -> BTreeSet<PartId> {
        if set.is_subset(&self.set) {
            for q in self.set.minus(set).iter() {
                self.take(q);
            }
        } else {
            self.count(set);
        }
        set.iter()
            .filter(|&p| self.free_in[p as usize] > 0)
            .collect()
    }

    fn count(&mut self, set: &PartSet) {
        let n = set.capacity();
        self.set = set.clone();
        self.blockers.fill(0);
        self.free_in.fill(0);
        for (g, dbg) in self.dbgs.iter().enumerate() {
            for &(a, b) in dbg.arcs() {
                if set.contains(a) && set.contains(b) {
                    self.blockers[g * n + a as usize] += 1;
                }
            }
            for p in set.iter() {
                if self.blockers[g * n + p as usize] == 0 {
                    self.free_in[p as usize] += 1;
                }
            }
        }
    }

    /// Part `q` leaves the set: the parts it blocked lose a blocker.
    fn take(&mut self, q: PartId) {
        let n = self.set.capacity();
        if self.blocks.is_empty() {
            self.blocks = vec![Vec::new(); n];
            for (g, dbg) in self.dbgs.iter().enumerate() {
                for &(p, b) in dbg.arcs() {
                    self.blocks[b as usize].push((g as u32, p));
                }
            }
        }
        self.set.remove(q);
        for &(g, p) in &self.blocks[q as usize] {
            if self.set.contains(p) {
                let k = g as usize * n + p as usize;
                self.blockers[k] -= 1;
                if self.blockers[k] == 0 {
                    self.free_in[p as usize] += 1;
                }
            }
        }
    }
}
