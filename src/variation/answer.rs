//! What a toleranced product's plan is worth (Latombe & Wilson §4, §6): a plan of the
//! strong NDBG works for every instance (`guaranteed`); where the weak NDBG has no
//! plan, no instance comes apart (`never`); otherwise a plan that works for some
//! instance found (`possible`, with that instance and its estimated success rate over
//! uniformly drawn instances), else `unknown`: neither side proven.

use super::instance::{instance, wilson_interval, Draws};
use super::{Toleranced, Variation};
use crate::blocking::Pairs;
use crate::error::{Error, Result};
use crate::geom::Vec3;
use crate::model::Assembly;
use crate::plan::{Motions, Plan};
use crate::session::Session;
use crate::validate::replay;
use crate::Strategy;
use serde::Serialize;
use std::sync::Arc;

/// Instances tried, beyond the nominal one and the two extremes, for a witness.
const WITNESS_TRIES: usize = 16;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Guarantee {
    Guaranteed,
    Possible,
    Never,
    Unknown,
}

/// A parameter as the user reads it: which face of which part (or, for a distance a
/// relation lets vary, the relation, 1-based, its second part, the constraint's
/// normal and a point of its first feature), and its zone.
#[derive(Clone, Debug, Serialize)]
pub struct ParameterReport {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub relation: Option<usize>,
    pub part: String,
    pub normal: [f64; 3],
    pub through: [f64; 3],
    pub zone: [f64; 2],
}

/// The plan replayed on instances drawn uniformly from the zones.
#[derive(Clone, Debug, Serialize)]
pub struct Sampling {
    pub seed: u64,
    pub instances: usize,
    pub clean: usize,
    /// The share of clean replays, with its 95 % (Wilson) interval.
    pub rate: f64,
    pub interval: [f64; 2],
    /// Whether the replay is clean on the instances with every parameter at its
    /// lowest, and at its highest.
    pub extremes: [bool; 2],
    /// The first instance (of the extremes, then the drawn ones) whose replay
    /// fails, as parameter values in user units: `ndbg instance --params` writes it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failed: Option<Vec<f64>>,
}

impl Sampling {
    /// Every replay was clean.
    pub fn clean(&self) -> bool {
        self.failed.is_none()
    }
}

/// A toleranced product's plan and what it is worth.
#[derive(Clone, Debug, Serialize)]
pub struct TolerancedPlan {
    pub guarantee: Guarantee,
    /// Why, in words.
    pub reason: String,
    #[serde(flatten)]
    pub plan: Plan,
    pub parameters: Vec<ParameterReport>,
    pub sampled: Sampling,
    /// The most floats an assembly operation of the plan holds at once (§7: the
    /// hands it needs).
    pub hands: usize,
}

/// How many instances to draw and from which seed.
#[derive(Clone, Copy, Debug)]
pub struct Draw {
    pub samples: usize,
    pub seed: u64,
}

/// The answer for toleranced `assembly` from its strong NDBG's session (or the error
/// building it gave: interpenetration in some instance).
pub fn plan(
    assembly: &Assembly,
    strong: Result<Session>,
    strategy: Strategy,
    draw: Draw,
) -> Result<TolerancedPlan> {
    let variation = assembly
        .variation
        .as_ref()
        .ok_or_else(|| Error::Usage("the input has no tolerances".into()))?;
    let stuck_reason = match strong {
        Ok(session) => {
            let (plan, _) = session.plan(strategy, Motions::default())?;
            if plan.feasible {
                let sampled = sample(assembly, variation, &plan, draw)?;
                return Ok(report(
                    assembly,
                    variation,
                    Guarantee::Guaranteed,
                    "the plan works for every instance the tolerances allow (strong NDBG)".into(),
                    plan,
                    sampled,
                ));
            }
            format!(
                "no plan works for every instance: in some instance {} cannot be taken apart",
                sets(&plan.stuck)
            )
        }
        Err(Error::Overlap { overlaps, .. }) => format!(
            "no plan works for every instance: parts '{}' and '{}' interpenetrate in some instance",
            overlaps[0].parts[0], overlaps[0].parts[1]
        ),
        Err(e) => return Err(e),
    };
    let weak = Toleranced::weak(assembly).expect("toleranced");
    let never = match Session::build_with(assembly.clone(), Pairs::Lazy, Arc::new(weak)) {
        Ok(session) => {
            let (plan, _) = session.plan(strategy, Motions::default())?;
            (!plan.feasible).then(|| {
                (
                    format!(
                        "in no instance can {} be taken apart (weak NDBG)",
                        sets(&plan.stuck)
                    ),
                    plan,
                )
            })
        }
        Err(Error::Overlap { overlaps, .. }) => {
            let names = assembly.part_names();
            Some((
                format!(
                    "parts '{}' and '{}' interpenetrate in every instance",
                    overlaps[0].parts[0], overlaps[0].parts[1]
                ),
                Plan {
                    approximate: false,
                    interference: None,
                    feasible: false,
                    steps: Vec::new(),
                    stuck: vec![names.clone()],
                    parts: names,
                    instance: None,
                },
            ))
        }
        Err(e) => return Err(e),
    };
    if let Some((why, plan)) = never {
        return Ok(report(
            assembly,
            variation,
            Guarantee::Never,
            format!("{stuck_reason}; {why}"),
            plan,
            unsampled(draw),
        ));
    }
    let mut candidates = vec![
        vec![0.0; variation.parameter_count()],
        extreme(variation, false),
        extreme(variation, true),
    ];
    let mut draws = Draws::new(draw.seed ^ 0x5eed_5eed);
    candidates.extend((0..WITNESS_TRIES).map(|_| draws.values(variation)));
    let tried = candidates.len();
    for values in candidates {
        let one = instance(assembly, variation, &values)?;
        let session = Session::new(one.clone())?.with_relations(variation.relations().to_vec());
        let (mut plan, _) = session.plan(strategy, Motions::default())?;
        if plan.feasible && replay(&one, &plan)?.is_empty() {
            plan.instance = Some(
                values
                    .iter()
                    .map(|&x| assembly.tolerance.to_user(x))
                    .collect(),
            );
            let sampled = sample(assembly, variation, &plan, draw)?;
            return Ok(report(
                assembly,
                variation,
                Guarantee::Possible,
                format!("{stuck_reason}; the plan works for the instance given with it"),
                plan,
                sampled,
            ));
        }
    }
    let (plan, _) = Session::new(instance(
        assembly,
        variation,
        &vec![0.0; variation.parameter_count()],
    )?)?
    .plan(strategy, Motions::default())?;
    Ok(report(
        assembly,
        variation,
        Guarantee::Unknown,
        format!("{stuck_reason}; none of {tried} instances tried (the nominal one, both extremes, {WITNESS_TRIES} drawn) comes apart"),
        plan,
        unsampled(draw),
    ))
}

/// No plan replayed: nothing to sample.
fn unsampled(draw: Draw) -> Sampling {
    Sampling {
        seed: draw.seed,
        instances: 0,
        clean: 0,
        rate: 0.0,
        interval: [0.0, 1.0],
        extremes: [false, false],
        failed: None,
    }
}

/// Subassemblies in words: `{a, b} and {c, d}`.
fn sets(sets: &[Vec<String>]) -> String {
    sets.iter()
        .map(|s| format!("{{{}}}", s.join(", ")))
        .collect::<Vec<_>>()
        .join(" and ")
}

/// Every parameter at its lowest (or highest) value.
fn extreme(variation: &Variation, high: bool) -> Vec<f64> {
    variation
        .parameters
        .iter()
        .map(|p| if high { p.zone.hi } else { p.zone.lo })
        .collect()
}

/// `plan` replayed on the extremes and on `draw.samples` drawn instances.
pub fn sample(
    assembly: &Assembly,
    variation: &Variation,
    plan: &Plan,
    draw: Draw,
) -> Result<Sampling> {
    let mut failed = None;
    let mut clean = |values: Vec<f64>| -> Result<bool> {
        let ok = replay(&instance(assembly, variation, &values)?, plan)?.is_empty();
        if !ok && failed.is_none() {
            failed = Some(
                values
                    .iter()
                    .map(|&x| assembly.tolerance.to_user(x))
                    .collect(),
            );
        }
        Ok(ok)
    };
    let extremes = [
        clean(extreme(variation, false))?,
        clean(extreme(variation, true))?,
    ];
    let mut draws = Draws::new(draw.seed);
    let mut ok = 0;
    for _ in 0..draw.samples {
        if clean(draws.values(variation))? {
            ok += 1;
        }
    }
    Ok(Sampling {
        seed: draw.seed,
        instances: draw.samples,
        clean: ok,
        rate: if draw.samples == 0 {
            0.0
        } else {
            ok as f64 / draw.samples as f64
        },
        interval: wilson_interval(ok, draw.samples),
        extremes,
        failed,
    })
}

fn report(
    assembly: &Assembly,
    variation: &Variation,
    guarantee: Guarantee,
    reason: String,
    plan: Plan,
    sampled: Sampling,
) -> TolerancedPlan {
    let t = &assembly.tolerance;
    TolerancedPlan {
        guarantee,
        reason,
        hands: plan
            .steps
            .iter()
            .filter_map(|s| s.floats.map(|[m, r]| m + r))
            .max()
            .unwrap_or(0),
        plan,
        parameters: variation
            .parameters
            .iter()
            .map(|p| {
                let mut through = assembly.frame.to_user(p.point);
                if assembly.planar {
                    through.z = 0.0;
                }
                ParameterReport {
                    relation: p.relation.map(|r| r + 1),
                    part: assembly.parts[p.part as usize].name.clone(),
                    // Adding zero turns a negative zero positive.
                    normal: (p.normal + Vec3::ZERO).to_array(),
                    through: through.to_array(),
                    zone: [t.to_user(p.zone.lo), t.to_user(p.zone.hi)],
                }
            })
            .collect(),
        sampled,
    }
}
