//! A turn, then a translation (Wilson & Latombe §5.2's suggested rotations, extended
//! as the paper extends translations): a side that shares an axis of revolution with
//! the rest (a cap on a post, a key in its cylinder) turns about it, either way, in
//! steps the parts leave room for, until its end state has a translation to
//! infinity; a bayonet cap leaves so: a turn until its lip's gaps are under the
//! post's lugs, then up.
//!
//! Each step of at most [`STEP`] is checked by the turning pieces' conservative
//! sweeps ([`TurnSweep`]) and halved, at most [`HALVINGS`] times, where they would
//! penetrate deeper than the contact tolerance; then the turn is blocked that way.
//! A turn goes at most half a revolution each way. A screw (a turn that advances
//! along its axis by a thread's lead, where the input lists one) goes as many
//! revolutions as it takes its thread out, within bounds. Where the end states of
//! successive checks are free, the middle one of the first run of them (at most
//! [`FREE_RUN`] long) is chosen, so that the translation after it has room on
//! both sides.

use super::extended::{leaves, First};
use crate::blocking::CellKind;
use crate::geom::axis::{Screw, TurnSweep};
use crate::geom::{ConvexPiece, Vec3};
use crate::model::{Assembly, PartSet};
use std::f64::consts::{PI, TAU};

/// The largest step of a turn (3°).
const STEP: f64 = PI / 60.0;
/// A step halved this many times (to 0.003°) that still penetrates is blocked.
const HALVINGS: u32 = 10;
/// A plain turn goes at most this far each way (half a revolution), and tries the
/// end state after each step.
const MOST: f64 = PI;
/// A screw goes at most this many revolutions each way (and no farther than
/// advances it twice the model size), and tries the end state after each
/// [`SCREW_CHECK`] of turning: it comes off only once its thread is out.
const SCREW_TURNS: f64 = 10.0;
const SCREW_CHECK: f64 = PI / 6.0;
/// Free end states sampled in a run before its middle is taken.
const FREE_RUN: usize = 7;

/// The motion of `moving` by `screw` (a plain turn where its lead is 0) after which
/// it leaves `rest` (of the way that frees it sooner), and the direction and cell it
/// then leaves by; `spend(weight)` says whether a pass over the pieces (a step,
/// weight 1, or an end state, 2) may still be made.
pub(super) fn turned(
    assembly: &Assembly,
    moving: &PartSet,
    rest: &PartSet,
    screw: Screw,
    spend: &mut impl FnMut(usize) -> bool,
) -> Option<(First, (Vec3, CellKind))> {
    let pieces = |set: &PartSet| -> Vec<&ConvexPiece> {
        set.iter()
            .flat_map(|p| &assembly.parts[p as usize].pieces)
            .collect()
    };
    let (turning, staying) = (pieces(moving), pieces(rest));
    let within = assembly.tolerance.contact();
    let clear = |from: f64, to: f64| {
        turning.iter().all(|a| {
            let sweep = TurnSweep::of(a, &screw, (from, to));
            staying.iter().all(|b| sweep.depth(b, within) <= within)
        })
    };
    let (most, check) = if screw.lead == 0.0 {
        (MOST, STEP)
    } else {
        let off = 2.0 * assembly.tolerance.size() / screw.lead.abs();
        (off.min(SCREW_TURNS * TAU), SCREW_CHECK)
    };
    // The least turn that frees found so far (how far), and the motion chosen in
    // its run and how it then leaves.
    let mut best: Option<(f64, First, (Vec3, CellKind))> = None;
    for sense in [1.0, -1.0] {
        let (mut angle, mut next) = (0.0_f64, check);
        let mut run: Vec<(f64, First, (Vec3, CellKind))> = Vec::new();
        // The other way is only worth turning until it frees sooner.
        let sooner = best.map_or(most, |b| b.0);
        'turning: while angle < most && run.len() < FREE_RUN && (angle < sooner || !run.is_empty())
        {
            let mut step = STEP.min(most - angle);
            loop {
                if !spend(1) {
                    break 'turning;
                }
                if clear(sense * angle, sense * (angle + step)) {
                    break;
                }
                step /= 2.0;
                if step < STEP / f64::from(1u32 << HALVINGS) {
                    break 'turning;
                }
            }
            angle += step;
            // Rounding of the sum is no reason to skip a check.
            if angle < next - 1e-9 * check {
                continue;
            }
            next += check;
            if !spend(2) {
                break;
            }
            let first = First::Turn {
                screw,
                angle: sense * angle,
            };
            match leaves(assembly, moving, rest, first.pose()) {
                Some(last) => run.push((angle, first, last)),
                None if !run.is_empty() => break,
                None => {}
            }
        }
        if let (Some(start), Some(&(_, first, last))) = (run.first(), run.get(run.len() / 2)) {
            if best.is_none_or(|b| start.0 < b.0) {
                best = Some((start.0, first, last));
            }
        }
    }
    best.map(|(_, first, last)| (first, last))
}
