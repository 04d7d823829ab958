//! Two-step translations (the 2-prismatic instructions of Wilson & Latombe §6): where
//! no translation to infinity splits a subassembly, a side that the infinitesimal
//! NDBG frees along some `first` direction translates that way as far as it can (and
//! half as far), and then leaves along a direction that the translation NDBG of that
//! end state frees. A drawer behind a lip leaves so: up under the top, then out.
//!
//! The search is bounded: per subassembly, at most [`MOVING_SETS`] moving sides (the
//! smallest first), [`FIRST_DIRECTIONS`] first directions each and [`FRACTIONS`] of
//! the free travel, so at most 128 end states, each the NDBG of two parts.

use super::{mover, Context, Split};
use crate::blocking::{Local, Ndbg, Pairs};
use crate::error::Result;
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

/// A first translation: `direction` (unit) by `distance` (model units).
#[derive(Clone, Copy, Debug)]
pub struct Leg {
    pub direction: Vec3,
    pub distance: f64,
}

/// What the search needs: the geometry, and the NDBG of infinitesimal translations
/// (contacts alone), which names the moving sides and their first directions.
pub struct TwoStep {
    local: Ndbg,
}

impl TwoStep {
    pub fn new(assembly: &Assembly) -> Result<TwoStep> {
        let local = Ndbg::build_with(assembly, assembly.tolerance, Pairs::All, Arc::new(Local))?;
        Ok(TwoStep { local })
    }

    /// A two-step split of `set`, the side without `ctx`'s heaviest part moving (its
    /// direction that of a cell of the end state's NDBG); none where no candidate
    /// within the bound works. With none locally free at all, no sequence of
    /// translations splits `set` (§6).
    pub fn split(&self, ctx: &Context, assembly: &Assembly, set: &PartSet) -> Option<Split> {
        let local = Context::new(&self.local, ctx.names, ctx.weights);
        let stays = ctx.heaviest(set);
        let mut sides: Vec<PartSet> = local
            .splits(set)
            .into_iter()
            .map(|c| mover(set, &c, stays))
            .collect::<std::collections::BTreeSet<_>>()
            .into_iter()
            .collect();
        sides.sort_by_key(|m| m.len());
        sides.into_iter().take(MOVING_SETS).find_map(|moving| {
            let rest = set.minus(&moving);
            local
                .free_directions(set, &moving, FIRST_DIRECTIONS)
                .into_iter()
                .find_map(|d| after(assembly, set, &moving, &rest, d))
        })
    }
}

/// The split that first translates `moving` along `d` (away from `rest`), if one
/// of the stops leaves it free to go.
fn after(
    assembly: &Assembly,
    set: &PartSet,
    moving: &PartSet,
    rest: &PartSet,
    d: Vec3,
) -> Option<Split> {
    let tolerance = assembly.tolerance;
    let travel = travel(assembly, moving, rest, d);
    // Free to infinity is a one-step motion, and no room is no motion.
    if !travel.is_finite() || travel <= tolerance.length() {
        return None;
    }
    FRACTIONS.iter().find_map(|f| {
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

/// How far `moving` translates along `d` before it penetrates `rest` by more than
/// half the contact tolerance (infinite where it never does): the least over piece
/// pairs whose boxes the translation brings together. So far, the end state is a
/// contact by the tolerance rule, not a borderline interference, and rounding cannot
/// stop a slide along a face (a margin of 0 would make that a ratio of roundings).
fn travel(assembly: &Assembly, moving: &PartSet, rest: &PartSet, d: Vec3) -> f64 {
    let within = assembly.tolerance.contact() / 2.0;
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
