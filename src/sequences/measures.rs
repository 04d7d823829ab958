//! Measures of the AND/OR graph (Wilson & Latombe; Sanderson et al.): D(n), C(h),
//! the best trees by depth, moving parts, weight and orders, and the fewest changes
//! of direction.

use super::enumerate::Restricted;
use super::{binomial, Arc, ChosenTree, Measures, Stack, Weights};
use crate::blocking::CellKind;
use crate::geom::FastMap;
use crate::model::{PartId, PartSet};
use crate::plan::Context;

/// D(n): the relative degrees of freedom of a node's loosest way apart, from the
/// widest cell kind among the DBGs in which some part of it leaves (`graphs`): 0 when
/// nothing can leave, 1 along isolated directions (vertex cells: exact fits), 2 along
/// arcs (edge cells), 3 over open sets (faces: free to move in a cone).
pub(super) fn loosest(graphs: &[Restricted], widest: &[u32]) -> u32 {
    graphs
        .iter()
        .flat_map(|r| r.dbgs.iter().map(|&g| widest[g as usize] + 1))
        .max()
        .unwrap_or(0)
}

/// The hyperarc each node's best value came from (`usize::MAX` for none).
fn choices<T: Copy>(best: &[Option<(T, usize)>]) -> Vec<usize> {
    best.iter().map(|b| b.map_or(usize::MAX, |x| x.1)).collect()
}

/// The hyperarcs of a tree from node `root` down, following `choice` (a hyperarc
/// index per node, `usize::MAX` for single parts).
fn tree_of(choice: &[usize], arcs: &[Arc], root: usize) -> Vec<usize> {
    let mut tree = Vec::new();
    let mut todo = vec![root];
    while let Some(i) = todo.pop() {
        if choice[i] != usize::MAX {
            tree.push(choice[i]);
            todo.extend(arcs[choice[i]].1);
        }
    }
    tree
}

/// Best trees bottom-up: `order` lists nodes by size, so children come first.
pub(super) fn measures(
    nodes: &[PartSet],
    arcs: &[Arc],
    order: &[usize],
    freedom: &[u32],
    complexity: &[u32],
    weights: Weights,
    stack: Option<Stack>,
) -> Measures {
    let n = nodes.len();
    let mut depth: Vec<Option<(u32, usize)>> = vec![None; n];
    let mut moving: Vec<Option<u32>> = vec![None; n];
    let mut linear = vec![false; n];
    let mut cost: Vec<Option<(f64, usize)>> = vec![None; n];
    let mut orders: Vec<Option<(u128, usize)>> = vec![None; n];
    for &i in order {
        if nodes[i].len() == 1 {
            depth[i] = Some((0, usize::MAX));
            moving[i] = Some(0);
            linear[i] = true;
            cost[i] = Some((0.0, usize::MAX));
            orders[i] = Some((1, usize::MAX));
            continue;
        }
        for (k, (_, [a, b], _)) in arcs.iter().enumerate().filter(|x| x.1 .0 == i) {
            if let (Some((da, _)), Some((db, _))) = (depth[*a], depth[*b]) {
                let d = 1 + da.max(db);
                if depth[i].is_none_or(|(best, _)| d < best) {
                    depth[i] = Some((d, k));
                }
            }
            if let (Some(ma), Some(mb)) = (moving[*a], moving[*b]) {
                let m = ma + mb + nodes[*a].len().min(nodes[*b].len()) as u32;
                moving[i] = Some(moving[i].map_or(m, |x| x.min(m)));
            }
            let single = nodes[*a].len() == 1 || nodes[*b].len() == 1;
            linear[i] |= single && linear[*a] && linear[*b];
            if let (Some((ca, _)), Some((cb, _))) = (cost[*a], cost[*b]) {
                let c = weights.freedom * f64::from(freedom[i])
                    + weights.complexity * f64::from(complexity[k])
                    + ca
                    + cb;
                if cost[i].is_none_or(|(best, _)| c < best) {
                    cost[i] = Some((c, k));
                }
            }
            if let (Some((oa, _)), Some((ob, _))) = (orders[*a], orders[*b]) {
                let (ta, tb) = (nodes[*a].len() as u128 - 1, nodes[*b].len() as u128 - 1);
                let o = oa * ob * binomial(ta + tb, ta);
                if orders[i].is_none_or(|(best, _)| o > best) {
                    orders[i] = Some((o, k));
                }
            }
        }
    }
    let tree = |choice: Vec<usize>| tree_of(&choice, arcs, 0);
    Measures {
        feasible: depth[0].is_some(),
        linearizable: linear[0],
        min_depth: depth[0].map(|d| d.0),
        min_moving_parts: moving[0],
        min_direction_changes: direction_changes(nodes, arcs, order),
        shallowest_tree: tree(choices(&depth)),
        lightest: cost[0].map(|(value, _)| ChosenTree {
            value,
            tree: tree(choices(&cost)),
        }),
        most_orders: orders[0].map(|(value, _)| ChosenTree {
            value,
            tree: tree(choices(&orders)),
        }),
        stack,
    }
}

/// The product as a stack ([`Stack`]), if one of its DBGs is acyclic: a DBG whose
/// order leaves the heaviest part last (the base the rest leaves) before one that
/// does not, then the widest cell (faces, then edges, then vertices); its direction
/// one where the DBG evaluated from scratch is acyclic too. Complete over a lazy
/// NDBG: a direction in a cell is no freer than the cell's point.
pub(super) fn stack(ctx: &Context) -> Option<Stack> {
    let ndbg = ctx.ndbg();
    let n = ndbg.part_count();
    let base = ctx.heaviest(&PartSet::full(n));
    let order_of = |arcs: &[(PartId, PartId)]| removal_order(arcs, n, base);
    let orders: Vec<Option<bool>> = ndbg
        .dbgs()
        .iter()
        .map(|g| order_of(g.arcs()).map(|o| o.last() == Some(&base)))
        .collect();
    let mut cells: Vec<_> = ndbg
        .cells()
        .iter()
        .filter_map(|c| Some((!orders[c.dbg() as usize]?, c)))
        .collect();
    cells.sort_by_key(|(not_last, c)| {
        let kind = match c.kind() {
            CellKind::Face => 0,
            CellKind::Edge => 1,
            CellKind::Vertex => 2,
        };
        (*not_last, kind)
    });
    cells.iter().find_map(|(_, cell)| {
        cell.sites().iter().find_map(|site| {
            site.witnesses(ndbg.tolerance()).into_iter().find_map(|d| {
                let order = order_of(ndbg.dbg_at(d).arcs())?;
                Some(Stack {
                    direction: (d + crate::geom::Vec3::ZERO).to_array(),
                    cell: cell.kind(),
                    order: order.into_iter().map(|p| ctx.name(p).to_string()).collect(),
                })
            })
        })
    })
}

/// The order in which parts leave one at a time along a DBG's direction, if it is
/// acyclic: each once the parts blocking it have left, the least index first, `base`
/// only when no other part can leave.
fn removal_order(arcs: &[(PartId, PartId)], n: usize, base: PartId) -> Option<Vec<PartId>> {
    let mut blockers = vec![0usize; n];
    let mut blocked_by: Vec<Vec<PartId>> = vec![Vec::new(); n];
    for &(a, b) in arcs {
        blockers[a as usize] += 1;
        blocked_by[b as usize].push(a);
    }
    let mut free: std::collections::BTreeSet<PartId> = (0..n as PartId)
        .filter(|&p| blockers[p as usize] == 0)
        .collect();
    let mut order = Vec::with_capacity(n);
    loop {
        let next = free
            .iter()
            .copied()
            .find(|&p| p != base)
            .or(free.first().copied());
        let Some(p) = next else { break };
        free.remove(&p);
        order.push(p);
        for &a in &blocked_by[p as usize] {
            blockers[a as usize] -= 1;
            if blockers[a as usize] == 0 {
                free.insert(a);
            }
        }
    }
    (order.len() == n).then_some(order)
}

/// The fewest changes of direction over the linear sequences (one part leaving at a
/// time): two steps share a direction when some cell lets both parts leave, i.e. they
/// leave in one DBG. `best[i][g]` is the fewest changes to take node `i` apart when
/// its first part leaves in DBG `g`.
fn direction_changes(nodes: &[PartSet], arcs: &[Arc], order: &[usize]) -> Option<u32> {
    let mut best: Vec<FastMap<u32, u32>> = vec![FastMap::default(); nodes.len()];
    // Per finished node, its fewest changes whatever DBG it starts in.
    let mut least: Vec<Option<u32>> = vec![None; nodes.len()];
    for &i in order.iter().filter(|&&i| nodes[i].len() > 1) {
        for (_, [a, b], split) in arcs.iter().filter(|x| x.0 == i) {
            // The half that is one part leaves; the other is taken apart next.
            for (single, rest, leaves) in [(*a, *b, &split.leaves[0]), (*b, *a, &split.leaves[1])] {
                if nodes[single].len() != 1 {
                    continue;
                }
                // The fewest changes to take `rest` apart after a step in DBG `g`:
                // starting in `g` costs nothing more, any other start one change.
                let after = |g: u32| -> Option<u32> {
                    if nodes[rest].len() == 1 {
                        return Some(0);
                    }
                    let same = best[rest].get(&g).copied();
                    let other = least[rest].map(|c| c + 1);
                    same.into_iter().chain(other).min()
                };
                let found: Vec<(u32, u32)> = leaves
                    .iter()
                    .filter_map(|&g| Some((g, after(g)?)))
                    .collect();
                for (g, c) in found {
                    let e = best[i].entry(g).or_insert(c);
                    *e = (*e).min(c);
                }
            }
        }
        least[i] = best[i].values().min().copied();
    }
    least[0]
}
