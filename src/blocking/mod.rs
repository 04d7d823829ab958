//! The non-directional blocking graph: the directional blocking graph (DBG) of every
//! cell (vertex, edge, face) of the arrangement of all blocking cones.
//!
//! Arc `i → j` of a DBG means part `i` translated along the cell's direction collides
//! with part `j`. Blocked sets are open, so a vertex's DBG has the fewest arcs of the
//! cells around it; an edge's DBG is taken at its midpoint, and each face's from the
//! edge beside it by the crossing rule (facets through the edge decided by the side).
//! Cells with equal DBGs share one [`Dbg`].

mod dbg;
mod distant;
mod motion;
mod progress;
mod refine;
mod twist;
mod walk;

pub use dbg::{Cell, CellKind, Dbg, Region, Site};
pub use motion::{Local, Motion, Translation};
pub use progress::{progress, Progress};
pub use twist::{Touching, TwistCell, TwistCircle};
pub use walk::{walk, Known, Sampled};

use crate::error::Result;
use crate::geom::{Cone, FastMap, Vec3};
use crate::graph;
use crate::model::{Assembly, Frame, PartId, PartSet, Tolerance};
use crate::sphere::{cube_order, Arrangement, Circle, ConeIndex, DirectionSpace, Sphere};
use distant::Distant;
use rayon::prelude::*;
use std::sync::Arc;
use walk::included_at;

/// Two part indices.
type PartPair = (PartId, PartId);

/// A site with its exact DBG (the included regions' and the distant pairs'), the arcs
/// the distant pairs give, those of them the included arcs do not imply, and the
/// piece pairs the arrangement needs for them (with their arcs).
struct Evaluated {
    sampled: Sampled,
    dbg: Dbg,
    far: Vec<PartPair>,
    open: Vec<PartPair>,
    needed: Vec<(PartPair, (u32, u32))>,
}

impl Evaluated {
    /// Every site of `sampled` evaluated; the distant pairs are asked once per point
    /// for all the sites there (an edge's midpoint and the faces beside it), and
    /// about nearby points together ([`distant::BATCH`] at a time).
    fn all(sampled: Vec<Sampled>, distant: &Distant, parts: usize) -> Vec<Evaluated> {
        let mut at_point: FastMap<[u64; 3], usize> = FastMap::default();
        let mut points: Vec<Vec<usize>> = Vec::new();
        for (k, s) in sampled.iter().enumerate() {
            let key = s.site.point.to_array().map(f64::to_bits);
            let next = points.len();
            let p = *at_point.entry(key).or_insert(next);
            if p == next {
                points.push(Vec::new());
            }
            points[p].push(k);
        }
        progress::sites_asked(sampled.len());
        // Nearby points asked together: one descent carries them all.
        let point = |ks: &Vec<usize>| sampled[ks[0]].site.point;
        points.sort_by_cached_key(|ks| cube_order(point(ks)));
        let mut far: Vec<Vec<PartPair>> = vec![Vec::new(); sampled.len()];
        let found: Vec<Vec<Vec<PartPair>>> = points
            .par_chunks(distant::BATCH)
            .flat_map_iter(|batch| {
                let asked: Vec<(Vec3, Vec<(Vec3, &Dbg)>)> = batch
                    .iter()
                    .map(|ks| {
                        let sites = ks.iter().map(|&k| (sampled[k].site.side, &sampled[k].dbg));
                        (point(ks), sites.collect())
                    })
                    .collect();
                distant.blocking_at(&asked)
            })
            .collect();
        for (ks, arcs) in points.iter().zip(found) {
            for (&k, a) in ks.iter().zip(arcs) {
                far[k] = a;
            }
        }
        // Distant arcs the included ones already imply change no free set: the reach
        // of each distinct included DBG, once for all the sites that have it.
        let mut sharing: FastMap<&Dbg, Vec<usize>> = FastMap::default();
        for (k, s) in sampled.iter().enumerate() {
            if !far[k].is_empty() {
                sharing.entry(&s.dbg).or_default().push(k);
            }
        }
        let sharing: Vec<(&Dbg, Vec<usize>)> = sharing.into_iter().collect();
        let unimplied: Vec<(usize, Vec<PartPair>)> = sharing
            .par_iter()
            .flat_map_iter(|(included, ks)| {
                let mut reach = graph::Reach::of(parts, included.arcs());
                let far = &far;
                ks.iter().map(move |&k| {
                    let open = far[k].iter().filter(|f| !reach.reaches(f.0, f.1));
                    (k, open.copied().collect())
                })
            })
            .collect();
        let mut open: Vec<Vec<PartPair>> = vec![Vec::new(); sampled.len()];
        for (k, arcs) in unimplied {
            open[k] = arcs;
        }
        let mut evaluated: Vec<Evaluated> = sampled
            .into_par_iter()
            .zip(far)
            .zip(open)
            .map(|((s, far), open)| Evaluated::of(s, far, open))
            .collect();
        Evaluated::bring_in(&mut evaluated, distant);
        evaluated
    }

    /// The piece pairs for the open arcs, asked for at the vertices first, then at
    /// the edges, then at the faces, each site only for the arcs that no pair
    /// brought in at an earlier kind gives there. Such a pair is in the next round's
    /// arrangement, with the arc there, so the site's arc is then included; and a
    /// pair a vertex brings in mostly gives its arc along the edges and faces about
    /// it, where each site would otherwise look for the deepest pair again (Misc_vesken:
    /// 113,010 descents to find 72 pairs).
    fn bring_in(evaluated: &mut [Evaluated], distant: &Distant) {
        let mut chosen: FastMap<PartPair, Vec<(u32, u32)>> = FastMap::default();
        for kind in [CellKind::Vertex, CellKind::Edge, CellKind::Face] {
            evaluated
                .par_iter_mut()
                .filter(|e| e.sampled.kind == kind)
                .for_each(|e| {
                    let (p, side) = (e.sampled.site.point, e.sampled.site.side);
                    let given = |&(i, j): &PartPair| {
                        chosen.get(&(i, j)).is_some_and(|pairs| {
                            pairs.iter().any(|&q| distant.gives(q, i, p, side))
                        })
                    };
                    let open: Vec<PartPair> =
                        e.open.iter().filter(|a| !given(a)).copied().collect();
                    e.needed = distant.pairs_giving(p, side, &open);
                    progress::site_done();
                });
            for e in evaluated.iter().filter(|e| e.sampled.kind == kind) {
                for &(arc, pair) in &e.needed {
                    chosen.entry(arc).or_default().push(pair);
                }
            }
        }
    }

    /// The site `sampled` where the distant pairs give the arcs `far`, of which the
    /// included ones do not imply `open`.
    fn of(sampled: Sampled, far: Vec<PartPair>, open: Vec<PartPair>) -> Evaluated {
        let dbg = sampled.dbg.clone().with(far.iter().copied());
        Evaluated {
            sampled,
            dbg,
            far,
            open,
            needed: Vec::new(),
        }
    }
}

/// The cells of the evaluated sites: a cell's sites with equal DBGs and distant arcs
/// are one cell (a face's boundary edges usually all; where rounding or a distant pair
/// makes them differ, each kind of site its own cell), numbered in the order of their
/// first sites, with the distinct DBGs in the order they first appear.
fn cells_of(evaluated: Vec<Evaluated>) -> (Vec<Cell>, Vec<Dbg>) {
    let mut distinct: FastMap<Dbg, u32> = FastMap::default();
    let mut dbgs = Vec::new();
    let mut cells: Vec<Cell> = Vec::new();
    let mut grouped: FastMap<(CellKind, u32, u32, Vec<PartPair>), usize> = FastMap::default();
    for e in evaluated {
        let next = dbgs.len() as u32;
        let dbg = *distinct.entry(e.dbg).or_insert_with_key(|g| {
            dbgs.push(g.clone());
            next
        });
        let key = (e.sampled.kind, e.sampled.cell, dbg, e.far);
        match grouped.get(&key) {
            Some(&k) => cells[k].add_site(e.sampled.site),
            None => {
                cells.push(Cell::new(
                    e.sampled.kind,
                    e.sampled.site,
                    dbg,
                    key.3.clone(),
                ));
                grouped.insert(key, cells.len() - 1);
            }
        }
    }
    (cells, dbgs)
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
    part_count: usize,
    /// The assembly's pieces are approximate ([`Assembly::approximate`]).
    approximate: bool,
    tolerance: Tolerance,
    /// Where the assembly's model coordinates come from (for points users read).
    frame: Frame,
    /// The regions the arrangement is built from (all of them for [`Pairs::All`]).
    regions: Vec<Region>,
    /// Per part, the regions in which it is the blocked one.
    by_blocked: Vec<Vec<u32>>,
    arrangement: Arrangement,
    index: ConeIndex,
    cells: Vec<Cell>,
    dbgs: Vec<Dbg>,
    /// Unordered part pairs in contact (some pair of pieces within the tolerance).
    contacts: Vec<(u32, u32)>,
    /// Arrangements built until no distant pair changed a cell (1 for all pairs).
    rounds: usize,
    distant: Distant,
}

impl Ndbg {
    pub fn part_count(&self) -> usize {
        self.part_count
    }

    /// The assembly's pieces are approximate ([`Assembly::approximate`]).
    pub fn approximate(&self) -> bool {
        self.approximate
    }

    pub fn tolerance(&self) -> &Tolerance {
        &self.tolerance
    }

    /// Where the assembly's model coordinates come from.
    pub fn frame(&self) -> &Frame {
        &self.frame
    }

    /// The regions the arrangement is built from (all of them for [`Pairs::All`]).
    pub fn regions(&self) -> &[Region] {
        &self.regions
    }

    pub fn arrangement(&self) -> &Arrangement {
        &self.arrangement
    }

    pub fn cone_index(&self) -> &ConeIndex {
        &self.index
    }

    /// Every cell (vertices, edges, faces), each with its DBG's index in [`Ndbg::dbgs`].
    pub fn cells(&self) -> &[Cell] {
        &self.cells
    }

    /// The distinct DBGs of the cells.
    pub fn dbgs(&self) -> &[Dbg] {
        &self.dbgs
    }

    /// Unordered part pairs in contact (some pair of pieces within the tolerance).
    pub fn contacts(&self) -> &[(PartId, PartId)] {
        &self.contacts
    }

    /// Arrangements built until no distant pair changed a cell (1 for all pairs).
    pub fn rounds(&self) -> usize {
        self.rounds
    }

    /// The NDBG with lazily added distant pairs ([`Pairs::Lazy`]).
    pub fn build(assembly: &Assembly, tolerance: Tolerance) -> Result<Ndbg> {
        Ndbg::build_with(assembly, tolerance, Pairs::Lazy, Arc::new(Translation))
    }

    /// The NDBG over the arrangement of `pairs`. Both give every cell's exact DBG at
    /// its point, and so the same free sets: a direction anywhere in a lazy cell is
    /// no freer than the cell's point, whose DBG implies the same reachability as the
    /// included regions there (see the README's "Scale").
    /// The NDBG for `motion` ([`Translation`] for [`Ndbg::build`]).
    pub fn build_with(
        assembly: &Assembly,
        tolerance: Tolerance,
        pairs: Pairs,
        motion: Arc<dyn Motion>,
    ) -> Result<Ndbg> {
        let mut distant = Distant::new(assembly, tolerance, motion.clone());
        let (near, contacts_only) = match pairs {
            Pairs::All => (distant.all_pairs(), false),
            Pairs::Lazy => (distant.near_pairs(), true),
        };
        let (mut regions, contacts) = distant.include(assembly, &near, contacts_only)?;
        regions.extend(motion.part_regions(assembly, &tolerance));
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
        let mut earlier: Option<Arrangement> = None;
        let mut known = Known::default();
        loop {
            rounds += 1;
            let cones: Vec<&Cone> = regions.iter().map(|r| &r.cone).collect();
            let unions: Vec<u32> = regions.iter().map(|r| r.blocked * n + r.blocker).collect();
            let index = ConeIndex::build(&cones, tolerance.box_margin(), tolerance.near_boundary());
            let space: &dyn DirectionSpace = if assembly.planar {
                &Circle(Vec3::Z)
            } else {
                &Sphere
            };
            let arrangement = space.arrange(&cones, &unions, &tolerance, earlier.as_ref());
            let sampled = walk(&arrangement, &regions, &index, &tolerance, &known);
            let evaluated = Evaluated::all(sampled, &distant, n as usize);
            let mut needed: Vec<PartPair> = evaluated
                .iter()
                .flat_map(|e| e.needed.iter().map(|n| n.1))
                .collect();
            needed.sort_unstable();
            needed.dedup();
            if !needed.is_empty() {
                known = Known::of(evaluated.iter().map(|e| &e.sampled), regions.len());
                regions.extend(distant.include(assembly, &needed, false)?.0);
                earlier = Some(arrangement);
                continue;
            }
            let (cells, dbgs) = cells_of(evaluated);
            let mut by_blocked = vec![Vec::new(); n as usize];
            for (k, r) in regions.iter().enumerate() {
                by_blocked[r.blocked as usize].push(k as u32);
            }
            return Ok(Ndbg {
                part_count: assembly.parts.len(),
                approximate: assembly.approximate(),
                tolerance,
                frame: assembly.frame,
                regions,
                by_blocked,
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
        mut query: impl FnMut(&Ndbg) -> Result<(T, Vec<PartSet>)>,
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

    /// The exact DBG at an arbitrary direction: the included regions, then the
    /// distant pairs whose swept bounds meet.
    pub fn dbg_at(&self, d: Vec3) -> Dbg {
        self.dbg_beside(d, Vec3::ZERO)
    }

    /// The exact DBG beside `d` towards `side` (facets through `d` decided by the side):
    /// what a face cell reached from an edge at `d` has, evaluated from scratch.
    pub fn dbg_beside(&self, d: Vec3, side: Vec3) -> Dbg {
        let included = included_at(&self.regions, &self.index, self.tolerance.angle(), d, side);
        let far = self
            .distant
            .blocking(&[(d, &[side])], |_, _, i, j| included.has(i, j));
        included.with(far.into_iter().flatten().flatten())
    }

    /// Whether some part of `moving` is blocked by some part of `staying` along `d`,
    /// exactly (every piece pair, included or distant).
    pub fn blocks(&self, d: Vec3, moving: &PartSet, staying: &PartSet) -> bool {
        let angle = self.tolerance.angle();
        let blocks = |k: &u32| {
            let r = &self.regions[*k as usize];
            moving.contains(r.blocked) && staying.contains(r.blocker) && r.cone.contains(d, angle)
        };
        // The regions near `d`, or those of the moving parts where they are fewer (a
        // part or a few leaving a large assembly).
        let near = self.index.near(d);
        let mine = moving.iter().map(|p| self.by_blocked[p as usize].len());
        let included = if mine.sum::<usize>() < near.len() {
            moving
                .iter()
                .any(|p| self.by_blocked[p as usize].iter().any(blocks))
        } else {
            near.iter().any(blocks)
        };
        included || self.distant.blocks(d, moving, staying)
    }

    /// How far `d` is from blocking `moving` against `staying` (positive: free with
    /// that angular margin; the smallest margin over the relevant cones).
    pub fn clearance(&self, d: Vec3, moving: &PartSet, staying: &PartSet) -> f64 {
        moving
            .iter()
            .flat_map(|p| &self.by_blocked[p as usize])
            .map(|&k| &self.regions[k as usize])
            .filter(|r| staying.contains(r.blocker))
            .map(|r| r.cone.clearance(d))
            .fold(f64::INFINITY, f64::min)
    }

    /// How far `d` is from the nearest cone boundary, the arrangement's or a distant
    /// pair's: a lower bound on the angle to it, so where it exceeds the tolerance,
    /// `d` is off every boundary and blocking there does not hinge on the tolerance.
    pub fn boundary_distance(&self, d: Vec3) -> f64 {
        let included = self
            .regions
            .iter()
            .map(|r| r.cone.boundary_distance(d))
            .fold(f64::INFINITY, f64::min);
        self.distant.boundary_distance(d, included)
    }

    pub fn counts(&self) -> CellCounts {
        CellCounts {
            vertices: self.arrangement.vertices().len(),
            edges: self.arrangement.edges().len(),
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
