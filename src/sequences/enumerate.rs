//! The feasible decompositions of one AND/OR node: from the ideals of each distinct
//! DBG restricted to it, or, where those are too many, from its connected subsets.

use super::Split;
use crate::blocking::Ndbg;
use crate::error::{Error, Result};
use crate::geom::{FastMap, FastSet, Vec3};
use crate::graph;
use crate::model::{PartId, PartSet};
use fixedbitset::FixedBitSet;
use petgraph::algo::condensation;
use petgraph::graph::{DiGraph, NodeIndex};
use std::collections::BTreeMap;

/// Ideals enumerated per subassembly before connected subsets are tried instead.
pub(super) const MAX_IDEALS: usize = 100_000;

/// Connected subsets of a subassembly enumerated per node before giving up.
const MAX_CONNECTED_SUBSETS: usize = 2_000_000;

/// The DBGs restricted to a subassembly, alike ones once: the arcs within it, the
/// DBGs (with a cell) that restrict to them, and a direction of one of their cells (a
/// witness for whatever leaves: free sets are closed, so an edge point of a face
/// serves the face).
pub(super) struct Restricted {
    pub(super) arcs: Vec<(PartId, PartId)>,
    pub(super) dbgs: Vec<u32>,
    witness: Vec3,
}

/// Every DBG with a cell, restricted to `set`, alike ones merged (in the order of
/// their first DBG).
pub(super) fn restricted(ndbg: &Ndbg, set: &PartSet) -> Vec<Restricted> {
    let mut witness: Vec<Option<Vec3>> = vec![None; ndbg.dbgs().len()];
    for c in ndbg.cells() {
        witness[c.dbg() as usize].get_or_insert(c.site().point);
    }
    let mut out: Vec<Restricted> = Vec::new();
    let mut seen: FastMap<Vec<(PartId, PartId)>, usize> = FastMap::default();
    for (g, (dbg, w)) in ndbg.dbgs().iter().zip(witness).enumerate() {
        let Some(witness) = w else { continue };
        let arcs: Vec<(PartId, PartId)> = set
            .iter()
            .flat_map(|a| dbg.blockers_of(a).iter().filter(|x| set.contains(x.1)))
            .copied()
            .collect();
        match seen.get(&arcs) {
            Some(&k) => out[k].dbgs.push(g as u32),
            None => {
                seen.insert(arcs.clone(), out.len());
                out.push(Restricted {
                    arcs,
                    dbgs: vec![g as u32],
                    witness,
                });
            }
        }
    }
    out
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
    let mut splits: BTreeMap<PartSet, Split> = Default::default();
    for r in graphs {
        let mut graph: DiGraph<PartId, ()> = DiGraph::new();
        let node: FastMap<PartId, _> = set.iter().map(|p| (p, graph.add_node(p))).collect();
        for (a, b) in &r.arcs {
            graph.add_edge(node[a], node[b], ());
        }
        let dag = condensation(graph, true);
        for ideal in ideals(&dag, &mut left)? {
            let members = ideal.iter().flat_map(|&c| dag[c].iter().copied());
            let side = PartSet::of(set.capacity(), members);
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
    Some(splits.into_iter().collect())
}

/// The non-empty successor-closed sets of SCCs of a condensation DAG: unions of the
/// SCCs' closures, grown one closure at a time (as bit sets over the SCCs, not parts).
/// `None` once more than `left` have been found in all.
fn ideals(dag: &DiGraph<Vec<PartId>, ()>, left: &mut usize) -> Option<Vec<Vec<NodeIndex>>> {
    let n = dag.node_count();
    // Successor closure of each SCC, sinks first (the order is topological).
    let order = petgraph::algo::toposort(dag, None).expect("a condensation is acyclic");
    let mut reach: Vec<FixedBitSet> = vec![FixedBitSet::with_capacity(n); n];
    for v in order.into_iter().rev() {
        let mut r = FixedBitSet::with_capacity(n);
        r.insert(v.index());
        for w in dag.neighbors(v) {
            r.union_with(&reach[w.index()]);
        }
        reach[v.index()] = r;
    }
    let mut out: FastSet<FixedBitSet> = FastSet::default();
    let mut frontier: Vec<FixedBitSet> = vec![FixedBitSet::with_capacity(n)];
    while !frontier.is_empty() {
        let mut next = Vec::new();
        for base in &frontier {
            for (i, closure) in reach.iter().enumerate() {
                if base.contains(i) {
                    continue;
                }
                let mut s = base.clone();
                s.union_with(closure);
                if !out.contains(&s) {
                    *left = left.checked_sub(1)?;
                    out.insert(s.clone());
                    next.push(s);
                }
            }
        }
        frontier = next;
    }
    let mut ideals: Vec<Vec<NodeIndex>> = out
        .into_iter()
        .map(|s| s.ones().map(NodeIndex::new).collect())
        .collect();
    ideals.sort();
    Some(ideals)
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
    let mut splits: BTreeMap<PartSet, Split> = Default::default();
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
    Ok(splits.into_iter().collect())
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
    splits: &mut BTreeMap<PartSet, Split>,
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
