//! Replaying a plan from the whole assembly: the steps must form a disassembly of
//! this assembly, and every moving piece is swept along its step's direction (the hull of
//! the piece and its far translate) and its exact penetration depth
//! into every staying piece of the same subassembly is found by the separating-axis
//! theorem. Independent of the cones the plan was made from. (parry's EPA depth was
//! tried first and reports 0 for long sweeps that do intersect.)

use crate::error::Result;
use crate::geom::axis::{Axis, TurnSweep};
use crate::geom::sat::{penetration_depth, Swept};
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
    /// From the parts' places, a turn by `angle` radians about `axis`.
    Turn { axis: Axis, angle: f64 },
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
        (MotionKind::RotateTranslate, None, Some(turn)) => {
            let direction = unit(turn.axis, "the rotation's axis ")?;
            let point = Vec3::from(turn.point);
            if !point.is_finite() {
                return Err("the rotation's point is not finite".into());
            }
            if !(turn.angle.is_finite() && turn.angle != 0.0 && turn.angle.abs() <= TAU) {
                return Err(format!(
                    "the rotation's angle {} is not a non-zero number of radians within a turn",
                    turn.angle
                ));
            }
            let axis = Axis {
                point: assembly.frame.to_model(point),
                direction,
            };
            Ok(vec![
                Leg::Turn {
                    axis,
                    angle: turn.angle,
                },
                slide(axis.turn(turn.angle)),
            ])
        }
        (motion, first, rotation) => Err(mismatch(motion, first.is_some(), rotation.is_some())),
    }
}

/// What is wrong with a step whose motion does not match the legs it gives.
fn mismatch(motion: MotionKind, first: bool, rotation: bool) -> String {
    let name = match motion {
        MotionKind::Translate => "translate",
        MotionKind::TranslateTranslate => "translate-translate",
        MotionKind::RotateTranslate => "rotate-translate",
    };
    let needs = match motion {
        MotionKind::Translate => "neither a 'first' leg nor a 'rotation'",
        MotionKind::TranslateTranslate => "a 'first' leg and no 'rotation'",
        MotionKind::RotateTranslate => "a 'rotation' and no 'first' leg",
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
/// the contact tolerance ([`TurnSweep`] bounds each step's sweep).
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
    match leg {
        Leg::Slide { start, by } => pieces
            .iter()
            .flat_map(|a| {
                let a = if start == DAffine3::IDENTITY {
                    std::borrow::Cow::Borrowed(a)
                } else {
                    std::borrow::Cow::Owned(a.moved(|v| start.transform_point3(v)))
                };
                others.iter().map(move |b| sweep_depth(&a, by, b, within))
            })
            .fold(0.0, f64::max),
        Leg::Turn { axis, angle } => {
            let radius = pieces
                .iter()
                .flat_map(|a| a.vertices())
                .map(|&v| axis.distance(v))
                .fold(0.0, f64::max);
            // A chord of a circle of radius r over angle Δ is off it by r(1 − cos Δ/2).
            let chord = assembly.tolerance.contact() / 2.0;
            let step = 2.0 * (1.0 - chord / radius).max(-1.0).acos();
            let steps = (angle.abs() / step).ceil().max(1.0) as usize;
            let at = |k: usize| angle * k as f64 / steps as f64;
            (0..steps)
                .flat_map(|k| {
                    pieces.iter().flat_map(move |a| {
                        let sweep = TurnSweep::of(a, &axis, (at(k), at(k + 1)));
                        others
                            .iter()
                            .map(|b| sweep.depth(b, within))
                            .collect::<Vec<_>>()
                    })
                })
                .fold(0.0, f64::max)
        }
    }
}

/// Penetration depth of piece `a` swept by `d` into piece `b` (0 when apart; exact
/// where more than `within`, as [`penetration_depth`] gives it).
fn sweep_depth(a: &ConvexPiece, d: Vec3, b: &ConvexPiece, within: f64) -> f64 {
    let swept = Swept::of(a, d);
    let (sl, sh) = crate::geom::convex::bounds(swept.polytope().vertices);
    let (bl, bh) = b.bounds();
    if (bl - sh).max(sl - bh).max_element() > 0.0 {
        return 0.0;
    }
    penetration_depth(swept.polytope(), b.polytope(), PARALLEL, within)
}
