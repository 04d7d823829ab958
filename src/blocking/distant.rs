//! The broad phase for piece pairs outside the arrangement: parts whose projections
//! across a direction overlap, then, per such pair, their hierarchies of groups of
//! pieces descended where the cone of two groups' hulls comes near the direction;
//! each cone computed once when first met.

use super::dbg::{site_key, SiteKey};
use super::{Dbg, Motion, PartPair, Region};
use crate::error::{Error, Overlap, Result};
use crate::geom::convex::{spread_apart, PointHull};
use crate::geom::grid::{cell_key, cells_near};
use crate::geom::{
    separation, separation_by_axes, Cone, ConvexPiece, FastMap, FastSet, PairRelation, Separation,
    Vec3,
};
use crate::model::tolerance::{COORDINATE_ROUNDING, PARALLEL, PLACEMENT_ROUNDING};
use crate::model::{Assembly, PartSet, Tolerance};
use crate::sphere::ConeIndex;
use foldhash::fast::FixedState;
use parry3d_f64::shape::ConvexPolyhedron;
use rayon::prelude::*;
use std::collections::{HashMap, HashSet};
use std::hash::{BuildHasher, Hash};
use std::sync::{Arc, OnceLock, RwLock};

/// How many axes across a direction the distant pieces' projections are compared on.
const ACROSS: usize = 8;

/// Lowest and highest extents along the axes across a direction, and along it (last).
#[derive(Clone, Copy)]
struct Extents {
    lo: [f64; ACROSS + 1],
    hi: [f64; ACROSS + 1],
}

impl Extents {
    /// Whether the projections across the direction overlap, within `margin`.
    fn meet(&self, other: &Extents, margin: f64) -> bool {
        (0..ACROSS)
            .all(|i| other.lo[i] <= self.hi[i] + margin && self.lo[i] <= other.hi[i] + margin)
    }
}

/// Calls `pair(a, b)` (in the order of `order`) for the items of `order`, sorted by
/// their lowest extent along the first axis, whose projections across the direction
/// meet: sweep and prune on the first axis.
fn sweep(order: &[u32], extents: &[Extents], margin: f64, mut pair: impl FnMut(u32, u32)) {
    for (k, &a) in order.iter().enumerate() {
        let ea = &extents[a as usize];
        for &b in &order[k + 1..] {
            let eb = &extents[b as usize];
            if eb.lo[0] > ea.hi[0] + margin {
                break;
            }
            if ea.meet(eb, margin) {
                pair(a, b);
            }
        }
    }
}

/// How many directions one descent carries ([`Distant::blocking`]): a bit each.
pub(super) const BATCH: usize = 64;

/// A set of directions of a batch, by their positions.
type Mask = u64;

/// The positions in `mask`, ascending.
fn bits(mut mask: Mask) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        (mask != 0).then(|| {
            let p = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            p
        })
    })
}

/// `items` sorted by key, the masks of equal keys joined.
fn merged<K: Ord + Copy>(mut items: Vec<(K, Mask)>) -> Vec<(K, Mask)> {
    items.sort_unstable_by_key(|item| item.0);
    items.dedup_by(|later, kept| {
        let same = later.0 == kept.0;
        if same {
            kept.1 |= later.1;
        }
        same
    });
    items
}

/// How two pieces lie, as far as the arrangement needs to know.
enum Found {
    /// Apart, or free of each other along every direction.
    Apart,
    /// The moving piece's part is blocked by the other's in the cone; whether the
    /// pieces touch.
    Blocks(PartPair, Cone, bool),
    /// In contact, and free of each other along every direction.
    Touches(PartPair),
    /// Interpenetrating this deep (model units); whether that is slight enough to
    /// suggest a tolerance for.
    Overlap(PartPair, f64, bool),
}

/// A node's two children (`None` for a piece).
type Children = Option<[u32; 2]>;

/// A node of a part's hierarchy: a piece (the first nodes, numbered as the pieces
/// are), or a group of two nodes' pieces, whose hull's cone against another node's
/// bounds the cones of every pair of pieces under them.
struct Node {
    part: u32,
    body: Body,
    shape: OnceLock<Option<ConvexPolyhedron>>,
    children: Children,
    /// The bounding box's centre and half its diagonal: a bounding sphere (the larger
    /// node of a pair is split first).
    centre: Vec3,
    radius: f64,
}

enum Body {
    Piece(ConvexPiece),
    /// The distinct vertices of the pieces under a node.
    Group(Vec<Vec3>),
}

impl Node {
    fn new(part: u32, body: Body, children: Children) -> Node {
        let (lo, hi) = match &body {
            Body::Piece(piece) => piece.bounds(),
            Body::Group(points) => crate::geom::convex::bounds(points),
        };
        Node {
            part,
            body,
            shape: OnceLock::new(),
            children,
            centre: (lo + hi) / 2.0,
            radius: (hi - lo).length() / 2.0,
        }
    }

    /// The node's shape for parry's distance queries, made when first asked: a flat
    /// group's is a slab about it `thickness` thick (the bound is of its points all
    /// the same); `None` for a flat piece.
    fn shape(&self, thickness: f64) -> Option<&ConvexPolyhedron> {
        self.shape
            .get_or_init(|| match &self.body {
                Body::Piece(piece) => piece.parry(),
                Body::Group(points) => hull_shape(points).or_else(|| {
                    let off = normal_of(points)? * thickness;
                    let slab: Vec<Vec3> =
                        points.iter().flat_map(|p| [*p + off, *p - off]).collect();
                    hull_shape(&slab)
                }),
            })
            .as_ref()
    }

    fn points(&self) -> &[Vec3] {
        match &self.body {
            Body::Piece(piece) => piece.vertices(),
            Body::Group(points) => points,
        }
    }
}

/// Up to how many points a part's outline keeps: the sweep projects every outline on
/// several axes at every direction it is asked about.
const OUTLINE_POINTS: usize = 96;

/// A part's extents for the sweep, few points however curved the part: some of its
/// points, spread out (each the farthest from those before), and the slack by which
/// the part reaches beyond their hull, so that along any unit axis the part lies
/// within their extent widened by the slack.
struct Outline {
    points: Vec<Vec3>,
    slack: f64,
}

impl Outline {
    /// The outline of `points`; `rounding` (a length) is added to a slack to cover the
    /// rounding of the distances it comes from. Where every kept point lies within the
    /// slack of the part's bounding sphere (a ball, a knob), the kept points bound the
    /// part no better than the sphere does, along any axis: the outline is then the
    /// sphere's centre, with its radius as the slack, one point to project instead of
    /// [`OUTLINE_POINTS`].
    fn of(points: Vec<Vec3>, rounding: f64) -> Outline {
        if points.len() <= OUTLINE_POINTS {
            return Outline { points, slack: 0.0 };
        }
        let mut kept = vec![points[0]];
        let mut gap: Vec<f64> = points
            .iter()
            .map(|p| p.distance_squared(points[0]))
            .collect();
        while kept.len() < OUTLINE_POINTS {
            let far = (0..points.len()).max_by(|&a, &b| gap[a].total_cmp(&gap[b]));
            let p = points[far.expect("more points than kept")];
            kept.push(p);
            for (g, q) in gap.iter_mut().zip(&points) {
                *g = g.min(q.distance_squared(p));
            }
        }
        let slack = beyond_hull(&points, &kept);
        let centre = points.iter().sum::<Vec3>() / points.len() as f64;
        let radius = points
            .iter()
            .map(|p| p.distance(centre))
            .fold(0.0, f64::max);
        let nearest = kept
            .iter()
            .map(|p| p.distance(centre))
            .fold(f64::INFINITY, f64::min);
        if radius - nearest <= slack {
            Outline {
                points: vec![centre],
                slack: radius + rounding,
            }
        } else {
            Outline {
                points: kept,
                slack: slack + rounding,
            }
        }
    }
}

/// How far the farthest of `points` lies outside the hull of `kept` (an upper bound).
/// From outside, the nearest point of a hull is on a facet whose plane `p` is beyond,
/// so the distance is the least over the facets whose planes `p` is not behind by more
/// than rounding (a facet is part of the hull, so any of them bounds it; rounding may
/// put a point of one plane on either side of it); where the kept points span no
/// volume, by GJK, whose nearest point is a combination of hull points (at least as
/// far as the hull).
fn beyond_hull(points: &[Vec3], kept: &[Vec3]) -> f64 {
    use parry3d_f64::query::{gjk::VoronoiSimplex, point, PointQuery};
    use parry3d_f64::shape::Triangle;
    let Some((vertices, triangles)) = crate::geom::convex::convex_hull(kept) else {
        let hull = PointHull(kept);
        return points
            .iter()
            .map(|&p| {
                let simplex = &mut VoronoiSimplex::new();
                let near = point::local_point_projection_on_support_map(&hull, simplex, p, true);
                p.distance(near.point)
            })
            .fold(0.0, f64::max);
    };
    // Planes through the hull's centre, so that rounding is relative to its size.
    let inside = vertices.iter().sum::<Vec3>() / vertices.len() as f64;
    let (lo, hi) = crate::geom::convex::bounds(&vertices);
    let rounding = (hi - lo).max_element() * COORDINATE_ROUNDING;
    let facets: Vec<(Vec3, f64, Triangle)> = triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|k| vertices[k as usize]);
            let n = (b - a).cross(c - a).normalize_or_zero();
            let n = if n.dot(a - inside) < 0.0 { -n } else { n };
            (n, n.dot(a - inside) - rounding, Triangle::new(a, b, c))
        })
        .collect();
    points
        .iter()
        .map(|&p| {
            let beyond = facets.iter().filter(|f| f.0.dot(p - inside) >= f.1);
            let least = beyond
                .map(|f| f.2.distance_to_local_point(p, true))
                .fold(f64::INFINITY, f64::min);
            if least.is_finite() {
                least
            } else {
                0.0
            }
        })
        .fold(0.0, f64::max)
}

/// The rounding of the sums of facet normals by which cones are put in buckets to
/// find equal ones: far above [`crate::model::tolerance::UNIT_ROUNDING`], to which
/// equal cones agree (two equal cones across a rounding boundary are both kept,
/// which costs a cone and changes no answer).
const SUM_ROUNDING: f64 = 1e-9;

/// How many pairs a frontier has before its cones are indexed by direction.
const INDEXED: usize = 32;

/// How many times [`Distant::slack`] a frontier's index answers for: beyond, all of
/// its pairs are tried.
const FRONTIER_REACH: f64 = 2.0;

/// Of two parts, the pairs of nodes (the lower part's first) where the descent from
/// their roots first finds a cone (two groups' bound, or two pieces' own), every
/// pair of pieces not in the arrangement under exactly one of them: the groups that
/// touch or overlap (no bound) are split once, here, and not again at every site.
/// Their cones, for the lower part moving, are indexed by direction.
struct Frontier {
    /// The pairs, each with the pairs under it as they are descended to.
    pairs: Vec<Below>,
    cones: Vec<Cone>,
    index: Option<ConeIndex>,
    /// Every pair's position, for a query beyond the index's reach.
    all: Vec<u32>,
    reach: f64,
}

/// A pair of nodes under a frontier's pair (the lower part's node first), with its
/// bound and its two children pairs, each made when first descended to: descents
/// from every site follow these, where a lookup in the cone cache per pair of nodes
/// (a hash, a probe, a lock shared by the threads) cost more than the bound's test.
struct Below {
    pair: (u32, u32),
    /// Its cone for the lower node moving, as the cache's ([`Distant::cone`]).
    cone: OnceLock<Option<Cone>>,
    children: OnceLock<Box<[Below; 2]>>,
}

impl Below {
    fn new(pair: (u32, u32)) -> Below {
        Below {
            pair,
            cone: OnceLock::new(),
            children: OnceLock::new(),
        }
    }
}

impl Frontier {
    /// The positions of the pairs whose cones may touch `d` within `reach` (a
    /// superset).
    fn near(&self, d: Vec3, reach: f64) -> &[u32] {
        match &self.index {
            Some(index) if reach <= self.reach => index.near(d),
            _ => &self.all,
        }
    }
}

/// The pieces of an assembly and which of their pairs have regions in the
/// arrangement; for the others, the blocking tests along a direction, culled by
/// the parts' projections across it and by the cones of their hulls, with each
/// pair's cone computed once when first met.
pub(super) struct Distant {
    /// The pieces, then the groups above them.
    nodes: Vec<Node>,
    piece_count: usize,
    /// Per part, its hierarchy's root (`None` for a part without pieces).
    roots: Vec<Option<u32>>,
    /// Per part, the outline its extents come from.
    outlines: Vec<Outline>,
    included: FastSet<(u32, u32)>,
    shapes: Shapes,
    cones: Shards<ConeKey, Option<Cone>>,
    /// Per pair of parts (lower first), its frontier, made on first use.
    frontiers: Shards<(u32, u32), Arc<Frontier>>,
    /// Per site (direction and side, by their bits), the arcs the distant pairs gave
    /// there when first asked.
    sites: RwLock<FastMap<SiteKey, Vec<PartPair>>>,
    tolerance: Tolerance,
    motion: Arc<dyn Motion>,
}

impl Distant {
    pub(super) fn new(
        assembly: &Assembly,
        tolerance: Tolerance,
        motion: Arc<dyn Motion>,
    ) -> Distant {
        let pieces: Vec<(u32, &ConvexPiece)> = assembly
            .parts
            .iter()
            .enumerate()
            .flat_map(|(i, p)| p.pieces.iter().map(move |c| (i as u32, c)))
            .collect();
        let piece_count = pieces.len();
        let shapes = Shapes::of(&pieces, PLACEMENT_ROUNDING * tolerance.size());
        let centres: Vec<Vec3> = pieces.iter().map(|(_, c)| c.centroid()).collect();
        // The hierarchies' shape first (median splits of the pieces' centres), then
        // every group's points at once.
        let mut groups: Vec<(u32, Vec<u32>, [u32; 2])> = Vec::new();
        let mut members: Vec<Vec<u32>> = vec![Vec::new(); assembly.parts.len()];
        for (k, (part, _)) in pieces.iter().enumerate() {
            members[*part as usize].push(k as u32);
        }
        let roots: Vec<Option<u32>> = members
            .iter_mut()
            .enumerate()
            .map(|(part, m)| {
                (!m.is_empty()).then(|| split(part as u32, m, &centres, piece_count, &mut groups))
            })
            .collect();
        let mut nodes: Vec<Node> = pieces
            .par_iter()
            .map(|&(part, piece)| Node::new(part, Body::Piece(piece.clone()), None))
            .collect();
        nodes.par_extend(groups.into_par_iter().map(|(part, under, children)| {
            let mut seen = FastSet::default();
            let points: Vec<Vec3> = under
                .iter()
                .flat_map(|&k| pieces[k as usize].1.vertices().iter().copied())
                .filter(|v| seen.insert(v.to_array().map(f64::to_bits)))
                .collect();
            Node::new(part, Body::Group(points), Some(children))
        }));
        // A part's extents are its hull's, when parry finds one.
        let outlines = roots
            .par_iter()
            .map(|root| {
                let points = root.map_or(Vec::new(), |r| {
                    let node = &nodes[r as usize];
                    match node.shape(tolerance.length()) {
                        Some(hull) if node.children.is_some() => hull.points().to_vec(),
                        _ => node.points().to_vec(),
                    }
                });
                Outline::of(points, tolerance.length() + motion.reach())
            })
            .collect();
        Distant {
            nodes,
            piece_count,
            roots,
            outlines,
            shapes,
            included: FastSet::default(),
            cones: Default::default(),
            frontiers: Default::default(),
            sites: Default::default(),
            tolerance,
            motion,
        }
    }

    /// Piece `k`.
    fn piece(&self, k: u32) -> &ConvexPiece {
        match &self.nodes[k as usize].body {
            Body::Piece(piece) => piece,
            Body::Group(_) => unreachable!("the first nodes are the pieces"),
        }
    }

    /// Every pair of pieces of different parts.
    pub(super) fn all_pairs(&self) -> Vec<(u32, u32)> {
        let n = self.piece_count as u32;
        (0..n)
            .flat_map(|a| (a + 1..n).map(move |b| (a, b)))
            .filter(|&(a, b)| self.nodes[a as usize].part != self.nodes[b as usize].part)
            .collect()
    }

    /// The pairs of pieces of different parts whose bounding boxes come within the
    /// tolerance: all that can touch or interfere (sweep and prune along x).
    pub(super) fn near_pairs(&self) -> Vec<(u32, u32)> {
        let tol = self.tolerance.contact() + self.motion.reach();
        let boxes: Vec<(Vec3, Vec3)> = (0..self.piece_count as u32)
            .map(|k| self.piece(k).bounds())
            .collect();
        let mut order: Vec<u32> = (0..self.piece_count as u32).collect();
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
                    && self.nodes[a as usize].part != self.nodes[b as usize].part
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
    pub(super) fn include(
        &mut self,
        assembly: &Assembly,
        pairs: &[(u32, u32)],
        contacts_only: bool,
    ) -> Result<(Vec<Region>, Vec<PartPair>)> {
        super::progress::pairs_asked(pairs.len());
        let found = pairs
            .par_iter()
            .map(|&(a, b)| {
                super::progress::pair_done();
                self.relation(a, b, contacts_only)
            })
            .collect::<Vec<_>>()
            .into_iter()
            .collect::<std::result::Result<Vec<_>, _>>()
            .map_err(|(a, b)| {
                let name = |p: u32| &assembly.parts[self.nodes[p as usize].part as usize].name;
                Error::part(
                    name(a),
                    format!("degenerate piece pair with part '{}'", name(b)),
                )
            })?;
        let overlaps: Vec<(PartPair, f64, bool)> = found
            .iter()
            .filter_map(|f| match *f {
                Found::Overlap(parts, depth, shallow) => Some((parts, depth, shallow)),
                _ => None,
            })
            .collect();
        if !overlaps.is_empty() {
            return Err(self.overlap_error(assembly, &overlaps));
        }
        let mut by_parts: HashMap<PartPair, Vec<Cone>> = HashMap::new();
        // Per part pair and rounded sum of facet normals, the positions of its cones
        // with that sum: equal cones are looked for among those only.
        let mut by_sum: FastMap<(PartPair, [i64; 3]), Vec<usize>> = FastMap::default();
        let mut contacts = HashSet::new();
        for (&pair, f) in pairs.iter().zip(found) {
            // Asked, a pair is decided: its cone, or that it blocks nothing.
            if !(contacts_only && matches!(f, Found::Apart)) {
                self.included.insert(pair);
            }
            let ((i, j), cone, touching) = match f {
                Found::Blocks(parts, cone, touching) => (parts, Some(cone), touching),
                Found::Touches(parts) => (parts, None, true),
                Found::Apart | Found::Overlap(..) => continue,
            };
            if touching {
                contacts.insert((i.min(j), i.max(j)));
            }
            let Some(cone) = cone else {
                continue;
            };
            // Equal cones of one part pair (gridded pieces) block the same directions.
            let cones = by_parts.entry((i, j)).or_default();
            let sum: Vec3 = cone.normals().iter().sum();
            let rounded = (sum / SUM_ROUNDING).round().as_i64vec3().to_array();
            let same = by_sum.entry(((i, j), rounded)).or_default();
            if !same.iter().any(|&k| cones[k].same_as(&cone)) {
                same.push(cones.len());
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

    /// How pieces `a` (moving) and `b` lie (`Apart` for a pair apart when only
    /// contacts are asked for); the pair itself if it is degenerate.
    fn relation(
        &self,
        a: u32,
        b: u32,
        contacts_only: bool,
    ) -> std::result::Result<Found, (u32, u32)> {
        let (pa, pb) = (&self.nodes[a as usize], &self.nodes[b as usize]);
        let separation = self.separation(a, b);
        let touching = matches!(separation, Separation::Near);
        // Pieces that may come nearer than they lie are near where their boxes are.
        if contacts_only && !touching && self.motion.reach() == 0.0 {
            return Ok(Found::Apart);
        }
        let t = &self.tolerance;
        match self
            .motion
            .relation((a, b), self.piece(a), self.piece(b), t, separation)
        {
            Some(PairRelation::Blocks(cone)) => {
                Ok(Found::Blocks((pa.part, pb.part), cone, touching))
            }
            Some(PairRelation::Free) if touching => Ok(Found::Touches((pa.part, pb.part))),
            Some(PairRelation::Free) => Ok(Found::Apart),
            Some(PairRelation::Overlap { depth }) => {
                let shallow =
                    depth <= t.suggestable_overlap() && depth <= 0.1 * pa.radius.min(pb.radius);
                Ok(Found::Overlap((pa.part, pb.part), depth, shallow))
            }
            None => Err((a, b)),
        }
    }

    /// The error for interpenetrating pieces: every part pair once with its deepest
    /// overlap, deepest first, and what accepts them all — a tolerance where every
    /// overlap is slight interference, else the interference to accept.
    fn overlap_error(&self, assembly: &Assembly, overlaps: &[(PartPair, f64, bool)]) -> Error {
        let t = &self.tolerance;
        let mut deepest: HashMap<PartPair, f64> = HashMap::new();
        for &((i, j), depth, _) in overlaps {
            let d = deepest.entry((i.min(j), i.max(j))).or_insert(0.0);
            *d = d.max(depth);
        }
        let mut pairs: Vec<(PartPair, f64)> = deepest.into_iter().collect();
        pairs.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
        let depth = pairs[0].1;
        let name = |p: u32| assembly.parts[p as usize].name.clone();
        Error::Overlap {
            overlaps: pairs
                .iter()
                .map(|&((i, j), d)| Overlap {
                    parts: [name(i), name(j)],
                    depth: t.to_user(d),
                })
                .collect(),
            tolerance: t.to_user(t.contact()),
            units: t.units(),
            suggested: overlaps.iter().all(|o| o.2).then(|| t.accepting(depth)),
            interference: t.accepting(depth),
        }
    }

    /// The arcs `(moving part, staying part)` that pairs outside the arrangement give
    /// at each of `points` (a direction and its sides, at most [`BATCH`]), beside it
    /// towards each side (zero: at the direction), except for the part pairs
    /// `skip(point, side, i, j)` says are known there: one descent per part pair for
    /// all of them (an edge's midpoint and the faces beside it, and nearby points), a
    /// point leaving a part pair when every side has its arc or knows it.
    pub(super) fn blocking(
        &self,
        points: &[(Vec3, &[Vec3])],
        skip: impl Fn(usize, usize, u32, u32) -> bool,
    ) -> Vec<Vec<Vec<PartPair>>> {
        let angle = self.tolerance.angle();
        let slack = self.slack();
        let ds: Vec<Vec3> = points.iter().map(|p| p.0).collect();
        let mut found: Vec<Vec<Vec<PartPair>>> = points
            .iter()
            .map(|(_, sides)| vec![Vec::new(); sides.len()])
            .collect();
        self.ahead_along(
            &ds,
            slack,
            &|p, c: &Cone, sign: f64| c.touches(ds[p] * sign, slack),
            |p, i, j| (0..points[p].1.len()).any(|k| !skip(p, k, i, j)),
            |p, m, s, c, sign| {
                let (i, j) = (self.nodes[m as usize].part, self.nodes[s as usize].part);
                let (d, sides) = points[p];
                let found = &mut found[p];
                let mut done = true;
                for (k, side) in sides.iter().enumerate() {
                    // A part pair's pieces come one after another.
                    if skip(p, k, i, j) || found[k].last() == Some(&(i, j)) {
                        continue;
                    }
                    if c.contains_beside(d * sign, *side * sign, angle) {
                        found[k].push((i, j));
                    } else {
                        done = false;
                    }
                }
                done
            },
        );
        for f in found.iter_mut().flatten() {
            f.sort_unstable();
        }
        found
    }

    /// [`Distant::blocking`] at sites of the arrangement at each of `points` (each
    /// site a side and the DBG of the arrangement's regions there, whose arcs are
    /// known), remembered across rounds: regions only join the arrangement, so what
    /// the distant pairs gave beyond the included arcs of an earlier round, less the
    /// arcs now included, is what they give now.
    pub(super) fn blocking_at(
        &self,
        points: &[(Vec3, Vec<(Vec3, &Dbg)>)],
    ) -> Vec<Vec<Vec<PartPair>>> {
        let mut far: Vec<Vec<Option<Vec<PartPair>>>> = {
            let known = self.sites.read().expect("site cache");
            points
                .iter()
                .map(|(d, sites)| {
                    sites
                        .iter()
                        .map(|(side, included)| {
                            known.get(&site_key(*d, *side)).map(|arcs| {
                                arcs.iter()
                                    .filter(|a| !included.has(a.0, a.1))
                                    .copied()
                                    .collect()
                            })
                        })
                        .collect()
                })
                .collect()
        };
        // Per point, its sites not yet asked about, their sides and known arcs (hashed:
        // the sweep asks about every part pair it meets).
        let new: Vec<(usize, Vec<usize>)> = far
            .iter()
            .enumerate()
            .map(|(p, f)| (p, (0..f.len()).filter(|&k| f[k].is_none()).collect()))
            .filter(|(_, ks): &(usize, Vec<usize>)| !ks.is_empty())
            .collect();
        if !new.is_empty() {
            let sides: Vec<Vec<Vec3>> = new
                .iter()
                .map(|(p, ks)| ks.iter().map(|&k| points[*p].1[k].0).collect())
                .collect();
            let known: Vec<Vec<FastSet<PartPair>>> = new
                .iter()
                .map(|(p, ks)| {
                    ks.iter()
                        .map(|&k| points[*p].1[k].1.arcs().iter().copied().collect())
                        .collect()
                })
                .collect();
            let asked: Vec<(Vec3, &[Vec3])> = new
                .iter()
                .zip(&sides)
                .map(|((p, _), s)| (points[*p].0, s.as_slice()))
                .collect();
            let found = self.blocking(&asked, |q, k, i, j| known[q][k].contains(&(i, j)));
            let mut known = self.sites.write().expect("site cache");
            for ((p, ks), arcs) in new.into_iter().zip(found) {
                for (k, arcs) in ks.into_iter().zip(arcs) {
                    known.insert(site_key(points[p].0, points[p].1[k].0), arcs.clone());
                    far[p][k] = Some(arcs);
                }
            }
        }
        far.into_iter()
            .map(|f| f.into_iter().flatten().collect())
            .collect()
    }

    /// For each of `arcs` at `d`, the piece pair that gives it deepest (`d` farthest
    /// inside its cone, in steps of the angle tolerance so that rounding does not
    /// decide; the lower pair of equal depths, so that the pose does not): what an
    /// unimplied arc brings into the arrangement. One is enough, and the deepest
    /// covers the most around `d`: where its cone ends before the arc does, the next
    /// round's cells there bring in the next pair, so a surface's hundreds of face
    /// pairs along `d` do not all come in.
    pub(super) fn pairs_giving(
        &self,
        d: Vec3,
        side: Vec3,
        arcs: &[PartPair],
    ) -> Vec<(PartPair, (u32, u32))> {
        let angle = self.tolerance.angle();
        let slack = self.slack();
        let depth = |c: &Cone, sign: f64| (c.clearance(d * sign) / angle).round() as i64;
        arcs.iter()
            .filter_map(|&(i, j)| {
                // Branch and bound: a pair under a bound is no deeper than the bound.
                let best: std::cell::Cell<Option<(i64, (u32, u32))>> = Default::default();
                let enter = |_, c: &Cone, sign: f64| {
                    c.touches(d * sign, slack)
                        && best
                            .get()
                            .is_none_or(|(deepest, _)| depth(c, sign) <= deepest)
                };
                self.descend(i, j, &[d], 1, slack, &enter, &mut |_, m, s, c, sign| {
                    if c.contains_beside(d * sign, side * sign, angle) {
                        let pair = (depth(c, sign), (m.min(s), m.max(s)));
                        best.set(Some(best.get().map_or(pair, |b| b.min(pair))));
                    }
                    false
                });
                best.get().map(|(_, pair)| ((i, j), pair))
            })
            .collect()
    }

    /// Whether the piece pair `(a, b)`, one a piece of part `moving`, gives its arc at
    /// `d` beside it towards `side`, as [`Distant::pairs_giving`] finds pairs that do.
    pub(super) fn gives(&self, (a, b): (u32, u32), moving: u32, d: Vec3, side: Vec3) -> bool {
        let (m, s) = if self.nodes[a as usize].part == moving {
            (a, b)
        } else {
            (b, a)
        };
        let angle = self.tolerance.angle();
        self.with_cone(m, s, |c, sign| {
            c.is_some_and(|c| c.contains_beside(d * sign, side * sign, angle))
        })
    }

    /// Whether a distant pair blocks a piece of a `moving` part by one of a `staying`
    /// part along `d`: each moving part against the staying parts its swept bounding
    /// sphere meets (no sweep over all parts: a plan asks this for one part against
    /// the rest, direction after direction).
    pub(super) fn blocks(&self, d: Vec3, moving: &PartSet, staying: &PartSet) -> bool {
        if !self.motion.reaches_apart() {
            return false;
        }
        let angle = self.tolerance.angle();
        let reach = self.tolerance.contact_reach() + self.motion.reach();
        let sphere = |p: u32| self.roots[p as usize].map(|r| &self.nodes[r as usize]);
        let movers: Vec<u32> = moving.iter().collect();
        movers.par_iter().any(|&i| {
            let Some(ni) = sphere(i) else { return false };
            staying.iter().any(|j| {
                let Some(nj) = sphere(j) else { return false };
                let offset = nj.centre - ni.centre;
                let along = offset.dot(d);
                let r = ni.radius + nj.radius + reach;
                if along <= -r || (offset - d * along).length() >= r {
                    return false;
                }
                let mut hit = false;
                let slack = self.slack();
                let enter = |_, c: &Cone, sign: f64| c.touches(d * sign, slack);
                self.descend(i, j, &[d], 1, slack, &enter, &mut |_, _, _, c, sign| {
                    hit = c.contains(d * sign, angle);
                    hit
                });
                hit
            })
        })
    }

    /// The least of `below` and [`Cone::boundary_distance`] over the distant pairs
    /// whose cones come within it of `d`: a lower bound on the angle from `d` to a
    /// boundary of theirs, as `below` is for the caller's.
    pub(super) fn boundary_distance(&self, d: Vec3, below: f64) -> f64 {
        let least = std::cell::Cell::new(below);
        self.ahead_along(
            &[d],
            below,
            &|_, c: &Cone, sign: f64| c.touches(d * sign, least.get()),
            |_, _, _| true,
            |_, _, _, c, _| {
                least.set(least.get().min(c.boundary_distance(d)));
                false
            },
        );
        least.get()
    }

    /// How far outside a bounding cone `d` may be and still be descended for the
    /// tests of [`Cone::contains_beside`] (which hold within the angle tolerance of
    /// the cone): twice that, and rounding.
    fn slack(&self) -> f64 {
        2.0 * self.tolerance.angle() + PARALLEL
    }

    /// Calls `visit(point, moving, staying, cone, sign)` (the position of a direction
    /// of `ds`, at most [`BATCH`] of them; the pair's cone, and the sign that turns the
    /// direction to its order) for distant pairs of pieces of different parts
    /// `want`ed there (point, moving part, staying part) whose cones `enter` takes
    /// there, as it took the bounds above them, until it says it is done with their
    /// part pair there: per part pair
    /// whose projections across the direction overlap (by [`ACROSS`] axes spread over
    /// the half turn, every extent grown by what the tolerance lets a blocked
    /// direction lean) with the staying part reaching ahead of the moving one's back,
    /// the two hierarchies descended through the bounds `enter` takes
    /// ([`Distant::descend`]), once for all the directions that want the pair.
    /// Several axes, not a box: the parts of a chair, at every angle across a
    /// direction, have boxes that meet far more often than the parts do.
    fn ahead_along(
        &self,
        ds: &[Vec3],
        reach: f64,
        enter: &impl Fn(usize, &Cone, f64) -> bool,
        want: impl Fn(usize, u32, u32) -> bool,
        mut visit: impl FnMut(usize, u32, u32, &Cone, f64) -> bool,
    ) {
        if !self.motion.reaches_apart() {
            return;
        }
        let margin = self.tolerance.contact_reach()
            + self.tolerance.angle() * self.tolerance.size()
            + self.motion.reach();
        let across: [(f64, f64); ACROSS] = std::array::from_fn(|i| {
            let (sin, cos) = (i as f64 * std::f64::consts::PI / ACROSS as f64).sin_cos();
            (cos, sin)
        });
        let mut order: Vec<u32> = (0..self.roots.len() as u32)
            .filter(|&p| self.roots[p as usize].is_some())
            .collect();
        // Per (moving part, staying part), the directions that may need it.
        let mut pairs: Vec<((u32, u32), Mask)> = Vec::new();
        for (p, &d) in ds.iter().enumerate() {
            let (u, w) = crate::geom::basis(d);
            // Per part: its lowest and highest extent along each axis (the last one d);
            // a point's coordinate on an axis across from its two in the frame (u, w).
            let parts: Vec<Extents> = self
                .outlines
                .iter()
                .map(|outline| {
                    let mut e = Extents {
                        lo: [f64::INFINITY; ACROSS + 1],
                        hi: [f64::NEG_INFINITY; ACROSS + 1],
                    };
                    for v in &outline.points {
                        let (a, b) = (v.dot(u), v.dot(w));
                        let xs = across.map(|(cos, sin)| a * cos + b * sin);
                        for (i, x) in xs.into_iter().chain([v.dot(d)]).enumerate() {
                            e.lo[i] = e.lo[i].min(x);
                            e.hi[i] = e.hi[i].max(x);
                        }
                    }
                    for i in 0..=ACROSS {
                        e.lo[i] -= outline.slack;
                        e.hi[i] += outline.slack;
                    }
                    e
                })
                .collect();
            order.sort_by(|&x, &y| parts[x as usize].lo[0].total_cmp(&parts[y as usize].lo[0]));
            sweep(&order, &parts, margin, |i, j| {
                let (ei, ej) = (&parts[i as usize], &parts[j as usize]);
                // Moving i meets staying j only if j reaches ahead of i's back.
                if want(p, i, j) && ej.hi[ACROSS] + margin > ei.lo[ACROSS] {
                    pairs.push(((i, j), 1 << p));
                }
                if want(p, j, i) && ei.hi[ACROSS] + margin > ej.lo[ACROSS] {
                    pairs.push(((j, i), 1 << p));
                }
            });
        }
        for ((i, j), mask) in merged(pairs) {
            self.descend(i, j, ds, mask, reach, enter, &mut visit);
        }
    }

    /// [`Distant::ahead_along`] for one part pair and the directions of `ds` in
    /// `mask` (bit `p`: `ds[p]`), in one descent: from the pairs of its frontier
    /// whose cones `enter` takes for some of them (given a direction's position, a
    /// cone and the sign that turns directions to its order; the frontier's index is
    /// asked for those within `reach` of each direction, which `enter` must not
    /// exceed), a pair of nodes is left, with all the pairs under it, by the
    /// directions for which `enter` refuses its hulls' cone (their cones lie inside
    /// it); while some direction goes on, the larger node is split. Nearby directions
    /// descend to mostly the same node pairs, each then loaded once for them all.
    #[allow(clippy::too_many_arguments)]
    fn descend(
        &self,
        moving: u32,
        staying: u32,
        ds: &[Vec3],
        mask: Mask,
        reach: f64,
        enter: &impl Fn(usize, &Cone, f64) -> bool,
        visit: &mut impl FnMut(usize, u32, u32, &Cone, f64) -> bool,
    ) {
        let (Some(a), Some(b)) = (self.roots[moving as usize], self.roots[staying as usize]) else {
            return;
        };
        // Two parts of one piece each: their pair is its own frontier.
        if self.nodes[a as usize].children.is_none() && self.nodes[b as usize].children.is_none() {
            if !self.included.contains(&(a.min(b), a.max(b))) {
                self.with_cone(a, b, |c, sign| {
                    let Some(c) = c else { return };
                    for p in bits(mask).filter(|&p| enter(p, c, sign)) {
                        visit(p, a, b, c, sign);
                    }
                });
            }
            return;
        }
        let Some(frontier) = self.frontier(moving.min(staying), moving.max(staying)) else {
            return;
        };
        // The frontier's pairs and cones are for the lower part moving.
        let sign = if moving < staying { 1.0 } else { -1.0 };
        let near = merged(
            bits(mask)
                .flat_map(|p| {
                    let listed = frontier.near(ds[p] * sign, reach);
                    listed.iter().map(move |&k| (k, 1 << p))
                })
                .collect(),
        );
        let entering = |m: Mask, c: &Cone, sign: f64| {
            bits(m)
                .filter(|&p| enter(p, c, sign))
                .fold(0, |m, p| m | 1 << p)
        };
        // The directions not yet done with the part pair.
        let mut going = mask;
        let mut stack = Vec::new();
        for (k, m) in near {
            let m = entering(m & going, &frontier.cones[k as usize], sign);
            if m == 0 {
                continue;
            }
            // The frontier's pair has passed `enter` here with its cone (for the lower
            // part moving), which a pair of pieces then gives as it is.
            stack.push((
                &frontier.pairs[k as usize],
                m,
                Some(&frontier.cones[k as usize]),
            ));
            while let Some((below, m, entered)) = stack.pop() {
                let m = m & going;
                if m == 0 {
                    continue;
                }
                let (lower, upper) = below.pair;
                let (a, b) = if sign > 0.0 {
                    (lower, upper)
                } else {
                    (upper, lower)
                };
                let Some((cl, cu)) = self.open_pair(lower, upper) else {
                    continue;
                };
                let node_sign = if a < b { 1.0 } else { -1.0 };
                // The frontier's pair has entered its directions already; below, a
                // group without a bound lets them all through.
                let (c, c_sign, m) = match entered {
                    Some(c) => (Some(c), sign, m),
                    None => {
                        // Its cone as the cache has it: for the lower node moving.
                        let c = below.cone.get_or_init(|| self.cone(a.min(b), a.max(b)));
                        let c = c.as_ref();
                        (c, node_sign, c.map_or(m, |c| entering(m, c, node_sign)))
                    }
                };
                if m == 0 {
                    continue;
                }
                if cl.is_none() && cu.is_none() {
                    let Some(c) = c else { continue };
                    for p in bits(m) {
                        if visit(p, a, b, c, c_sign) {
                            going &= !(1 << p);
                        }
                    }
                    if going == 0 {
                        return;
                    }
                    continue;
                }
                let children = below.children.get_or_init(|| {
                    Box::new(self.split_pair(lower, upper, cl, cu).map(Below::new))
                });
                stack.extend(children.iter().map(|below| (below, m, None)));
            }
        }
    }

    /// The children of nodes `a` and `b` (`None` for a piece), or `None` for two
    /// pieces whose pair is in the arrangement.
    fn open_pair(&self, a: u32, b: u32) -> Option<(Children, Children)> {
        let children = (
            self.nodes[a as usize].children,
            self.nodes[b as usize].children,
        );
        let included =
            matches!(children, (None, None)) && self.included.contains(&(a.min(b), a.max(b)));
        (!included).then_some(children)
    }

    /// The children pairs of nodes `a` and `b`, at least one a group: the larger
    /// node splits; a piece never does.
    fn split_pair(&self, a: u32, b: u32, ca: Children, cb: Children) -> [(u32, u32); 2] {
        let (ra, rb) = (self.nodes[a as usize].radius, self.nodes[b as usize].radius);
        match (ca, cb) {
            (Some(ca), Some(_)) if ra >= rb => ca.map(|c| (c, b)),
            (Some(ca), None) => ca.map(|c| (c, b)),
            (_, Some(cb)) => cb.map(|c| (a, c)),
            (None, None) => unreachable!("a pair of pieces does not split"),
        }
    }

    /// The frontier of parts `lower` < `upper` (`None` if one has no pieces), made
    /// on first use.
    fn frontier(&self, lower: u32, upper: u32) -> Option<Arc<Frontier>> {
        let shard = self.frontiers.shard(&(lower, upper));
        if let Some(f) = shard.read().expect("frontiers").get(&(lower, upper)) {
            return Some(f.clone());
        }
        let (a, b) = (self.roots[lower as usize]?, self.roots[upper as usize]?);
        let (mut pairs, mut cones) = (Vec::new(), Vec::new());
        let mut stack = vec![(a, b)];
        while let Some((a, b)) = stack.pop() {
            let Some((ca, cb)) = self.open_pair(a, b) else {
                continue;
            };
            let pieces = ca.is_none() && cb.is_none();
            let cone = self.with_cone(a, b, |c, sign| {
                c.map(|c| if sign > 0.0 { c.clone() } else { c.reversed() })
            });
            match cone {
                Some(cone) => {
                    pairs.push((a, b));
                    cones.push(cone);
                }
                None if pieces => {}
                None => stack.extend(self.split_pair(a, b, ca, cb)),
            }
        }
        let index = (pairs.len() >= INDEXED).then(|| {
            let refs: Vec<&Cone> = cones.iter().collect();
            ConeIndex::build(&refs, FRONTIER_REACH * self.slack(), 0.0)
        });
        let all = (0..pairs.len() as u32).collect();
        let frontier = Arc::new(Frontier {
            pairs: pairs.into_iter().map(Below::new).collect(),
            cones,
            index,
            all,
            reach: FRONTIER_REACH * self.slack(),
        });
        shard
            .write()
            .expect("frontiers")
            .insert((lower, upper), frontier.clone());
        Some(frontier)
    }

    /// How pieces `a` (moving) and `b` lie, by parry's distance between them.
    fn separation(&self, a: u32, b: u32) -> Separation {
        self.separation_shifted(a, b, Vec3::ZERO, self.piece(b))
    }

    /// [`Distant::separation`] with `b` moved by `shift` (`moved`: that piece).
    fn separation_shifted(&self, a: u32, b: u32, shift: Vec3, moved: &ConvexPiece) -> Separation {
        let (na, nb) = (&self.nodes[a as usize], &self.nodes[b as usize]);
        match (na.shape(0.0), nb.shape(0.0)) {
            (Some(sa), Some(sb)) => separation(sa, sb, shift, &self.tolerance),
            _ => separation_by_axes(self.piece(a), moved, &self.tolerance),
        }
    }

    /// Where pieces `a0` (moving) and `b0` moved by `shift` block ([`Shapes::key`]):
    /// for translates, the same cone whichever of them is asked first.
    fn piece_cone(&self, (a0, b0): (u32, u32), shift: Vec3) -> Option<Cone> {
        let moved;
        let (staying, separation) = if shift == Vec3::ZERO {
            (self.piece(b0), self.separation(a0, b0))
        } else {
            moved = self.piece(b0).moved(|v| v + shift);
            (&moved, self.separation_shifted(a0, b0, shift, &moved))
        };
        match self.motion.relation(
            (a0, b0),
            self.piece(a0),
            staying,
            &self.tolerance,
            separation,
        ) {
            Some(PairRelation::Blocks(c)) => Some(c),
            _ => None,
        }
    }

    /// The bound of the groups of pieces of nodes `a` (moving) and `b`, at least one
    /// of them a group: towards where parry's distance query finds them apart, or
    /// (for a flat one) from centre to centre; `None` where they are near.
    fn bound(&self, a: u32, b: u32) -> Option<Cone> {
        let (na, nb) = (&self.nodes[a as usize], &self.nodes[b as usize]);
        let thickness = self.tolerance.length();
        let (sa, sb) = (na.shape(thickness), nb.shape(thickness));
        let towards = match (sa, sb) {
            (Some(sa), Some(sb)) => match separation(sa, sb, Vec3::ZERO, &self.tolerance) {
                Separation::Apart(s) => s,
                Separation::Near => return None,
            },
            _ => (nb.centre - na.centre).normalize_or_zero(),
        };
        // A hull's vertices (or a flat group's slab's, which holds it) bound what its
        // points do, and are fewer.
        let (pa, pb) = (
            sa.map_or(na.points(), |s| s.points()),
            sb.map_or(nb.points(), |s| s.points()),
        );
        self.motion.bound(pa, pb, &self.tolerance, towards)
    }

    /// `f` of the cone of node `m` moving against node `s`, computed once per
    /// [`ConeKey`] (for the lower node moving) and given with the sign that turns
    /// directions to its order: for two pieces, where the pair blocks (`None`: not
    /// at all); above, a [`Motion::bound`] (`None`: no bound). `f` runs under the
    /// cache's read lock: no reference count is taken, as sweeps look cones up by
    /// the million from both threads.
    fn with_cone<R>(&self, m: u32, s: u32, f: impl FnOnce(Option<&Cone>, f64) -> R) -> R {
        let ((a, b), sign) = if m < s { ((m, s), 1.0) } else { ((s, m), -1.0) };
        let key = if b < self.piece_count as u32 {
            self.piece_key(a, b).0
        } else {
            ConeKey::Nodes(a, b)
        };
        let shard = self.cones.shard(&key);
        if let Some(c) = shard.read().expect("cone cache").get(&key) {
            return f(c.as_ref(), sign);
        }
        let cone = self.cone(a, b);
        let answer = f(cone.as_ref(), sign);
        shard.write().expect("cone cache").insert(key, cone);
        answer
    }

    /// The cone of nodes `a` < `b` for `a` moving, as [`Distant::with_cone`] caches
    /// it, computed anew.
    fn cone(&self, a: u32, b: u32) -> Option<Cone> {
        if b < self.piece_count as u32 {
            let (_, stand_ins, shift) = self.piece_key(a, b);
            self.piece_cone(stand_ins, shift)
        } else {
            self.bound(a, b)
        }
    }

    /// What the cone of pieces `a` < `b` is cached by, the pair it is computed from
    /// and that pair's shift ([`Shapes::key`]): themselves where translates are not
    /// shared.
    fn piece_key(&self, a: u32, b: u32) -> (ConeKey, (u32, u32), Vec3) {
        if self.motion.shares_translates() {
            self.shapes.key(a, b)
        } else {
            (ConeKey::Nodes(a, b), (a, b), Vec3::ZERO)
        }
    }
}

/// Parry's hull of `points` (`None` where they span no volume).
fn hull_shape(points: &[Vec3]) -> Option<ConvexPolyhedron> {
    let (vertices, triangles) = crate::geom::convex::convex_hull(points)?;
    ConvexPolyhedron::from_convex_mesh(vertices, &triangles)
}

/// A unit normal of a plane through three of `points` far apart (`None` where they
/// lie on a line).
fn normal_of(points: &[Vec3]) -> Option<Vec3> {
    let [first, far, third] = spread_apart(points, *points.first()?)?;
    let n = (far - first).normalize_or_zero().cross(third - first);
    (n.length() > PARALLEL * (far - first).length() * (third - first).length())
        .then(|| n.normalize())
}

/// Splits the pieces `under` of `part` at the median of their centres along the
/// axis they spread most on, down to single pieces, pushing each group (its part,
/// pieces and two children) to `groups`; the node of them all (node ids: the pieces,
/// then the groups from `first`).
fn split(
    part: u32,
    under: &mut [u32],
    centres: &[Vec3],
    first: usize,
    groups: &mut Vec<(u32, Vec<u32>, [u32; 2])>,
) -> u32 {
    if let [one] = under {
        return *one;
    }
    let (lo, hi) = crate::geom::convex::bounds(
        &under
            .iter()
            .map(|&k| centres[k as usize])
            .collect::<Vec<_>>(),
    );
    let axis = (hi - lo).max_position();
    let mid = under.len() / 2;
    under.select_nth_unstable_by(mid, |&x, &y| {
        centres[x as usize][axis].total_cmp(&centres[y as usize][axis])
    });
    let (left, right) = under.split_at_mut(mid);
    let children = [
        split(part, left, centres, first, groups),
        split(part, right, centres, first, groups),
    ];
    groups.push((part, under.to_vec(), children));
    (first + groups.len() - 1) as u32
}

/// Values per key, computed on first use from any thread (cones by [`ConeKey`],
/// frontiers of part pairs): sharded so that threads rarely share a lock, with a
/// fast hash (lookups dominate the sweeps).
struct Shards<K, V> {
    shards: Vec<RwLock<FastMap<K, V>>>,
}

impl<K, V> Default for Shards<K, V> {
    fn default() -> Self {
        Shards {
            shards: (0..64).map(|_| RwLock::default()).collect(),
        }
    }
}

/// The seed of the hash that picks a key's shard: not the maps' own, whose low bits
/// pick the bucket, or every key of a shard would start its probe in one bucket of
/// 64 (long probes, a key comparison at each step).
const SHARD_SEED: u64 = 0x9e37_79b9_7f4a_7c15;

impl<K: Hash, V> Shards<K, V> {
    fn shard(&self, key: &K) -> &RwLock<FastMap<K, V>> {
        let k = FixedState::with_seed(SHARD_SEED).hash_one(key) as usize % self.shards.len();
        &self.shards[k]
    }
}

/// What a cone is cached by: two nodes; or, for two pieces that have translates
/// elsewhere, their shapes' classes and the offset between their origins in steps of
/// [`Shapes::step`], so that translates of one pair of pieces (a grid of parts, a row
/// of bolts) share one cone.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
enum ConeKey {
    Nodes(u32, u32),
    Translates(u32, u32, [i64; 3]),
}

/// The pieces' shape classes: pieces whose vertices less their origin (the least
/// corner of their box) agree one to one within the rounding of a placement are
/// translates of one shape, and the first of them stands for the class. Within that
/// rounding, not within a tolerance: a stand-in moved by more would decide the close
/// pairs of a model's own pose otherwise than its own pieces do, while the rounding
/// is what any change of pose brings anyway.
struct Shapes {
    /// Per piece, its class and origin.
    of: Vec<(u32, Vec3)>,
    /// Per class, its first piece and how many pieces it has.
    classes: Vec<(u32, u32)>,
    /// The power of two nearest twice the rounding: offsets are taken in its steps,
    /// so that a stand-in lies within the rounding of where it stands in, and a
    /// model placed to the bit keeps its offsets exact.
    step: f64,
}

impl Shapes {
    /// The classes of `pieces`, whose vertices may be off by `rounding` (model units).
    fn of(pieces: &[(u32, &ConvexPiece)], rounding: f64) -> Shapes {
        // A vertex less its origin is off by twice the rounding.
        let reach = 2.0 * rounding;
        let cell = 2.0 * reach;
        // Per vertex count and cell of the box's extent, the classes there; per
        // class, its first piece's vertices less its origin by cell (empty where two
        // share a cell, so that nothing else joins it).
        let mut by_extent: FastMap<(usize, [i64; 3]), Vec<u32>> = FastMap::default();
        let mut grids: Vec<FastMap<[i64; 3], Vec3>> = Vec::new();
        let mut classes: Vec<(u32, u32)> = Vec::new();
        let of = pieces
            .iter()
            .enumerate()
            .map(|(k, (_, piece))| {
                let (origin, top) = piece.bounds();
                let relative: Vec<Vec3> = piece.vertices().iter().map(|v| *v - origin).collect();
                let extent = (relative.len(), top - origin);
                let class = cells_near(extent.1, cell, reach)
                    .find_map(|g| {
                        by_extent.get(&(extent.0, g))?.iter().copied().find(|&c| {
                            matches_one_to_one(&grids[c as usize], &relative, cell, reach)
                        })
                    })
                    .unwrap_or_else(|| {
                        let mut grid = FastMap::default();
                        for &u in &relative {
                            if grid.insert(cell_key(u, cell), u).is_some() {
                                grid.clear();
                                break;
                            }
                        }
                        grids.push(grid);
                        classes.push((k as u32, 0));
                        let c = classes.len() as u32 - 1;
                        by_extent
                            .entry((extent.0, cell_key(extent.1, cell)))
                            .or_default()
                            .push(c);
                        c
                    });
                classes[class as usize].1 += 1;
                (class, origin)
            })
            .collect();
        let step = (2.0 * rounding).log2().round().exp2();
        Shapes { of, classes, step }
    }

    /// The key of the cone of pieces `a` (moving) and `b`, with the stand-ins that
    /// give it (the first pieces of their classes) and the shift that puts the second
    /// where `b` lies from `a`, to a step (zero when `a` and `b` stand for
    /// themselves: a class of one piece shares no cone).
    fn key(&self, a: u32, b: u32) -> (ConeKey, (u32, u32), Vec3) {
        let ((ca, oa), (cb, ob)) = (self.of[a as usize], self.of[b as usize]);
        let ((a0, na), (b0, nb)) = (self.classes[ca as usize], self.classes[cb as usize]);
        if na < 2 || nb < 2 {
            return (ConeKey::Nodes(a, b), (a, b), Vec3::ZERO);
        }
        let steps = ((ob - oa) / self.step).round();
        let shift = steps * self.step - (self.of[b0 as usize].1 - self.of[a0 as usize].1);
        let steps = steps.as_i64vec3().to_array();
        (ConeKey::Translates(ca, cb, steps), (a0, b0), shift)
    }
}

/// Whether each of `points` lies within `reach` (per coordinate) of its own point of
/// `grid` (points by cells of side `cell`), none of them shared: with as many points
/// as the grid holds, the two sets are one within the reach.
fn matches_one_to_one(
    grid: &FastMap<[i64; 3], Vec3>,
    points: &[Vec3],
    cell: f64,
    reach: f64,
) -> bool {
    let mut used = FastSet::default();
    points.iter().all(|&u| {
        cells_near(u, cell, reach)
            .find(|g| {
                grid.get(g)
                    .is_some_and(|w| (*w - u).abs().max_element() <= reach)
            })
            .is_some_and(|g| used.insert(g))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::{uniform, unit_vector};

    /// The extent of `points` along `axis`.
    fn extent(points: &[Vec3], axis: Vec3) -> (f64, f64) {
        points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p.dot(axis)), hi.max(p.dot(axis)))
            })
    }

    #[test]
    fn an_outline_holds_its_part_along_every_axis_and_a_ball_is_its_sphere() {
        use parry3d_f64::query::{gjk::VoronoiSimplex, point};
        let mut rnd = uniform(0x2545_f491_4f6c_dd1d);
        let at = Vec3::new(3.0, -2.0, 5.0);
        let mut cloud = |f: &dyn Fn(&mut dyn FnMut() -> f64) -> Vec3| -> Vec<Vec3> {
            (0..2000).map(|_| at + f(&mut rnd)).collect()
        };
        let ball = cloud(&|r| unit_vector(&mut || r()) * 0.5);
        let slab = cloud(&|r| Vec3::new(r() * 2.0, r() * 0.5, r() * 0.1));
        let needle = cloud(&|r| Vec3::new(r() * 3.0, r() * 0.01, r() * 0.01));
        let flat = cloud(&|r| Vec3::new(r(), r(), 0.0));
        // A tessellated cylinder's vertices: the corners of each quad lie in one plane.
        use parry3d_f64::glamx::{DQuat, EulerRot};
        let turned = DQuat::from_euler(EulerRot::XYZ, 0.3, -1.1, 2.2);
        let lattice: Vec<Vec3> = (0..21 * 64)
            .map(|k| {
                let turn = (k % 64) as f64 / 64.0 * std::f64::consts::TAU;
                let p = Vec3::new(0.5 * turn.cos(), 0.5 * turn.sin(), (k / 64) as f64 / 10.0);
                at + turned * p
            })
            .collect();
        let clouds = [
            (ball, true),
            (slab, false),
            (needle, false),
            (flat, false),
            (lattice, false),
        ];
        for (points, round) in clouds {
            let outline = Outline::of(points.clone(), 0.0);
            assert_eq!(outline.points.len() == 1, round);
            for _ in 0..100 {
                let axis = unit_vector(&mut rnd);
                let (lo, hi) = extent(&outline.points, axis);
                let (plo, phi) = extent(&points, axis);
                assert!(plo >= lo - outline.slack - 1e-12 && phi <= hi + outline.slack + 1e-12);
            }
            // The slack from the kept points' facets is the distance GJK finds to their
            // hull, not a looser bound.
            if !round {
                let hull = PointHull(&outline.points);
                let gjk = points
                    .iter()
                    .map(|&p| {
                        let simplex = &mut VoronoiSimplex::new();
                        let near =
                            point::local_point_projection_on_support_map(&hull, simplex, p, true);
                        p.distance(near.point)
                    })
                    .fold(0.0, f64::max);
                assert!(gjk > 1e-3 && (outline.slack - gjk).abs() <= 1e-9 * gjk);
            }
        }
    }

    #[test]
    fn copies_placed_with_rounding_share_a_class_and_their_cone_key_but_a_nudged_one_not() {
        let mut rnd = uniform(0x9e37_79b9_7f4a_7c15);
        let shape: Vec<Vec3> = (0..40).map(|_| unit_vector(&mut rnd) * 0.3).collect();
        let at = |c: Vec3, shape: &[Vec3]| {
            ConvexPiece::hull(&shape.iter().map(|v| c + *v).collect::<Vec<_>>()).unwrap()
        };
        // 0.1 steps are not representable: the copies' vertices less their origins
        // differ in the last bits.
        let places: Vec<Vec3> = (0..4).map(|k| Vec3::splat(0.1 * k as f64 + 0.05)).collect();
        let mut pieces: Vec<ConvexPiece> = places.iter().map(|c| at(*c, &shape)).collect();
        let mut nudged = shape.clone();
        nudged[7].x += 1e-9;
        pieces.push(at(places[1] + Vec3::X, &nudged));
        let relative = |p: &ConvexPiece| {
            let mut bits: Vec<[u64; 3]> = p
                .vertices()
                .iter()
                .map(|v| (*v - p.bounds().0).to_array().map(f64::to_bits))
                .collect();
            bits.sort_unstable();
            bits
        };
        assert!((1..4).any(|k| relative(&pieces[k]) != relative(&pieces[0])));
        let listed: Vec<(u32, &ConvexPiece)> = pieces.iter().map(|p| (0, p)).collect();
        let rounding = PLACEMENT_ROUNDING * 2.0;
        let shapes = Shapes::of(&listed, rounding);
        let classes: Vec<u32> = shapes.of.iter().map(|o| o.0).collect();
        assert_eq!(classes, vec![0, 0, 0, 0, 1]);
        // Equal offsets, one key; the stand-ins placed within the rounding of the pair.
        let keys: Vec<ConeKey> = (0..3).map(|k| shapes.key(k, k + 1).0).collect();
        assert!(keys
            .iter()
            .all(|k| *k == keys[0] && matches!(k, ConeKey::Translates(..))));
        for (a, b) in [(0, 1), (1, 2), (2, 3), (0, 3), (3, 1)] {
            let (_, (a0, b0), shift) = shapes.key(a, b);
            let offset = |a: u32, b: u32| shapes.of[b as usize].1 - shapes.of[a as usize].1;
            let off = offset(a0, b0) + shift - offset(a, b);
            assert!(off.abs().max_element() <= rounding, "{a} {b}: {off}");
        }
        assert!(matches!(shapes.key(0, 4).0, ConeKey::Nodes(0, 4)));
    }
}
