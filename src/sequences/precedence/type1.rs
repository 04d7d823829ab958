//! Type 1 relations (connection–state): prime implicants covering the infeasible
//! states.

use super::enumerate::{is_state, states};
use super::{join, Steps, Type1};
use std::collections::HashSet;

/// A Type 1 relation as a cube: (established, not established) connection masks.
pub(super) fn cube(r: &Type1) -> (u32, u32) {
    let mask = |v: &[usize]| v.iter().fold(0u32, |m, &c| m | 1 << (c - 1));
    (mask(&r.state), mask(&r.before))
}

pub(super) fn satisfies_type1(steps: &Steps, cubes: &[(u32, u32)]) -> bool {
    states(steps).all(|s| {
        cubes
            .iter()
            .all(|&(pos, neg)| !(s & pos == pos && s & neg == 0))
    })
}

/// Prime implicants of the infeasible states (non-states don't care), then a cover:
/// essential primes first, then greedily the prime covering most, fewest literals.
pub(super) fn relations(n: usize, connections: &[(u32, u32)], feasible: &[Steps]) -> Vec<Type1> {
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
