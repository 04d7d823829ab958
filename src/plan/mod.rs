//! Planning over the NDBG: partitions of the whole assembly and full disassembly plans.
//!
//! A subassembly `S` splits into `M | S − M` along a cell's direction when the cell's
//! DBG restricted to `S` has no arc from `M` to `S − M`; the smallest such `M` holding a
//! part `p` is `p`'s closure under "blocked by". Subassemblies are planned from the same
//! cells (the arrangement of all cones refines the arrangement of any subset).

mod direction;
mod extended;
mod grasp;
mod lone;
mod turn;
mod twists;
mod two_step;

pub use extended::{part_axes, Extended, First, Motions};
pub use grasp::{grasp, Finger, Grasp};
use lone::LoneFreedom;
pub use twists::{shared_lines, twist_partitions, Line, TwistPartition};

use crate::blocking::{CellKind, Ndbg};
use crate::geom::axis::{Axis, Screw};
use crate::geom::Vec3;
use crate::graph;
use crate::model::tolerance::{Frame, Tolerance, COORDINATE_ROUNDING};
use crate::model::{Assembly, PartId, PartSet};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;
use std::f64::consts::TAU;

/// A subassembly that can be translated to infinity, with a direction to do it.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Partition {
    pub moving: Vec<String>,
    pub direction: [f64; 3],
    pub cell: CellKind,
    /// For a partition of local motion: whether a translation to infinity frees the
    /// same subassembly too (if not, a planner must look further).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub globally_free: Option<bool>,
}

/// One step of a disassembly: `moving` leaves `from` along `direction`, first going
/// `first` where the motion is two translations, or turning `rotation` where it
/// turns first.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Step {
    pub from: Vec<String>,
    pub moving: Vec<String>,
    #[serde(default)]
    pub motion: MotionKind,
    /// For a two-step motion, the bounded translation before the one to infinity.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub first: Option<FirstLeg>,
    /// For a turn-then-translate motion, the turn before the translation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotation: Option<Rotation>,
    pub direction: [f64; 3],
    #[serde(default = "face")]
    pub cell: CellKind,
    /// For a toleranced product, the floats of the moving side and of the rest: read
    /// backwards, the operation merging them holds that many pieces in hand.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub floats: Option<[usize; 2]>,
}

fn face() -> CellKind {
    CellKind::Face
}

/// How a step's moving side leaves.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MotionKind {
    /// One translation to infinity along the step's direction.
    #[default]
    Translate,
    /// A translation by a bounded distance (the step's `first`), then one to
    /// infinity along its direction.
    TranslateTranslate,
    /// A turn (the step's `rotation`), then a translation to infinity along its
    /// direction.
    RotateTranslate,
    /// A screw motion (the step's `rotation`, with its `pitch`), then a translation
    /// to infinity along its direction.
    ScrewTranslate,
}

/// A step's first, bounded translation: a direction and how far (the user's units).
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
pub struct FirstLeg {
    pub direction: [f64; 3],
    pub distance: f64,
}

/// A step's turn: by `angle` radians, right-handed about the line through `point`
/// (user coordinates) along the unit `axis`; for a screw motion, advancing along the
/// axis by `pitch` (user units) per revolution as it turns.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
pub struct Rotation {
    pub point: [f64; 3],
    pub axis: [f64; 3],
    pub angle: f64,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub pitch: f64,
}

impl Rotation {
    /// The screw motion `screw` by `angle` radians in the user's coordinates and units.
    pub fn of(screw: &Screw, angle: f64, frame: &Frame, tolerance: &Tolerance) -> Rotation {
        Rotation {
            point: frame.to_user(screw.axis.point).to_array(),
            axis: screw.axis.direction.to_array(),
            angle,
            pitch: tolerance.to_user(screw.lead * TAU),
        }
    }

    /// The screw motion (a plain turn for pitch 0) in the model coordinates of
    /// `assembly`, its axis `direction` as given (the caller checks it).
    pub fn screw(&self, assembly: &Assembly, direction: Vec3) -> Screw {
        Screw {
            axis: Axis {
                point: assembly.frame.to_model(Vec3::from(self.point)),
                direction,
            },
            lead: assembly.tolerance.to_model(self.pitch) / TAU,
        }
    }
}

pub(crate) fn is_zero(x: &f64) -> bool {
    *x == 0.0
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
    /// For a toleranced product, the instance the plan is for (one value per
    /// parameter, user units); none: the loaded geometry, or every instance.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub instance: Option<Vec<f64>>,
}

/// How the planner chooses among the splits of a subassembly.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Strategy {
    /// One part at a time where possible (the smaller side moves).
    Single,
    /// The split whose smaller side is smallest.
    MinMoving,
    /// The most even split, for the least deep plan.
    Balanced,
    /// The split into the fewest floats (Latombe & Wilson §7: parts of a side not
    /// placed by relations among themselves), so that read backwards each assembly
    /// operation needs the fewest hands; then the smaller moving side.
    MinFloats,
}

/// What the planner needs besides the NDBG: part names (for reports) and weights
/// (which side of a split stays put).
pub struct Context<'a> {
    ndbg: &'a Ndbg,
    names: &'a [String],
    weights: &'a [f64],
    /// A toleranced product's relations (pairs of parts), which make its floats.
    relations: &'a [(PartId, PartId)],
}

impl<'a> Context<'a> {
    /// `names` and `weights` (volumes: of two sides, the side holding the heaviest
    /// part stays) per part of `ndbg`.
    pub fn new(ndbg: &'a Ndbg, names: &'a [String], weights: &'a [f64]) -> Context<'a> {
        assert!(names.len() == ndbg.part_count() && weights.len() == ndbg.part_count());
        Context {
            ndbg,
            names,
            weights,
            relations: &[],
        }
    }

    /// The same context for a product whose parts `relations` place.
    pub fn with_relations(self, relations: &'a [(PartId, PartId)]) -> Context<'a> {
        Context { relations, ..self }
    }

    /// The floats of `set`: the connected parts of the relation graph restricted
    /// to it (each part alone where there are no relations).
    pub fn floats(&self, set: &PartSet) -> usize {
        let mut within: Vec<(PartId, PartId)> = self
            .relations
            .iter()
            .filter(|(a, b)| set.contains(*a) && set.contains(*b))
            .flat_map(|&(a, b)| [(a, b), (b, a)])
            .collect();
        within.sort_unstable();
        let mut left = set.clone();
        let mut floats = 0;
        loop {
            let Some(p) = left.iter().next() else { break };
            let float = graph::reached(&within, &left, p);
            left = left.minus(&float);
            floats += 1;
        }
        floats
    }

    pub fn ndbg(&self) -> &'a Ndbg {
        self.ndbg
    }

    /// Every part's name, in part order.
    pub fn names(&self) -> &'a [String] {
        self.names
    }

    pub fn name(&self, p: PartId) -> &'a str {
        &self.names[p as usize]
    }

    /// The names of a set's parts, in part order: what reports show.
    pub fn names_of(&self, set: &PartSet) -> Vec<String> {
        set.iter().map(|p| self.name(p).to_string()).collect()
    }

    fn all(&self) -> PartSet {
        PartSet::full(self.ndbg.part_count())
    }

    /// Every distinct closure `M ⊊ S` over all cells.
    fn splits(&self, set: &PartSet) -> BTreeSet<PartSet> {
        let mut out = BTreeSet::new();
        for dbg in self.ndbg.dbgs() {
            for p in set.iter() {
                let c = graph::reached(dbg.arcs(), set, p);
                if c.len() < set.len() {
                    out.insert(c);
                }
            }
        }
        out
    }

    /// The part of `set` that stays put: the heaviest. Weights equal within a
    /// rounding (relative, [`COORDINATE_ROUNDING`]) tie, and the lowest index wins, so
    /// that rounding (of a rotation, say) cannot flip the choice.
    pub fn heaviest(&self, set: &PartSet) -> PartId {
        let weight = |p: PartId| self.weights[p as usize];
        let top = set.iter().map(weight).fold(f64::NEG_INFINITY, f64::max);
        set.iter()
            .find(|&p| weight(p) >= top - COORDINATE_ROUNDING * top.abs())
            .expect("non-empty set")
    }
}

/// The side of a split of `set` that moves: the one without the part that stays,
/// `heaviest` ([`Context::heaviest`]).
fn mover(set: &PartSet, side: &PartSet, heaviest: PartId) -> PartSet {
    if side.contains(heaviest) {
        set.minus(side)
    } else {
        side.clone()
    }
}

/// Every minimal subassembly that can leave the whole assembly, as reported.
pub fn partitions(ctx: &Context) -> Vec<Partition> {
    partitions_against(ctx, None)
}

/// [`partitions`]; with `global`, the context of the translation NDBG, each says
/// whether it also leaves along a translation to infinity.
pub fn partitions_against(ctx: &Context, global: Option<&Context>) -> Vec<Partition> {
    let all = ctx.all();
    minimal_free(ctx)
        .into_iter()
        .map(|(moving, d, cell)| Partition {
            moving: ctx.names_of(&moving),
            direction: d.to_array(),
            cell,
            globally_free: global.map(|g| g.free_direction(&all, &moving).is_some()),
        })
        .collect()
}

/// Every minimal subassembly that can leave the whole assembly, with a direction and
/// its cell's kind ([`minimal_sides`] over the DBGs).
fn minimal_free(ctx: &Context) -> Vec<(PartSet, Vec3, CellKind)> {
    let all = ctx.all();
    let graphs: Vec<&[(PartId, PartId)]> = ctx.ndbg.dbgs().iter().map(|d| d.arcs()).collect();
    minimal_sides(&graphs, &all, ctx.heaviest(&all))
        .into_par_iter()
        .filter_map(|moving| {
            let (d, cell) = ctx.free_direction(&all, &moving)?;
            Some((moving, d, cell))
        })
        .collect()
}

/// The minimal sides of `all` the blocking graphs `graphs` free: for each part, its
/// inclusion-minimal closures over them; each split once, the side without `stays`
/// moving. A closure holding part `p` holds `p`'s closure in the same graph, so
/// `p`'s own closures (one per graph) are the candidates.
fn minimal_sides(graphs: &[&[(PartId, PartId)]], all: &PartSet, stays: PartId) -> Vec<PartSet> {
    all.to_vec()
        .into_par_iter()
        .flat_map_iter(|p| {
            let mine: BTreeSet<PartSet> = graphs
                .iter()
                .map(|arcs| graph::reached(arcs, all, p))
                .filter(|c| c.len() < all.len())
                .collect();
            mine.iter()
                .filter(|c| !mine.iter().any(|o| o.len() < c.len() && o.is_subset(c)))
                .map(|c| mover(all, c, stays))
                .collect::<Vec<_>>()
        })
        .collect::<BTreeSet<PartSet>>()
        .into_iter()
        .collect()
}

/// A step as found, parts by index: the subassembly, the side that moves, the
/// direction and its cell kind, and the motion before it, if any.
#[derive(Clone)]
pub struct Split {
    pub from: PartSet,
    pub moving: PartSet,
    pub direction: Vec3,
    pub cell: CellKind,
    pub first: Option<First>,
}

/// A disassembly as found: its steps, the subassemblies left stuck, and those no
/// translation to infinity splits (the stuck ones and those two translations split),
/// for which a lazy NDBG is refined.
pub struct Disassembly {
    pub steps: Vec<Split>,
    pub stuck: Vec<PartSet>,
    pub unsplit: Vec<PartSet>,
}

impl Disassembly {
    /// The plan as reported, parts by name, points in user coordinates.
    pub fn report(&self, ctx: &Context) -> Plan {
        let ndbg = ctx.ndbg;
        let frame = ndbg.frame();
        Plan {
            approximate: ndbg.approximate(),
            interference: ndbg.tolerance().accepted_interference(),
            parts: ctx.names.to_vec(),
            feasible: self.stuck.is_empty(),
            steps: self
                .steps
                .iter()
                .map(|s| Step {
                    from: ctx.names_of(&s.from),
                    moving: ctx.names_of(&s.moving),
                    motion: match s.first {
                        None => MotionKind::Translate,
                        Some(First::Translate { .. }) => MotionKind::TranslateTranslate,
                        Some(First::Turn { screw, .. }) if screw.lead == 0.0 => {
                            MotionKind::RotateTranslate
                        }
                        Some(First::Turn { .. }) => MotionKind::ScrewTranslate,
                    },
                    first: match s.first {
                        Some(First::Translate {
                            direction,
                            distance,
                        }) => Some(FirstLeg {
                            direction: direction.to_array(),
                            distance: ndbg.tolerance().to_user(distance),
                        }),
                        _ => None,
                    },
                    rotation: match s.first {
                        Some(First::Turn { screw, angle }) => {
                            Some(Rotation::of(&screw, angle, frame, ndbg.tolerance()))
                        }
                        _ => None,
                    },
                    direction: s.direction.to_array(),
                    cell: s.cell,
                    floats: (!ctx.relations.is_empty())
                        .then(|| [ctx.floats(&s.moving), ctx.floats(&s.from.minus(&s.moving))]),
                })
                .collect(),
            stuck: self.stuck.iter().map(|s| ctx.names_of(s)).collect(),
            instance: None,
        }
    }
}

/// A complete disassembly plan ([`disassemble`] by translations to infinity, reported).
pub fn plan(ctx: &Context, strategy: Strategy) -> Plan {
    disassemble(ctx, strategy, None).report(ctx)
}

/// A complete disassembly, splitting every subassembly until all are single parts or
/// stuck; with `extended`, a subassembly no translation to infinity splits is split by
/// its motions where it can be.
pub fn disassemble(
    ctx: &Context,
    strategy: Strategy,
    extended: Option<(&Extended, &Assembly)>,
) -> Disassembly {
    let mut todo = vec![ctx.all()];
    // One part at a time needs only the parts free alone, not every closure.
    let mut lone = (strategy == Strategy::Single).then(|| LoneFreedom::new(ctx.ndbg));
    let mut steps = Vec::new();
    let mut stuck = Vec::new();
    let mut unsplit = Vec::new();
    while let Some(set) = todo.pop() {
        if set.len() < 2 {
            continue;
        }
        let singles = match &mut lone {
            Some(lone) => lone.free_of(&set),
            None => BTreeSet::new(),
        };
        let stays = ctx.heaviest(&set);
        let moving = if singles.is_empty() {
            ctx.splits(&set)
                .into_iter()
                .map(|c| mover(&set, &c, stays))
                .collect::<BTreeSet<_>>()
                .into_iter()
                .min_by_key(|m| match strategy {
                    Strategy::Single | Strategy::MinMoving => (0, m.len()),
                    Strategy::Balanced => (0, set.len() - m.len().min(set.len() - m.len())),
                    Strategy::MinFloats => (ctx.floats(m) + ctx.floats(&set.minus(m)), m.len()),
                })
        } else {
            // The least part free alone that is not the one staying (sets order as
            // their sorted members do), else the rest leaving that one.
            let one = |p| PartSet::of(set.capacity(), [p]);
            Some(match singles.into_iter().find(|&p| p != stays) {
                Some(p) => one(p),
                None => set.minus(&one(stays)),
            })
        };
        let one = moving.and_then(|m| {
            let (direction, cell) = ctx.free_direction(&set, &m)?;
            Some(Split {
                from: set.clone(),
                moving: m,
                direction,
                cell,
                first: None,
            })
        });
        let split = one.or_else(|| {
            unsplit.push(set.clone());
            let (search, assembly) = extended?;
            search.split(ctx, assembly, &set)
        });
        match split {
            Some(split) => {
                todo.push(set.minus(&split.moving));
                todo.push(split.moving.clone());
                steps.push(split);
            }
            None => stuck.push(set),
        }
    }
    Disassembly {
        steps,
        stuck,
        unsplit,
    }
}
