//! Planning over the NDBG: partitions of the whole assembly and full disassembly plans.
//!
//! A subassembly `S` splits into `M | S − M` along a cell's direction when the cell's
//! DBG restricted to `S` has no arc from `M` to `S − M`; the smallest such `M` holding a
//! part `p` is `p`'s closure under "blocked by". Subassemblies are planned from the same
//! cells (the arrangement of all cones refines the arrangement of any subset).

use crate::geom::tolerance::{COORDINATE_ROUNDING, PARALLEL};
use crate::geom::Vec3;
use crate::ndbg::{Cell, CellKind, Dbg, Ndbg};
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;

/// A subassembly that can be translated to infinity, with a direction to do it.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Partition {
    pub moving: Vec<String>,
    pub direction: [f64; 3],
    pub cell: CellKind,
}

/// One step of a disassembly: `moving` leaves `from` along `direction`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Step {
    pub from: Vec<String>,
    pub moving: Vec<String>,
    pub direction: [f64; 3],
    #[serde(default = "face")]
    pub cell: CellKind,
}

fn face() -> CellKind {
    CellKind::Face
}

/// A disassembly plan; read backwards it is an assembly sequence.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Plan {
    /// Built on approximate convex pieces (`--decompose approx`).
    #[serde(default)]
    pub approximate: bool,
    /// Interference accepted as contact (`--interference`, relative to the model
    /// size), if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub interference: Option<f64>,
    pub parts: Vec<String>,
    pub feasible: bool,
    pub steps: Vec<Step>,
    /// Subassemblies that no translation splits.
    pub stuck: Vec<Vec<String>>,
}

/// How the planner chooses among the splits of a subassembly.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Strategy {
    /// One part at a time where possible (the smaller side moves).
    Single,
    /// The split whose smaller side is smallest.
    MinMoving,
    /// The most even split, for the least deep plan.
    Balanced,
}

/// What the planner needs besides the NDBG: part names and which part stays put.
pub struct Context<'a> {
    pub ndbg: &'a Ndbg,
    pub names: &'a [String],
    /// Part weights (volumes): of two sides, the side holding the heaviest part stays.
    pub weights: &'a [f64],
}

impl Context<'_> {
    /// The parts named `names`, as indices.
    pub fn indices(&self, names: &[String]) -> Vec<u32> {
        names
            .iter()
            .filter_map(|n| self.names.iter().position(|x| x == n))
            .map(|k| k as u32)
            .collect()
    }

    fn mask(&self, set: &[u32]) -> Vec<bool> {
        let mut m = vec![false; self.ndbg.part_count];
        for &p in set {
            m[p as usize] = true;
        }
        m
    }

    fn names_of(&self, set: &[u32]) -> Vec<String> {
        set.iter()
            .map(|&p| self.names[p as usize].clone())
            .collect()
    }

    /// Every distinct closure `M ⊊ S` over all cells, as sorted part lists.
    fn splits(&self, set: &[u32]) -> BTreeSet<Vec<u32>> {
        let members = self.mask(set);
        let mut out = BTreeSet::new();
        for dbg in &self.ndbg.dbgs {
            for c in closures(dbg, set, &members) {
                if c.len() < set.len() {
                    out.insert(c);
                }
            }
        }
        out
    }

    /// The parts of `set` that can leave it alone along some cell's direction.
    fn free_parts(&self, set: &[u32]) -> BTreeSet<u32> {
        let members = self.mask(set);
        set.iter()
            .copied()
            .filter(|&p| {
                self.ndbg
                    .dbgs
                    .iter()
                    .any(|g| !g.blockers_of(p).iter().any(|&(_, b)| members[b as usize]))
            })
            .collect()
    }

    /// The side of a split that moves: the one without the heaviest part.
    pub fn mover(&self, set: &[u32], side: &[u32]) -> Vec<u32> {
        // Weights equal within a rounding (relative, [`COORDINATE_ROUNDING`]) tie, and
        // the lowest index wins, so that rounding (of a rotation, say) cannot flip the
        // choice.
        let top = set
            .iter()
            .map(|&p| self.weights[p as usize])
            .fold(f64::NEG_INFINITY, f64::max);
        let heaviest = *set
            .iter()
            .find(|&&p| self.weights[p as usize] >= top - COORDINATE_ROUNDING * top.abs())
            .expect("non-empty set");
        if side.contains(&heaviest) {
            set.iter().copied().filter(|p| !side.contains(p)).collect()
        } else {
            side.to_vec()
        }
    }

    /// The direction with the widest angular margin along which `moving` leaves `set`.
    pub fn free_direction(&self, set: &[u32], moving: &[u32]) -> Option<(Vec3, CellKind)> {
        let mov = self.mask(moving);
        let stay: Vec<bool> = self
            .mask(set)
            .iter()
            .zip(&mov)
            .map(|(s, m)| *s && !m)
            .collect();
        let free: Vec<bool> = self
            .ndbg
            .dbgs
            .iter()
            .map(|g| {
                !g.arcs
                    .iter()
                    .any(|&(a, b)| mov[a as usize] && stay[b as usize])
            })
            .collect();
        let mut candidates: Vec<_> = self
            .ndbg
            .cells
            .iter()
            .filter(|c| free[c.dbg as usize])
            .collect();
        // Faces are robust witnesses, then long edges; vertices (exact fits) only when
        // nothing wider is free.
        let rank = |k: CellKind| match k {
            CellKind::Face => 0,
            CellKind::Edge => 1,
            CellKind::Vertex => 2,
        };
        // In a fixed order whatever the rounding (reach to the tolerance, then the
        // point to [`PARALLEL`]), so that the sample below is the same in every pose and scale.
        let tol = self.ndbg.tolerance.angle();
        let at = |d: &Vec3| d.to_array().map(|x| (x / PARALLEL).round() as i64);
        candidates.sort_by_cached_key(|c| {
            let reach = (c.reach / tol).round() as i64;
            (
                rank(c.kind),
                std::cmp::Reverse(reach),
                at(&c.point),
                at(&c.side),
            )
        });
        let stride = (candidates.len() / 256).max(1);
        let scored: Vec<(f64, Vec3, &Cell)> = candidates
            .iter()
            .step_by(stride)
            .flat_map(|c| {
                c.witnesses(&self.ndbg.tolerance)
                    .into_iter()
                    .map(move |d| (d, *c))
            })
            .map(|(d, c)| (self.ndbg.clearance(d, &mov, &stay), d, c))
            .filter(|(m, _, _)| *m >= -tol)
            .collect();
        // The widest margin within the first kind (faces, then edges, then vertices)
        // where the set is free at all: a face, however thin, is a region of freedom,
        // a vertex only an exact fit. Margins count the arrangement's regions only, so
        // the chosen direction is confirmed against every piece pair.
        let mut scored = scored;
        scored.sort_by(|a, b| {
            rank(a.2.kind)
                .cmp(&rank(b.2.kind))
                .then(b.0.total_cmp(&a.0))
        });
        // A face's witness must be free with a margin (off the boundary of every cone
        // that could block it): a point that only a vertex or an edge frees would be
        // an exact fit reported as loose.
        let inside = self.ndbg.tolerance.free_margin();
        let passes = |(m, d, c): &(f64, Vec3, &Cell)| {
            (c.kind != CellKind::Face || *m > inside) && !self.ndbg.blocks(*d, &mov, &stay)
        };
        let first = scored.iter().position(passes)?;
        // Margins within the tolerance of the best tie, and ties go to the least
        // direction (coordinates to [`PARALLEL`]), so that rounding (of a scale, say) does not
        // pick another of two symmetric directions.
        let (best, kind) = (scored[first].0, scored[first].2.kind);
        let ties = scored[first + 1..]
            .iter()
            .take_while(|(m, _, c)| c.kind == kind && *m >= best - tol)
            .filter(|x| passes(x));
        std::iter::once(&scored[first])
            .chain(ties)
            .min_by_key(|(_, d, _)| at(d))
            // Adding +0 turns negative zeros positive: one spelling per direction.
            .map(|(_, d, c)| (*d + Vec3::ZERO, c.kind))
    }
}

/// For each part of `set`, the parts it reaches in `dbg` restricted to `set`.
fn closures(dbg: &Dbg, set: &[u32], members: &[bool]) -> Vec<Vec<u32>> {
    let n = members.len();
    let mut adj: Vec<Vec<u32>> = vec![Vec::new(); n];
    for &(a, b) in &dbg.arcs {
        if members[a as usize] && members[b as usize] {
            adj[a as usize].push(b);
        }
    }
    let mut seen = vec![u32::MAX; n];
    set.iter()
        .enumerate()
        .map(|(k, &p)| {
            let mut stack = vec![p];
            let mut reached = Vec::new();
            seen[p as usize] = k as u32;
            while let Some(x) = stack.pop() {
                reached.push(x);
                for &y in &adj[x as usize] {
                    if seen[y as usize] != k as u32 {
                        seen[y as usize] = k as u32;
                        stack.push(y);
                    }
                }
            }
            reached.sort_unstable();
            reached
        })
        .collect()
}

/// Every minimal subassembly that can leave the whole assembly: for each part, its
/// inclusion-minimal closures over all cells; each split once, the side without the
/// heaviest part moving.
pub fn partitions(ctx: &Context) -> Vec<Partition> {
    let all: Vec<u32> = (0..ctx.ndbg.part_count as u32).collect();
    let splits = ctx.splits(&all);
    let minimal: BTreeSet<Vec<u32>> = all
        .iter()
        .flat_map(|p| {
            let mine: Vec<&Vec<u32>> = splits
                .iter()
                .filter(|c| c.binary_search(p).is_ok())
                .collect();
            mine.iter()
                .filter(|c| {
                    !mine
                        .iter()
                        .any(|o| o.len() < c.len() && o.iter().all(|x| c.binary_search(x).is_ok()))
                })
                .map(|c| ctx.mover(&all, c))
                .collect::<Vec<_>>()
        })
        .collect();
    minimal
        .into_iter()
        .filter_map(|moving| {
            let (d, cell) = ctx.free_direction(&all, &moving)?;
            Some(Partition {
                moving: ctx.names_of(&moving),
                direction: d.to_array(),
                cell,
            })
        })
        .collect()
}

/// A complete disassembly, splitting every subassembly until all are single parts or
/// stuck.
pub fn plan(ctx: &Context, strategy: Strategy) -> Plan {
    let all: Vec<u32> = (0..ctx.ndbg.part_count as u32).collect();
    let mut todo = vec![all];
    let mut steps = Vec::new();
    let mut stuck = Vec::new();
    while let Some(set) = todo.pop() {
        if set.len() < 2 {
            continue;
        }
        // One part at a time needs only the parts free alone, not every closure.
        let singles = match strategy {
            Strategy::Single => ctx.free_parts(&set),
            _ => BTreeSet::new(),
        };
        let sides = if singles.is_empty() {
            ctx.splits(&set)
        } else {
            singles.into_iter().map(|p| vec![p]).collect()
        };
        let choice = sides
            .into_iter()
            .map(|c| ctx.mover(&set, &c))
            .collect::<BTreeSet<_>>()
            .into_iter()
            .min_by_key(|m| match strategy {
                Strategy::Single | Strategy::MinMoving => m.len(),
                Strategy::Balanced => set.len() - m.len().min(set.len() - m.len()),
            })
            .and_then(|m| Some((ctx.free_direction(&set, &m)?, m)));
        match choice {
            Some(((d, cell), moving)) => {
                let rest: Vec<u32> = set
                    .iter()
                    .copied()
                    .filter(|p| !moving.contains(p))
                    .collect();
                steps.push(Step {
                    from: ctx.names_of(&set),
                    moving: ctx.names_of(&moving),
                    direction: d.to_array(),
                    cell,
                });
                todo.push(rest);
                todo.push(moving);
            }
            None => stuck.push(ctx.names_of(&set)),
        }
    }
    Plan {
        approximate: ctx.ndbg.approximate,
        interference: ctx.ndbg.tolerance.accepted_interference(),
        parts: ctx.names.to_vec(),
        feasible: stuck.is_empty(),
        steps,
        stuck,
    }
}
