//! The crossing-rule walk: every cell of an arrangement with the DBG of the included
//! regions there, each re-deciding only the arcs whose boundary passes through it.

use super::{Cell, CellKind, Dbg, PartPair, Region};
use crate::geom::{FastMap, Vec3};
use crate::model::Tolerance;
use crate::sphere::{Arrangement, ConeIndex};
use rayon::prelude::*;

/// The DBG of the included regions at `p` (beside it towards `side`, for a face;
/// `side` zero otherwise), from every region near it.
pub(super) fn included_at(
    regions: &[Region],
    index: &ConeIndex,
    angle: f64,
    p: Vec3,
    side: Vec3,
) -> Dbg {
    Dbg::of(
        index
            .near(p)
            .iter()
            .map(|&k| &regions[k as usize])
            .filter(|r| r.cone.contains_beside(p, side, angle))
            .map(|r| (r.blocked, r.blocker)),
    )
}

/// Every cell of an arrangement (vertices, edges, then the two faces beside each
/// edge), with the DBG of the included regions there, found by the crossing rule: a
/// DBG changes between neighbouring cells only in the arcs whose union has a
/// boundary through the point where they meet (a facet within the tolerance of it,
/// found through the cone index), so only those are re-decided.
/// - Along a circle, an edge's DBG is the one of the edge before it with the arcs
///   through the vertex between them re-decided (any other union boundary crossing
///   the circle there would be a vertex); each run of consecutive edges starts from
///   one full evaluation.
/// - A vertex re-decides the arcs through it from an edge at it; a vertex that is no
///   crossing (put on a circle nothing crosses) is evaluated from scratch.
/// - A face beside an edge adds to the edge's DBG the arcs through its midpoint whose
///   union opens towards the face.
///
/// The cells' `dbg` and `distant` are left for the caller.
pub fn walk(
    arrangement: &Arrangement,
    regions: &[Region],
    index: &ConeIndex,
    tol: &Tolerance,
) -> Vec<(Cell, Dbg)> {
    let (angle, near) = (tol.angle(), tol.near_boundary());
    let mut by_arc: FastMap<PartPair, Vec<u32>> = FastMap::default();
    for (k, r) in regions.iter().enumerate() {
        by_arc
            .entry((r.blocked, r.blocker))
            .or_default()
            .push(k as u32);
    }
    // Whether the union of `arc` holds beside `p` towards `side` (at `p` for zero).
    let blocks = |arc: &PartPair, p: Vec3, side: Vec3| {
        by_arc[arc]
            .iter()
            .any(|&k| regions[k as usize].cone.contains_beside(p, side, angle))
    };
    // The arcs with a boundary through `p`: a facet within a few tolerances (vertices
    // are merged crossings up to a tolerance apart) of a cone whose closure holds `p`.
    let through = |p: Vec3| {
        let mut arcs: Vec<PartPair> = index
            .near(p)
            .iter()
            .map(|&k| &regions[k as usize])
            .filter(|r| {
                r.cone.normals().iter().any(|m| m.dot(p).abs() <= near) && r.cone.touches(p, near)
            })
            .map(|r| (r.blocked, r.blocker))
            .collect();
        arcs.sort_unstable();
        arcs.dedup();
        arcs
    };
    // `dbg` with the arcs of `arcs` re-decided beside `p` towards `side`.
    let redecide = |dbg: &Dbg, arcs: &[PartPair], p: Vec3, side: Vec3| {
        dbg.redecided(arcs, |arc| blocks(arc, p, side))
    };
    let edges = &arrangement.edges;
    let vertices = &arrangement.vertices;
    // Edges come grouped by circle, in order along it: walk each circle on its own.
    let mut runs: Vec<std::ops::Range<usize>> = Vec::new();
    for k in 0..edges.len() {
        match runs.last_mut() {
            Some(r) if edges[k - 1].circle == edges[k].circle => r.end = k + 1,
            _ => runs.push(k..k + 1),
        }
    }
    let edge_dbgs: Vec<Dbg> = runs
        .into_par_iter()
        .flat_map_iter(|run| {
            let mut out: Vec<Dbg> = Vec::with_capacity(run.len());
            for k in run.clone() {
                let e = &edges[k];
                let dbg = match out.last() {
                    Some(last) if edges[k - 1].ends[1] == e.ends[0] => {
                        let v = vertices[e.ends[0] as usize].direction;
                        redecide(last, &through(v), e.midpoint, Vec3::ZERO)
                    }
                    _ => included_at(regions, index, angle, e.midpoint, Vec3::ZERO),
                };
                out.push(dbg);
            }
            out
        })
        .collect();
    let mut at_vertex: Vec<Option<usize>> = vec![None; vertices.len()];
    for (k, e) in edges.iter().enumerate() {
        for v in e.ends {
            at_vertex[v as usize].get_or_insert(k);
        }
    }
    let cell = |kind, point, side, reach| Cell {
        kind,
        point,
        side,
        reach,
        dbg: 0,
        distant: Vec::new(),
    };
    let mut cells: Vec<(Cell, Dbg)> = vertices
        .par_iter()
        .zip(at_vertex)
        .map(|(vertex, edge)| {
            let p = vertex.direction;
            let dbg = match edge {
                Some(k) if vertex.circles.len() > 1 => {
                    redecide(&edge_dbgs[k], &through(p), p, Vec3::ZERO)
                }
                _ => included_at(regions, index, angle, p, Vec3::ZERO),
            };
            (cell(CellKind::Vertex, p, Vec3::ZERO, 0.0), dbg)
        })
        .collect();
    // Directions in the plane only: vertices and arcs are all the cells.
    let mut faces: Vec<(Cell, Dbg)> = Vec::new();
    if !arrangement.one_dimensional {
        faces = edges
            .par_iter()
            .zip(&edge_dbgs)
            .flat_map_iter(|(e, dbg)| {
                let n = arrangement.circles[e.circle as usize];
                let crossed = through(e.midpoint);
                [n, -n].map(|side| {
                    let opening = crossed
                        .iter()
                        .filter(|arc| !dbg.has(arc.0, arc.1) && blocks(arc, e.midpoint, side));
                    (
                        cell(CellKind::Face, e.midpoint, side, e.length),
                        dbg.clone().with(opening.copied()),
                    )
                })
            })
            .collect();
        if edges.is_empty() {
            let p = point_off(regions);
            let dbg = included_at(regions, index, angle, p, Vec3::ZERO);
            faces.push((cell(CellKind::Face, p, Vec3::ZERO, 0.0), dbg));
        }
    }
    cells.extend(
        edges
            .iter()
            .zip(edge_dbgs)
            .map(|(e, d)| (cell(CellKind::Edge, e.midpoint, Vec3::ZERO, e.length), d)),
    );
    cells.extend(faces);
    cells
}

/// A direction inside the one face of an arrangement without edges (the sphere less
/// its isolated vertices): of a fixed spread of directions, the one farthest from
/// every region's facet planes, so from every vertex too. A fixed spread, so the face
/// is the same cell in every pose whatever it turns to; the sides of a cube and its
/// corners first, then a Fibonacci sphere.
fn point_off(regions: &[Region]) -> Vec3 {
    let spread = (0..27)
        .filter(|&k| k != 13)
        .map(|k| Vec3::from([k % 3, k / 3 % 3, k / 9].map(|x| x as f64 - 1.0)).normalize())
        .chain((0..256).map(|k| {
            let z = 1.0 - (2 * k + 1) as f64 / 256.0;
            let a = k as f64 * std::f64::consts::PI * (3.0 - 5f64.sqrt());
            let r = (1.0 - z * z).sqrt();
            Vec3::new(r * a.cos(), r * a.sin(), z)
        }));
    let margin = |d: Vec3| {
        regions
            .iter()
            .map(|r| r.cone.boundary_distance(d))
            .fold(f64::INFINITY, f64::min)
    };
    // The first of equal margins (`min_by` keeps the first of equals).
    spread
        .map(|d| (margin(d), d))
        .min_by(|a, b| b.0.total_cmp(&a.0))
        .map_or(Vec3::Z, |best| best.1)
}
