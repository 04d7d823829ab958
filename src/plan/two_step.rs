//! Two translations (the 2-prismatic instructions of Wilson & Latombe §6): a side
//! that the infinitesimal NDBG frees along some first direction translates that way
//! as far as it can (and half as far), and then leaves by a translation to infinity.
//! A drawer behind a lip leaves so: up under the top, then out. At most
//! [`FIRST_DIRECTIONS`] first directions per side and [`FRACTIONS`] of the travel
//! are tried.

use super::extended::{leaves, First};
use crate::blocking::CellKind;
use crate::geom::sat::free_travel;
use crate::geom::Vec3;
use crate::model::{Assembly, PartSet};

/// First directions tried per moving side.
pub(super) const FIRST_DIRECTIONS: usize = 4;
/// Where the first translation stops, as fractions of the free travel along it.
const FRACTIONS: [f64; 2] = [1.0, 0.5];

/// The motion that first translates `moving` along `d` (away from `rest`), and the
/// direction and cell it then leaves by, if one of the stops leaves it free to go;
/// `spend(weight)` says whether a pass over the pieces (a travel, weight 1, or an
/// end state, 2) may still be made.
pub(super) fn after(
    assembly: &Assembly,
    moving: &PartSet,
    rest: &PartSet,
    d: Vec3,
    spend: &mut impl FnMut(usize) -> bool,
) -> Option<(First, (Vec3, CellKind))> {
    if !spend(1) {
        return None;
    }
    let travel = travel(assembly, moving, rest, d);
    // Free to infinity is a one-step motion, and no room is no motion.
    if !travel.is_finite() || travel <= assembly.tolerance.length() {
        return None;
    }
    FRACTIONS.iter().find_map(|f| {
        if !spend(2) {
            return None;
        }
        let first = First::Translate {
            direction: d,
            distance: travel * f,
        };
        Some((first, leaves(assembly, moving, rest, first.pose())?))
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
