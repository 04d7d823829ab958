//! The directed graph of assembly states, counted.

use super::Arc;
use crate::model::PartSet;
use std::collections::{HashMap, HashSet};

/// States of the directed graph of assembly states enumerated before giving up.
pub const MAX_STATES: usize = 100_000;

/// The directed graph of assembly states: partitions of the parts into AND/OR nodes,
/// from the whole assembly down to single parts; an edge applies one decomposition.
/// Its node and edge counts, or `None` beyond [`MAX_STATES`] states.
pub(super) fn state_graph(nodes: &[PartSet], arcs: &[Arc]) -> Option<(usize, usize)> {
    let mut by_node: HashMap<usize, Vec<[usize; 2]>> = HashMap::new();
    for (node, parts, _) in arcs {
        by_node.entry(*node).or_default().push(*parts);
    }
    let mut seen: HashSet<Vec<usize>> = HashSet::from([vec![0]]);
    let mut todo = vec![vec![0usize]];
    let mut edges = 0;
    while let Some(state) = todo.pop() {
        for (k, &block) in state.iter().enumerate() {
            if nodes[block].len() < 2 {
                continue;
            }
            for parts in by_node.get(&block).into_iter().flatten() {
                let mut next: Vec<usize> = state
                    .iter()
                    .enumerate()
                    .filter(|(j, _)| *j != k)
                    .map(|(_, &b)| b)
                    .collect();
                next.extend(parts);
                next.sort_unstable();
                edges += 1;
                if seen.insert(next.clone()) {
                    if seen.len() > MAX_STATES {
                        return None;
                    }
                    todo.push(next);
                }
            }
        }
    }
    Some((seen.len(), edges))
}
