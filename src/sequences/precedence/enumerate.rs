//! The sequences of connections a product allows: feasible ones from its AND/OR
//! decompositions, candidates from its graph of connections alone; states as bit
//! masks (at most 64 parts, at most [`super::MAX_CONNECTIONS`] connections: these
//! enumerations are exhaustive, for small products only).

use super::{Steps, MAX_SEQUENCES};
use std::collections::{BTreeSet, HashMap};

pub(super) fn adjacency(n: usize, connections: &[(u32, u32)]) -> Vec<u64> {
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
pub(super) fn free_splits(block: u64, adjacent: &[u64]) -> Vec<[u64; 2]> {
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
pub(super) fn sequences(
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
pub(super) fn states(steps: &Steps) -> impl Iterator<Item = u32> + '_ {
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
pub(super) fn is_state(mask: u32, n: usize, connections: &[(u32, u32)]) -> bool {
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
