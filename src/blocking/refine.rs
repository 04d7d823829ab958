//! Refinement for subassemblies: the lazy arrangement holds every cell's DBG across
//! the cell for the whole assembly; for a subassembly, arcs implied only through
//! parts outside it bring their pairs in.

use super::{Ndbg, PartPair};
use crate::error::Result;
use crate::geom::FastMap;
use crate::graph::Rows;
use crate::model::{Assembly, PartId, PartSet};
use rayon::prelude::*;
use std::collections::BTreeSet;

impl Ndbg {
    /// Makes every cell's DBG restricted to each of `sets` hold across the cell. The
    /// lazy arrangement only guarantees that for the whole assembly: a distant arc
    /// implied at a cell's point through a part outside a set may not hold elsewhere
    /// in the cell. Such arcs bring their pairs in; says whether any did.
    pub fn refine_for(self, assembly: &Assembly, sets: &[PartSet]) -> Result<(Ndbg, bool)> {
        // Cells with distant arcs, those alike in DBG and distant arcs together (they
        // ask the same questions), each group with the arcs its included regions give
        // (they hold across the cell).
        let n = self.part_count;
        let mut group_of: FastMap<(u32, &[PartPair]), usize> = FastMap::default();
        let mut groups: Vec<Vec<usize>> = Vec::new();
        for (k, c) in self.cells.iter().enumerate() {
            if !c.distant().is_empty() {
                let next = groups.len();
                let g = *group_of.entry((c.dbg(), c.distant())).or_insert(next);
                if g == next {
                    groups.push(Vec::new());
                }
                groups[g].push(k);
            }
        }
        let included: Vec<Rows> = groups
            .par_iter()
            .map(|cells| {
                let c = &self.cells[cells[0]];
                let arcs = self.dbgs[c.dbg() as usize].arcs().iter();
                let arcs: Vec<PartPair> = arcs
                    .filter(|arc| c.distant().binary_search(arc).is_err())
                    .copied()
                    .collect();
                Rows::of(n, &arcs)
            })
            .collect();
        // (group, arc) with an arc not implied within some set.
        let open: BTreeSet<(usize, PartPair)> = sets
            .par_iter()
            .filter(|s| s.len() > 1)
            .flat_map_iter(|set| {
                let mut open = Vec::new();
                for (g, (cells, rows)) in groups.iter().zip(&included).enumerate() {
                    // Per searched part, what it reaches through the set's parts only.
                    let mut reached: FastMap<PartId, PartSet> = FastMap::default();
                    let inside = |f: &&PartPair| set.contains(f.0) && set.contains(f.1);
                    for &(a, b) in self.cells[cells[0]].distant().iter().filter(inside) {
                        let seen = reached.entry(a).or_insert_with(|| rows.reached(set, a));
                        if !seen.contains(b) {
                            open.push((g, (a, b)));
                        }
                    }
                }
                open
            })
            .collect();
        // Per cell, its open arcs (the set is ordered by group).
        let mut by_cell: Vec<(usize, Vec<PartPair>)> = Vec::new();
        for (g, arc) in open {
            match by_cell.last_mut() {
                Some((h, arcs)) if *h == g => arcs.push(arc),
                _ => by_cell.push((g, vec![arc])),
            }
        }
        let by_cell: Vec<(usize, Vec<PartPair>)> = by_cell
            .into_iter()
            .flat_map(|(g, arcs)| groups[g].iter().map(move |&k| (k, arcs.clone())))
            .collect();
        let needed: BTreeSet<(u32, u32)> = by_cell
            .into_par_iter()
            .flat_map_iter(|(k, arcs)| {
                let c = &self.cells[k];
                self.distant
                    .pairs_giving(c.site().point, c.site().side, &arcs)
                    .into_iter()
                    .map(|n| n.1)
            })
            .collect();
        if needed.is_empty() {
            return Ok((self, false));
        }
        let needed: Vec<(u32, u32)> = needed.into_iter().collect();
        let Ndbg {
            tolerance,
            mut regions,
            mut distant,
            contacts,
            rounds,
            ..
        } = self;
        regions.extend(distant.include(assembly, &needed, false)?.0);
        let refined = Ndbg::arrange(assembly, tolerance, distant, regions, contacts, rounds)?;
        Ok((refined, true))
    }
}
