//! Partitions by infinitesimal twists (Wilson & Latombe §5.2's hybrid of the pure
//! translations and the suggested motions): for each line that two parts share as an
//! axis (of revolution or of a thread, [`super::part_axes`]), the minimal
//! subassemblies some twist about it frees to first order — by turning, screwing or
//! advancing along it — from the DBGs of its twist circle
//! ([`crate::blocking::TwistCircle`]).

use super::Context;
use crate::blocking::{CellKind, Touching, TwistCircle};
use crate::geom::axis::{Axis, Screw};
use crate::geom::contact::twist_angle;
use crate::model::{Assembly, PartId, PartSet};

/// A line two parts share, and the leads of the threads on it.
#[derive(Clone, Debug)]
pub struct Line {
    pub axis: Axis,
    pub leads: Vec<f64>,
}

/// The lines at least two parts share as an axis, each once, with its threads' leads.
pub fn shared_lines(assembly: &Assembly) -> Vec<Line> {
    let tolerance = &assembly.tolerance;
    let axes = super::part_axes(assembly);
    // Each line with the one part that has it, or none once two do.
    let mut lines: Vec<(Line, Option<usize>)> = Vec::new();
    for (p, own) in axes.iter().enumerate() {
        for s in own {
            match lines
                .iter_mut()
                .find(|(l, _)| l.axis.coincides(&s.axis, tolerance))
            {
                Some((line, owner)) => {
                    if *owner != Some(p) {
                        *owner = None;
                    }
                    if s.lead != 0.0 && !line.leads.iter().any(|&l| same_lead(l, s, tolerance)) {
                        line.leads.push(s.lead);
                    }
                }
                None => lines.push((
                    Line {
                        axis: s.axis,
                        leads: [s.lead].into_iter().filter(|&l| l != 0.0).collect(),
                    },
                    Some(p),
                )),
            }
        }
    }
    lines
        .into_iter()
        .filter(|(_, owner)| owner.is_none())
        .map(|(l, _)| l)
        .collect()
}

fn same_lead(lead: f64, s: &Screw, tolerance: &crate::model::Tolerance) -> bool {
    Screw { lead, ..*s }.same(s, tolerance)
}

/// A subassembly a twist frees: the twist's angle on the circle (0 turns
/// right-handed about the line, π/2 advances along it), the kind of its cell.
#[derive(Clone, Debug)]
pub struct TwistPartition {
    pub moving: PartSet,
    pub angle: f64,
    pub cell: CellKind,
}

/// The minimal subassemblies a twist about `line` frees from the rest (as
/// translations' partitions are found, over the circle's cells), at a suggested twist that frees it
/// (a thread's screws first, then the plain turns; an arc's end within the arcs'
/// widening of one is that twist), else at its first open arc round the circle from
/// the right-handed turn, else at its first end.
pub fn twist_partitions(
    ctx: &Context,
    assembly: &Assembly,
    touching: &Touching,
    line: &Line,
) -> Vec<TwistPartition> {
    let size = assembly.tolerance.size();
    let half = std::f64::consts::PI;
    let mut prefer: Vec<f64> = line
        .leads
        .iter()
        .flat_map(|lead| {
            let screw = twist_angle(*lead, size);
            [screw, screw + half]
        })
        .collect();
    prefer.extend([0.0, half]);
    let cells = TwistCircle::of(assembly, touching, &line.axis).cells(&prefer);
    // A suggested twist at an arc's end is that end, within the arcs' widening.
    let near = 2.0 * assembly.tolerance.angle();
    let all = ctx.all();
    let graphs: Vec<&[(PartId, PartId)]> = cells.iter().map(|c| c.arcs.as_slice()).collect();
    let minimal = super::minimal_sides(&graphs, &all, ctx.heaviest(&all));
    minimal
        .into_iter()
        .filter_map(|moving| {
            let stay = all.minus(&moving);
            let frees = |k: &usize| {
                let arcs = &cells[*k].arcs;
                !arcs
                    .iter()
                    .any(|&(i, j)| moving.contains(i) && stay.contains(j))
            };
            let free: Vec<usize> = (0..cells.len()).filter(frees).collect();
            let close = |a: f64, p: f64| {
                let d = (a - p).rem_euclid(std::f64::consts::TAU);
                d.min(std::f64::consts::TAU - d) <= near
            };
            let suggested = prefer.iter().find_map(|&p| {
                let k = free.iter().copied().find(|&k| close(cells[k].angle, p))?;
                Some((k, p))
            });
            let (k, angle) = suggested.or_else(|| {
                let k = free
                    .iter()
                    .copied()
                    .find(|&k| cells[k].kind == CellKind::Edge)
                    .or(free.first().copied())?;
                Some((k, cells[k].angle))
            })?;
            Some(TwistPartition {
                moving,
                angle,
                cell: cells[k].kind,
            })
        })
        .collect()
}
