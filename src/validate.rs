//! Replaying a plan from the whole assembly: the steps must form a disassembly of
//! this assembly, and every moving piece is swept along its step's direction (the hull of
//! the piece and its far translate) and its exact penetration depth
//! into every staying piece of the same subassembly is found by the separating-axis
//! theorem. Independent of the cones the plan was made from. (parry's EPA depth was
//! tried first and reports 0 for long sweeps that do intersect.)

use crate::error::Result;
use crate::geom::sat::{penetration_depth, Swept};
use crate::geom::{ConvexPiece, Vec3};
use crate::model::tolerance::PARALLEL;
use crate::model::{show_length, Assembly, Units};
use crate::plan::{MotionKind, Plan, Step};
use rayon::prelude::*;
use serde::Serialize;
use std::collections::{BTreeSet, HashMap};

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
        .map(|&(step, m, s, start, d)| {
            let depth = part_sweep_depth(assembly, m, s, start, d, tolerance.contact());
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

/// A sweep to check: step (from 1), moving part, staying part, where the moving part
/// starts (a shift from its place) and the translation from there.
type Sweep = (usize, usize, usize, Vec3, Vec3);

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
                checks.extend(legs.iter().map(|&(start, d)| (k + 1, m, s, start, d)));
            }
        }
        current.swap_remove(at);
        current.push(moving);
        current.push(staying);
    }
    (checks, current)
}

/// The sweeps of a step's motion, each a start (a shift from the parts' places) and a
/// translation from there (the last one far past everything), or what is wrong with
/// the step's motion.
fn legs(assembly: &Assembly, step: &Step) -> std::result::Result<Vec<(Vec3, Vec3)>, String> {
    let tolerance = assembly.tolerance;
    let unit = |d: [f64; 3], what: &str| {
        unit_direction(d).ok_or_else(|| {
            let [x, y, z] = d;
            format!("{what}direction [{x}, {y}, {z}] is not a finite non-zero vector")
        })
    };
    let last = unit(step.direction, "")? * tolerance.sweep_length();
    match (step.motion, step.first) {
        (MotionKind::Translate, None) => Ok(vec![(Vec3::ZERO, last)]),
        (MotionKind::TranslateTranslate, Some(first)) => {
            let d = unit(first.direction, "the first leg's ")?;
            let distance = tolerance.to_model(first.distance);
            if !(distance > 0.0 && distance <= tolerance.sweep_length()) {
                return Err(format!(
                    "the first leg's distance {} is not positive and within three model sizes",
                    first.distance
                ));
            }
            let shift = d * distance;
            Ok(vec![(Vec3::ZERO, shift), (shift, last)])
        }
        (MotionKind::Translate, Some(_)) => {
            Err("a 'first' leg is given, but the motion is 'translate'".into())
        }
        (MotionKind::TranslateTranslate, None) => {
            Err("motion 'translate-translate' needs a 'first' leg".into())
        }
    }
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

/// The deepest penetration of part `moving`, shifted by `start` and swept from there
/// by `d` (a translation vector), into part `staying`, over all their piece pairs:
/// exactly where it is more than `within`, and where it is not, perhaps a bound
/// between the depth and `within`.
pub fn part_sweep_depth(
    assembly: &Assembly,
    moving: usize,
    staying: usize,
    start: Vec3,
    d: Vec3,
    within: f64,
) -> f64 {
    assembly.parts[moving]
        .pieces
        .iter()
        .flat_map(|a| {
            let a = if start == Vec3::ZERO {
                std::borrow::Cow::Borrowed(a)
            } else {
                std::borrow::Cow::Owned(a.moved(|v| v + start))
            };
            assembly.parts[staying]
                .pieces
                .iter()
                .map(move |b| sweep_depth(&a, d, b, within))
        })
        .fold(0.0, f64::max)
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
