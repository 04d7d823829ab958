//! The non-directional blocking graph: the directional blocking graph (DBG) of every
//! cell (vertex, edge, face) of the arrangement of all blocking cones.
//!
//! Arc `i → j` of a DBG means part `i` translated along the cell's direction collides
//! with part `j`. Blocked sets are open, so a vertex's DBG has the fewest arcs of the
//! cells around it; an edge's DBG is taken at its midpoint, and each face's from the
//! edge beside it by the crossing rule (facets through the edge decided by the side).
//! Cells with equal DBGs share one [`Dbg`].

use crate::error::{Error, Result};
use crate::geom::{blocking_cone, Assembly, Cone, PairRelation, Tolerance, Vec3};
use crate::sphere::{Arrangement, ConeIndex};
use rayon::prelude::*;
use std::collections::HashMap;

/// Two part indices.
type PartPair = (u32, u32);

/// Part `blocked` is blocked by part `blocker` along every direction in `cone`.
#[derive(Clone, Debug)]
pub struct Region {
    pub blocked: u32,
    pub blocker: u32,
    pub cone: Cone,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CellKind {
    Vertex,
    Edge,
    Face,
}

/// A cell of the arrangement: a vertex, an edge (at its midpoint), or the face on side
/// `side` of an edge.
#[derive(Clone, Debug)]
pub struct Cell {
    pub kind: CellKind,
    pub point: Vec3,
    /// For a face: the unit normal of the edge's circle pointing into the face.
    pub side: Vec3,
    /// For a face: the length of the edge it was reached from (bounds how far to step).
    pub reach: f64,
    pub dbg: u32,
}

impl Cell {
    /// Directions inside the cell to try, best-placed first: a face offers points at
    /// decreasing distances from its edge, but never closer than 16 angle tolerances
    /// (nearer, a direction is as good as on the edge); vertices and edges their point.
    pub fn witnesses(&self, angle_tol: f64) -> Vec<Vec3> {
        match self.kind {
            CellKind::Face => {
                let closest = 16.0 * angle_tol;
                let mut step = (self.reach / 2.0).min(0.5);
                let mut out = Vec::new();
                while step >= closest {
                    out.push((self.point + self.side * step.tan()).normalize());
                    step /= 4.0;
                }
                out
            }
            _ => vec![self.point],
        }
    }
}

/// A directional blocking graph: sorted, distinct arcs `(blocked, blocker)`.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Dbg {
    pub arcs: Vec<(u32, u32)>,
}

impl Dbg {
    /// The arcs out of part `p` (the parts blocking it), a contiguous run.
    pub fn blockers_of(&self, p: u32) -> &[(u32, u32)] {
        let lo = self.arcs.partition_point(|a| a.0 < p);
        let hi = self.arcs.partition_point(|a| a.0 <= p);
        &self.arcs[lo..hi]
    }
}

pub struct Ndbg {
    pub part_count: usize,
    pub tolerance: Tolerance,
    pub regions: Vec<Region>,
    pub arrangement: Arrangement,
    pub index: ConeIndex,
    pub cells: Vec<Cell>,
    pub dbgs: Vec<Dbg>,
    /// Unordered part pairs in contact (some pair of pieces within the tolerance).
    pub contacts: Vec<(u32, u32)>,
}

impl Ndbg {
    pub fn build(assembly: &Assembly, tolerance: Tolerance) -> Result<Ndbg> {
        let (regions, contacts) = blocking_regions(assembly, tolerance)?;
        let cones: Vec<&Cone> = regions.iter().map(|r| &r.cone).collect();
        let n = assembly.parts.len() as u32;
        let unions: Vec<u32> = regions.iter().map(|r| r.blocked * n + r.blocker).collect();
        let index = ConeIndex::build(&cones, tolerance.angle);
        let arrangement = if assembly.planar {
            Arrangement::on_circle(&cones, &unions, tolerance.angle, Vec3::Z)
        } else {
            Arrangement::build(&cones, &unions, tolerance.angle)
        };
        let mut cells: Vec<(CellKind, Vec3, Vec3, f64)> = Vec::new();
        for v in &arrangement.vertices {
            cells.push((CellKind::Vertex, v.direction, Vec3::ZERO, 0.0));
        }
        for e in &arrangement.edges {
            cells.push((CellKind::Edge, e.midpoint, Vec3::ZERO, e.length));
        }
        // Directions in the plane only: vertices and arcs are all the cells.
        if !arrangement.one_dimensional {
            for e in &arrangement.edges {
                let n = arrangement.circles[e.circle as usize];
                for side in [n, -n] {
                    cells.push((CellKind::Face, e.midpoint, side, e.length));
                }
            }
            if arrangement.edges.is_empty() {
                cells.push((CellKind::Face, Vec3::Z, Vec3::ZERO, 0.0));
            }
        }
        let angle = tolerance.angle;
        let graphs: Vec<Dbg> = cells
            .par_iter()
            .map(|&(kind, p, side, _)| {
                let mut arcs: Vec<(u32, u32)> = index
                    .near(p)
                    .iter()
                    .map(|&k| &regions[k as usize])
                    .filter(|r| match kind {
                        CellKind::Face if side != Vec3::ZERO => {
                            r.cone.contains_beside(p, side, angle)
                        }
                        _ => r.cone.contains(p, angle),
                    })
                    .map(|r| (r.blocked, r.blocker))
                    .collect();
                arcs.sort_unstable();
                arcs.dedup();
                Dbg { arcs }
            })
            .collect();
        let mut distinct: HashMap<Dbg, u32> = HashMap::new();
        let mut dbgs = Vec::new();
        let cells = cells
            .into_iter()
            .zip(graphs)
            .map(|((kind, point, side, reach), g)| {
                let dbg = *distinct.entry(g.clone()).or_insert_with(|| {
                    dbgs.push(g);
                    dbgs.len() as u32 - 1
                });
                Cell {
                    kind,
                    point,
                    side,
                    reach,
                    dbg,
                }
            })
            .collect();
        Ok(Ndbg {
            part_count: assembly.parts.len(),
            tolerance,
            regions,
            arrangement,
            index,
            cells,
            dbgs,
            contacts,
        })
    }

    /// The DBG at an arbitrary direction, from the cones themselves.
    pub fn dbg_at(&self, d: Vec3) -> Dbg {
        let mut arcs: Vec<(u32, u32)> = self
            .index
            .near(d)
            .iter()
            .map(|&k| &self.regions[k as usize])
            .filter(|r| r.cone.contains(d, self.tolerance.angle))
            .map(|r| (r.blocked, r.blocker))
            .collect();
        arcs.sort_unstable();
        arcs.dedup();
        Dbg { arcs }
    }

    /// How far `d` is from blocking `moving` against `staying` (positive: free with
    /// that angular margin; the smallest margin over the relevant cones).
    pub fn clearance(&self, d: Vec3, moving: &[bool], staying: &[bool]) -> f64 {
        self.regions
            .iter()
            .filter(|r| moving[r.blocked as usize] && staying[r.blocker as usize])
            .map(|r| r.cone.clearance(d))
            .fold(f64::INFINITY, f64::min)
    }

    /// How far `d` is from the nearest cone boundary (an upper bound on the angle to
    /// it): below the tolerance, `d` is on a boundary and blocking is decided by it.
    pub fn boundary_distance(&self, d: Vec3) -> f64 {
        self.regions
            .iter()
            .map(|r| {
                r.cone
                    .normals
                    .iter()
                    .map(|m| m.dot(d))
                    .fold(f64::INFINITY, f64::min)
                    .abs()
            })
            .fold(f64::INFINITY, f64::min)
    }

    pub fn counts(&self) -> CellCounts {
        CellCounts {
            vertices: self.arrangement.vertices.len(),
            edges: self.arrangement.edges.len(),
            faces: self.arrangement.face_count(),
        }
    }
}

#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct CellCounts {
    pub vertices: usize,
    pub edges: usize,
    pub faces: usize,
}

/// The blocking cones of every pair of pieces of different parts, both ways, and the
/// part pairs in contact. Interpenetration deeper than the tolerance is an error.
fn blocking_regions(
    assembly: &Assembly,
    tolerance: Tolerance,
) -> Result<(Vec<Region>, Vec<PartPair>)> {
    let n = assembly.parts.len();
    let pairs: Vec<(usize, usize)> = (0..n)
        .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
        .collect();
    let results: Vec<Result<(Vec<Region>, bool)>> = pairs
        .par_iter()
        .map(|&(i, j)| {
            let (a, b) = (&assembly.parts[i], &assembly.parts[j]);
            let mut out = Vec::new();
            let mut touching = false;
            for pa in &a.pieces {
                for pb in &b.pieces {
                    match blocking_cone(pa, pb, tolerance.length) {
                        Some(PairRelation::Blocks(cone)) => {
                            touching |= is_contact(pa, pb, tolerance.length);
                            out.push(Region {
                                blocked: j as u32,
                                blocker: i as u32,
                                cone: cone.reversed(),
                            });
                            out.push(Region {
                                blocked: i as u32,
                                blocker: j as u32,
                                cone,
                            });
                        }
                        Some(PairRelation::Overlap { depth }) => {
                            return Err(Error::Overlap {
                                a: a.name.clone(),
                                b: b.name.clone(),
                                depth,
                                tolerance: tolerance.length,
                            })
                        }
                        None => {
                            return Err(Error::part(
                                &a.name,
                                format!("degenerate piece pair with part '{}'", b.name),
                            ))
                        }
                    }
                }
            }
            // Equal cones of one part pair (gridded pieces) block the same directions.
            let mut distinct: Vec<Region> = Vec::with_capacity(out.len());
            for r in out {
                if !distinct
                    .iter()
                    .any(|d| d.blocked == r.blocked && d.cone.same_as(&r.cone))
                {
                    distinct.push(r);
                }
            }
            Ok((distinct, touching))
        })
        .collect();
    let mut regions = Vec::new();
    let mut contacts = Vec::new();
    for (&(i, j), r) in pairs.iter().zip(results) {
        let (rs, touching) = r?;
        regions.extend(rs);
        if touching {
            contacts.push((i as u32, j as u32));
        }
    }
    Ok((regions, contacts))
}

/// Whether two pieces are within the tolerance of each other: their bounding boxes,
/// then parry's distance between the convex hulls.
fn is_contact(a: &crate::geom::ConvexPiece, b: &crate::geom::ConvexPiece, tol: f64) -> bool {
    let ((la, ha), (lb, hb)) = (a.bounds(), b.bounds());
    let gap = (lb - ha).max(la - hb).max(Vec3::ZERO);
    if gap.length() > tol {
        return false;
    }
    use parry3d_f64::{math::Pose, query, shape::ConvexPolyhedron};
    match (
        ConvexPolyhedron::from_convex_hull(&a.vertices),
        ConvexPolyhedron::from_convex_hull(&b.vertices),
    ) {
        (Some(ca), Some(cb)) => query::distance(&Pose::IDENTITY, &ca, &Pose::IDENTITY, &cb)
            .map(|d| d.distance <= tol)
            .unwrap_or(true),
        _ => true,
    }
}
