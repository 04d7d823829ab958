//! The crossing-rule walk: every site of every cell of an arrangement with the DBG of
//! the included regions there, each re-deciding only the arcs whose boundary passes
//! through it.

use super::dbg::{site_key, SiteKey};
use super::{CellKind, Dbg, PartPair, Region, Site};
use crate::geom::{Cone, FastMap, Vec3};
use crate::model::Tolerance;
use crate::sphere::{Arrangement, ConeIndex};
use rayon::prelude::*;
use std::cell::OnceCell;

/// The DBG of the included regions at `p` (beside it towards `side`, for a face;
/// `side` zero otherwise), from every region near it: those the index has holding
/// `p` deep inside (deeper than the angle) without a test of their facets.
pub(super) fn included_at(
    regions: &[Region],
    index: &ConeIndex,
    angle: f64,
    p: Vec3,
    side: Vec3,
) -> Dbg {
    let (near, crossing) = index.lists(p);
    let mut crossing = crossing.iter().peekable();
    Dbg::of(
        near.iter()
            .filter(|&&k| {
                let tested = crossing.next_if_eq(&&k).is_some();
                !tested || regions[k as usize].cone.contains_beside(p, side, angle)
            })
            .map(|&k| (regions[k as usize].blocked, regions[k as usize].blocker)),
    )
}

/// The DBGs of the included regions at an earlier round's sites, by point and side,
/// and how many regions there were then: regions only join the arrangement, so a
/// site's DBG now is the one it had then with the arcs of the regions since. Most
/// sites of a round were sites of the round before (a few regions join, and split
/// few edges), and are not walked again.
#[derive(Default)]
pub struct Known {
    dbgs: FastMap<SiteKey, Dbg>,
    regions: usize,
}

impl Known {
    /// The sites of a round over the first `regions` regions.
    pub fn of<'a>(sampled: impl Iterator<Item = &'a Sampled>, regions: usize) -> Known {
        let dbgs = sampled
            .map(|s| (site_key(s.site.point, s.site.side), s.dbg.clone()))
            .collect();
        Known { dbgs, regions }
    }
}

/// The crossing rule's queries over the included regions: a DBG changes between
/// neighbouring cells only in the arcs whose union has a boundary through the point
/// where they meet (a facet within the tolerance of it, found through the cone
/// index), so only those are re-decided.
struct Crossing<'a> {
    regions: &'a [Region],
    index: &'a ConeIndex,
    by_arc: FastMap<PartPair, Vec<u32>>,
    angle: f64,
    near: f64,
    known: &'a Known,
    /// The index of the regions since the known sites' round.
    since: Option<ConeIndex>,
}

impl Crossing<'_> {
    /// The DBG at a known site: its DBG then with the arcs of the regions since.
    fn known(&self, p: Vec3, side: Vec3) -> Option<Dbg> {
        let dbg = self.known.dbgs.get(&site_key(p, side))?.clone();
        Some(match &self.since {
            Some(index) => {
                let since = &self.regions[self.known.regions..];
                let added = included_at(since, index, self.angle, p, side);
                dbg.with(added.arcs().iter().copied())
            }
            None => dbg,
        })
    }

    /// Whether the union of `arc` holds beside `p` towards `side` (at `p` for zero).
    fn blocks(&self, arc: &PartPair, p: Vec3, side: Vec3) -> bool {
        self.by_arc[arc].iter().any(|&k| {
            self.regions[k as usize]
                .cone
                .contains_beside(p, side, self.angle)
        })
    }

    /// The arcs with a boundary through `p`: a facet within a few tolerances (vertices
    /// are merged crossings up to a tolerance apart) of a cone whose closure holds `p`.
    fn through(&self, p: Vec3) -> Vec<PartPair> {
        let near = self.near;
        let mut arcs: Vec<PartPair> = self
            .index
            .crossing(p)
            .iter()
            .map(|&k| &self.regions[k as usize])
            .filter(|r| r.cone.on_boundary(p, near))
            .map(|r| (r.blocked, r.blocker))
            .collect();
        arcs.sort_unstable();
        arcs.dedup();
        arcs
    }

    /// `dbg` with the arcs through `at` re-decided beside `p` towards `side`.
    fn redecide(&self, dbg: &Dbg, at: Vec3, p: Vec3, side: Vec3) -> Dbg {
        dbg.redecided(&self.through(at), |arc| self.blocks(arc, p, side))
    }

    /// The DBG from scratch at `p`.
    fn at(&self, p: Vec3) -> Dbg {
        included_at(self.regions, self.index, self.angle, p, Vec3::ZERO)
    }

    /// Along a circle, an edge's DBG is the one of the edge before it with the arcs
    /// through the vertex between them re-decided (any other union boundary crossing
    /// the circle there would be a vertex); each run of consecutive edges starts from
    /// one full evaluation.
    fn edges(&self, arrangement: &Arrangement) -> Vec<Dbg> {
        let (edges, vertices) = (&arrangement.edges(), &arrangement.vertices());
        // Edges come grouped by circle, in order along it: walk each circle on its own.
        let mut runs: Vec<std::ops::Range<usize>> = Vec::new();
        for k in 0..edges.len() {
            match runs.last_mut() {
                Some(r) if edges[k - 1].circle == edges[k].circle => r.end = k + 1,
                _ => runs.push(k..k + 1),
            }
        }
        runs.into_par_iter()
            .flat_map_iter(|run| {
                let mut out: Vec<Dbg> = Vec::with_capacity(run.len());
                for k in run {
                    let e = &edges[k];
                    let known = self.known(e.midpoint, Vec3::ZERO);
                    let dbg = known.unwrap_or_else(|| match out.last() {
                        Some(last) if edges[k - 1].ends[1] == e.ends[0] => {
                            let v = vertices[e.ends[0] as usize].direction;
                            self.redecide(last, v, e.midpoint, Vec3::ZERO)
                        }
                        _ => self.at(e.midpoint),
                    });
                    out.push(dbg);
                }
                out
            })
            .collect()
    }

    /// A vertex re-decides the arcs through it from an edge at it; a vertex that is no
    /// crossing (put on a circle nothing crosses) is evaluated from scratch.
    fn vertices(&self, arrangement: &Arrangement, edge_dbgs: &[Dbg]) -> Vec<Dbg> {
        let mut at_vertex: Vec<Option<usize>> = vec![None; arrangement.vertices().len()];
        for (k, e) in arrangement.edges().iter().enumerate() {
            for v in e.ends {
                at_vertex[v as usize].get_or_insert(k);
            }
        }
        arrangement
            .vertices()
            .par_iter()
            .zip(at_vertex)
            .map(|(vertex, edge)| {
                let p = vertex.direction;
                self.known(p, Vec3::ZERO).unwrap_or_else(|| match edge {
                    Some(k) if vertex.circles.len() > 1 => {
                        self.redecide(&edge_dbgs[k], p, p, Vec3::ZERO)
                    }
                    _ => self.at(p),
                })
            })
            .collect()
    }

    /// The sites of the faces, beside each edge on each side (edges by index, `+n`
    /// before `−n`), each with its face's number and DBG: the edge's DBG with the arcs
    /// through its midpoint whose union opens towards the face.
    /// Without faces (directions on S¹), there are none.
    fn faces(&self, arrangement: &Arrangement, edge_dbgs: &[Dbg]) -> Vec<Sampled> {
        if arrangement.faces().is_empty() {
            return Vec::new();
        }
        let mut face_of = vec![0u32; 2 * arrangement.edges().len()];
        for (f, cycle) in arrangement.faces().iter().enumerate() {
            for &(e, plus) in cycle {
                face_of[2 * e as usize + usize::from(!plus)] = f as u32;
            }
        }
        let mut faces: Vec<Sampled> = arrangement
            .edges()
            .par_iter()
            .zip(edge_dbgs)
            .enumerate()
            .flat_map_iter(|(k, (edge, dbg))| {
                let n = arrangement.circles()[edge.circle as usize];
                let crossed = OnceCell::new();
                let face_of = &face_of;
                [(n, 2 * k), (-n, 2 * k + 1)].map(move |(side, h)| {
                    let dbg = self.known(edge.midpoint, side).unwrap_or_else(|| {
                        let crossed = crossed.get_or_init(|| self.through(edge.midpoint));
                        let opening = crossed.iter().filter(|arc| {
                            !dbg.has(arc.0, arc.1) && self.blocks(arc, edge.midpoint, side)
                        });
                        dbg.clone().with(opening.copied())
                    });
                    let site = Site {
                        point: edge.midpoint,
                        side,
                        reach: edge.length,
                    };
                    Sampled {
                        kind: CellKind::Face,
                        cell: face_of[h],
                        site,
                        dbg,
                    }
                })
            })
            .collect();
        // A face without a boundary: the sphere less its isolated vertices.
        if arrangement.faces().iter().any(|f| f.is_empty()) {
            let p = point_off(self.regions);
            faces.push(Sampled {
                kind: CellKind::Face,
                cell: 0,
                site: Site {
                    point: p,
                    side: Vec3::ZERO,
                    reach: 0.0,
                },
                dbg: self.known(p, Vec3::ZERO).unwrap_or_else(|| self.at(p)),
            });
        }
        faces
    }
}

/// A site of a cell with the DBG of the included regions there: `cell` numbers the
/// cell among those of its kind (a face's number is its boundary cycle's).
pub struct Sampled {
    pub kind: CellKind,
    pub cell: u32,
    pub site: Site,
    pub dbg: Dbg,
}

/// Every site of every cell of an arrangement (vertices, edges, then the faces beside
/// each edge), with the DBG of the included regions there, by the crossing rule: a
/// DBG changes between neighbouring cells only in the arcs whose union has a boundary
/// through the point where they meet, so only those are re-decided.
/// Sites `known` from an earlier round take their DBG then with the arcs of the
/// regions since, and are not walked.
pub fn walk(
    arrangement: &Arrangement,
    regions: &[Region],
    index: &ConeIndex,
    tol: &Tolerance,
    known: &Known,
) -> Vec<Sampled> {
    let mut by_arc: FastMap<PartPair, Vec<u32>> = FastMap::default();
    for (k, r) in regions.iter().enumerate() {
        by_arc
            .entry((r.blocked, r.blocker))
            .or_default()
            .push(k as u32);
    }
    let since = &regions[known.regions..];
    let since = (!known.dbgs.is_empty() && !since.is_empty()).then(|| {
        let cones: Vec<&Cone> = since.iter().map(|r| &r.cone).collect();
        ConeIndex::build(&cones, tol.box_margin(), tol.near_boundary())
    });
    let crossing = Crossing {
        regions,
        index,
        by_arc,
        angle: tol.angle(),
        near: tol.near_boundary(),
        known,
        since,
    };
    let edge_dbgs = crossing.edges(arrangement);
    let at = |kind, cell: usize, point, reach, dbg| Sampled {
        kind,
        cell: cell as u32,
        site: Site {
            point,
            side: Vec3::ZERO,
            reach,
        },
        dbg,
    };
    let vertices = crossing.vertices(arrangement, &edge_dbgs);
    let mut sampled: Vec<Sampled> = arrangement
        .vertices()
        .iter()
        .zip(vertices)
        .enumerate()
        .map(|(k, (v, dbg))| at(CellKind::Vertex, k, v.direction, 0.0, dbg))
        .collect();
    let faces = crossing.faces(arrangement, &edge_dbgs);
    sampled.extend(
        arrangement
            .edges()
            .iter()
            .zip(edge_dbgs)
            .enumerate()
            .map(|(k, (e, dbg))| at(CellKind::Edge, k, e.midpoint, e.length, dbg)),
    );
    sampled.extend(faces);
    sampled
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
