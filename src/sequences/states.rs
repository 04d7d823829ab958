//! The directed graph of assembly states, counted.

use super::Arc;
use crate::geom::{FastMap, FastSet};
use crate::model::PartSet;

/// States of the directed graph of assembly states enumerated before giving up.
pub const MAX_STATES: usize = 100_000;

/// The directed graph of assembly states: partitions of the parts into AND/OR nodes,
/// from the whole assembly down to single parts; an edge applies one decomposition.
/// Its node and edge counts, or `None` beyond [`MAX_STATES`] states.
pub(super) fn state_graph(nodes: &[PartSet], arcs: &[Arc]) -> Option<(usize, usize)> {
    let mut by_node: FastMap<usize, Vec<[usize; 2]>> = FastMap::default();
    for (node, parts, _) in arcs {
        by_node.entry(*node).or_default().push(*parts);
    }
    // At least this many states come from each node alone (children first, as they
    // are smaller): itself, or those of one of its decompositions' two children side
    // by side, all distinct. Past the limit, the count is not enumerated to find so.
    let mut order: Vec<usize> = (0..nodes.len()).collect();
    order.sort_by_key(|&n| nodes[n].len());
    let mut least = vec![1usize; nodes.len()];
    for n in order {
        for [a, b] in by_node.get(&n).into_iter().flatten() {
            least[n] = least[n].max(least[*a].saturating_mul(least[*b]).saturating_add(1));
        }
    }
    if least[0] > MAX_STATES {
        return None;
    }
    // A state is its blocks' node indices, ascending; the successor of a state by a
    // decomposition of one block is built in one buffer, kept only when new.
    let mut seen: FastSet<Vec<u32>> = FastSet::from_iter([vec![0]]);
    let mut todo = vec![vec![0u32]];
    let mut next = Vec::new();
    let mut edges = 0;
    while let Some(state) = todo.pop() {
        for (k, &block) in state.iter().enumerate() {
            for &[a, b] in by_node.get(&(block as usize)).into_iter().flatten() {
                next.clear();
                next.extend_from_slice(&state[..k]);
                next.extend_from_slice(&state[k + 1..]);
                for c in [a, b] {
                    let at = next.partition_point(|&x| x < c as u32);
                    next.insert(at, c as u32);
                }
                edges += 1;
                if !seen.contains(&next) {
                    if seen.len() == MAX_STATES {
                        return None;
                    }
                    seen.insert(next.clone());
                    todo.push(next.clone());
                }
            }
        }
    }
    Some((seen.len(), edges))
}

#[cfg(test)]
mod tests {
    use super::super::Split;
    use super::*;

    /// A tower of `n` parts where every interval splits anywhere: its states are the
    /// partitions of the parts into intervals, 2^(n−1), with one edge per state and
    /// cut between two parts of one of its intervals.
    fn tower(n: usize) -> (Vec<PartSet>, Vec<Arc>) {
        let intervals: Vec<(usize, usize)> = (0..n)
            .flat_map(|i| (i + 1..=n).map(move |j| (i, j)))
            .filter(|&(i, j)| (i, j) != (0, n))
            .collect();
        let mut all = vec![(0, n)];
        all.extend(intervals);
        let node = |i: usize, j: usize| all.iter().position(|&x| x == (i, j)).unwrap();
        let nodes = all
            .iter()
            .map(|&(i, j)| PartSet::of(n, (i as u32)..(j as u32)))
            .collect();
        let mut arcs = Vec::new();
        for &(i, j) in &all {
            for k in i + 1..j {
                let split = Split {
                    direction: [0.0, 0.0, 1.0],
                    leaves: [Vec::new(), Vec::new()],
                };
                arcs.push((node(i, j), [node(i, k), node(k, j)], split));
            }
        }
        (nodes, arcs)
    }

    #[test]
    fn states_are_counted_or_known_too_many() {
        let (nodes, arcs) = tower(10);
        // 2^9 states; from each, one edge per cut inside its intervals: the 9 cuts
        // each lie inside an interval in half of the states.
        assert_eq!(state_graph(&nodes, &arcs), Some((512, 9 * 256)));
        // 2^39 states: beyond the limit by the bound alone, nothing enumerated.
        let (nodes, arcs) = tower(40);
        assert_eq!(state_graph(&nodes, &arcs), None);
        // 2^19 states, the bound below the limit: enumerated until past it.
        let (nodes, arcs) = tower(20);
        assert_eq!(state_graph(&nodes, &arcs), None);
    }
}
