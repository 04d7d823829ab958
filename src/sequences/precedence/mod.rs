//! Precedence relations (Sanderson, Zhang & Homem de Mello, §4): the feasible
//! sequences of an AND/OR graph written as logical conditions on connections.
//!
//! Connections are the contacts, numbered c1, c2, … in sorted order; a state is the
//! set of established connections (bit k for c(k+1)).
//! - Type 1 (connection–state): `c_p + c_q → x_a·x_b` says one of c_p, c_q must be
//!   established before any state where c_a and c_b both are. The conditions are the
//!   prime implicants covering the infeasible states, with sets that are no state at
//!   all as don't-cares.
//! - Type 2 (connection–connection): `c_i ≤ c_j·c_k + c_l` says c_i is established no
//!   later than both c_j and c_k, or no later than c_l. Each connection gets the
//!   minimal sets established after (and before) it over the feasible sequences;
//!   relations the others imply are dropped.
//!
//! Both are checked against every sequence the graph of connections allows when no
//! geometry blocks: `exact` says whether they accept exactly the feasible ones (the
//! paper's Properties 1 and 2 guarantee it for Type 1 and Type 2 respectively).

use serde::Serialize;
use std::collections::HashSet;

/// The relations, or why they were not computed.
#[derive(Clone, Debug, Serialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum Precedence {
    Computed(Relations),
    Skipped { reason: String },
}

#[derive(Clone, Debug, Serialize)]
pub struct Relations {
    pub type1: Vec<Type1>,
    pub type2: Vec<Type2>,
    /// The Type 1 relations accept exactly the feasible sequences.
    pub type1_exact: bool,
    /// The Type 2 relations accept exactly the feasible sequences.
    pub type2_exact: bool,
    /// Sequences the graph of connections allows without geometry.
    pub candidate_sequences: usize,
}

/// One of `before` (connection numbers) precedes every state holding all of `state`.
#[derive(Clone, Debug, Serialize, PartialEq, Eq)]
pub struct Type1 {
    pub before: Vec<usize>,
    pub state: Vec<usize>,
    pub text: String,
}

/// `connection ≤ Σ Π terms` when `no_later`, else `Σ Π terms ≤ connection`.
#[derive(Clone, Debug, Serialize, PartialEq, Eq)]
pub struct Type2 {
    pub connection: usize,
    pub no_later: bool,
    pub terms: Vec<Vec<usize>>,
    pub text: String,
}

/// Connections beyond which relations are not computed (cubes grow as 3^L).
pub const MAX_CONNECTIONS: usize = 12;
/// Sequences enumerated (feasible, or allowed by the graph of connections) at most.
pub const MAX_SEQUENCES: usize = 200_000;

/// A sequence as the assembly step (0-based) at which each connection is established.
type Steps = Vec<u8>;

/// Relations for parts `0..n` with `connections` (sorted part pairs); `splits` gives
/// the feasible decompositions of a subassembly (a part bitmask) into two, down to
/// single parts.
pub fn relations(
    n: usize,
    connections: &[(u32, u32)],
    splits: &dyn Fn(u64) -> Vec<[u64; 2]>,
) -> Precedence {
    let l = connections.len();
    if l > MAX_CONNECTIONS || n > 64 {
        return Precedence::Skipped {
            reason: format!(
                "{l} connections among {n} parts; relations are computed for at most {MAX_CONNECTIONS}"
            ),
        };
    }
    let whole = if n == 64 { u64::MAX } else { (1u64 << n) - 1 };
    let Some(feasible) = sequences(whole, connections, splits) else {
        return too_many("feasible");
    };
    if feasible.is_empty() {
        return Precedence::Skipped {
            reason: "no feasible sequence".into(),
        };
    }
    let adjacent = adjacency(n, connections);
    let free = |block: u64| free_splits(block, &adjacent);
    let Some(candidates) = sequences(whole, connections, &free) else {
        return too_many("candidate");
    };
    let type1 = type1::relations(n, connections, &feasible);
    let drafts = type2::relations(l, &feasible, &candidates);
    let feasible_set: HashSet<&Steps> = feasible.iter().collect();
    let accepted = |ok: &dyn Fn(&Steps) -> bool| -> HashSet<&Steps> {
        candidates.iter().filter(|s| ok(s)).collect()
    };
    let masks1: Vec<(u32, u32)> = type1.iter().map(cube).collect();
    let type1_exact = accepted(&|s| satisfies_type1(s, &masks1)) == feasible_set;
    let type2_exact = accepted(&|s| drafts.iter().all(|r| r.accepts(s))) == feasible_set;
    let type2 = drafts.iter().map(Draft::relation).collect();
    Precedence::Computed(Relations {
        type1,
        type2,
        type1_exact,
        type2_exact,
        candidate_sequences: candidates.len(),
    })
}

fn too_many(what: &str) -> Precedence {
    Precedence::Skipped {
        reason: format!("more than {MAX_SEQUENCES} {what} sequences"),
    }
}

mod enumerate;
mod type1;
mod type2;

use enumerate::{adjacency, free_splits, sequences};
use type1::{cube, satisfies_type1};
use type2::Draft;

fn join(numbers: &[usize], letter: &str, sep: &str) -> String {
    numbers
        .iter()
        .map(|c| format!("{letter}{c}"))
        .collect::<Vec<_>>()
        .join(sep)
}
