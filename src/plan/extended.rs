//! Motions beyond one translation to infinity, tried where no such translation
//! splits a subassembly (Wilson & Latombe §5.2, §6): two translations (a bounded one
//! first, [`super::two_step`]) and a turn about an axis of revolution, then a
//! translation ([`super::turn`]).
//!
//! Both start from the same moving sides: the closures of the NDBG of infinitesimal
//! translations (contacts alone), the side without the heaviest part moving, the
//! smallest first; turns add the single parts that share an axis with the rest, and
//! skip a side that no infinitesimal twist of the turn frees from its contacts.
//! Each end state is the translation NDBG of two parts, the side moved and the rest,
//! whose free direction (chosen and confirmed as any step's) leaves.
//!
//! The search is bounded: per subassembly, at most [`MOVING_SETS`] moving sides, and
//! passes over the pieces (a travel or a turn's step counts 1, an end state 2) only
//! until they sum past [`PIECE_BUDGET`] (on surfaces of tens of thousands of faces,
//! each costs seconds). [`super::two_step`] and [`super::turn`] bound their own
//! candidates.

use super::{mover, turn, two_step, Context, Split};
use crate::blocking::{CellKind, Local, Ndbg, Pairs, Touching};
use crate::geom::axis::{cylinder_axes, thread_leads, Axis, Screw};
use crate::geom::contact::twist_angle;
use crate::geom::convex::bounds;
use crate::geom::{TriMesh, Vec3};
use crate::model::tolerance::model_size;
use crate::model::{Assembly, Intake, Part, PartSet};
use parry3d_f64::glamx::DAffine3;
use std::sync::{Arc, Mutex, OnceLock};

/// Moving sides tried per subassembly.
const MOVING_SETS: usize = 16;
/// Travels, turn steps and end states are computed per subassembly until their
/// pieces sum past this, an end state's counted twice (an NDBG costs more).
const PIECE_BUDGET: usize = 60_000;

/// Which motions beyond one translation to infinity a plan may use.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Motions {
    /// A bounded translation, then one to infinity.
    pub two_step: bool,
    /// A turn about an axis of revolution two parts share, then a translation.
    pub turn: bool,
}

impl Motions {
    pub fn any(&self) -> bool {
        self.two_step || self.turn
    }
}

/// A step's motion before its translation to infinity, where it has one.
#[derive(Clone, Copy, Debug)]
pub enum First {
    /// A bounded translation: `direction` (unit) by `distance` (model units).
    Translate { direction: Vec3, distance: f64 },
    /// A screw motion (a plain turn where its lead is 0) by `angle` radians.
    Turn { screw: Screw, angle: f64 },
}

impl First {
    /// Where the moving side is once the motion is done.
    pub fn pose(&self) -> DAffine3 {
        match *self {
            First::Translate {
                direction,
                distance,
            } => DAffine3::from_translation(direction * distance),
            First::Turn { screw, angle } => screw.pose(angle),
        }
    }
}

/// What the search keeps: the NDBG of infinitesimal translations, which names the
/// moving sides and the first directions, and each part's axes of revolution, both
/// built when first asked for (a plan that single translations finish never needs
/// them). It keeps each subassembly's answer too: a lazy NDBG's refinement plans
/// again, and the answer does not depend on it.
#[derive(Default)]
pub struct Extended {
    motions: Motions,
    local: OnceLock<Option<Ndbg>>,
    axes: OnceLock<Vec<Vec<Screw>>>,
    touching: OnceLock<Touching>,
    found: Mutex<std::collections::BTreeMap<PartSet, Option<Split>>>,
}

impl Extended {
    pub fn new(motions: Motions) -> Extended {
        Extended {
            motions,
            ..Extended::default()
        }
    }

    /// A split of `set` by one of the motions, the side without `ctx`'s heaviest
    /// part moving (its last direction that of a cell of the end state's NDBG);
    /// none where no candidate within the bound works.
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
        sides.truncate(MOVING_SETS);
        let pieces: usize = set
            .iter()
            .map(|p| assembly.parts[p as usize].pieces.len())
            .sum();
        let mut budget = PIECE_BUDGET;
        let mut spend = |weight: usize| {
            let go = budget > 0;
            budget = budget.saturating_sub(weight * pieces);
            go
        };
        let split = |moving: &PartSet, first: First, (direction, cell): (Vec3, CellKind)| Split {
            from: set.clone(),
            moving: moving.clone(),
            direction,
            cell,
            first: Some(first),
        };
        if self.motions.two_step {
            for moving in &sides {
                let rest = set.minus(moving);
                for d in local.free_directions(set, moving, two_step::FIRST_DIRECTIONS) {
                    if let Some((first, last)) =
                        two_step::after(assembly, moving, &rest, d, &mut spend)
                    {
                        return Some(split(moving, first, last));
                    }
                }
            }
        }
        if self.motions.turn {
            let axes = self.axes.get_or_init(|| part_axes(assembly));
            let tol = &assembly.tolerance;
            for (moving, screw) in turn_candidates(assembly, set, &sides, stays, axes) {
                let rest = set.minus(&moving);
                let touching = self
                    .touching
                    .get_or_init(|| Touching::of(assembly, local.ndbg().contacts()));
                // A side no infinitesimal twist of this screw frees, either way,
                // cannot start to turn (§5.2's filter).
                let twist = twist_angle(screw.lead, tol.size());
                let ways = [twist, twist + std::f64::consts::PI];
                if !touching.frees_either(tol, &moving, &rest, &screw.axis, ways) {
                    continue;
                }
                if let Some((first, last)) =
                    turn::turned(assembly, &moving, &rest, screw, &mut spend)
                {
                    return Some(split(&moving, first, last));
                }
            }
        }
        None
    }
}

/// Each part's axes of revolution, with their threads' leads: those the input
/// lists, then those found in its mesh, each motion once, at its point nearest the
/// model's centre (the area-weighted centroid of its surfaces, in every pose and
/// scale the same point of the model). Cylinders are found per part; threads about
/// each line a part found (its own, or a neighbour's: a tapped hole's thread may
/// show no cylinder, the screw's shank does) that passes through its bounds.
pub fn part_axes(assembly: &Assembly) -> Vec<Vec<Screw>> {
    use rayon::prelude::*;
    let centre = model_size(assembly.parts.iter().map(|p| &p.mesh)).map_or(Vec3::ZERO, |c| c.0);
    let tolerance = &assembly.tolerance;
    let own: Vec<Vec<Screw>> = assembly
        .parts
        .par_iter()
        .map(|p| {
            let mut axes: Vec<Screw> = p
                .axes
                .iter()
                .map(|s| Screw {
                    axis: s.axis.canonical(centre),
                    lead: s.lead,
                })
                .collect();
            for a in cylinder_axes(&p.mesh, tolerance, centre) {
                if !axes.iter().any(|b| b.axis.coincides(&a, tolerance)) {
                    axes.push(a.plain());
                }
            }
            axes
        })
        .collect();
    let mut lines: Vec<Axis> = Vec::new();
    for a in own.iter().flatten() {
        if !lines.iter().any(|b| b.coincides(&a.axis, tolerance)) {
            lines.push(a.axis);
        }
    }
    assembly
        .parts
        .par_iter()
        .zip(own)
        .map(|(p, mut axes)| {
            let (lo, hi) = bounds(&p.mesh.vertices);
            let (middle, reach) = ((lo + hi) / 2.0, (hi - lo).length() / 2.0);
            for line in lines.iter().filter(|l| l.distance(middle) <= reach) {
                for lead in thread_leads(&p.mesh, line, tolerance) {
                    let screw = Screw { axis: *line, lead };
                    if !axes.iter().any(|s| s.same(&screw, tolerance)) {
                        axes.push(screw);
                    }
                }
            }
            axes
        })
        .collect()
}

/// The sides that may turn and how: the local sides, then each single part of `set`
/// but the staying one, each with every axis one of its parts shares with a part of
/// the rest, screwing where either has a thread on it (each lead it has), plainly
/// turning where neither does; at most [`MOVING_SETS`] sides.
fn turn_candidates(
    assembly: &Assembly,
    set: &PartSet,
    sides: &[PartSet],
    stays: crate::model::PartId,
    axes: &[Vec<Screw>],
) -> Vec<(PartSet, Screw)> {
    let mut tried: Vec<PartSet> = sides.to_vec();
    for p in set.iter().filter(|&p| p != stays) {
        let one = PartSet::of(set.capacity(), [p]);
        if !tried.contains(&one) {
            tried.push(one);
        }
    }
    let tolerance = &assembly.tolerance;
    let mut candidates = Vec::new();
    for moving in tried.into_iter().take(MOVING_SETS) {
        let rest = set.minus(&moving);
        let mut shared: Vec<Screw> = Vec::new();
        for a in moving.iter().flat_map(|p| &axes[p as usize]) {
            let fitting: Vec<&Screw> = rest
                .iter()
                .flat_map(|q| &axes[q as usize])
                .filter(|b| a.axis.coincides(&b.axis, tolerance))
                .collect();
            if fitting.is_empty() {
                continue;
            }
            let threads: Vec<Screw> = std::iter::once(*a)
                .chain(fitting.into_iter().copied())
                .filter(|s| s.lead != 0.0)
                .collect();
            let motions = if threads.is_empty() {
                vec![a.axis.plain()]
            } else {
                threads
            };
            for screw in motions {
                if !shared.iter().any(|s| s.same(&screw, tolerance)) {
                    shared.push(Screw {
                        axis: a.axis,
                        lead: screw.lead,
                    });
                }
            }
        }
        candidates.extend(shared.into_iter().map(|s| (moving.clone(), s)));
    }
    candidates
}

/// Where `moving`, moved to `pose`, leaves `rest` by a translation to infinity:
/// the free direction of the two-part end state and its cell kind.
pub(super) fn leaves(
    assembly: &Assembly,
    moving: &PartSet,
    rest: &PartSet,
    pose: DAffine3,
) -> Option<(Vec3, CellKind)> {
    let end = end_state(assembly, moving, rest, pose);
    let ndbg = Ndbg::build(&end, assembly.tolerance).ok()?;
    let (names, weights) = (end.part_names(), [1.0, 0.0]);
    let ctx = Context::new(&ndbg, &names, &weights);
    ctx.free_direction(&PartSet::full(2), &PartSet::of(2, [0]))
}

/// The two-part assembly of `moving` moved to `pose` (part 0) and `rest`.
fn end_state(assembly: &Assembly, moving: &PartSet, rest: &PartSet, pose: DAffine3) -> Assembly {
    let merged = |set: &PartSet, name: String, by: DAffine3| {
        let mut mesh = TriMesh::default();
        let mut pieces = Vec::new();
        for p in set.iter() {
            let part = &assembly.parts[p as usize];
            mesh.append(&part.mesh);
            pieces.extend(
                part.pieces
                    .iter()
                    .map(|q| q.moved(|v| by.transform_point3(v))),
            );
        }
        mesh.map_vertices(|v| by.transform_point3(v));
        Part {
            name,
            mesh,
            pieces,
            intake: Intake::Given,
            repairs: 0,
            axes: Vec::new(),
        }
    };
    Assembly {
        name: assembly.name.clone(),
        parts: vec![
            merged(moving, "moving".into(), pose),
            merged(rest, "rest".into(), DAffine3::IDENTITY),
        ],
        notes: Vec::new(),
        planar: assembly.planar,
        tolerance: assembly.tolerance,
        frame: assembly.frame,
        variation: None,
    }
}
