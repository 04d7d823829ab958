//! What the commands answer, as typed records (JSON on stdout through serde): parts by
//! name here only; inside, the library works with part indices.
//!
//! Plans ([`crate::plan::Plan`]) and AND/OR graphs ([`crate::sequences::AndOrGraph`])
//! are reports of their own; these are the rest.

use crate::blocking::{CellCounts, Ndbg};
use crate::model::{Assembly, Intake, PartId, Units};
use crate::plan::{self, Context, Partition, Plan};
use crate::validate::Failure;
use serde::Serialize;

/// Part pairs by name.
fn named_pairs(names: &[String], pairs: &[(PartId, PartId)]) -> Vec<[String; 2]> {
    pairs
        .iter()
        .map(|&(a, b)| [a, b].map(|p| names[p as usize].clone()))
        .collect()
}

/// Every minimal subassembly that can leave the whole.
#[derive(Clone, Debug, Serialize)]
pub struct Partitions {
    pub parts: Vec<String>,
    pub partitions: Vec<Partition>,
    pub cells: CellCounts,
    pub approximate: bool,
    pub interference: Option<f64>,
    /// What infinitesimal twists about the lines parts share free (`--turn`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub turns: Option<Vec<LinePartitions>>,
}

/// The partitions infinitesimal twists about one line that parts share free
/// (Wilson & Latombe §5.2), the line in user coordinates, its threads' pitches.
#[derive(Clone, Debug, Serialize)]
pub struct LinePartitions {
    pub point: [f64; 3],
    pub direction: [f64; 3],
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub pitches: Vec<f64>,
    pub partitions: Vec<TwistPartition>,
}

/// A subassembly a twist frees: per unit of the twist, `turn` radians about the line
/// (right-handed) while advancing `advance` user units along it; whether an
/// infinitesimal translation frees it too (if not, only turning or screwing does).
#[derive(Clone, Debug, Serialize)]
pub struct TwistPartition {
    pub moving: Vec<String>,
    pub turn: f64,
    pub advance: f64,
    pub cell: crate::blocking::CellKind,
    pub translation_frees: bool,
}

impl LinePartitions {
    /// Every shared line's twist partitions, from `ctx` (the NDBG of infinitesimal
    /// translations of `assembly`).
    pub fn all(ctx: &Context, assembly: &Assembly) -> Vec<LinePartitions> {
        let touching = crate::blocking::Touching::of(assembly, ctx.ndbg().contacts());
        let tol = &assembly.tolerance;
        let tiny = |x: f64| if x.abs() < 1e-12 { 0.0 } else { x };
        let all = crate::model::PartSet::full(assembly.parts.len());
        plan::shared_lines(assembly)
            .into_iter()
            .map(|line| {
                let r = plan::Rotation::of(&line.axis.plain(), 0.0, &assembly.frame, tol);
                let pitch = |lead: &f64| tol.to_user(lead * std::f64::consts::TAU);
                LinePartitions {
                    point: r.point,
                    direction: r.axis,
                    pitches: line.leads.iter().map(pitch).collect(),
                    partitions: plan::twist_partitions(ctx, assembly, &touching, &line)
                        .into_iter()
                        .map(|t| TwistPartition {
                            translation_frees: ctx.free_direction(&all, &t.moving).is_some(),
                            moving: ctx.names_of(&t.moving),
                            turn: tiny(t.angle.cos()),
                            advance: tiny(tol.to_user(tol.size()) * t.angle.sin()),
                            cell: t.cell,
                        })
                        .collect(),
                }
            })
            .collect()
    }
}

impl Partitions {
    /// The partitions of `ctx`'s NDBG; with `global`, the context of the translation
    /// NDBG, each says whether it also leaves along a translation to infinity.
    pub fn of(ctx: &Context, global: Option<&Context>) -> Partitions {
        let ndbg = ctx.ndbg();
        Partitions {
            partitions: plan::partitions_against(ctx, global),
            parts: ctx.names().to_vec(),
            cells: ndbg.counts(),
            approximate: ndbg.approximate(),
            interference: ndbg.tolerance().accepted_interference(),
            turns: None,
        }
    }
}

/// The graph of connections: part pairs in contact.
#[derive(Clone, Debug, Serialize)]
pub struct Connections {
    pub parts: Vec<String>,
    pub connections: Vec<[String; 2]>,
}

impl Connections {
    pub fn of(names: &[String], ndbg: &Ndbg) -> Connections {
        Connections {
            parts: names.to_vec(),
            connections: named_pairs(names, ndbg.contacts()),
        }
    }
}

/// One part's convex pieces, each as its vertices in the user's coordinates.
#[derive(Clone, Debug, Serialize)]
pub struct PartPieces {
    pub name: String,
    pub pieces: Vec<Vec<[f64; 3]>>,
}

/// The tolerance as external checkers need it, in the user's units.
#[derive(Clone, Debug, Serialize)]
pub struct ToleranceReport {
    /// Contact length (with any accepted interference).
    pub length: f64,
    /// Angle (radians).
    pub angle: f64,
    /// Relative to the model size.
    pub relative: f64,
    /// The unit of `length` (and of the size and coordinates), when known.
    pub units: Option<Units>,
}

/// The convex pieces of every part with the model size and tolerance: what external
/// checkers replay plans against.
#[derive(Clone, Debug, Serialize)]
pub struct Pieces {
    pub parts: Vec<PartPieces>,
    pub size: f64,
    pub tolerance: ToleranceReport,
    pub interference: Option<f64>,
}

impl Pieces {
    pub fn of(a: &Assembly) -> Pieces {
        let t = a.tolerance;
        let user = |q: &crate::geom::ConvexPiece| {
            q.vertices()
                .iter()
                .map(|v| a.frame.to_user(*v).to_array())
                .collect()
        };
        Pieces {
            parts: a
                .parts
                .iter()
                .map(|p| PartPieces {
                    name: p.name.clone(),
                    pieces: p.pieces.iter().map(user).collect(),
                })
                .collect(),
            size: t.to_user(t.size()),
            tolerance: ToleranceReport {
                length: t.to_user(t.contact()),
                angle: t.angle(),
                relative: t.relative(),
                units: t.units(),
            },
            interference: t.accepted_interference(),
        }
    }
}

/// The DBG at one direction, and how far the direction is from any cone boundary.
#[derive(Clone, Debug, Serialize)]
pub struct Blocking {
    pub direction: [f64; 3],
    pub blocked_by: Vec<[String; 2]>,
    pub boundary_distance: f64,
}

impl Blocking {
    pub fn at(names: &[String], ndbg: &Ndbg, d: crate::geom::Vec3) -> Blocking {
        Blocking {
            direction: d.to_array(),
            blocked_by: named_pairs(names, ndbg.dbg_at(d).arcs()),
            boundary_distance: ndbg.boundary_distance(d),
        }
    }
}

/// A plan's replay.
#[derive(Clone, Debug, Serialize)]
pub struct Validation {
    pub steps: usize,
    pub failures: Vec<Failure>,
    /// For a toleranced product and a plan for every instance: the plan replayed on
    /// instances drawn from the zones as well.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sampled: Option<crate::variation::answer::Sampling>,
}

impl Validation {
    /// `plan` replayed against `assembly`'s pieces.
    pub fn of(assembly: &Assembly, plan: &Plan) -> crate::Result<Validation> {
        Ok(Validation {
            steps: plan.steps.len(),
            failures: crate::validate::replay(assembly, plan)?,
            sampled: None,
        })
    }

    /// Whether the plan replayed clean everywhere it was replayed.
    pub fn clean(&self) -> bool {
        self.failures.is_empty() && self.sampled.as_ref().is_none_or(|s| s.clean())
    }
}

/// Seconds per phase.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Seconds {
    pub load: f64,
    pub ndbg: f64,
    pub plan: f64,
    /// Replaying the plan against the pieces ([`crate::validate::replay`]).
    pub replay: f64,
}

/// What the intake made of one part.
#[derive(Clone, Debug, Serialize)]
pub struct PartIntake {
    pub name: String,
    pub intake: Intake,
    pub repairs: usize,
    pub triangles: usize,
    pub pieces: usize,
}

/// An axis a part may turn about (`plan --turn`), in the user's coordinates: at its
/// point nearest the model's centre, and a thread's pitch (user units a revolution).
#[derive(Clone, Debug, Serialize)]
pub struct PartAxis {
    pub part: String,
    pub point: [f64; 3],
    pub direction: [f64; 3],
    #[serde(skip_serializing_if = "crate::plan::is_zero")]
    pub pitch: f64,
    /// Listed in the manifest, not found in the mesh.
    pub listed: bool,
}

impl PartAxis {
    /// Every part's axes and threads, listed then found, as `plan --turn` uses them.
    pub fn all(a: &Assembly) -> Vec<PartAxis> {
        let axes = crate::plan::part_axes(a);
        a.parts
            .iter()
            .zip(axes)
            .flat_map(|(p, axes)| {
                axes.into_iter().enumerate().map(|(k, s)| {
                    let r = crate::plan::Rotation::of(&s, 0.0, &a.frame, &a.tolerance);
                    PartAxis {
                        part: p.name.clone(),
                        point: r.point,
                        direction: r.axis,
                        pitch: r.pitch,
                        listed: k < p.axes.len(),
                    }
                })
            })
            .collect()
    }
}

/// Sizes, counts and timings of one assembly's run.
#[derive(Clone, Debug, Serialize)]
pub struct Info {
    pub name: String,
    pub approximate: bool,
    pub parts: usize,
    pub pieces: usize,
    pub triangles: usize,
    pub regions: usize,
    pub rounds: usize,
    pub cells: CellCounts,
    pub distinct_dbgs: usize,
    pub contacts: usize,
    pub feasible: bool,
    /// The plan replayed without interpenetration.
    pub replayed: bool,
    /// The least m such that a plan of m-prismatic instructions (m translations per
    /// step, Wilson & Latombe §6) was found: 1 where single translations take it
    /// apart (where they do not, no sequence of them does), 2 where two per step do
    /// in a plan found and replayed clean (a witness: the search is bounded), null
    /// where neither was found; absent where single translations do not and two
    /// per step were not searched (`info --prismatic` searches them).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub prismatic: Option<Option<u8>>,
    /// The axes and threads parts may turn about (`info --axes`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub axes: Option<Vec<PartAxis>>,
    pub interference: Option<f64>,
    /// The unit of the user's coordinates, when known.
    pub units: Option<Units>,
    pub intake: Vec<PartIntake>,
    /// What the intake repaired or chose, as the command line notes it.
    pub notes: Vec<String>,
    pub seconds: Seconds,
    pub peak_rss_mib: f64,
}

impl Info {
    pub fn of(
        a: &Assembly,
        ndbg: &Ndbg,
        feasible: bool,
        replayed: bool,
        prismatic: Option<Option<u8>>,
        seconds: Seconds,
    ) -> Info {
        Info {
            name: a.name.clone(),
            approximate: a.approximate(),
            parts: a.parts.len(),
            pieces: a.piece_count(),
            triangles: a.triangle_count(),
            regions: ndbg.regions().len(),
            rounds: ndbg.rounds(),
            cells: ndbg.counts(),
            distinct_dbgs: ndbg.dbgs().len(),
            contacts: ndbg.contacts().len(),
            feasible,
            replayed,
            prismatic,
            axes: None,
            interference: a.tolerance.accepted_interference(),
            units: a.tolerance.units(),
            intake: a
                .parts
                .iter()
                .map(|p| PartIntake {
                    name: p.name.clone(),
                    intake: p.intake,
                    repairs: p.repairs,
                    triangles: p.mesh.triangles.len(),
                    pieces: p.pieces.len(),
                })
                .collect(),
            notes: a.notes.clone(),
            seconds,
            peak_rss_mib: peak_rss_mib(),
        }
    }
}

/// The process's peak resident memory (Linux; NaN elsewhere).
pub fn peak_rss_mib() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse::<f64>().ok())
        })
        .map_or(f64::NAN, |kb| kb / 1024.0)
}
