//! All assembly sequences (Sanderson, Zhang & Homem de Mello): the AND/OR graph of
//! feasible decompositions, its assembly trees and linear sequences, and the directed
//! graph of assembly states, all from the NDBG.
//!
//! A subassembly `S` decomposes into `S1 | S − S1` when some cell's DBG restricted to
//! `S` lets `S1` leave: `S1` is closed under "blocked by" (an ideal of the DBG's
//! condensation). Both halves must be connected in the graph of connections (parts in
//! contact), as in the paper, unless disconnected halves are allowed.

mod andor;
mod enumerate;
mod measures;
pub mod precedence;
mod states;

pub use andor::and_or_graph;
pub use precedence::{Precedence, Relations};
pub use states::MAX_STATES;

use serde::Serialize;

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
    /// Whether it is a stack product, and how ([`Stack`]).
    pub stack: Option<Stack>,
}

/// A stack product (Wilson & Latombe §6): one DBG is acyclic, so every part leaves
/// the rest one at a time along one direction, in `order` (a part leaves once every
/// part blocking it has).
#[derive(Clone, Debug, Serialize)]
pub struct Stack {
    pub direction: [f64; 3],
    pub cell: crate::blocking::CellKind,
    pub order: Vec<String>,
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

/// The number of ways to choose `k` of `n`.
fn binomial(n: u128, k: u128) -> u128 {
    (0..k).fold(1, |acc, i| acc * (n - i) / (i + 1))
}
