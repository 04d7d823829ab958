//! All assembly sequences (Sanderson, Zhang & Homem de Mello): the AND/OR graph of
//! feasible decompositions, its assembly trees and linear sequences, and the directed
//! graph of assembly states, all from the NDBG.
//!
//! A subassembly `S` decomposes into `S1 | S − S1` when some cell's DBG restricted to
//! `S` lets `S1` leave: `S1` is closed under "blocked by" (an ideal of the DBG's
//! condensation). Both halves must be connected in the graph of connections (parts in
//! contact), as in the paper, unless disconnected halves are allowed.

use crate::error::{Error, Result};
use crate::geom::{Assembly, Vec3};
use crate::ndbg::Ndbg;
use crate::plan::Context;
use crate::precedence::{self, Precedence};
use petgraph::algo::condensation;
use petgraph::graph::DiGraph;
use serde::Serialize;
use std::collections::{BTreeMap, HashMap, HashSet};

/// A decomposition of node `node` into nodes `parts`, with a direction for the first.
#[derive(Clone, Debug, Serialize)]
pub struct Hyperarc {
    pub node: usize,
    pub parts: [usize; 2],
    pub direction: [f64; 3],
    /// C(h): how precisely the task must be aimed: 0 when an open set of directions
    /// (a face cell) does it, 1 when only a one-parameter family (edge cells) does,
    /// 2 when only single directions (vertex cells: exact fits) do.
    pub complexity: u32,
}

#[derive(Clone, Debug, Serialize)]
pub struct AndOrGraph {
    /// Built on approximate convex pieces (`--decompose approx`).
    pub approximate: bool,
    /// Interference accepted as contact (`--interference`, relative to the model
    /// size), if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub interference: Option<f64>,
    /// Subassemblies (sorted part names); node 0 is the whole assembly.
    pub nodes: Vec<Vec<String>>,
    /// Per node, D(n): the relative degrees of freedom of its loosest way apart (0
    /// rigid or one part, 1 exact fit, 2 sliding along arcs of directions, 3 loose).
    pub freedom: Vec<u32>,
    pub hyperarcs: Vec<Hyperarc>,
    /// Assembly trees: ways to decompose the whole into single parts.
    pub trees: u128,
    /// Linear sequences: orderings of the N − 1 tasks of every tree.
    pub sequences: u128,
    /// Nodes and edges of the directed graph of assembly states; `None` beyond
    /// [`MAX_STATES`] states (it grows exponentially: 2^(n−1) for an n-part tower).
    pub states: Option<usize>,
    pub state_edges: Option<usize>,
    pub measures: Measures,
    /// Type 1 and Type 2 precedence relations over the connections (the contacts in
    /// sorted order, c1 first).
    pub connections: Vec<[String; 2]>,
    pub precedence: Precedence,
}

/// Wilson & Latombe's complexity measures and best trees, by exact dynamic programming
/// over the AND/OR graph (every task is two-handed: one subassembly moves, one stays).
#[derive(Clone, Debug, Serialize)]
pub struct Measures {
    /// Some two-handed monotone plan exists (the graph has an assembly tree).
    pub feasible: bool,
    /// Some sequence adds one part at a time.
    pub linearizable: bool,
    /// The least depth of an assembly tree (steps that cannot run in parallel).
    pub min_depth: Option<u32>,
    /// The least total of moving-side sizes over a tree's tasks (the smaller side of
    /// each split moves).
    pub min_moving_parts: Option<u32>,
    /// The fewest changes of insertion direction (reorientations) over the linear
    /// sequences; `None` when the product is not linearizable.
    pub min_direction_changes: Option<u32>,
    /// A tree of least depth, as hyperarc indices from the root down.
    pub shallowest_tree: Vec<usize>,
    /// The tree of least weighted cost W1 (Sanderson et al. §5): k_D · D(n) over its
    /// subassemblies plus k_C · C(h) over its tasks.
    pub lightest: Option<ChosenTree<f64>>,
    /// The tree whose tasks can run in the most orders (most flexible to schedule).
    pub most_orders: Option<ChosenTree<u128>>,
}

/// A best tree for some evaluation, as hyperarc indices from the root down.
#[derive(Clone, Debug, Serialize)]
pub struct ChosenTree<T> {
    pub value: T,
    pub tree: Vec<usize>,
}

/// The weights of the weighted evaluation W1.
#[derive(Clone, Copy, Debug)]
pub struct Weights {
    /// k_D, on each subassembly's freedom D(n).
    pub freedom: f64,
    /// k_C, on each task's complexity C(h).
    pub complexity: f64,
}

impl Default for Weights {
    fn default() -> Self {
        Weights {
            freedom: 1.0,
            complexity: 1.0,
        }
    }
}

/// A split of a node: its first half (holding the node's first part), a direction
/// along which that half leaves, and the DBGs (indices into the NDBG's distinct DBGs)
/// in which each half leaves, for counting changes of direction.
#[derive(Clone, Debug, Default)]
struct Split {
    direction: [f64; 3],
    leaves: [Vec<u32>; 2],
}

impl Split {
    /// C(h) from the widest cell kind in which either half leaves.
    fn complexity(&self, widest: &[u32]) -> u32 {
        let best = self
            .leaves
            .iter()
            .flatten()
            .map(|&g| widest[g as usize])
            .max();
        2 - best.unwrap_or(0)
    }
}

/// A hyperarc as built: node, halves, and the split.
type Arc = (usize, [usize; 2], Split);

/// The AND/OR graph of `assembly` once `ndbg` is refined for every subassembly in it
/// ([`Ndbg::settle`]), with the refined NDBG.
pub fn settled(
    assembly: &Assembly,
    ndbg: Ndbg,
    allow_disconnected: bool,
    max_nodes: usize,
    weights: Weights,
) -> Result<(AndOrGraph, Ndbg)> {
    let (names, volumes) = (assembly.part_names(), assembly.part_volumes());
    ndbg.settle(assembly, |n| {
        let ctx = Context {
            ndbg: n,
            names: &names,
            weights: &volumes,
        };
        let g = and_or_graph(&ctx, allow_disconnected, max_nodes, weights)?;
        let nodes = g.nodes.iter().map(|s| ctx.indices(s)).collect();
        Ok((g, nodes))
    })
}

/// Builds the AND/OR graph; fails when it would exceed `max_nodes` nodes.
pub fn and_or_graph(
    ctx: &Context,
    allow_disconnected: bool,
    max_nodes: usize,
    weights: Weights,
) -> Result<AndOrGraph> {
    let n = ctx.ndbg.part_count;
    let mut adjacent = vec![vec![false; n]; n];
    for &(a, b) in &ctx.ndbg.contacts {
        adjacent[a as usize][b as usize] = true;
        adjacent[b as usize][a as usize] = true;
    }
    let connected = |set: &[u32]| {
        let mut seen = vec![set[0]];
        let mut k = 0;
        while k < seen.len() {
            let x = seen[k] as usize;
            k += 1;
            for &y in set {
                if adjacent[x][y as usize] && !seen.contains(&y) {
                    seen.push(y);
                }
            }
        }
        seen.len() == set.len()
    };
    let all: Vec<u32> = (0..n as u32).collect();
    let mut index: HashMap<Vec<u32>, usize> = HashMap::from([(all.clone(), 0)]);
    let mut nodes = vec![all];
    let mut arcs: Vec<Arc> = Vec::new();
    // Per DBG, the widest kind of cell it holds on (0 vertex, 1 edge, 2 face).
    let mut widest = vec![0u32; ctx.ndbg.dbgs.len()];
    for c in &ctx.ndbg.cells {
        let w = &mut widest[c.dbg as usize];
        *w = (*w).max(c.kind as u32);
    }
    let rows = Rows::of(ctx);
    let mut freedom = Vec::new();
    let mut k = 0;
    while k < nodes.len() {
        let set = nodes[k].clone();
        k += 1;
        freedom.resize(k, 0);
        if set.len() < 2 {
            continue;
        }
        let graphs = restricted(&rows, &set);
        freedom[k - 1] = loosest(&set, &graphs, &widest, n);
        // Whichever enumeration stays small: closures of the DBGs (few where parts
        // are held), or connected subsets (few where everything slides, as in a tower).
        let budget = (!allow_disconnected).then_some(MAX_IDEALS);
        let splits = match decompositions(&set, &graphs, budget) {
            Some(splits) => splits,
            None => connected_decompositions(&set, &graphs, &adjacent)?,
        };
        for (s1, split) in splits {
            let s2: Vec<u32> = set.iter().copied().filter(|p| !s1.contains(p)).collect();
            let halves_connected = connected(&s1) && connected(&s2);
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
    // Trees and sequences bottom-up (children are smaller than parents).
    let mut order: Vec<usize> = (0..nodes.len()).collect();
    order.sort_by_key(|&i| nodes[i].len());
    let mut trees = vec![0u128; nodes.len()];
    let mut sequences = vec![0u128; nodes.len()];
    for &i in &order {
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
    let (states, state_edges) = state_graph(&nodes, &arcs).unzip();
    let complexity: Vec<u32> = arcs.iter().map(|a| a.2.complexity(&widest)).collect();
    let measures = measures(&nodes, &arcs, &order, &freedom, &complexity, weights);
    let precedence = if allow_disconnected {
        Precedence::Skipped {
            reason: "precedence relations assume connected subassemblies".into(),
        }
    } else {
        let mask = |set: &[u32]| set.iter().fold(0u64, |m, &p| m | 1 << p);
        let mut complete: HashMap<u64, Vec<[u64; 2]>> = HashMap::new();
        if n <= 64 {
            for (node, [a, b], _) in &arcs {
                if trees[*a] > 0 && trees[*b] > 0 {
                    complete
                        .entry(mask(&nodes[*node]))
                        .or_default()
                        .push([mask(&nodes[*a]), mask(&nodes[*b])]);
                }
            }
        }
        let splits = |block: u64| complete.get(&block).cloned().unwrap_or_default();
        precedence::relations(n, &ctx.ndbg.contacts, &splits)
    };
    Ok(AndOrGraph {
        approximate: ctx.ndbg.approximate,
        interference: ctx.ndbg.tolerance.accepted_interference(),
        nodes: nodes
            .iter()
            .map(|s| s.iter().map(|&p| ctx.names[p as usize].clone()).collect())
            .collect(),
        freedom,
        hyperarcs: arcs
            .into_iter()
            .zip(complexity)
            .map(|((node, parts, split), complexity)| Hyperarc {
                node,
                parts,
                direction: split.direction,
                complexity,
            })
            .collect(),
        trees: trees[0],
        sequences: sequences[0],
        states,
        state_edges,
        measures,
        connections: ctx
            .ndbg
            .contacts
            .iter()
            .map(|&(a, b)| [ctx.names[a as usize].clone(), ctx.names[b as usize].clone()])
            .collect(),
        precedence,
    })
}

/// D(n): the relative degrees of freedom of a node's loosest way apart, from the
/// widest cell kind (by DBG) in which its DBG is not strongly connected: 0 when
/// nothing can leave, 1 along isolated directions (vertex cells: exact fits), 2 along
/// arcs (edge cells), 3 over open sets (faces: free to move in a cone).
fn loosest(set: &[u32], graphs: &[Restricted], widest: &[u32], n: usize) -> u32 {
    graphs
        .iter()
        .filter(|r| !strongly_connected(set, &r.arcs, n))
        .flat_map(|r| r.dbgs.iter().map(|&g| widest[g as usize] + 1))
        .max()
        .unwrap_or(0)
}

/// Whether the arcs within `set` connect every part of it to every other.
fn strongly_connected(set: &[u32], arcs: &[(u32, u32)], n: usize) -> bool {
    let mut member = vec![false; n];
    for &p in set {
        member[p as usize] = true;
    }
    let inner: Vec<(u32, u32)> = arcs
        .iter()
        .copied()
        .filter(|&(a, b)| member[a as usize] && member[b as usize])
        .collect();
    let reaches_all = |forward: bool| {
        let mut seen = vec![false; n];
        seen[set[0] as usize] = true;
        let mut stack = vec![set[0]];
        while let Some(x) = stack.pop() {
            for &(a, b) in &inner {
                let (from, to) = if forward { (a, b) } else { (b, a) };
                if from == x && !std::mem::replace(&mut seen[to as usize], true) {
                    stack.push(to);
                }
            }
        }
        set.iter().all(|&p| seen[p as usize])
    };
    reaches_all(true) && reaches_all(false)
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
fn measures(
    nodes: &[Vec<u32>],
    arcs: &[Arc],
    order: &[usize],
    freedom: &[u32],
    complexity: &[u32],
    weights: Weights,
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
    }
}

/// The fewest changes of direction over the linear sequences (one part leaving at a
/// time): two steps share a direction when some cell lets both parts leave, i.e. they
/// leave in one DBG. `best[i][g]` is the fewest changes to take node `i` apart when
/// its first part leaves in DBG `g`.
fn direction_changes(nodes: &[Vec<u32>], arcs: &[Arc], order: &[usize]) -> Option<u32> {
    let mut best: Vec<HashMap<u32, u32>> = vec![HashMap::new(); nodes.len()];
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

/// The DBGs restricted to a subassembly, alike ones once: the arcs within it, the
/// DBGs (with a cell) that restrict to them, and a direction of one of their cells (a
/// witness for whatever leaves: free sets are closed, so an edge point of a face
/// serves the face).
struct Restricted {
    arcs: Vec<(u32, u32)>,
    dbgs: Vec<u32>,
    witness: Vec3,
}

/// Every DBG that holds on some cell, as bit rows (row `a`: the parts blocking `a`),
/// so that restricting one to a subassembly is a few word operations.
struct Rows {
    words: usize,
    /// Per DBG: its index, a point of one of its cells, and its rows.
    dbgs: Vec<(u32, Vec3, Vec<u64>)>,
}

impl Rows {
    fn of(ctx: &Context) -> Rows {
        let n = ctx.ndbg.part_count;
        let words = n.div_ceil(64);
        let mut witness: Vec<Option<Vec3>> = vec![None; ctx.ndbg.dbgs.len()];
        for c in &ctx.ndbg.cells {
            witness[c.dbg as usize].get_or_insert(c.point);
        }
        let dbgs = ctx
            .ndbg
            .dbgs
            .iter()
            .zip(witness)
            .enumerate()
            .filter_map(|(g, (dbg, w))| {
                let mut rows = vec![0u64; n * words];
                for &(a, b) in &dbg.arcs {
                    rows[a as usize * words + b as usize / 64] |= 1 << (b % 64);
                }
                Some((g as u32, w?, rows))
            })
            .collect();
        Rows { words, dbgs }
    }
}

fn restricted(rows: &Rows, set: &[u32]) -> Vec<Restricted> {
    use std::hash::{Hash, Hasher};
    let w = rows.words;
    let mut mask = vec![0u64; w];
    for &p in set {
        mask[p as usize / 64] |= 1 << (p % 64);
    }
    // The set's rows of a DBG, restricted to the set.
    let within = |r: &'_ [u64]| -> Vec<u64> {
        set.iter()
            .flat_map(|&a| (0..w).map(move |i| (a, i)))
            .map(|(a, i)| r[a as usize * w + i] & mask[i])
            .collect()
    };
    let mut out: Vec<(Vec<u64>, Restricted)> = Vec::new();
    let mut by_hash: HashMap<u64, Vec<usize>> = HashMap::new();
    for (g, witness, r) in &rows.dbgs {
        let key = within(r);
        let mut h = std::collections::hash_map::DefaultHasher::new();
        key.hash(&mut h);
        let same = by_hash.entry(h.finish()).or_default();
        match same.iter().find(|&&k| out[k].0 == key) {
            Some(&k) => out[k].1.dbgs.push(*g),
            None => {
                same.push(out.len());
                let arcs = set
                    .iter()
                    .enumerate()
                    .flat_map(|(k, &a)| {
                        let row = &key[k * w..(k + 1) * w];
                        (0..w).flat_map(move |i| {
                            let mut bits = row[i];
                            std::iter::from_fn(move || {
                                (bits != 0).then(|| {
                                    let b = (i * 64) as u32 + bits.trailing_zeros();
                                    bits &= bits - 1;
                                    (a, b)
                                })
                            })
                        })
                    })
                    .collect();
                let restricted = Restricted {
                    arcs,
                    dbgs: vec![*g],
                    witness: *witness,
                };
                out.push((key, restricted));
            }
        }
    }
    out.into_iter().map(|(_, r)| r).collect()
}

/// Connected subsets of a subassembly enumerated per node before giving up.
const MAX_CONNECTED_SUBSETS: usize = 2_000_000;

/// The splits of `set` into two connected halves where one half leaves in some DBG:
/// connected subsets are enumerated (each once, growing from its least part), which
/// stays small where ideals are many (nothing blocks sideways in a tower).
fn connected_decompositions(
    set: &[u32],
    graphs: &[Restricted],
    adjacent: &[Vec<bool>],
) -> Result<Vec<(Vec<u32>, Split)>> {
    let position: HashMap<u32, usize> = set.iter().enumerate().map(|(k, &p)| (p, k)).collect();
    let neighbours: Vec<Vec<usize>> = set
        .iter()
        .map(|&a| {
            (0..set.len())
                .filter(|&k| adjacent[a as usize][set[k] as usize])
                .collect()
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
    let mut splits: BTreeMap<Vec<u32>, Split> = Default::default();
    let mut count = 0usize;
    let mut visit = |inside: &[bool]| -> Result<()> {
        count += 1;
        if count > MAX_CONNECTED_SUBSETS {
            return Err(Error::Usage(format!(
                "more than {MAX_CONNECTED_SUBSETS} connected subassemblies of a {}-part node to try",
                set.len()
            )));
        }
        let rest: Vec<usize> = (0..set.len()).filter(|&k| !inside[k]).collect();
        if rest.is_empty() || !connected_within(&rest, &neighbours) {
            return Ok(());
        }
        for (r, arcs) in graphs.iter().zip(&arcs) {
            if arcs.iter().any(|&(a, b)| inside[a] && !inside[b]) {
                continue;
            }
            let first = if inside[0] {
                (0..set.len()).filter(|&k| inside[k]).collect::<Vec<_>>()
            } else {
                rest.clone()
            };
            let first: Vec<u32> = first.into_iter().map(|k| set[k]).collect();
            record(&mut splits, first, inside[0], r);
        }
        Ok(())
    };
    // Connected subsets whose least position is `v` (Wernicke's ESU): extend by one
    // part of the extension, whose new neighbours above `v` that touch nothing chosen
    // so far join the extension; each subset comes once.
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
    let mut inside = vec![false; set.len()];
    for v in 0..set.len() {
        inside[v] = true;
        let extension: Vec<usize> = neighbours[v].iter().copied().filter(|&u| u > v).collect();
        grow(&mut inside, extension, v, &neighbours, &mut visit)?;
        inside[v] = false;
    }
    Ok(splits.into_iter().collect())
}

/// Notes that in the DBGs of `r` the half `first` of a split (the one holding the
/// node's first part) leaves if `leaving_first`, else its complement does.
fn record(
    splits: &mut BTreeMap<Vec<u32>, Split>,
    first: Vec<u32>,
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

/// Whether `members` (positions) are connected by `neighbours`.
fn connected_within(members: &[usize], neighbours: &[Vec<usize>]) -> bool {
    let mut member = vec![false; neighbours.len()];
    for &m in members {
        member[m] = true;
    }
    let mut seen = vec![members[0]];
    member[members[0]] = false;
    let mut k = 0;
    while k < seen.len() {
        for &y in &neighbours[seen[k]] {
            if std::mem::replace(&mut member[y], false) {
                seen.push(y);
            }
        }
        k += 1;
    }
    seen.len() == members.len()
}

/// Ideals enumerated per subassembly before connected subsets are tried instead.
const MAX_IDEALS: usize = 100_000;

/// Every split of `set` some cell allows, from the ideals of each distinct DBG
/// restricted to `set`; `None` past `budget` ideals.
fn decompositions(
    set: &[u32],
    graphs: &[Restricted],
    budget: Option<usize>,
) -> Option<Vec<(Vec<u32>, Split)>> {
    let mut left = budget.unwrap_or(usize::MAX);
    let mut splits: BTreeMap<Vec<u32>, Split> = Default::default();
    for r in graphs {
        let mut graph: DiGraph<u32, ()> = DiGraph::new();
        let node: HashMap<u32, _> = set.iter().map(|&p| (p, graph.add_node(p))).collect();
        for (a, b) in &r.arcs {
            graph.add_edge(node[a], node[b], ());
        }
        let dag = condensation(graph, true);
        for ideal in ideals(&dag, &mut left)? {
            let mut side: Vec<u32> = ideal.iter().flat_map(|&c| dag[c].iter().copied()).collect();
            side.sort_unstable();
            if side.len() == set.len() {
                continue;
            }
            if side.contains(&set[0]) {
                record(&mut splits, side, true, r);
            } else {
                let first = set.iter().copied().filter(|p| !side.contains(p)).collect();
                record(&mut splits, first, false, r);
            }
        }
    }
    Some(splits.into_iter().collect())
}

/// The non-empty successor-closed sets of SCCs of a condensation DAG: unions of the
/// SCCs' closures, grown one closure at a time (as bit sets over the SCCs).
/// `None` once more than `left` have been found in all.
fn ideals(
    dag: &DiGraph<Vec<u32>, ()>,
    left: &mut usize,
) -> Option<Vec<Vec<petgraph::graph::NodeIndex>>> {
    let n = dag.node_count();
    let words = n.div_ceil(64);
    let union =
        |a: &[u64], b: &[u64]| -> Vec<u64> { a.iter().zip(b).map(|(x, y)| x | y).collect() };
    // Successor closure of each SCC, sinks first (the order is topological).
    let order = petgraph::algo::toposort(dag, None).expect("a condensation is acyclic");
    let mut reach: Vec<Vec<u64>> = vec![vec![0; words]; n];
    for v in order.into_iter().rev() {
        let mut r = vec![0u64; words];
        r[v.index() / 64] |= 1 << (v.index() % 64);
        for w in dag.neighbors(v) {
            r = union(&r, &reach[w.index()]);
        }
        reach[v.index()] = r;
    }
    let mut out: HashSet<Vec<u64>> = HashSet::new();
    let mut frontier: Vec<Vec<u64>> = vec![vec![0; words]];
    while !frontier.is_empty() {
        let mut next = Vec::new();
        for base in &frontier {
            for (i, closure) in reach.iter().enumerate() {
                if base[i / 64] & 1 << (i % 64) != 0 {
                    continue;
                }
                let s = union(base, closure);
                if !out.contains(&s) {
                    *left = left.checked_sub(1)?;
                    out.insert(s.clone());
                    next.push(s);
                }
            }
        }
        frontier = next;
    }
    let mut ideals: Vec<Vec<petgraph::graph::NodeIndex>> = out
        .into_iter()
        .map(|bits| {
            (0..n)
                .filter(|i| bits[i / 64] & 1 << (i % 64) != 0)
                .map(petgraph::graph::NodeIndex::new)
                .collect()
        })
        .collect();
    ideals.sort();
    Some(ideals)
}

fn binomial(n: u128, k: u128) -> u128 {
    (0..k).fold(1, |acc, i| acc * (n - i) / (i + 1))
}

/// States of the directed graph of assembly states enumerated before giving up.
pub const MAX_STATES: usize = 100_000;

/// The directed graph of assembly states: partitions of the parts into AND/OR nodes,
/// from the whole assembly down to single parts; an edge applies one decomposition.
/// Its node and edge counts, or `None` beyond [`MAX_STATES`] states.
fn state_graph(nodes: &[Vec<u32>], arcs: &[Arc]) -> Option<(usize, usize)> {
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
