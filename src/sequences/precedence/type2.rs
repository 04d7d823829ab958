//! Type 2 relations (connection–connection): per connection, the minimal sets
//! established after (and before) it over the feasible sequences.

use super::{join, Steps, Type2};
use std::collections::BTreeSet;

/// A Type 2 relation as built: terms are connection masks.
#[derive(Clone, PartialEq)]
pub(super) struct Draft {
    connection: usize,
    no_later: bool,
    terms: Vec<u32>,
}

impl Draft {
    pub(super) fn accepts(&self, steps: &Steps) -> bool {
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

    pub(super) fn relation(&self) -> Type2 {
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
pub(super) fn relations(l: usize, feasible: &[Steps], candidates: &[Steps]) -> Vec<Draft> {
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
