//! The non-directional blocking graph: the directional blocking graph (DBG) of every
//! cell (vertex, edge, face) of the arrangement of all blocking cones.
//!
//! Arc `i → j` of a DBG means part `i` translated along the cell's direction collides
//! with part `j`. Blocked sets are open, so a vertex's DBG has the fewest arcs of the
//! cells around it; an edge's DBG is taken at its midpoint, and each face's from the
//! edge beside it by the crossing rule (facets through the edge decided by the side).
//! Cells with equal DBGs share one [`Dbg`].

use crate::error::{Error, Result};
use crate::geom::{
    blocking_cone_apart, separation, separation_by_axes, Assembly, Cone, FastMap, FastSet,
    PairRelation, Separation, Tolerance, Vec3,
};
use crate::sphere::{Arrangement, Circle, ConeIndex, DirectionSpace, Sphere};
use rayon::prelude::*;
use std::collections::{BTreeSet, HashMap, HashSet};
use std::sync::{Arc, RwLock};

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
    /// The arcs of the DBG that distant pairs outside the arrangement give at the
    /// point: they need not hold across the cell.
    pub distant: Vec<(u32, u32)>,
}

impl Cell {
    /// Directions inside the cell to try, best-placed first: a face offers points at
    /// decreasing distances from its edge, but never closer than 16 angle tolerances
    /// (nearer, a direction is as good as on the edge); vertices and edges their point,
    /// and so does the one face of an arrangement without edges (the whole sphere).
    pub fn witnesses(&self, tol: &Tolerance) -> Vec<Vec3> {
        match self.kind {
            CellKind::Face if self.reach > 0.0 => {
                let closest = tol.face_step();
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
    /// The DBG of the given arcs (any order, repeats allowed).
    fn of(arcs: impl Iterator<Item = (u32, u32)>) -> Dbg {
        let mut arcs: Vec<(u32, u32)> = arcs.collect();
        arcs.sort_unstable();
        arcs.dedup();
        Dbg { arcs }
    }

    /// This DBG with `more` arcs.
    fn with(self, more: impl Iterator<Item = (u32, u32)>) -> Dbg {
        Dbg::of(self.arcs.into_iter().chain(more))
    }

    /// Whether part `a` is blocked by part `b`.
    pub fn has(&self, a: u32, b: u32) -> bool {
        self.arcs.binary_search(&(a, b)).is_ok()
    }

    /// The arcs out of part `p` (the parts blocking it), a contiguous run.
    pub fn blockers_of(&self, p: u32) -> &[(u32, u32)] {
        let lo = self.arcs.partition_point(|a| a.0 < p);
        let hi = self.arcs.partition_point(|a| a.0 <= p);
        &self.arcs[lo..hi]
    }
}

/// Which piece pairs the arrangement is built from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pairs {
    /// Every pair of pieces of different parts: the full arrangement.
    All,
    /// Pairs in contact (or interfering) first; a distant pair joins only when it
    /// blocks a cell's direction in a way the included arcs do not already imply.
    Lazy,
}

pub struct Ndbg {
    pub part_count: usize,
    /// The assembly's pieces are approximate ([`Assembly::approximate`]).
    pub approximate: bool,
    pub tolerance: Tolerance,
    /// The regions the arrangement is built from (all of them for [`Pairs::All`]).
    pub regions: Vec<Region>,
    pub arrangement: Arrangement,
    pub index: ConeIndex,
    pub cells: Vec<Cell>,
    pub dbgs: Vec<Dbg>,
    /// Unordered part pairs in contact (some pair of pieces within the tolerance).
    pub contacts: Vec<(u32, u32)>,
    /// Arrangements built until no distant pair changed a cell (1 for all pairs).
    pub rounds: usize,
    distant: Distant,
}

impl Ndbg {
    /// The NDBG with lazily added distant pairs ([`Pairs::Lazy`]).
    pub fn build(assembly: &Assembly, tolerance: Tolerance) -> Result<Ndbg> {
        Ndbg::build_with(assembly, tolerance, Pairs::Lazy)
    }

    /// The NDBG over the arrangement of `pairs`. Both give every cell's exact DBG at
    /// its point, and so the same free sets: a direction anywhere in a lazy cell is
    /// no freer than the cell's point, whose DBG implies the same reachability as the
    /// included regions there (see the README's "Scale").
    pub fn build_with(assembly: &Assembly, tolerance: Tolerance, pairs: Pairs) -> Result<Ndbg> {
        let mut distant = Distant::new(assembly, tolerance);
        let (near, contacts_only) = match pairs {
            Pairs::All => (distant.all_pairs(), false),
            Pairs::Lazy => (distant.near_pairs(), true),
        };
        let (regions, contacts) = distant.include(assembly, &near, contacts_only)?;
        Ndbg::arrange(assembly, tolerance, distant, regions, contacts, 0)
    }

    /// Arrangements of `regions` until no distant pair gives an arc at a cell's point
    /// that the included arcs there do not imply.
    fn arrange(
        assembly: &Assembly,
        tolerance: Tolerance,
        mut distant: Distant,
        mut regions: Vec<Region>,
        contacts: Vec<PartPair>,
        mut rounds: usize,
    ) -> Result<Ndbg> {
        let n = assembly.parts.len() as u32;
        loop {
            rounds += 1;
            let cones: Vec<&Cone> = regions.iter().map(|r| &r.cone).collect();
            let unions: Vec<u32> = regions.iter().map(|r| r.blocked * n + r.blocker).collect();
            let index = ConeIndex::build(&cones, &tolerance);
            let space: &dyn DirectionSpace = if assembly.planar {
                &Circle(Vec3::Z)
            } else {
                &Sphere
            };
            let arrangement = space.arrange(&cones, &unions, &tolerance);
            let cells = walk(&arrangement, &regions, &index, &tolerance);
            // Per cell: its DBG, the arcs distant pairs give, the piece pairs needed.
            type Evaluated = (Cell, Dbg, Vec<PartPair>, Vec<(u32, u32)>);
            let evaluated: Vec<Evaluated> = cells
                .into_par_iter()
                .map(|(c, included)| {
                    let far = distant.blocking(c.point, c.side, |i, j| included.has(i, j));
                    // Distant arcs the included ones already imply change no free set.
                    let mut reach = Reach::of(&included.arcs, n as usize);
                    let needed: Vec<(u32, u32)> = far
                        .iter()
                        .filter(|f| !reach.reaches(f.0, f.1))
                        .flat_map(|&arc| distant.pairs_giving(c.point, c.side, arc))
                        .collect();
                    let dbg = included.with(far.iter().copied());
                    (c, dbg, far, needed)
                })
                .collect();
            let mut needed: Vec<(u32, u32)> =
                evaluated.iter().flat_map(|e| e.3.iter().copied()).collect();
            needed.sort_unstable();
            needed.dedup();
            if !needed.is_empty() {
                regions.extend(distant.include(assembly, &needed, false)?.0);
                continue;
            }
            let mut distinct: HashMap<Dbg, u32> = HashMap::new();
            let mut dbgs = Vec::new();
            let cells = evaluated
                .into_iter()
                .map(|(cell, g, far, _)| {
                    let dbg = *distinct.entry(g.clone()).or_insert_with(|| {
                        dbgs.push(g);
                        dbgs.len() as u32 - 1
                    });
                    Cell {
                        dbg,
                        distant: far,
                        ..cell
                    }
                })
                .collect();
            return Ok(Ndbg {
                part_count: assembly.parts.len(),
                approximate: assembly.approximate,
                tolerance,
                regions,
                arrangement,
                index,
                cells,
                dbgs,
                contacts,
                rounds,
                distant,
            });
        }
    }

    /// Answers `query`, which also names the subassemblies its answer relies on, and
    /// refines the NDBG for them ([`Ndbg::refine_for`]) until they need nothing more:
    /// then the answer holds for those subassemblies as the full arrangement's would.
    pub fn settle<T>(
        mut self,
        assembly: &Assembly,
        mut query: impl FnMut(&Ndbg) -> Result<(T, Vec<Vec<u32>>)>,
    ) -> Result<(T, Ndbg)> {
        loop {
            let (answer, sets) = query(&self)?;
            let (refined, changed) = self.refine_for(assembly, &sets)?;
            self = refined;
            if !changed {
                return Ok((answer, self));
            }
        }
    }

    /// Makes every cell's DBG restricted to each of `sets` hold across the cell. The
    /// lazy arrangement only guarantees that for the whole assembly: a distant arc
    /// implied at a cell's point through a part outside a set may not hold elsewhere
    /// in the cell. Such arcs bring their pairs in; says whether any did.
    pub fn refine_for(self, assembly: &Assembly, sets: &[Vec<u32>]) -> Result<(Ndbg, bool)> {
        let n = self.part_count;
        let words = n.div_ceil(64);
        let bits = |parts: &mut dyn Iterator<Item = u32>| {
            let mut m = vec![0u64; words];
            for p in parts {
                m[p as usize / 64] |= 1 << (p % 64);
            }
            m
        };
        // Per cell with distant arcs, the arcs its included regions give (they hold
        // across the cell), as a bit row of blockers per part.
        let included: Vec<Option<Vec<u64>>> = self
            .cells
            .par_iter()
            .map(|c| {
                if c.distant.is_empty() {
                    return None;
                }
                let mut rows = vec![0u64; n * words];
                for &(a, b) in &self.dbgs[c.dbg as usize].arcs {
                    if c.distant.binary_search(&(a, b)).is_err() {
                        rows[a as usize * words + b as usize / 64] |= 1 << (b % 64);
                    }
                }
                Some(rows)
            })
            .collect();
        // (cell, arc) with an arc not implied within some set.
        let open: BTreeSet<(usize, (u32, u32))> = sets
            .par_iter()
            .filter(|s| s.len() > 1)
            .flat_map_iter(|set| {
                let mask = bits(&mut set.iter().copied());
                let inside = |p: u32| mask[p as usize / 64] & 1 << (p % 64) != 0;
                let mut open = Vec::new();
                for (k, (c, rows)) in self.cells.iter().zip(&included).enumerate() {
                    let Some(rows) = rows else { continue };
                    // Per searched part, what it reaches through the set's parts only.
                    let mut reached: HashMap<u32, Vec<u64>> = HashMap::new();
                    for &(a, b) in c.distant.iter().filter(|f| inside(f.0) && inside(f.1)) {
                        let seen = reached.entry(a).or_insert_with(|| {
                            let mut seen = bits(&mut std::iter::once(a));
                            let mut todo = vec![a];
                            while let Some(x) = todo.pop() {
                                for i in 0..words {
                                    let row = rows[x as usize * words + i];
                                    let mut new = row & mask[i] & !seen[i];
                                    seen[i] |= new;
                                    while new != 0 {
                                        todo.push((i * 64) as u32 + new.trailing_zeros());
                                        new &= new - 1;
                                    }
                                }
                            }
                            seen
                        });
                        if seen[b as usize / 64] & 1 << (b % 64) == 0 {
                            open.push((k, (a, b)));
                        }
                    }
                }
                open
            })
            .collect();
        let needed: BTreeSet<(u32, u32)> = open
            .into_iter()
            .flat_map(|(k, arc)| {
                let c = &self.cells[k];
                self.distant.pairs_giving(c.point, c.side, arc)
            })
            .collect();
        if needed.is_empty() {
            return Ok((self, false));
        }
        let needed: Vec<(u32, u32)> = needed.into_iter().collect();
        let Ndbg {
            tolerance,
            mut regions,
            mut distant,
            contacts,
            rounds,
            ..
        } = self;
        regions.extend(distant.include(assembly, &needed, false)?.0);
        let refined = Ndbg::arrange(assembly, tolerance, distant, regions, contacts, rounds)?;
        Ok((refined, true))
    }

    /// The exact DBG at an arbitrary direction: the included regions, then the
    /// distant pairs whose swept bounds meet.
    pub fn dbg_at(&self, d: Vec3) -> Dbg {
        self.dbg_beside(d, Vec3::ZERO)
    }

    /// The exact DBG beside `d` towards `side` (facets through `d` decided by the side):
    /// what a face cell reached from an edge at `d` has, evaluated from scratch.
    pub fn dbg_beside(&self, d: Vec3, side: Vec3) -> Dbg {
        let included = included_at(&self.regions, &self.index, self.tolerance.angle(), d, side);
        let far = self.distant.blocking(d, side, |i, j| included.has(i, j));
        included.with(far.into_iter())
    }

    /// Whether some part of `moving` is blocked by some part of `staying` along `d`,
    /// exactly (every piece pair, included or distant).
    pub fn blocks(&self, d: Vec3, moving: &[bool], staying: &[bool]) -> bool {
        let angle = self.tolerance.angle();
        self.index.near(d).iter().any(|&k| {
            let r = &self.regions[k as usize];
            moving[r.blocked as usize] && staying[r.blocker as usize] && r.cone.contains(d, angle)
        }) || self.distant.blocks(d, moving, staying)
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

    /// How far `d` is from the nearest cone boundary, the arrangement's or a distant
    /// pair's: a lower bound on the angle to it, so where it exceeds the tolerance,
    /// `d` is off every boundary and blocking there does not hinge on the tolerance.
    pub fn boundary_distance(&self, d: Vec3) -> f64 {
        self.regions
            .iter()
            .map(|r| r.cone.boundary_distance(d))
            .fold(self.distant.boundary_distance(d), f64::min)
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

/// The DBG of the included regions at `p` (beside it towards `side`, for a face;
/// `side` zero otherwise), from every region near it.
fn included_at(regions: &[Region], index: &ConeIndex, angle: f64, p: Vec3, side: Vec3) -> Dbg {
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
                r.cone.normals.iter().any(|m| m.dot(p).abs() <= near) && r.cone.touches(p, near)
            })
            .map(|r| (r.blocked, r.blocker))
            .collect();
        arcs.sort_unstable();
        arcs.dedup();
        arcs
    };
    // `dbg` with the arcs of `arcs` re-decided beside `p` towards `side`.
    let redecide = |dbg: &Dbg, arcs: &[PartPair], p: Vec3, side: Vec3| {
        let mut out = dbg.arcs.clone();
        for arc in arcs {
            match (out.binary_search(arc), blocks(arc, p, side)) {
                (Err(at), true) => out.insert(at, *arc),
                (Ok(at), false) => {
                    out.remove(at);
                }
                _ => {}
            }
        }
        Dbg { arcs: out }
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

/// Reachability over sorted arcs, by one search from each asked part.
struct Reach<'a> {
    arcs: &'a [(u32, u32)],
    n: usize,
    /// The parts each searched part reaches.
    from: HashMap<u32, Vec<bool>>,
}

impl<'a> Reach<'a> {
    fn of(arcs: &'a [(u32, u32)], n: usize) -> Reach<'a> {
        debug_assert!(arcs.is_sorted());
        Reach {
            arcs,
            n,
            from: HashMap::new(),
        }
    }

    fn reaches(&mut self, from: u32, to: u32) -> bool {
        let (arcs, n) = (self.arcs, self.n);
        self.from.entry(from).or_insert_with(|| {
            let mut seen = vec![false; n];
            let mut stack = vec![from];
            while let Some(x) = stack.pop() {
                let lo = arcs.partition_point(|a| a.0 < x);
                for &(_, y) in arcs[lo..].iter().take_while(|a| a.0 == x) {
                    if !std::mem::replace(&mut seen[y as usize], true) {
                        stack.push(y);
                    }
                }
            }
            seen
        })[to as usize]
    }
}

/// A piece, for pairs: its part, bounding sphere and parry shape.
struct PieceRef {
    part: u32,
    piece: crate::geom::ConvexPiece,
    shape: Option<parry3d_f64::shape::ConvexPolyhedron>,
    centre: Vec3,
    radius: f64,
}

/// The pieces of an assembly and which of their pairs have regions in the
/// arrangement; for the others, the blocking tests along a direction, culled by
/// bounding spheres, with each pair's cone computed once when first met.
struct Distant {
    pieces: Vec<PieceRef>,
    included: FastSet<(u32, u32)>,
    cones: ConeCache,
    tolerance: Tolerance,
}

impl Distant {
    fn new(assembly: &Assembly, tolerance: Tolerance) -> Distant {
        let pieces = assembly
            .parts
            .iter()
            .enumerate()
            .flat_map(|(i, p)| p.pieces.iter().map(move |c| (i as u32, c)))
            .collect::<Vec<_>>()
            .into_par_iter()
            .map(|(part, piece)| {
                let (lo, hi) = piece.bounds();
                PieceRef {
                    part,
                    shape: piece.parry(),
                    piece: piece.clone(),
                    centre: (lo + hi) / 2.0,
                    radius: (hi - lo).length() / 2.0,
                }
            })
            .collect();
        Distant {
            pieces,
            included: FastSet::default(),
            cones: Default::default(),
            tolerance,
        }
    }

    /// Every pair of pieces of different parts.
    fn all_pairs(&self) -> Vec<(u32, u32)> {
        let n = self.pieces.len() as u32;
        (0..n)
            .flat_map(|a| (a + 1..n).map(move |b| (a, b)))
            .filter(|&(a, b)| self.pieces[a as usize].part != self.pieces[b as usize].part)
            .collect()
    }

    /// The pairs of pieces of different parts whose bounding boxes come within the
    /// tolerance: all that can touch or interfere (sweep and prune along x).
    fn near_pairs(&self) -> Vec<(u32, u32)> {
        let tol = self.tolerance.contact();
        let boxes: Vec<(Vec3, Vec3)> = self.pieces.iter().map(|p| p.piece.bounds()).collect();
        let mut order: Vec<u32> = (0..self.pieces.len() as u32).collect();
        order.sort_by(|&a, &b| boxes[a as usize].0.x.total_cmp(&boxes[b as usize].0.x));
        let mut pairs = Vec::new();
        for (k, &a) in order.iter().enumerate() {
            let (la, ha) = boxes[a as usize];
            for &b in &order[k + 1..] {
                let (lb, hb) = boxes[b as usize];
                if lb.x > ha.x + tol {
                    break;
                }
                let apart = (lb - ha).max(la - hb);
                if apart.y <= tol
                    && apart.z <= tol
                    && self.pieces[a as usize].part != self.pieces[b as usize].part
                {
                    pairs.push((a.min(b), a.max(b)));
                }
            }
        }
        pairs.sort_unstable();
        pairs
    }

    /// The regions of `pairs` (both ways, equal cones of a part pair once; only the
    /// touching ones if `contacts_only`, which keeps the set independent of how
    /// the boxes lie), marking them included, and the part pairs in contact.
    /// Interpenetration deeper than the tolerance is an error.
    fn include(
        &mut self,
        assembly: &Assembly,
        pairs: &[(u32, u32)],
        contacts_only: bool,
    ) -> Result<(Vec<Region>, Vec<PartPair>)> {
        let tol = self.tolerance.contact();
        let mut found: Vec<Result<Option<(PartPair, Cone, bool)>>> = pairs
            .par_iter()
            .map(|&(a, b)| {
                let (pa, pb) = (&self.pieces[a as usize], &self.pieces[b as usize]);
                let name = |p: &PieceRef| &assembly.parts[p.part as usize].name;
                let separation = self.separation(a, b);
                let touching = matches!(separation, Separation::Near);
                if contacts_only && !touching {
                    return Ok(None);
                }
                match blocking_cone_apart(&pa.piece, &pb.piece, &self.tolerance, separation) {
                    Some(PairRelation::Blocks(cone)) => {
                        Ok(Some(((pa.part, pb.part), cone, touching)))
                    }
                    Some(PairRelation::Overlap { depth }) => {
                        let t = &self.tolerance;
                        let shallow = depth <= t.suggestable_overlap()
                            && depth <= 0.1 * pa.radius.min(pb.radius);
                        Err(Error::Overlap {
                            a: name(pa).clone(),
                            b: name(pb).clone(),
                            depth: t.to_user(depth),
                            tolerance: t.to_user(tol),
                            suggested: shallow.then(|| t.accepting(depth)),
                            interference: t.accepting(depth),
                        })
                    }
                    None => Err(Error::part(
                        name(pa),
                        format!("degenerate piece pair with part '{}'", name(pb)),
                    )),
                }
            })
            .collect();
        // Of several overlaps, the deepest: the tolerance it suggests accepts them all.
        let deepest = found
            .iter()
            .enumerate()
            .filter_map(|(k, f)| match f {
                Err(Error::Overlap { depth, .. }) => Some((k, *depth)),
                _ => None,
            })
            .max_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((k, _)) = deepest {
            return Err(found.swap_remove(k).expect_err("an overlap"));
        }
        let mut by_parts: HashMap<PartPair, Vec<Cone>> = HashMap::new();
        let mut contacts = HashSet::new();
        for (&pair, f) in pairs.iter().zip(found) {
            let Some(((i, j), cone, touching)) = f? else {
                continue;
            };
            if touching {
                contacts.insert((i.min(j), i.max(j)));
            }
            self.included.insert(pair);
            // Equal cones of one part pair (gridded pieces) block the same directions.
            let cones = by_parts.entry((i, j)).or_default();
            if !cones.iter().any(|c| c.same_as(&cone)) {
                cones.push(cone);
            }
        }
        let mut keys: Vec<PartPair> = by_parts.keys().copied().collect();
        keys.sort_unstable();
        let mut regions = Vec::new();
        for (i, j) in keys {
            for cone in by_parts.remove(&(i, j)).into_iter().flatten() {
                regions.push(Region {
                    blocked: j,
                    blocker: i,
                    cone: cone.reversed(),
                });
                regions.push(Region {
                    blocked: i,
                    blocker: j,
                    cone,
                });
            }
        }
        let mut contacts: Vec<PartPair> = contacts.into_iter().collect();
        contacts.sort_unstable();
        Ok((regions, contacts))
    }

    /// The arcs `(moving part, staying part)` that pairs outside the arrangement give
    /// at `d` (beside it towards `side`, for a face), except for part pairs `skip`
    /// says are known.
    fn blocking(&self, d: Vec3, side: Vec3, skip: impl Fn(u32, u32) -> bool) -> Vec<PartPair> {
        let mut found: FastSet<PartPair> = FastSet::default();
        self.ahead_along(d, |m, s| {
            let parts = (self.pieces[m as usize].part, self.pieces[s as usize].part);
            if !skip(parts.0, parts.1)
                && !found.contains(&parts)
                && self.blocks_beside(m, s, d, side)
            {
                found.insert(parts);
            }
        });
        let mut found: Vec<PartPair> = found.into_iter().collect();
        found.sort_unstable();
        found
    }

    /// Every piece pair that gives `arc` at `d`: what an unimplied arc brings into the
    /// arrangement (all of them, so the choice does not depend on the pose).
    fn pairs_giving(&self, d: Vec3, side: Vec3, arc: PartPair) -> Vec<(u32, u32)> {
        let mut pairs = Vec::new();
        self.ahead_along(d, |m, s| {
            let parts = (self.pieces[m as usize].part, self.pieces[s as usize].part);
            if parts == arc && self.blocks_beside(m, s, d, side) {
                pairs.push((m.min(s), m.max(s)));
            }
        });
        pairs
    }

    fn blocks_beside(&self, m: u32, s: u32, d: Vec3, side: Vec3) -> bool {
        self.cone(m, s)
            .is_some_and(|c| c.contains_beside(d, side, self.tolerance.angle()))
    }

    /// [`Cone::boundary_distance`] over the distant pairs that come near along `d`
    /// (infinite when none does).
    fn boundary_distance(&self, d: Vec3) -> f64 {
        let mut least = f64::INFINITY;
        self.ahead_along(d, |m, s| {
            if let Some(c) = self.cone(m, s) {
                least = least.min(c.boundary_distance(d));
            }
        });
        least
    }

    /// Calls `visit(moving, staying)` for every distant pair of pieces of different
    /// parts where the staying piece's bounding sphere meets the moving one's swept
    /// along `d` (sweep and prune on the circles they project to across `d`).
    fn ahead_along(&self, d: Vec3, mut visit: impl FnMut(u32, u32)) {
        let tol = self.tolerance.contact();
        let (u, w) = crate::sphere::basis(d);
        let mut order: Vec<(f64, f64, f64, u32)> = self
            .pieces
            .iter()
            .enumerate()
            .map(|(k, p)| (p.centre.dot(u), p.centre.dot(w), p.centre.dot(d), k as u32))
            .collect();
        let radius = |k: u32| self.pieces[k as usize].radius + tol;
        order.sort_by(|x, y| (x.0 - radius(x.3)).total_cmp(&(y.0 - radius(y.3))));
        for (k, &(ua, wa, ta, a)) in order.iter().enumerate() {
            let ra = radius(a);
            for &(ub, wb, tb, b) in &order[k + 1..] {
                let rb = radius(b);
                if ub - rb > ua + ra {
                    break;
                }
                if self.pieces[a as usize].part == self.pieces[b as usize].part
                    || (ua - ub).powi(2) + (wa - wb).powi(2) > (ra + rb).powi(2)
                    || self.included.contains(&(a.min(b), a.max(b)))
                {
                    continue;
                }
                // Moving m meets staying s only if s reaches ahead of m's back.
                if tb + rb > ta - ra {
                    visit(a, b);
                }
                if ta + ra > tb - rb {
                    visit(b, a);
                }
            }
        }
    }

    /// How piece `a` (moving) and piece `b` lie, by parry's distance between them.
    fn separation(&self, a: u32, b: u32) -> Separation {
        let (pa, pb) = (&self.pieces[a as usize], &self.pieces[b as usize]);
        match (&pa.shape, &pb.shape) {
            (Some(sa), Some(sb)) => separation(sa, sb, &self.tolerance),
            _ => separation_by_axes(&pa.piece, &pb.piece, &self.tolerance),
        }
    }

    /// Whether a distant pair blocks a piece of a `moving` part by one of a `staying`
    /// part along `d`: each moving piece against the staying pieces its swept
    /// bounding sphere meets.
    fn blocks(&self, d: Vec3, moving: &[bool], staying: &[bool]) -> bool {
        let angle = self.tolerance.angle();
        let indices = |mask: &[bool]| -> Vec<u32> {
            (0..self.pieces.len() as u32)
                .filter(|&k| mask[self.pieces[k as usize].part as usize])
                .collect()
        };
        let (movers, stayers) = (indices(moving), indices(staying));
        movers.par_iter().any(|&m| {
            let pm = &self.pieces[m as usize];
            stayers.iter().any(|&s| {
                let ps = &self.pieces[s as usize];
                let offset = ps.centre - pm.centre;
                let along = offset.dot(d);
                let reach = pm.radius + ps.radius + self.tolerance.contact_reach();
                along > -reach
                    && (offset - d * along).length() < reach
                    && !self.included.contains(&(m.min(s), m.max(s)))
                    && self.cone(m, s).is_some_and(|c| c.contains(d, angle))
            })
        })
    }

    /// The cone of piece `m` moving against piece `s`, computed once.
    fn cone(&self, m: u32, s: u32) -> Option<Arc<Cone>> {
        let shard = self.cones.shard(m, s);
        if let Some(c) = shard.read().expect("cone cache").get(&(m, s)) {
            return c.clone();
        }
        let (pm, ps) = (&self.pieces[m as usize], &self.pieces[s as usize]);
        let cone =
            match blocking_cone_apart(&pm.piece, &ps.piece, &self.tolerance, self.separation(m, s))
            {
                Some(PairRelation::Blocks(c)) => Some(Arc::new(c)),
                _ => None,
            };
        shard
            .write()
            .expect("cone cache")
            .insert((m, s), cone.clone());
        cone
    }
}

/// Cones of distant piece pairs, computed on first use from any thread: sharded so
/// that threads rarely share a lock, with a fast hash (lookups dominate the sweeps).
struct ConeCache {
    shards: Vec<RwLock<ConeMap>>,
}

type ConeMap = FastMap<(u32, u32), Option<Arc<Cone>>>;

impl Default for ConeCache {
    fn default() -> Self {
        ConeCache {
            shards: (0..64).map(|_| RwLock::default()).collect(),
        }
    }
}

impl ConeCache {
    fn shard(&self, m: u32, s: u32) -> &RwLock<ConeMap> {
        let k = (m.wrapping_mul(0x9E37_79B9) ^ s) as usize % self.shards.len();
        &self.shards[k]
    }
}
