//! Two-step translations (the 2-prismatic instructions of Wilson & Latombe §6): where
//! no translation to infinity splits a subassembly, a side that the infinitesimal
//! NDBG frees along some `first` direction translates that way as far as it can (and
//! half as far), and then leaves along a direction that the translation NDBG of that
//! end state frees. A drawer behind a lip leaves so: up under the top, then out.
//!
//! The search is bounded: per subassembly, at most [`MOVING_SETS`] moving sides (the
//! smallest first), [`FIRST_DIRECTIONS`] first directions each and [`FRACTIONS`] of
//! the free travel, so at most 128 end states, each the NDBG of two parts; and the
//! travels and end states are computed only until their pieces sum past
//! [`PIECE_BUDGET`] (on surfaces of tens of thousands of faces, each costs seconds).

use super::{mover, Context, Split};
use crate::blocking::{Local, Ndbg, Pairs};
use crate::geom::sat::free_travel;
use crate::geom::{TriMesh, Vec3};
use crate::model::{Assembly, Intake, Part, PartSet};
use std::sync::Arc;

/// Moving sides tried per subassembly.
const MOVING_SETS: usize = 16;
/// First directions tried per moving side.
const FIRST_DIRECTIONS: usize = 4;
/// Where the first translation stops, as fractions of the free travel along it.
const FRACTIONS: [f64; 2] = [1.0, 0.5];
/// Travels and end states are computed per subassembly until their pieces sum past
/// this, an end state's counted twice (an NDBG costs more than a travel).
const PIECE_BUDGET: usize = 60_000;

/// A first translation: `direction` (unit) by `distance` (model units).
#[derive(Clone, Copy, Debug)]
pub struct Leg {
    pub direction: Vec3,
    pub distance: f64,
}

/// What the search keeps: the NDBG of infinitesimal translations (contacts alone),
/// which names the moving sides and their first directions, built when first asked
/// for (a plan that one translation at a time finishes never needs it).
/// It keeps each subassembly's answer too: a lazy NDBG's refinement plans again,
/// and the answer does not depend on it.
#[derive(Default)]
pub struct TwoStep {
    local: std::sync::OnceLock<Option<Ndbg>>,
    found: std::sync::Mutex<std::collections::BTreeMap<PartSet, Option<Split>>>,
}

impl TwoStep {
    /// A two-step split of `set`, the side without `ctx`'s heaviest part moving (its
    /// direction that of a cell of the end state's NDBG); none where no candidate
    /// within the bound works. With none locally free at all, no sequence of
    /// translations splits `set` (§6).
    pub fn split(&self, ctx: &Context, assembly: &Assembly, set: &PartSet) -> Option<Split> {
        let found = self.found.lock().expect("not poisoned").get(set).cloned();
        found.unwrap_or_else(|| {
            let split = self.search(ctx, assembly, set);
            let mut found = self.found.lock().expect("not poisoned");
            found.insert(set.clone(), split.clone());
            split
        })
    }

    fn search(&self, ctx: &Context, assembly: &Assembly, set: &PartSet) -> Option<Split> {
        // It fails only where the translation NDBG of the same assembly did (an
        // overlap), and then there is no plan to extend.
        let local = self.local.get_or_init(|| {
            Ndbg::build_with(assembly, assembly.tolerance, Pairs::Lazy, Arc::new(Local)).ok()
        });
        let local = Context::new(local.as_ref()?, ctx.names, ctx.weights);
        let stays = ctx.heaviest(set);
        let mut sides: Vec<PartSet> = local
            .splits(set)
            .into_iter()
            .map(|c| mover(set, &c, stays))
            .collect::<std::collections::BTreeSet<_>>()
            .into_iter()
            .collect();
        sides.sort_by_key(|m| m.len());
        let pieces: usize = set
            .iter()
            .map(|p| assembly.parts[p as usize].pieces.len())
            .sum();
        let mut budget = PIECE_BUDGET;
        for moving in sides.into_iter().take(MOVING_SETS) {
            let rest = set.minus(&moving);
            for d in local.free_directions(set, &moving, FIRST_DIRECTIONS) {
                let found = after(assembly, set, &moving, &rest, d, |weight| {
                    let go = budget > 0;
                    budget = budget.saturating_sub(weight * pieces);
                    go
                });
                if found.is_some() || budget == 0 {
                    return found;
                }
            }
        }
        None
    }
}

/// The split that first translates `moving` along `d` (away from `rest`), if one
/// of the stops leaves it free to go; `spend(weight)` says whether a pass over the
/// pieces (a travel, weight 1, or an end state, 2) may still be made.
fn after(
    assembly: &Assembly,
    set: &PartSet,
    moving: &PartSet,
    rest: &PartSet,
    d: Vec3,
    mut spend: impl FnMut(usize) -> bool,
) -> Option<Split> {
    let tolerance = assembly.tolerance;
    if !spend(1) {
        return None;
    }
    let travel = travel(assembly, moving, rest, d);
    // Free to infinity is a one-step motion, and no room is no motion.
    if !travel.is_finite() || travel <= tolerance.length() {
        return None;
    }
    FRACTIONS.iter().find_map(|f| {
        if !spend(2) {
            return None;
        }
        let first = Leg {
            direction: d,
            distance: travel * f,
        };
        let end = end_state(assembly, moving, rest, d * first.distance);
        let ndbg = Ndbg::build(&end, tolerance).ok()?;
        let (names, weights) = (end.part_names(), [1.0, 0.0]);
        let ctx = Context::new(&ndbg, &names, &weights);
        let (direction, cell) = ctx.free_direction(&PartSet::full(2), &PartSet::of(2, [0]))?;
        Some(Split {
            from: set.clone(),
            moving: moving.clone(),
            direction,
            cell,
            first: Some(first),
        })
    })
}

/// How far `moving` translates along `d` while it penetrates `rest` by no more than
/// the contact tolerance, with room to spare ([`free_travel`]; infinite where it
/// never does): the least over piece pairs whose boxes the translation brings
/// together.
fn travel(assembly: &Assembly, moving: &PartSet, rest: &PartSet, d: Vec3) -> f64 {
    let within = assembly.tolerance.contact();
    let pieces = |set: &PartSet| {
        set.iter()
            .flat_map(|p| &assembly.parts[p as usize].pieces)
            .collect::<Vec<_>>()
    };
    let staying = pieces(rest);
    let mut best = f64::INFINITY;
    for a in pieces(moving) {
        let (al, ah) = a.bounds();
        for b in &staying {
            let (bl, bh) = b.bounds();
            if meeting(al - bh, ah - bl, d, within) < best {
                best = best.min(free_travel(a.polytope(), b.polytope(), d, within));
            }
        }
    }
    best
}

/// The two-part assembly of `moving` shifted by `shift` (part 0) and `rest`.
fn end_state(assembly: &Assembly, moving: &PartSet, rest: &PartSet, shift: Vec3) -> Assembly {
    let merged = |set: &PartSet, name: String, by: Vec3| {
        let mut mesh = TriMesh::default();
        let mut pieces = Vec::new();
        for p in set.iter() {
            let part = &assembly.parts[p as usize];
            mesh.append(&part.mesh);
            pieces.extend(part.pieces.iter().map(|q| q.moved(|v| v + by)));
        }
        mesh.map_vertices(|v| v + by);
        Part {
            name,
            mesh,
            pieces,
            intake: Intake::Given,
            repairs: 0,
        }
    };
    Assembly {
        name: assembly.name.clone(),
        parts: vec![
            merged(moving, "moving".into(), shift),
            merged(rest, "rest".into(), Vec3::ZERO),
        ],
        notes: Vec::new(),
        planar: assembly.planar,
        tolerance: assembly.tolerance,
        frame: assembly.frame,
        variation: None,
    }
}

/// The least t ≥ 0 at which a box translated by t·d comes within `within` of
/// another, their offsets spanning `[lo, hi]` (the first's lower corner minus the
/// second's upper, the first's upper minus the second's lower): infinite if never.
fn meeting(lo: Vec3, hi: Vec3, d: Vec3, within: f64) -> f64 {
    let (mut start, mut end) = (0.0_f64, f64::INFINITY);
    for k in 0..3 {
        // Along axis k the boxes meet while lo + t·d ≤ within and hi + t·d ≥ −within.
        let (l, h, v) = (lo[k] - within, hi[k] + within, d[k]);
        if v == 0.0 {
            if l > 0.0 || h < 0.0 {
                return f64::INFINITY;
            }
        } else {
            let (a, b) = ((-h) / v, (-l) / v);
            start = start.max(a.min(b));
            end = end.min(a.max(b));
        }
    }
    if start <= end {
        start
    } else {
        f64::INFINITY
    }
}
