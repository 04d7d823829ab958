//! The AND/OR graph built top-down from the whole assembly: each node's feasible
//! decompositions, then its counts, measures and precedence relations.

use super::enumerate::{connected_decompositions, decompositions, Dbgs, MAX_IDEALS};
use super::measures::{loosest, measures, stack};
use super::precedence::{self, Precedence};
use super::states::state_graph;
use super::{binomial, AndOrGraph, Arc, Hyperarc, Weights};
use crate::error::{Error, Result};
use crate::geom::FastMap;
use crate::graph;
use crate::model::{PartId, PartSet};
use crate::plan::Context;

/// The AND/OR graph and its nodes as part sets (node 0 the whole assembly); fails
/// when it would exceed `max_nodes` nodes.
pub fn and_or_graph(
    ctx: &Context,
    allow_disconnected: bool,
    max_nodes: usize,
    weights: Weights,
) -> Result<(AndOrGraph, Vec<PartSet>)> {
    let ndbg = ctx.ndbg();
    let grown = Grown::of(ctx, allow_disconnected, max_nodes)?;
    let (nodes, arcs) = (&grown.nodes, &grown.arcs);
    // Children are smaller than parents: bottom-up by size.
    let mut order: Vec<usize> = (0..nodes.len()).collect();
    order.sort_by_key(|&i| nodes[i].len());
    let (trees, sequences) = tree_counts(nodes, arcs, &order);
    let (states, state_edges) = state_graph(nodes, arcs).unzip();
    let complexity: Vec<u32> = arcs.iter().map(|a| a.2.complexity(&grown.widest)).collect();
    let measures = measures(
        nodes,
        arcs,
        &order,
        &grown.freedom,
        &complexity,
        weights,
        stack(ctx),
    );
    let precedence = if allow_disconnected {
        Precedence::Skipped {
            reason: "precedence relations assume connected subassemblies".into(),
        }
    } else {
        precedence_of(ndbg.part_count(), ndbg.contacts(), nodes, arcs, &trees)
    };
    let names = |set: &PartSet| ctx.names_of(set);
    let graph = AndOrGraph {
        approximate: ndbg.approximate(),
        interference: ndbg.tolerance().accepted_interference(),
        nodes: nodes.iter().map(names).collect(),
        freedom: grown.freedom,
        hyperarcs: grown
            .arcs
            .iter()
            .zip(complexity)
            .map(|((node, parts, split), complexity)| Hyperarc {
                node: *node,
                parts: *parts,
                direction: split.direction,
                complexity,
            })
            .collect(),
        trees: trees[0],
        sequences: sequences[0],
        states,
        state_edges,
        measures,
        connections: ndbg
            .contacts()
            .iter()
            .map(|&(a, b)| [a, b].map(|p| ctx.name(p).to_string()))
            .collect(),
        precedence,
    };
    Ok((graph, grown.nodes))
}

/// The nodes and hyperarcs reached from the whole assembly, with each node's D(n)
/// and, per DBG, the widest kind of cell it holds on (0 vertex, 1 edge, 2 face).
struct Grown {
    nodes: Vec<PartSet>,
    arcs: Vec<Arc>,
    freedom: Vec<u32>,
    widest: Vec<u32>,
}

impl Grown {
    fn of(ctx: &Context, allow_disconnected: bool, max_nodes: usize) -> Result<Grown> {
        let ndbg = ctx.ndbg();
        let contacts = graph::both_ways(ndbg.contacts());
        let all = PartSet::full(ndbg.part_count());
        let mut index: FastMap<PartSet, usize> = FastMap::default();
        index.insert(all.clone(), 0);
        let mut nodes = vec![all];
        let mut arcs: Vec<Arc> = Vec::new();
        let mut widest = vec![0u32; ndbg.dbgs().len()];
        for c in ndbg.cells() {
            let w = &mut widest[c.dbg() as usize];
            *w = (*w).max(c.kind() as u32);
        }
        let dbgs = Dbgs::of(ndbg);
        let mut freedom = Vec::new();
        let mut k = 0;
        while k < nodes.len() {
            let set = nodes[k].clone();
            k += 1;
            freedom.resize(k, 0);
            if set.len() < 2 {
                continue;
            }
            let graphs = dbgs.restricted(&set);
            freedom[k - 1] = loosest(&graphs, &widest);
            // Whichever enumeration stays small: closures of the DBGs (few where parts
            // are held), or connected subsets (few where everything slides, as in a
            // tower).
            let budget = (!allow_disconnected).then_some(MAX_IDEALS);
            let splits = match decompositions(&set, &graphs, budget) {
                Some(splits) => splits,
                None => connected_decompositions(&set, &graphs, &contacts)?,
            };
            for (s1, split) in splits {
                let s2 = set.minus(&s1);
                let halves_connected =
                    graph::connected(&contacts, &s1) && graph::connected(&contacts, &s2);
                if !(allow_disconnected || halves_connected) {
                    continue;
                }
                let mut ids = [0; 2];
                for (slot, part) in [s1, s2].into_iter().enumerate() {
                    let next = nodes.len();
                    ids[slot] = *index.entry(part.clone()).or_insert_with(|| {
                        nodes.push(part);
                        next
                    });
                }
                if nodes.len() > max_nodes {
                    return Err(Error::Usage(format!(
                        "the AND/OR graph has more than {max_nodes} nodes; raise --max-nodes"
                    )));
                }
                arcs.push((k - 1, ids, split));
            }
        }
        Ok(Grown {
            nodes,
            arcs,
            freedom,
            widest,
        })
    }
}

/// Per node, its assembly trees and linear sequences, bottom-up in `order`.
fn tree_counts(nodes: &[PartSet], arcs: &[Arc], order: &[usize]) -> (Vec<u128>, Vec<u128>) {
    let mut trees = vec![0u128; nodes.len()];
    let mut sequences = vec![0u128; nodes.len()];
    for &i in order {
        if nodes[i].len() == 1 {
            trees[i] = 1;
            sequences[i] = 1;
            continue;
        }
        for (_, [a, b], _) in arcs.iter().filter(|x| x.0 == i) {
            let (ta, tb) = (nodes[*a].len() as u128 - 1, nodes[*b].len() as u128 - 1);
            trees[i] += trees[*a] * trees[*b];
            sequences[i] += sequences[*a] * sequences[*b] * binomial(ta + tb, ta);
        }
    }
    (trees, sequences)
}

/// The precedence relations of the complete decompositions (both halves with a
/// tree), over states as bit masks of at most 64 parts (the relations enumerate
/// states exhaustively, so they are for small products anyway).
fn precedence_of(
    n: usize,
    contacts: &[(PartId, PartId)],
    nodes: &[PartSet],
    arcs: &[Arc],
    trees: &[u128],
) -> Precedence {
    let mask = |set: &PartSet| set.iter().fold(0u64, |m, p| m | 1 << p);
    let mut complete: FastMap<u64, Vec<[u64; 2]>> = FastMap::default();
    if n <= 64 {
        for (node, [a, b], _) in arcs {
            if trees[*a] > 0 && trees[*b] > 0 {
                complete
                    .entry(mask(&nodes[*node]))
                    .or_default()
                    .push([mask(&nodes[*a]), mask(&nodes[*b])]);
            }
        }
    }
    let splits = |block: u64| complete.get(&block).cloned().unwrap_or_default();
    precedence::relations(n, contacts, &splits)
}
