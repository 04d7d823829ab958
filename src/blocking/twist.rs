//! The NDBG of infinitesimal twists about one line (Wilson & Latombe §5.2's
//! suggested motions, the hybrid's extra direction spaces): its directions are the
//! circle of twists (turning about the line and advancing along it at once,
//! [`crate::geom::contact`]), each piece pair in contact is free on closed arcs of
//! it, and the arcs' ends cut the circle into cells — the ends themselves (a tight
//! thread leaves by one screw only) and the open arcs between — each with one DBG.
//! As for infinitesimal translations, pieces apart block nothing.

use super::dbg::CellKind;
use crate::geom::axis::Axis;
use crate::geom::contact::{contacts, free_twists, Arcs, Contact};
use crate::model::{Assembly, PartId, PartSet, Tolerance};
use rayon::prelude::*;
use std::f64::consts::{PI, TAU};

/// The contacts of the assembly's piece pairs, per pair of parts in contact.
pub struct Touching {
    /// Part `.0`'s piece moving against part `.1`'s, and their contacts.
    pairs: Vec<(PartId, PartId, Vec<Contact>)>,
}

impl Touching {
    /// The contacts of every piece pair of the part pairs `parts` (in contact, as an
    /// NDBG found them).
    pub fn of(assembly: &Assembly, parts: &[(PartId, PartId)]) -> Touching {
        let tol = &assembly.tolerance;
        let reach = tol.contact_reach();
        let pairs = parts
            .par_iter()
            .flat_map_iter(|&(i, j)| {
                let (a, b) = (&assembly.parts[i as usize], &assembly.parts[j as usize]);
                a.pieces.iter().flat_map(move |p| {
                    b.pieces.iter().filter_map(move |q| {
                        let ((pl, ph), (ql, qh)) = (p.bounds(), q.bounds());
                        if (pl - qh).max(ql - ph).max_element() > reach {
                            return None;
                        }
                        let c = contacts(p, q, tol);
                        (!c.is_empty()).then_some((i, j, c))
                    })
                })
            })
            .collect();
        Touching { pairs }
    }

    /// Whether `moving`, twisting by one of `angles` about `axis` (radians round its
    /// twist circle), is free of `rest` to first order: every piece pair between them
    /// leaves it so. Pieces apart block no infinitesimal twist.
    pub fn frees_either(
        &self,
        tol: &Tolerance,
        moving: &PartSet,
        rest: &PartSet,
        axis: &Axis,
        angles: [f64; 2],
    ) -> bool {
        let mut open = [true; 2];
        for (i, j, c) in &self.pairs {
            // The pair's contacts are for `i`'s piece moving: `j`'s twist is its reversed.
            let turn = if moving.contains(*i) && rest.contains(*j) {
                0.0
            } else if moving.contains(*j) && rest.contains(*i) {
                PI
            } else {
                continue;
            };
            let free = free_twists(c, axis, tol.size(), tol.angle());
            for (open, angle) in open.iter_mut().zip(angles) {
                *open = *open && free.contains(angle + turn);
            }
            if open == [false; 2] {
                return false;
            }
        }
        true
    }
}

/// A cell round the circle before its point is chosen: from, to (an end: the same),
/// its kind and DBG.
type Span = (f64, f64, CellKind, Vec<(PartId, PartId)>);

/// One cell of the twist circle: its angle (an arc's chosen point), its kind, and
/// the DBG there (an arc (i, j): part i, so twisting, meets part j).
#[derive(Clone, Debug)]
pub struct TwistCell {
    pub angle: f64,
    pub kind: CellKind,
    pub arcs: Vec<(PartId, PartId)>,
}

/// The twist circle of one line: per piece pair in contact, each way, the twists
/// that leave it free.
pub struct TwistCircle {
    /// Part `.0`'s piece twisting against part `.1`'s: where it is free.
    free: Vec<(PartId, PartId, Arcs)>,
    angle: f64,
}

impl TwistCircle {
    pub fn of(assembly: &Assembly, touching: &Touching, axis: &Axis) -> TwistCircle {
        let tol = &assembly.tolerance;
        let free = touching
            .pairs
            .par_iter()
            .flat_map_iter(|(i, j, c)| {
                let f = free_twists(c, axis, tol.size(), tol.angle());
                let back = f.reversed();
                [(*i, *j, f), (*j, *i, back)]
            })
            .collect();
        TwistCircle {
            free,
            angle: tol.angle(),
        }
    }

    /// The DBG at the twist `angle` (radians round the circle): an arc (i, j) where
    /// part i, so twisting, meets part j.
    pub fn dbg_at(&self, angle: f64) -> Vec<(PartId, PartId)> {
        let mut arcs: Vec<(PartId, PartId)> = self
            .free
            .iter()
            .filter(|(_, _, f)| !f.contains(angle))
            .map(|(i, j, _)| (*i, *j))
            .collect();
        arcs.sort_unstable();
        arcs.dedup();
        arcs
    }

    /// The cells in order round the circle, neighbours with one DBG joined (an arc's
    /// end where no DBG changes is no cell). An arc's point is the first of `prefer`
    /// (the suggested twists) inside it, else its middle.
    pub fn cells(&self, prefer: &[f64]) -> Vec<TwistCell> {
        let dbg = |angle: f64| self.dbg_at(angle);
        let free = &self.free;
        let angle_tol = self.angle;
        let mut ends: Vec<f64> = free.iter().flat_map(|(_, _, f)| f.ends()).collect();
        ends.sort_by(f64::total_cmp);
        ends.dedup_by(|a, b| *a - *b <= angle_tol);
        if ends.len() > 1 && ends[0] + TAU - ends[ends.len() - 1] <= angle_tol {
            ends.pop();
        }
        // Arcs are widened by the angle tolerance: a preferred twist that far inside an
        // end is inside (its rounding aside).
        let margin = 1e-3 * angle_tol;
        let inside = |from: f64, to: f64| {
            prefer
                .iter()
                .map(|p| from + (p - from).rem_euclid(TAU))
                .find(|p| *p > from + margin && *p < to - margin)
                .unwrap_or((from + to) / 2.0)
                .rem_euclid(TAU)
        };
        if ends.is_empty() {
            let angle = inside(0.0, TAU);
            return vec![TwistCell {
                angle,
                kind: CellKind::Edge,
                arcs: dbg(angle),
            }];
        }
        // Round the circle: each end, then the arc after it (from, to).
        let mut cells: Vec<Span> = Vec::new();
        for (k, &from) in ends.iter().enumerate() {
            let to = ends.get(k + 1).copied().unwrap_or(ends[0] + TAU);
            cells.push((from, from, CellKind::Vertex, dbg(from)));
            cells.push((from, to, CellKind::Edge, dbg(inside(from, to))));
        }
        // An end between two arcs of its own DBG bounds nothing: the arcs are one.
        let n = cells.len();
        let bounds = |k: usize| {
            cells[k].2 == CellKind::Edge
                || cells[k].3 != cells[(k + n - 1) % n].3
                || cells[k].3 != cells[(k + 1) % n].3
        };
        let kept: Vec<usize> = (0..n).filter(|&k| bounds(k)).collect();
        let mut joined: Vec<Span> = Vec::new();
        for k in kept {
            let c = cells[k].clone();
            match joined.last_mut() {
                Some(last) if last.2 == CellKind::Edge && c.2 == CellKind::Edge => last.1 = c.1,
                _ => joined.push(c),
            }
        }
        if joined.len() > 1
            && joined[0].2 == CellKind::Edge
            && joined[joined.len() - 1].2 == CellKind::Edge
        {
            let last = joined.pop().expect("two cells");
            joined[0].0 = last.0 - TAU;
        }
        if joined.len() == 1 {
            joined[0].1 = joined[0].0 + TAU;
        }
        joined
            .into_iter()
            .map(|(from, to, kind, arcs)| TwistCell {
                angle: match kind {
                    CellKind::Vertex => from,
                    _ => inside(from, to),
                },
                kind,
                arcs,
            })
            .collect()
    }
}
