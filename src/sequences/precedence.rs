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
use std::collections::{BTreeSet, HashMap, HashSet};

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
    let type1 = type1(n, connections, &feasible);
    let drafts = type2(l, &feasible, &candidates);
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

fn adjacency(n: usize, connections: &[(u32, u32)]) -> Vec<u64> {
    let mut adjacent = vec![0u64; n];
    for &(a, b) in connections {
        adjacent[a as usize] |= 1 << b;
        adjacent[b as usize] |= 1 << a;
    }
    adjacent
}

fn connected(set: u64, adjacent: &[u64]) -> bool {
    let mut seen = set & set.wrapping_neg();
    loop {
        let mut next = seen;
        let mut rest = seen;
        while rest != 0 {
            let k = rest.trailing_zeros() as usize;
            rest &= rest - 1;
            next |= adjacent[k] & set;
        }
        if next == seen {
            return seen == set;
        }
        seen = next;
    }
}

/// Every split of `block` into two connected halves (the graph of connections with
/// nothing blocking), each once: the first half holds the block's lowest part.
fn free_splits(block: u64, adjacent: &[u64]) -> Vec<[u64; 2]> {
    let low = block & block.wrapping_neg();
    let rest = block & !low;
    let mut out = Vec::new();
    // Submasks of `rest` joined to `low`, except the whole block.
    let mut sub = rest;
    loop {
        let first = low | sub;
        if first != block && connected(first, adjacent) && connected(block & !first, adjacent) {
            out.push([first, block & !first]);
        }
        if sub == 0 {
            break;
        }
        sub = (sub - 1) & rest;
    }
    out
}

/// Every disassembly from `whole` to single parts by `splits`, as assembly steps per
/// connection; `None` beyond [`MAX_SEQUENCES`].
fn sequences(
    whole: u64,
    connections: &[(u32, u32)],
    splits: &dyn Fn(u64) -> Vec<[u64; 2]>,
) -> Option<Vec<Steps>> {
    let tasks = whole.count_ones() as usize - 1;
    let mut memo: HashMap<u64, Vec<[u64; 2]>> = HashMap::new();
    let mut out = Vec::new();
    let mut steps = vec![0u8; connections.len()];
    #[allow(clippy::too_many_arguments)]
    fn walk(
        blocks: &mut Vec<u64>,
        done: usize,
        tasks: usize,
        connections: &[(u32, u32)],
        splits: &dyn Fn(u64) -> Vec<[u64; 2]>,
        memo: &mut HashMap<u64, Vec<[u64; 2]>>,
        steps: &mut Steps,
        out: &mut Vec<Steps>,
    ) -> bool {
        if done == tasks {
            out.push(steps.clone());
            return out.len() <= MAX_SEQUENCES;
        }
        for k in 0..blocks.len() {
            let block = blocks[k];
            if block.count_ones() < 2 {
                continue;
            }
            let options = memo.entry(block).or_insert_with(|| splits(block)).clone();
            for [a, b] in options {
                // Disassembly step `done` is assembly step `tasks − 1 − done`.
                for (c, &(p, q)) in connections.iter().enumerate() {
                    let (p, q) = (1u64 << p, 1u64 << q);
                    if (a & p != 0 && b & q != 0) || (a & q != 0 && b & p != 0) {
                        steps[c] = (tasks - 1 - done) as u8;
                    }
                }
                blocks[k] = a;
                blocks.push(b);
                let ok = walk(
                    blocks,
                    done + 1,
                    tasks,
                    connections,
                    splits,
                    memo,
                    steps,
                    out,
                );
                blocks.pop();
                blocks[k] = block;
                if !ok {
                    return false;
                }
            }
        }
        true
    }
    let complete = walk(
        &mut vec![whole],
        0,
        tasks,
        connections,
        splits,
        &mut memo,
        &mut steps,
        &mut out,
    );
    if !complete {
        return None;
    }
    // A sequence is fixed by its steps; orders of disjoint tasks give distinct steps.
    let unique: BTreeSet<Steps> = out.into_iter().collect();
    Some(unique.into_iter().collect())
}

/// The states (established-connection masks) after each step of a sequence.
fn states(steps: &Steps) -> impl Iterator<Item = u32> + '_ {
    let tasks = steps.iter().copied().max().map_or(0, |m| m + 1);
    (0..=tasks).map(move |t| {
        steps
            .iter()
            .enumerate()
            .filter(|(_, &s)| s < t)
            .fold(0u32, |m, (c, _)| m | 1 << c)
    })
}

/// Whether a connection mask is a state: every connection inside a group of parts it
/// joins is established.
fn is_state(mask: u32, n: usize, connections: &[(u32, u32)]) -> bool {
    let mut group: Vec<usize> = (0..n).collect();
    fn find(group: &mut [usize], x: usize) -> usize {
        let mut r = x;
        while group[r] != r {
            r = group[r];
        }
        group[x] = r;
        r
    }
    for (c, &(a, b)) in connections.iter().enumerate() {
        if mask & 1 << c != 0 {
            let (ra, rb) = (find(&mut group, a as usize), find(&mut group, b as usize));
            group[ra] = rb;
        }
    }
    connections.iter().enumerate().all(|(c, &(a, b))| {
        mask & 1 << c != 0 || find(&mut group, a as usize) != find(&mut group, b as usize)
    })
}

/// A Type 1 relation as a cube: (established, not established) connection masks.
fn cube(r: &Type1) -> (u32, u32) {
    let mask = |v: &[usize]| v.iter().fold(0u32, |m, &c| m | 1 << (c - 1));
    (mask(&r.state), mask(&r.before))
}

fn satisfies_type1(steps: &Steps, cubes: &[(u32, u32)]) -> bool {
    states(steps).all(|s| {
        cubes
            .iter()
            .all(|&(pos, neg)| !(s & pos == pos && s & neg == 0))
    })
}

/// Prime implicants of the infeasible states (non-states don't care), then a cover:
/// essential primes first, then greedily the prime covering most, fewest literals.
fn type1(n: usize, connections: &[(u32, u32)], feasible: &[Steps]) -> Vec<Type1> {
    let l = connections.len();
    let reachable: HashSet<u32> = feasible.iter().flat_map(states).collect();
    let reachable: Vec<u32> = reachable.into_iter().collect();
    let infeasible: Vec<u32> = (0..1u32 << l)
        .filter(|m| is_state(*m, n, connections) && !reachable.contains(m))
        .collect();
    let covers = |(pos, neg): (u32, u32), s: u32| s & pos == pos && s & neg == 0;
    // Cubes by number of literals; a cube holding a smaller implicant is not prime.
    let mut primes: Vec<(u32, u32)> = Vec::new();
    for literals in 1..=l {
        let mut found = Vec::new();
        for vars in (0..1u32 << l).filter(|v| v.count_ones() as usize == literals) {
            // Each variable of `vars` is positive or negated.
            let mut neg = vars;
            loop {
                let c = (vars & !neg, neg);
                let implicant = !reachable.iter().any(|&s| covers(c, s));
                let prime = !primes.iter().any(|&(p, q)| p & c.0 == p && q & c.1 == q);
                if implicant && prime && infeasible.iter().any(|&s| covers(c, s)) {
                    found.push(c);
                }
                if neg == 0 {
                    break;
                }
                neg = (neg - 1) & vars;
            }
        }
        primes.extend(found);
    }
    let mut chosen: Vec<(u32, u32)> = Vec::new();
    for &s in &infeasible {
        let holding: Vec<_> = primes.iter().filter(|&&c| covers(c, s)).collect();
        if let [only] = holding[..] {
            if !chosen.contains(only) {
                chosen.push(*only);
            }
        }
    }
    loop {
        let open: Vec<u32> = infeasible
            .iter()
            .copied()
            .filter(|&s| !chosen.iter().any(|&c| covers(c, s)))
            .collect();
        if open.is_empty() {
            break;
        }
        let best = primes
            .iter()
            .copied()
            .max_by_key(|&c| {
                let gain = open.iter().filter(|&&s| covers(c, s)).count();
                (gain, std::cmp::Reverse((c.0 | c.1).count_ones()))
            })
            .expect("every infeasible state lies in some prime");
        chosen.push(best);
    }
    let numbers = |m: u32| (0..l).filter(|c| m & 1 << c != 0).map(|c| c + 1).collect();
    let mut out: Vec<Type1> = chosen
        .into_iter()
        .map(|(pos, neg)| {
            let (state, before): (Vec<usize>, Vec<usize>) = (numbers(pos), numbers(neg));
            let text = format!("{} → {}", join(&before, "c", " + "), join(&state, "x", "·"));
            Type1 {
                before,
                state,
                text,
            }
        })
        .collect();
    out.sort_by(|a, b| (&a.before, &a.state).cmp(&(&b.before, &b.state)));
    out
}

fn join(numbers: &[usize], letter: &str, sep: &str) -> String {
    numbers
        .iter()
        .map(|c| format!("{letter}{c}"))
        .collect::<Vec<_>>()
        .join(sep)
}

/// A Type 2 relation as built: terms are connection masks.
#[derive(Clone, PartialEq)]
struct Draft {
    connection: usize,
    no_later: bool,
    terms: Vec<u32>,
}

impl Draft {
    fn accepts(&self, steps: &Steps) -> bool {
        let i = steps[self.connection];
        self.terms.iter().any(|&t| {
            (0..steps.len()).filter(|k| t & 1 << k != 0).all(|k| {
                if self.no_later {
                    i <= steps[k]
                } else {
                    steps[k] <= i
                }
            })
        })
    }

    fn atoms(&self) -> BTreeSet<Vec<(usize, usize)>> {
        let i = self.connection;
        self.terms
            .iter()
            .map(|&t| {
                (0..32)
                    .filter(|k| t & 1 << k != 0)
                    .map(|k| if self.no_later { (i, k) } else { (k, i) })
                    .collect()
            })
            .collect()
    }

    fn relation(&self) -> Type2 {
        let numbers =
            |m: u32| -> Vec<usize> { (0..32).filter(|k| m & 1 << k != 0).map(|k| k + 1).collect() };
        let terms: Vec<Vec<usize>> = self.terms.iter().map(|&t| numbers(t)).collect();
        let sum = terms
            .iter()
            .map(|t| join(t, "c", "·"))
            .collect::<Vec<_>>()
            .join(" + ");
        let c = self.connection + 1;
        Type2 {
            connection: c,
            no_later: self.no_later,
            text: if self.no_later {
                format!("c{c} ≤ {sum}")
            } else {
                format!("{sum} ≤ c{c}")
            },
            terms,
        }
    }
}

/// Subsets of candidate relations tried, smallest first, before settling for a
/// greedy choice.
const MAX_SUBSETS: usize = 100_000;

/// Per connection, the minimal sets established no earlier (and no later) than it
/// over the feasible sequences. Of these relations the fewest that accept the same
/// candidate sequences are kept, and from those every literal the rest make
/// unnecessary is dropped.
fn type2(l: usize, feasible: &[Steps], candidates: &[Steps]) -> Vec<Draft> {
    let mut drafts: Vec<Draft> = Vec::new();
    for connection in 0..l {
        for no_later in [true, false] {
            let mut sets: Vec<u32> = feasible
                .iter()
                .map(|s| {
                    let i = s[connection];
                    (0..l)
                        .filter(|&k| {
                            k != connection && if no_later { s[k] >= i } else { s[k] <= i }
                        })
                        .fold(0u32, |m, k| m | 1 << k)
                })
                .collect();
            sets.sort_by_key(|m| (m.count_ones(), *m));
            sets.dedup();
            let mut terms: Vec<u32> = Vec::new();
            for m in sets {
                if !terms.iter().any(|&x| x & !m == 0) {
                    terms.push(m);
                }
            }
            // Vacuous when some sequence has nothing on that side.
            let d = Draft {
                connection,
                no_later,
                terms,
            };
            if !d.terms.contains(&0) && !drafts.iter().any(|x| x.atoms() == d.atoms()) {
                drafts.push(d);
            }
        }
    }
    let accepted = |rs: &[&Draft]| -> Vec<bool> {
        candidates
            .iter()
            .map(|s| rs.iter().all(|r| r.accepts(s)))
            .collect()
    };
    let target = accepted(&drafts.iter().collect::<Vec<_>>());
    let mut kept = fewest(&drafts, &|rs| accepted(rs) == target);
    // Drop literals, then terms a shorter term absorbs.
    for r in 0..kept.len() {
        for t in 0..kept[r].terms.len() {
            for k in 0..l {
                let bit = 1u32 << k;
                if kept[r].terms[t] & bit == 0 || kept[r].terms[t] == bit {
                    continue;
                }
                let mut trial = kept.clone();
                trial[r].terms[t] &= !bit;
                if accepted(&trial.iter().collect::<Vec<_>>()) == target {
                    kept = trial;
                }
            }
        }
        let terms = std::mem::take(&mut kept[r].terms);
        for &m in &terms {
            let absorbed = terms.iter().any(|&x| x != m && x & m == x);
            if !absorbed && !kept[r].terms.contains(&m) {
                kept[r].terms.push(m);
            }
        }
    }
    kept
}

/// The smallest subset of `drafts` that `ok` accepts, by size then order; past
/// [`MAX_SUBSETS`] tries, all but what greedily can be removed (largest first).
fn fewest(drafts: &[Draft], ok: &dyn Fn(&[&Draft]) -> bool) -> Vec<Draft> {
    let n = drafts.len();
    let mut tries = 0;
    for size in 0..=n {
        let mut pick: Vec<usize> = (0..size).collect();
        loop {
            tries += 1;
            if tries > MAX_SUBSETS {
                break;
            }
            let subset: Vec<&Draft> = pick.iter().map(|&k| &drafts[k]).collect();
            if ok(&subset) {
                return subset.into_iter().cloned().collect();
            }
            // Next combination of `size` out of `n`.
            let Some(k) = (0..size).rev().find(|&k| pick[k] < n - size + k) else {
                break;
            };
            pick[k] += 1;
            for j in k + 1..size {
                pick[j] = pick[j - 1] + 1;
            }
        }
        if tries > MAX_SUBSETS {
            break;
        }
    }
    let size = |d: &Draft| d.terms.iter().map(|t| t.count_ones()).sum::<u32>();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by_key(|&k| std::cmp::Reverse((size(&drafts[k]), k)));
    let mut keep = vec![true; n];
    for k in order {
        keep[k] = false;
        let rest: Vec<&Draft> = drafts
            .iter()
            .zip(&keep)
            .filter(|(_, &y)| y)
            .map(|(d, _)| d)
            .collect();
        if !ok(&rest) {
            keep[k] = true;
        }
    }
    drafts
        .iter()
        .zip(keep)
        .filter(|(_, y)| *y)
        .map(|(d, _)| d.clone())
        .collect()
}
