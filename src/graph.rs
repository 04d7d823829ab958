//! Graph algorithms over blocking graphs and contact graphs restricted to a set of
//! parts, as free functions over plain data (petgraph's style): a graph is its arcs
//! `(from, to)` sorted, so the arcs out of a part are one contiguous run; a contact
//! graph lists each contact both ways.
//!
//! In a DBG, arc `a → b` means `a` is blocked by `b`: the parts `a` reaches must move
//! with it, and a strongly connected set cannot be split along that direction.

use crate::geom::FastMap;
use crate::model::{PartId, PartSet};
use petgraph::graph::DiGraph;

/// The arcs out of `p`.
pub fn out_of(arcs: &[(PartId, PartId)], p: PartId) -> &[(PartId, PartId)] {
    let lo = arcs.partition_point(|a| a.0 < p);
    let hi = lo + arcs[lo..].partition_point(|a| a.0 <= p);
    &arcs[lo..hi]
}

/// The parts of `within` that `from` reaches through arcs inside `within` (itself
/// included): what must move with `from`.
pub fn reached(arcs: &[(PartId, PartId)], within: &PartSet, from: PartId) -> PartSet {
    let mut seen = PartSet::of(within.capacity(), [from]);
    let mut todo = vec![from];
    while let Some(x) = todo.pop() {
        for &(_, y) in out_of(arcs, x) {
            if within.contains(y) && seen.insert(y) {
                todo.push(y);
            }
        }
    }
    seen
}

/// Whether the contacts (each listed both ways, sorted) inside `within` connect it.
pub fn connected(contacts: &[(PartId, PartId)], within: &PartSet) -> bool {
    within
        .iter()
        .next()
        .is_none_or(|first| reached(contacts, within, first).len() == within.len())
}

/// Unordered pairs as a graph with each pair both ways, sorted.
pub fn both_ways(pairs: &[(PartId, PartId)]) -> Vec<(PartId, PartId)> {
    let mut arcs: Vec<(PartId, PartId)> =
        pairs.iter().flat_map(|&(a, b)| [(a, b), (b, a)]).collect();
    arcs.sort_unstable();
    arcs.dedup();
    arcs
}

/// A graph as bit rows, dense: row `p` holds the parts `p` has arcs to, so a search
/// within a set is a few word operations per part reached. For the many reachability
/// questions asked of one small graph (the refinement asks one per subassembly).
pub struct Rows {
    n: usize,
    words: usize,
    bits: Vec<usize>,
}

impl Rows {
    /// The rows of `arcs` over parts `0..n`.
    pub fn of(n: usize, arcs: &[(PartId, PartId)]) -> Rows {
        let words = n.div_ceil(usize::BITS as usize);
        let mut bits = vec![0usize; n * words];
        for &(a, b) in arcs {
            let b = b as usize;
            bits[a as usize * words + b / usize::BITS as usize] |= 1 << (b % usize::BITS as usize);
        }
        Rows { n, words, bits }
    }

    /// [`reached`] by word operations.
    pub fn reached(&self, within: &PartSet, from: PartId) -> PartSet {
        let (w, bits) = (self.words, usize::BITS as usize);
        let mask = within.blocks();
        let mut seen = vec![0usize; w];
        seen[from as usize / bits] |= 1 << (from as usize % bits);
        let mut todo = vec![from as usize];
        while let Some(x) = todo.pop() {
            for (i, row) in self.bits[x * w..(x + 1) * w].iter().enumerate() {
                let mut new = row & mask[i] & !seen[i];
                seen[i] |= new;
                while new != 0 {
                    todo.push(i * bits + new.trailing_zeros() as usize);
                    new &= new - 1;
                }
            }
        }
        PartSet::from_blocks(self.n, seen)
    }

    /// Whether row `a` holds `b`.
    fn has(&self, a: PartId, b: PartId) -> bool {
        let (a, b) = (a as usize, b as usize);
        self.bits[a * self.words + b / usize::BITS as usize] >> (b % usize::BITS as usize) & 1 == 1
    }
}

/// Up to how many parts [`Reach`] keeps every part's reach (n² bits: 32 MiB here).
const DENSE_REACH: usize = 1 << 14;

/// Whether one part reaches another through a graph's arcs, over every part, for
/// many questions about one graph: every part's reach at once up to [`DENSE_REACH`]
/// parts, beyond that each asking part's reach searched once.
pub enum Reach<'a> {
    Dense(Rows),
    Searched {
        arcs: &'a [(PartId, PartId)],
        all: PartSet,
        seen: FastMap<PartId, PartSet>,
    },
}

impl<'a> Reach<'a> {
    /// The reach of `arcs` (sorted) over parts `0..n`.
    pub fn of(n: usize, arcs: &'a [(PartId, PartId)]) -> Reach<'a> {
        if n > DENSE_REACH {
            return Reach::Searched {
                arcs,
                all: PartSet::full(n),
                seen: FastMap::default(),
            };
        }
        let mut graph = DiGraph::<(), (), PartId>::with_capacity(n, arcs.len());
        for _ in 0..n {
            graph.add_node(());
        }
        graph.extend_with_edges(arcs);
        // Tarjan's components come successors first: a component's reach is its
        // members and their successors' reaches, all known when it comes.
        let words = n.div_ceil(usize::BITS as usize);
        let mut rows = Rows {
            n,
            words,
            bits: vec![0usize; n * words],
        };
        let mut row = vec![0usize; words];
        for component in petgraph::algo::tarjan_scc(&graph) {
            row.fill(0);
            for v in &component {
                let v = v.index();
                row[v / usize::BITS as usize] |= 1 << (v % usize::BITS as usize);
                for &(_, y) in out_of(arcs, v as PartId) {
                    let y = y as usize;
                    for (r, b) in row.iter_mut().zip(&rows.bits[y * words..(y + 1) * words]) {
                        *r |= b;
                    }
                }
            }
            for v in &component {
                let v = v.index();
                rows.bits[v * words..(v + 1) * words].copy_from_slice(&row);
            }
        }
        Reach::Dense(rows)
    }

    /// Whether `a` reaches `b`.
    pub fn reaches(&mut self, a: PartId, b: PartId) -> bool {
        match self {
            Reach::Dense(rows) => rows.has(a, b),
            Reach::Searched { arcs, all, seen } => seen
                .entry(a)
                .or_insert_with(|| reached(arcs, all, a))
                .contains(b),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 0 → 1 → 2 → 0 (a cycle), 2 → 3, 4 alone.
    fn sample() -> Vec<(PartId, PartId)> {
        let mut arcs = vec![(0, 1), (1, 2), (2, 0), (2, 3)];
        arcs.sort_unstable();
        arcs
    }

    #[test]
    fn reach_and_closure_stay_within_the_set() {
        let arcs = sample();
        let all = PartSet::full(5);
        assert_eq!(reached(&arcs, &all, 0).to_vec(), vec![0, 1, 2, 3]);
        assert_eq!(reached(&arcs, &all, 3).to_vec(), vec![3]);
        let without_1 = PartSet::of(5, [0, 2, 3, 4]);
        assert_eq!(reached(&arcs, &without_1, 0).to_vec(), vec![0]);
        assert_eq!(reached(&arcs, &without_1, 2).to_vec(), vec![0, 2, 3]);
        // Bit rows give the same, across block boundaries too.
        let far: Vec<(PartId, PartId)> = vec![(0, 70), (5, 0), (70, 129), (129, 3)];
        let (rows, big) = (Rows::of(130, &far), PartSet::full(130));
        for p in [0, 3, 5, 70, 129] {
            assert_eq!(rows.reached(&big, p), reached(&far, &big, p));
        }
        let no_70 = big.minus(&PartSet::of(130, [70]));
        assert_eq!(rows.reached(&no_70, 5).to_vec(), vec![0, 5]);
    }

    #[test]
    fn reach_over_components_is_the_search_from_each_part() {
        // Two cycles across block boundaries, one leading into the other, and a tail.
        let mut arcs: Vec<(PartId, PartId)> = vec![
            (0, 70),
            (70, 5),
            (5, 0),
            (5, 129),
            (129, 100),
            (100, 129),
            (3, 0),
        ];
        arcs.sort_unstable();
        let all = PartSet::full(130);
        let mut dense = Reach::of(130, &arcs);
        assert!(matches!(dense, Reach::Dense(_)));
        let mut searched = Reach::Searched {
            arcs: &arcs,
            all: all.clone(),
            seen: FastMap::default(),
        };
        for a in [0, 3, 5, 70, 100, 129, 64] {
            let r = reached(&arcs, &all, a);
            for b in 0..130 {
                assert_eq!(dense.reaches(a, b), r.contains(b), "{a} → {b}");
                assert_eq!(searched.reaches(a, b), r.contains(b), "{a} → {b}");
            }
        }
        assert!(dense.reaches(3, 100) && !dense.reaches(100, 3));
    }

    #[test]
    fn contact_connection() {
        let contacts = both_ways(&[(0, 1), (2, 3)]);
        assert!(connected(&contacts, &PartSet::of(4, [0, 1])));
        assert!(!connected(&contacts, &PartSet::of(4, [0, 1, 2])));
        assert!(connected(&contacts, &PartSet::of(4, [3])));
    }
}
