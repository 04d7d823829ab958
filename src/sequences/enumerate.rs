//! The feasible decompositions of one AND/OR node: from the ideals of each distinct
//! DBG restricted to it, or, where those are too many, from its connected subsets.

use super::Split;
use crate::blocking::Ndbg;
use crate::error::{Error, Result};
use crate::geom::{FastMap, Vec3};
use crate::graph;
use crate::model::{PartId, PartSet};
use petgraph::algo::condensation;
use petgraph::graph::{DiGraph, NodeIndex};

/// Ideals enumerated per subassembly before connected subsets are tried instead.
pub(super) const MAX_IDEALS: usize = 100_000;

/// Connected subsets of a subassembly enumerated per node before giving up.
const MAX_CONNECTED_SUBSETS: usize = 2_000_000;

/// The DBGs restricted to a subassembly that let some part of it leave, alike ones
/// once: the arcs within it, the DBGs (with a cell) that restrict to them, and a
/// direction of one of their cells (a witness for whatever leaves: free sets are
/// closed, so an edge point of a face serves the face).
pub(super) struct Restricted {
    pub(super) arcs: Vec<(PartId, PartId)>,
    pub(super) dbgs: Vec<u32>,
    witness: Vec3,
}

/// Every DBG with a cell, with its arcs reversed (sorted) and a witness direction,
/// made once per AND/OR graph: most DBGs hold a node together (strongly connected
/// within it), which a search each way from one part tells before any graph is
/// built.
pub(super) struct Dbgs<'a> {
    ndbg: &'a Ndbg,
    dbgs: Vec<WithCell>,
}

/// A DBG with a cell: its index, its arcs reversed, and a direction of its cells.
struct WithCell {
    dbg: u32,
    backward: Vec<(PartId, PartId)>,
    witness: Vec3,
}

impl<'a> Dbgs<'a> {
    pub(super) fn of(ndbg: &'a Ndbg) -> Dbgs<'a> {
        let mut witness: Vec<Option<Vec3>> = vec![None; ndbg.dbgs().len()];
        for c in ndbg.cells() {
            witness[c.dbg() as usize].get_or_insert(c.site().point);
        }
        let dbgs = ndbg
            .dbgs()
            .iter()
            .zip(witness)
            .enumerate()
            .filter_map(|(g, (dbg, w))| {
                let mut back: Vec<(PartId, PartId)> =
                    dbg.arcs().iter().map(|&(a, b)| (b, a)).collect();
                back.sort_unstable();
                w.map(|witness| WithCell {
                    dbg: g as u32,
                    backward: back,
                    witness,
                })
            })
            .collect();
        Dbgs { ndbg, dbgs }
    }

    /// The DBGs restricted to `set` in which some part of it can leave, alike ones
    /// merged (in the order of their first DBG).
    pub(super) fn restricted(&self, set: &PartSet) -> Vec<Restricted> {
        let first = set.iter().next().expect("a node has parts");
        let mut out: Vec<Restricted> = Vec::new();
        let mut seen: FastMap<Vec<(PartId, PartId)>, usize> = FastMap::default();
        for WithCell {
            dbg: g,
            backward,
            witness,
        } in &self.dbgs
        {
            let dbg = &self.ndbg.dbgs()[*g as usize];
            let whole =
                |arcs: &[(PartId, PartId)]| graph::reached(arcs, set, first).len() == set.len();
            if whole(dbg.arcs()) && whole(backward) {
                continue;
            }
            let arcs: Vec<(PartId, PartId)> = set
                .iter()
                .flat_map(|a| dbg.blockers_of(a).iter().filter(|x| set.contains(x.1)))
                .copied()
                .collect();
            match seen.get(&arcs) {
                Some(&k) => out[k].dbgs.push(*g),
                None => {
                    seen.insert(arcs.clone(), out.len());
                    out.push(Restricted {
                        arcs,
                        dbgs: vec![*g],
                        witness: *witness,
                    });
                }
            }
        }
        out
    }
}

/// Every split of `set` some cell allows, from the ideals of each distinct DBG
/// restricted to `set`; `None` past `budget` ideals.
pub(super) fn decompositions(
    set: &PartSet,
    graphs: &[Restricted],
    budget: Option<usize>,
) -> Option<Vec<(PartSet, Split)>> {
    let mut left = budget.unwrap_or(usize::MAX);
    let first = set.iter().next().expect("a node has parts");
    let mut splits: FastMap<PartSet, Split> = FastMap::default();
    for r in graphs {
        let mut graph: DiGraph<PartId, ()> = DiGraph::new();
        let node: FastMap<PartId, _> = set.iter().map(|p| (p, graph.add_node(p))).collect();
        for (a, b) in &r.arcs {
            graph.add_edge(node[a], node[b], ());
        }
        let dag = condensation(graph, true);
        // A split both of whose halves are ideals takes its direction from the half
        // holding the first part.
        let mut sides = ideals(&dag, set.capacity(), &mut left)?;
        sides.sort_by_key(|side| !side.contains(first));
        for side in sides {
            if side.len() == set.len() {
                continue;
            }
            if side.contains(first) {
                record(&mut splits, side, true, r);
            } else {
                record(&mut splits, set.minus(&side), false, r);
            }
        }
    }
    Some(sorted(splits))
}

/// The non-empty successor-closed sets of SCCs of a condensation DAG, as the parts
/// they hold (of `n`), each once. `None` once more than `left` have been found in all.
fn ideals(dag: &DiGraph<Vec<PartId>, ()>, n: usize, left: &mut usize) -> Option<Vec<PartSet>> {
    let mut order = petgraph::algo::toposort(dag, None).expect("a condensation is acyclic");
    order.reverse();
    let mut found = Ideals {
        dag,
        order,
        chosen: vec![false; dag.node_count()],
        parts: PartSet::empty(n),
        out: Vec::new(),
        left,
    };
    found.decide(0)?;
    Some(found.out)
}

/// The search behind [`ideals`]: SCCs decided sinks first, each out and then, if all
/// its successors are in, in, so that every branch ends in a distinct ideal.
struct Ideals<'a> {
    dag: &'a DiGraph<Vec<PartId>, ()>,
    order: Vec<NodeIndex>,
    chosen: Vec<bool>,
    parts: PartSet,
    out: Vec<PartSet>,
    left: &'a mut usize,
}

impl Ideals<'_> {
    fn decide(&mut self, k: usize) -> Option<()> {
        let Some(&v) = self.order.get(k) else {
            if !self.parts.is_empty() {
                *self.left = self.left.checked_sub(1)?;
                self.out.push(self.parts.clone());
            }
            return Some(());
        };
        self.decide(k + 1)?;
        if self.dag.neighbors(v).all(|w| self.chosen[w.index()]) {
            self.chosen[v.index()] = true;
            self.dag[v].iter().for_each(|&p| {
                self.parts.insert(p);
            });
            self.decide(k + 1)?;
            self.chosen[v.index()] = false;
            self.dag[v].iter().for_each(|&p| {
                self.parts.remove(p);
            });
        }
        Some(())
    }
}

/// The splits of `set` into two connected halves where one half leaves in some DBG:
/// connected subsets are enumerated (each once, growing from its least part), which
/// stays small where ideals are many (nothing blocks sideways in a tower).
pub(super) fn connected_decompositions(
    set: &PartSet,
    graphs: &[Restricted],
    contacts: &[(PartId, PartId)],
) -> Result<Vec<(PartSet, Split)>> {
    let members = set.to_vec();
    let position: FastMap<PartId, usize> =
        members.iter().enumerate().map(|(k, &p)| (p, k)).collect();
    let neighbours: Vec<Vec<usize>> = members
        .iter()
        .map(|&a| {
            let near = graph::out_of(contacts, a).iter();
            near.filter_map(|(_, b)| position.get(b).copied()).collect()
        })
        .collect();
    // Per restricted DBG, its arcs as positions.
    let arcs: Vec<Vec<(usize, usize)>> = graphs
        .iter()
        .map(|r| {
            r.arcs
                .iter()
                .map(|(a, b)| (position[a], position[b]))
                .collect()
        })
        .collect();
    let parts = |inside: &[bool], keep: bool| {
        let chosen = (0..members.len()).filter(|&k| inside[k] == keep);
        PartSet::of(set.capacity(), chosen.map(|k| members[k]))
    };
    let mut splits: FastMap<PartSet, Split> = FastMap::default();
    let mut count = 0usize;
    let mut visit = |inside: &[bool]| -> Result<()> {
        count += 1;
        if count > MAX_CONNECTED_SUBSETS {
            return Err(Error::Usage(format!(
                "more than {MAX_CONNECTED_SUBSETS} connected subassemblies of a {}-part node to try",
                members.len()
            )));
        }
        let rest = parts(inside, false);
        if rest.is_empty() || !graph::connected(contacts, &rest) {
            return Ok(());
        }
        for (r, arcs) in graphs.iter().zip(&arcs) {
            if arcs.iter().any(|&(a, b)| inside[a] && !inside[b]) {
                continue;
            }
            let first = if inside[0] {
                parts(inside, true)
            } else {
                rest.clone()
            };
            record(&mut splits, first, inside[0], r);
        }
        Ok(())
    };
    let mut inside = vec![false; members.len()];
    for v in 0..members.len() {
        inside[v] = true;
        let extension: Vec<usize> = neighbours[v].iter().copied().filter(|&u| u > v).collect();
        grow(&mut inside, extension, v, &neighbours, &mut visit)?;
        inside[v] = false;
    }
    Ok(sorted(splits))
}

/// Connected subsets whose least position is `v` (Wernicke's ESU): extend by one part
/// of the extension, whose new neighbours above `v` that touch nothing chosen so far
/// join the extension; each subset comes once.
fn grow(
    inside: &mut Vec<bool>,
    mut extension: Vec<usize>,
    v: usize,
    neighbours: &[Vec<usize>],
    visit: &mut dyn FnMut(&[bool]) -> Result<()>,
) -> Result<()> {
    visit(inside)?;
    while let Some(w) = extension.pop() {
        let mut next = extension.clone();
        for &u in &neighbours[w] {
            let touches = inside[u] || neighbours[u].iter().any(|&x| inside[x]);
            if u > v && !touches && !next.contains(&u) {
                next.push(u);
            }
        }
        inside[w] = true;
        grow(inside, next, v, neighbours, visit)?;
        inside[w] = false;
    }
    Ok(())
}

/// Notes that in the DBGs of `r` the half `first` of a split (the one holding the
/// node's first part) leaves if `leaving_first`, else its complement does.
fn record(
    splits: &mut FastMap<PartSet, Split>,
    first: PartSet,
    leaving_first: bool,
    r: &Restricted,
) {
    let d = r.witness;
    let split = splits.entry(first).or_insert_with(|| Split {
        direction: if leaving_first { d } else { -d }.to_array(),
        leaves: Default::default(),
    });
    split.leaves[usize::from(!leaving_first)].extend(&r.dbgs);
}

/// The splits by their first half (the order reports and tie-breaks follow).
fn sorted(splits: FastMap<PartSet, Split>) -> Vec<(PartSet, Split)> {
    let mut splits: Vec<(PartSet, Split)> = splits.into_iter().collect();
    splits.sort_unstable_by(|a, b| a.0.cmp(&b.0));
    splits
}
