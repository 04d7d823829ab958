//! Replaying a plan from the whole assembly: the steps must form a disassembly of
//! this assembly, and every moving piece is swept along its step's direction (the hull of
//! the piece and its far translate) and its exact penetration depth
//! into every staying piece of the same subassembly is found by the separating-axis
//! theorem. Independent of the cones the plan was made from. (parry's EPA depth was
//! tried first and reports 0 for long sweeps that do intersect.)

use crate::error::Result;
use crate::geom::axis::{Screw, TurnSweep};
use crate::geom::sat::{penetration_depth, Polytope, Swept};
use crate::geom::{ConvexPiece, Vec3};
use crate::model::tolerance::PARALLEL;
use crate::model::{show_length, Assembly, Units};
use crate::plan::{MotionKind, Plan, Step};
use parry3d_f64::glamx::DAffine3;
use rayon::prelude::*;
use serde::Serialize;
use std::collections::{BTreeSet, HashMap};
use std::f64::consts::TAU;

/// What is wrong with a plan. Steps are numbered from 1, as `plan` prints them.
#[derive(Clone, Debug, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Failure {
    /// The step's motion interpenetrates a staying part deeper than the tolerance
    /// (`depth` in the user's units).
    Collision {
        step: usize,
        moving: String,
        staying: String,
        depth: f64,
        units: Option<Units>,
    },
    /// The plan does not describe a disassembly of this assembly (`step` absent for
    /// the plan as a whole).
    Invalid { step: Option<usize>, reason: String },
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Failure::Collision {
                step,
                moving,
                staying,
                depth,
                units,
            } => write!(
                f,
                "step {step}: '{moving}' penetrates '{staying}' by {}",
                show_length(*depth, *units)
            ),
            Failure::Invalid {
                step: Some(step),
                reason,
            } => write!(f, "step {step}: {reason}"),
            Failure::Invalid { step: None, reason } => write!(f, "plan: {reason}"),
        }
    }
}

/// Replays `plan` from the whole assembly: each step must split a current
/// subassembly, move along a finite non-zero direction without interpenetration, and
/// at the end every part must be alone or in a listed stuck set. Returns the failures
/// (empty when the plan is clean).
pub fn replay(assembly: &Assembly, plan: &Plan) -> Result<Vec<Failure>> {
    let index: HashMap<&str, usize> = assembly
        .parts
        .iter()
        .enumerate()
        .map(|(k, p)| (p.name.as_str(), k))
        .collect();
    if let Some(failure) = foreign_parts(plan, &index) {
        return Ok(vec![failure]);
    }
    let set_of = |names: &[String]| -> std::result::Result<BTreeSet<usize>, String> {
        let mut set = BTreeSet::new();
        for n in names {
            let k = *index
                .get(n.as_str())
                .ok_or_else(|| format!("names part '{n}', which the assembly does not have"))?;
            if !set.insert(k) {
                return Err(format!("names part '{n}' twice"));
            }
        }
        Ok(set)
    };
    let mut failures = Vec::new();
    let (checks, left) = motions(assembly, plan, &set_of, &mut failures);
    match plan
        .stuck
        .iter()
        .map(|s| set_of(s))
        .collect::<std::result::Result<Vec<_>, _>>()
    {
        Err(reason) => failures.push(invalid(None, format!("'stuck' {reason}"))),
        Ok(stuck) => failures.extend(unexplained(assembly, &left, &stuck)),
    }
    let tolerance = assembly.tolerance;
    let collisions: Vec<Option<Failure>> = checks
        .par_iter()
        .map(|&(step, m, s, leg)| {
            let depth = part_sweep_depth(assembly, m, s, leg, tolerance.contact());
            (depth > tolerance.contact()).then(|| Failure::Collision {
                step,
                moving: assembly.parts[m].name.clone(),
                staying: assembly.parts[s].name.clone(),
                depth: tolerance.to_user(depth),
                units: tolerance.units(),
            })
        })
        .collect();
    failures.extend(collisions.into_iter().flatten());
    Ok(failures)
}

fn invalid(step: Option<usize>, reason: String) -> Failure {
    Failure::Invalid { step, reason }
}

/// A failure if the plan's parts are not the assembly's.
fn foreign_parts(plan: &Plan, index: &HashMap<&str, usize>) -> Option<Failure> {
    let listed: BTreeSet<&str> = plan.parts.iter().map(|s| s.as_str()).collect();
    let ours: BTreeSet<&str> = index.keys().copied().collect();
    if listed == ours && listed.len() == plan.parts.len() {
        return None;
    }
    let names = |set: Vec<&&str>| {
        let list: Vec<&str> = set.into_iter().copied().collect();
        if list.is_empty() {
            "none".to_string()
        } else {
            list.join(", ")
        }
    };
    let missing = names(ours.difference(&listed).collect());
    let foreign = names(listed.difference(&ours).collect());
    Some(invalid(
        None,
        format!(
            "its parts are not the assembly's (missing: {missing}; unknown: {foreign}; {} listed for {} parts)",
            plan.parts.len(),
            ours.len()
        ),
    ))
}

/// One leg of a step's motion, as replayed.
#[derive(Clone, Copy, Debug)]
pub enum Leg {
    /// From `start` (a rigid motion from the parts' places), a translation by `by`.
    Slide { start: DAffine3, by: Vec3 },
    /// From the parts' places, a screw motion (a plain turn where its lead is 0) by
    /// `angle` radians.
    Turn { screw: Screw, angle: f64 },
}

/// A sweep to check: step (from 1), moving part, staying part, and the leg.
type Sweep = (usize, usize, usize, Leg);

/// Part names as a set of indices, or what is wrong with them.
type SetOf<'a> = dyn Fn(&[String]) -> std::result::Result<BTreeSet<usize>, String> + 'a;

/// The sweeps to check and the subassemblies the valid steps leave; what is wrong
/// with a step goes to `failures`.
fn motions(
    assembly: &Assembly,
    plan: &Plan,
    set_of: &SetOf,
    failures: &mut Vec<Failure>,
) -> (Vec<Sweep>, Vec<BTreeSet<usize>>) {
    let mut current: Vec<BTreeSet<usize>> = vec![(0..assembly.parts.len()).collect()];
    let mut checks = Vec::new();
    for (k, step) in plan.steps.iter().enumerate() {
        let number = Some(k + 1);
        let sets = set_of(&step.from).and_then(|f| Ok((f, set_of(&step.moving)?)));
        let (from, moving) = match sets {
            Ok(sets) => sets,
            Err(reason) => {
                failures.push(invalid(number, reason));
                continue;
            }
        };
        let Some(at) = current.iter().position(|c| *c == from) else {
            failures.push(invalid(
                number,
                "'from' is not a current subassembly (not the whole assembly or a side of an earlier split)".into(),
            ));
            continue;
        };
        if moving.is_empty() || moving.len() >= from.len() || !moving.is_subset(&from) {
            failures.push(invalid(
                number,
                "'moving' must be a non-empty proper subset of 'from'".into(),
            ));
            continue;
        }
        let legs = match legs(assembly, step) {
            Ok(legs) => legs,
            Err(reason) => {
                failures.push(invalid(number, reason));
                continue;
            }
        };
        let staying: BTreeSet<usize> = from.difference(&moving).copied().collect();
        for &m in &moving {
            for &s in &staying {
                checks.extend(legs.iter().map(|&leg| (k + 1, m, s, leg)));
            }
        }
        current.swap_remove(at);
        current.push(moving);
        current.push(staying);
    }
    (checks, current)
}

/// The legs of a step's motion (the last one far past everything), or what is
/// wrong with the step's motion.
fn legs(assembly: &Assembly, step: &Step) -> std::result::Result<Vec<Leg>, String> {
    let tolerance = assembly.tolerance;
    let unit = |d: [f64; 3], what: &str| {
        unit_direction(d).ok_or_else(|| {
            let [x, y, z] = d;
            format!("{what}direction [{x}, {y}, {z}] is not a finite non-zero vector")
        })
    };
    let last = unit(step.direction, "")? * tolerance.sweep_length();
    let slide = |start: DAffine3| Leg::Slide { start, by: last };
    match (step.motion, step.first, step.rotation) {
        (MotionKind::Translate, None, None) => Ok(vec![slide(DAffine3::IDENTITY)]),
        (MotionKind::TranslateTranslate, Some(first), None) => {
            let d = unit(first.direction, "the first leg's ")?;
            let distance = tolerance.to_model(first.distance);
            if !(distance > 0.0 && distance <= tolerance.sweep_length()) {
                return Err(format!(
                    "the first leg's distance {} is not positive and within three model sizes",
                    first.distance
                ));
            }
            let shift = d * distance;
            Ok(vec![
                Leg::Slide {
                    start: DAffine3::IDENTITY,
                    by: shift,
                },
                slide(DAffine3::from_translation(shift)),
            ])
        }
        (kind @ (MotionKind::RotateTranslate | MotionKind::ScrewTranslate), None, Some(turn)) => {
            let direction = unit(turn.axis, "the rotation's axis ")?;
            let point = Vec3::from(turn.point);
            if !point.is_finite() {
                return Err("the rotation's point is not finite".into());
            }
            let screws = kind == MotionKind::ScrewTranslate;
            if !turn.pitch.is_finite() || screws == (turn.pitch == 0.0) {
                return Err(format!(
                    "the rotation's pitch {} must be {} for motion '{}'",
                    turn.pitch,
                    if screws {
                        "finite and non-zero"
                    } else {
                        "0 (or absent)"
                    },
                    motion_name(kind)
                ));
            }
            let revolutions = if screws { SCREW_REVOLUTIONS } else { 1.0 };
            if !(turn.angle.is_finite()
                && turn.angle != 0.0
                && turn.angle.abs() <= revolutions * TAU)
            {
                return Err(format!(
                    "the rotation's angle {} is not a non-zero number of radians within {revolutions} revolution(s)",
                    turn.angle
                ));
            }
            let screw = turn.screw(assembly, direction);
            Ok(vec![
                Leg::Turn {
                    screw,
                    angle: turn.angle,
                },
                slide(screw.pose(turn.angle)),
            ])
        }
        (motion, first, rotation) => Err(mismatch(motion, first.is_some(), rotation.is_some())),
    }
}

/// A screw motion in a plan turns at most this many revolutions.
const SCREW_REVOLUTIONS: f64 = 10.0;

/// A motion as plans name it.
fn motion_name(motion: MotionKind) -> &'static str {
    match motion {
        MotionKind::Translate => "translate",
        MotionKind::TranslateTranslate => "translate-translate",
        MotionKind::RotateTranslate => "rotate-translate",
        MotionKind::ScrewTranslate => "screw-translate",
    }
}

/// What is wrong with a step whose motion does not match the legs it gives.
fn mismatch(motion: MotionKind, first: bool, rotation: bool) -> String {
    let name = motion_name(motion);
    let needs = match motion {
        MotionKind::Translate => "neither a 'first' leg nor a 'rotation'",
        MotionKind::TranslateTranslate => "a 'first' leg and no 'rotation'",
        MotionKind::RotateTranslate | MotionKind::ScrewTranslate => {
            "a 'rotation' and no 'first' leg"
        }
    };
    let has = match (first, rotation) {
        (false, false) => "neither",
        (true, false) => "a 'first' leg",
        (false, true) => "a 'rotation'",
        (true, true) => "both",
    };
    format!("motion '{name}' needs {needs}, but the step gives {has}")
}

/// Failures for subassemblies the plan leaves together without listing them stuck,
/// and for stuck sets it never leaves.
fn unexplained(
    assembly: &Assembly,
    left: &[BTreeSet<usize>],
    stuck: &[BTreeSet<usize>],
) -> Vec<Failure> {
    let mut failures = Vec::new();
    for c in left.iter().filter(|c| c.len() > 1) {
        if !stuck.contains(c) {
            let names: Vec<&str> = c.iter().map(|&p| assembly.parts[p].name.as_str()).collect();
            failures.push(invalid(
                None,
                format!(
                    "it leaves {{{}}} together, which is neither split nor listed as stuck",
                    names.join(", ")
                ),
            ));
        }
    }
    if stuck.iter().any(|s| !left.contains(s)) {
        failures.push(invalid(
            None,
            "a 'stuck' set is not a subassembly the plan leaves".into(),
        ));
    }
    failures
}

/// `d` as a unit vector, if it is finite and not zero (scaled first, so that huge
/// components do not overflow).
pub fn unit_direction(d: [f64; 3]) -> Option<Vec3> {
    let d = Vec3::from(d);
    let big = d.abs().max_element();
    (d.is_finite() && big > 0.0).then(|| (d / big).normalize())
}

/// The deepest penetration of part `moving`, moved along `leg`, into part
/// `staying`, over all their piece pairs: exactly where it is more than `within` (for
/// a turn, up to its steps' bulge), and where it is not, perhaps a bound between the
/// depth and `within`. A turn is replayed in steps whose chord error is at most half
/// the contact tolerance where a coarser one's bound is deeper than `within`
/// ([`TurnSweep`] bounds each step's sweep, never less than the truth).
pub fn part_sweep_depth(
    assembly: &Assembly,
    moving: usize,
    staying: usize,
    leg: Leg,
    within: f64,
) -> f64 {
    let (pieces, others) = (
        &assembly.parts[moving].pieces,
        &assembly.parts[staying].pieces,
    );
    let staying = Staying::of(others);
    match leg {
        Leg::Slide { start, by } => pieces
            .iter()
            .map(|a| {
                let a = if start == DAffine3::IDENTITY {
                    std::borrow::Cow::Borrowed(a)
                } else {
                    std::borrow::Cow::Owned(a.moved(|v| start.transform_point3(v)))
                };
                staying.depth(Swept::of(&a, by).polytope(), within)
            })
            .fold(0.0, f64::max),
        Leg::Turn { screw, angle } => {
            let radius = pieces
                .iter()
                .flat_map(|a| a.vertices())
                .map(|&v| screw.axis.distance(v))
                .fold(0.0, f64::max);
            // A chord of a circle of radius r over angle Δ is off it by r(1 − cos Δ/2):
            // the finest step's is half the contact tolerance.
            let chord = assembly.tolerance.contact() / 2.0;
            let finest = 2.0 * (1.0 - chord / radius).max(-1.0).acos();
            let coarse = (angle.abs() / COARSE_TURN).ceil().max(1.0);
            let at = |k: f64| angle * k / coarse;
            (0..coarse as usize)
                .map(|k| {
                    let span = (at(k as f64), at(k as f64 + 1.0));
                    turn_depth(pieces, &staying, &screw, span, within, finest)
                })
                .fold(0.0, f64::max)
        }
    }
}

/// A turn is replayed in spans of at most this (3°), each halved where its sweep's
/// bound is deeper than the tolerance, down to spans whose chord error is half of it.
const COARSE_TURN: f64 = std::f64::consts::PI / 60.0;

/// The deepest penetration of `pieces`, moved by `screw` over `span` (radians), into
/// `others`: the sweeps' bound where it is within `within`; the depth at the span's
/// end where that is deeper (a collision for sure); else the deepest of the span's
/// halves, down to spans of `finest`, where the bound is the depth up to half the
/// tolerance.
fn turn_depth(
    pieces: &[ConvexPiece],
    others: &Staying,
    screw: &Screw,
    span: (f64, f64),
    within: f64,
    finest: f64,
) -> f64 {
    let bound = pieces
        .iter()
        .flat_map(|a| {
            let sweep = TurnSweep::of(a, screw, span);
            others
                .pieces
                .iter()
                .map(|b| sweep.depth(b, within))
                .collect::<Vec<_>>()
        })
        .fold(0.0, f64::max);
    if bound <= within || (span.1 - span.0).abs() <= finest {
        return bound;
    }
    // The pose at the span's end is swept through: deeper than `within` there, the
    // motion collides at least that deep, and halving the span tells no more.
    let end = screw.pose(span.1);
    let posed = pieces
        .iter()
        .map(|a| others.depth(a.moved(|v| end.transform_point3(v)).polytope(), within))
        .fold(0.0, f64::max);
    if posed > within {
        return posed;
    }
    let middle = (span.0 + span.1) / 2.0;
    turn_depth(pieces, others, screw, (span.0, middle), within, finest).max(turn_depth(
        pieces,
        others,
        screw,
        (middle, span.1),
        within,
        finest,
    ))
}

/// The staying pieces a moving one is replayed against, with their boxes (found
/// once, not per moving piece).
struct Staying<'a> {
    pieces: &'a [ConvexPiece],
    boxes: Vec<(Vec3, Vec3)>,
}

impl<'a> Staying<'a> {
    fn of(pieces: &'a [ConvexPiece]) -> Staying<'a> {
        Staying {
            pieces,
            boxes: pieces.iter().map(ConvexPiece::bounds).collect(),
        }
    }

    /// The deepest penetration of `a` into the pieces, as [`penetration_depth`]
    /// gives it (exact where more than `within`; 0 for pieces whose boxes are apart).
    fn depth(&self, a: Polytope, within: f64) -> f64 {
        let (al, ah) = crate::geom::convex::bounds(a.vertices);
        self.pieces
            .iter()
            .zip(&self.boxes)
            .filter(|(_, (bl, bh))| (*bl - ah).max(al - *bh).max_element() <= 0.0)
            .map(|(b, _)| penetration_depth(a, b.polytope(), PARALLEL, within))
            .fold(0.0, f64::max)
    }
}
