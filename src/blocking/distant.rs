//! The broad phase for piece pairs outside the arrangement: projections across a
//! direction swept against each other (parts, then their pieces), each pair's cone
//! computed once when first met.

use super::{Dbg, Motion, PartPair, Region};
use crate::error::{Error, Overlap, Result};
use crate::geom::{
    separation, separation_by_axes, Cone, FastMap, FastSet, PairRelation, Separation, Vec3,
};
use crate::model::{Assembly, PartSet, Tolerance};
use rayon::prelude::*;
use std::collections::{HashMap, HashSet};
use std::sync::{Arc, RwLock};

/// How many axes across a direction the distant pieces' projections are compared on.
const ACROSS: usize = 8;

/// Lowest and highest extents along the axes across a direction, and along it (last).
#[derive(Clone, Copy)]
struct Extents {
    lo: [f64; ACROSS + 1],
    hi: [f64; ACROSS + 1],
}

impl Extents {
    fn grow(&mut self, other: &Extents) {
        for i in 0..=ACROSS {
            self.lo[i] = self.lo[i].min(other.lo[i]);
            self.hi[i] = self.hi[i].max(other.hi[i]);
        }
    }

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

/// Calls `pair(a, b)` for the items `a` of `first` and `b` of `second` (each sorted
/// by its lowest extent along the first axis) whose projections across the
/// direction meet: each list swept against the other, so that items of one list are
/// never compared with each other. Each pair once, from the one that starts first
/// (ties: from `first`).
fn sweep_between(
    first: &[u32],
    second: &[u32],
    extents: &[Extents],
    margin: f64,
    mut pair: impl FnMut(u32, u32),
) {
    scan(first, second, extents, margin, false, &mut |a, b| {
        pair(a, b)
    });
    scan(second, first, extents, margin, true, &mut |b, a| pair(a, b));
}

/// For each item of `from`, the items of `into` that start at or after it (strictly
/// after, if `strict`) and whose projections meet it (both lists sorted by their
/// lowest extent along the first axis).
fn scan(
    from: &[u32],
    into: &[u32],
    extents: &[Extents],
    margin: f64,
    strict: bool,
    pair: &mut impl FnMut(u32, u32),
) {
    let mut start = 0;
    for &a in from {
        let ea = &extents[a as usize];
        while start < into.len() && {
            let lo = extents[into[start] as usize].lo[0];
            lo < ea.lo[0] || (strict && lo == ea.lo[0])
        } {
            start += 1;
        }
        for &b in &into[start..] {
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

/// A site's direction and side, by their bits.
type SiteKey = ([u64; 3], [u64; 3]);

/// How two pieces lie, as far as the arrangement needs to know.
enum Found {
    /// Apart, or free of each other along every direction.
    Apart,
    /// The moving piece's part is blocked by the other's in the cone; whether the
    /// pieces touch.
    Blocks(PartPair, Cone, bool),
    /// Interpenetrating this deep (model units); whether that is slight enough to
    /// suggest a tolerance for.
    Overlap(PartPair, f64, bool),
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
/// their projections across it, with each pair's cone computed once when first met.
pub(super) struct Distant {
    pieces: Vec<PieceRef>,
    included: FastSet<(u32, u32)>,
    cones: ConeCache,
    /// Per site (direction and side, by their bits), the arcs the distant pairs gave
    /// there when first asked.
    sites: RwLock<FastMap<SiteKey, Vec<PartPair>>>,
    tolerance: Tolerance,
    motion: Arc<dyn Motion>,
    part_count: usize,
}

impl Distant {
    pub(super) fn new(
        assembly: &Assembly,
        tolerance: Tolerance,
        motion: Arc<dyn Motion>,
    ) -> Distant {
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
            sites: Default::default(),
            tolerance,
            motion,
            part_count: assembly.parts.len(),
        }
    }

    /// Every pair of pieces of different parts.
    pub(super) fn all_pairs(&self) -> Vec<(u32, u32)> {
        let n = self.pieces.len() as u32;
        (0..n)
            .flat_map(|a| (a + 1..n).map(move |b| (a, b)))
            .filter(|&(a, b)| self.pieces[a as usize].part != self.pieces[b as usize].part)
            .collect()
    }

    /// The pairs of pieces of different parts whose bounding boxes come within the
    /// tolerance: all that can touch or interfere (sweep and prune along x).
    pub(super) fn near_pairs(&self) -> Vec<(u32, u32)> {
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
    pub(super) fn include(
        &mut self,
        assembly: &Assembly,
        pairs: &[(u32, u32)],
        contacts_only: bool,
    ) -> Result<(Vec<Region>, Vec<PartPair>)> {
        let found = pairs
            .par_iter()
            .map(|&(a, b)| self.relation(a, b, contacts_only))
            .collect::<Vec<_>>()
            .into_iter()
            .collect::<std::result::Result<Vec<_>, _>>()
            .map_err(|(a, b)| {
                let name = |p: u32| &assembly.parts[self.pieces[p as usize].part as usize].name;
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
        let mut contacts = HashSet::new();
        for (&pair, f) in pairs.iter().zip(found) {
            let Found::Blocks((i, j), cone, touching) = f else {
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

    /// How pieces `a` (moving) and `b` lie (`Apart` for a pair apart when only
    /// contacts are asked for); the pair itself if it is degenerate.
    fn relation(
        &self,
        a: u32,
        b: u32,
        contacts_only: bool,
    ) -> std::result::Result<Found, (u32, u32)> {
        let (pa, pb) = (&self.pieces[a as usize], &self.pieces[b as usize]);
        let separation = self.separation(a, b);
        let touching = matches!(separation, Separation::Near);
        if contacts_only && !touching {
            return Ok(Found::Apart);
        }
        let t = &self.tolerance;
        match self.motion.relation(&pa.piece, &pb.piece, t, separation) {
            Some(PairRelation::Blocks(cone)) => {
                Ok(Found::Blocks((pa.part, pb.part), cone, touching))
            }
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
    /// at `d` (beside it towards `side`, for a face), except for part pairs `skip`
    /// says are known.
    pub(super) fn blocking(
        &self,
        d: Vec3,
        side: Vec3,
        skip: impl Fn(u32, u32) -> bool,
    ) -> Vec<PartPair> {
        // Part pairs decided (known, or found blocking), one bit each: most piece
        // pairs met belong to one.
        let n = self.part_count;
        let mut decided = fixedbitset::FixedBitSet::with_capacity(n * n);
        let mut found: Vec<PartPair> = Vec::new();
        self.ahead_along(
            d,
            |i, j| !(skip(i, j) && skip(j, i)),
            |m, s| {
                let parts = (self.pieces[m as usize].part, self.pieces[s as usize].part);
                let k = parts.0 as usize * n + parts.1 as usize;
                if decided.contains(k) {
                    return;
                }
                let known = skip(parts.0, parts.1);
                if known || self.blocks_beside(m, s, d, side) {
                    decided.insert(k);
                    if !known {
                        found.push(parts);
                    }
                }
            },
        );
        found.sort_unstable();
        found
    }

    /// [`Distant::blocking`] at a site of the arrangement, except for the arcs in
    /// `included` (the site's DBG from the arrangement's regions), remembered across
    /// rounds: regions only join the arrangement, so what the distant pairs gave
    /// beyond the included arcs of an earlier round, less the arcs now included, is
    /// what they give now.
    pub(super) fn blocking_at(&self, d: Vec3, side: Vec3, included: &Dbg) -> Vec<PartPair> {
        let key = (
            d.to_array().map(f64::to_bits),
            side.to_array().map(f64::to_bits),
        );
        if let Some(far) = self.sites.read().expect("site cache").get(&key) {
            return far
                .iter()
                .filter(|a| !included.has(a.0, a.1))
                .copied()
                .collect();
        }
        let far = self.blocking(d, side, |i, j| included.has(i, j));
        self.sites
            .write()
            .expect("site cache")
            .insert(key, far.clone());
        far
    }

    /// For each of `arcs` at `d`, the piece pair that gives it deepest (`d` farthest
    /// inside its cone, in steps of the angle tolerance so that rounding does not
    /// decide; the lower pair of equal depths, so that the pose does not): what an
    /// unimplied arc brings into the arrangement. One is enough, and the deepest
    /// covers the most around `d`: where its cone ends before the arc does, the next
    /// round's cells there bring in the next pair, so a surface's hundreds of face
    /// pairs along `d` do not all come in. One sweep over the pieces of the arcs'
    /// parts.
    pub(super) fn pairs_giving(&self, d: Vec3, side: Vec3, arcs: &[PartPair]) -> Vec<(u32, u32)> {
        if arcs.is_empty() {
            return Vec::new();
        }
        let angle = self.tolerance.angle();
        let mut deepest: FastMap<PartPair, (i64, (u32, u32))> = FastMap::default();
        self.ahead_along(
            d,
            |i, j| arcs.contains(&(i, j)) || arcs.contains(&(j, i)),
            |m, s| {
                let arc = (self.pieces[m as usize].part, self.pieces[s as usize].part);
                if !arcs.contains(&arc) {
                    return;
                }
                let depth = self.with_cone(m, s, |c| {
                    c.filter(|c| c.contains_beside(d, side, angle))
                        .map(|c| (c.clearance(d) / angle).round() as i64)
                });
                if let Some(depth) = depth {
                    let pair = (m.min(s), m.max(s));
                    let best = deepest.entry(arc).or_insert((depth, pair));
                    *best = (*best).min((depth, pair));
                }
            },
        );
        deepest.into_values().map(|(_, pair)| pair).collect()
    }

    fn blocks_beside(&self, m: u32, s: u32, d: Vec3, side: Vec3) -> bool {
        self.with_cone(m, s, |c| {
            c.is_some_and(|c| c.contains_beside(d, side, self.tolerance.angle()))
        })
    }

    /// [`Cone::boundary_distance`] over the distant pairs that come near along `d`
    /// (infinite when none does).
    pub(super) fn boundary_distance(&self, d: Vec3) -> f64 {
        let mut least = f64::INFINITY;
        self.ahead_along(
            d,
            |_, _| true,
            |m, s| {
                if let Some(b) = self.with_cone(m, s, |c| c.map(|c| c.boundary_distance(d))) {
                    least = least.min(b);
                }
            },
        );
        least
    }

    /// Calls `visit(moving, staying)` for every distant pair of pieces of different
    /// parts `want`ed whose projections across `d` overlap (by [`ACROSS`] axes spread
    /// over the half turn, each piece's vertices projected), with the staying one
    /// reaching ahead of the moving one's back, every extent grown by what the
    /// tolerance lets a blocked direction lean (a cone that holds `d` within the
    /// tolerance holds a direction whose sweep overlaps). Several axes, not a box:
    /// the thin faces of a curved surface, at every angle across `d`, have boxes that
    /// meet far more often than the faces do. Sweep and prune twice: parts whose
    /// projections overlap, then the pieces of each such pair, so that the many
    /// pieces of one part never stand in each other's way.
    fn ahead_along(
        &self,
        d: Vec3,
        want: impl Fn(u32, u32) -> bool,
        mut visit: impl FnMut(u32, u32),
    ) {
        if !self.motion.reaches_apart() {
            return;
        }
        let margin =
            self.tolerance.contact_reach() + self.tolerance.angle() * self.tolerance.size();
        let (u, w) = crate::geom::basis(d);
        let mut axes = [d; ACROSS + 1];
        for (i, axis) in axes.iter_mut().take(ACROSS).enumerate() {
            let (sin, cos) = (i as f64 * std::f64::consts::PI / ACROSS as f64).sin_cos();
            *axis = u * cos + w * sin;
        }
        let empty = Extents {
            lo: [f64::INFINITY; ACROSS + 1],
            hi: [f64::NEG_INFINITY; ACROSS + 1],
        };
        // Per piece and per part: its lowest and highest extent along each axis (the
        // last one d); per part its pieces, by their lowest along the first axis.
        let mut parts = vec![empty; self.part_count];
        let mut members: Vec<Vec<u32>> = vec![Vec::new(); self.part_count];
        let pieces: Vec<Extents> = self
            .pieces
            .iter()
            .enumerate()
            .map(|(k, p)| {
                let mut e = empty;
                for v in p.piece.vertices() {
                    for (i, axis) in axes.iter().enumerate() {
                        let x = v.dot(*axis);
                        e.lo[i] = e.lo[i].min(x);
                        e.hi[i] = e.hi[i].max(x);
                    }
                }
                parts[p.part as usize].grow(&e);
                members[p.part as usize].push(k as u32);
                e
            })
            .collect();
        let by_first = |list: &mut Vec<u32>, of: &[Extents]| {
            list.sort_by(|&x, &y| of[x as usize].lo[0].total_cmp(&of[y as usize].lo[0]));
        };
        let mut order: Vec<u32> = (0..self.part_count as u32).collect();
        by_first(&mut order, &parts);
        for m in &mut members {
            by_first(m, &pieces);
        }
        sweep(&order, &parts, margin, |i, j| {
            if !want(i, j) {
                return;
            }
            let (a, b) = (&members[i as usize], &members[j as usize]);
            sweep_between(a, b, &pieces, margin, |a, b| {
                if self.included.contains(&(a.min(b), a.max(b))) {
                    return;
                }
                let (ea, eb) = (&pieces[a as usize], &pieces[b as usize]);
                // Moving m meets staying s only if s reaches ahead of m's back.
                if eb.hi[ACROSS] + margin > ea.lo[ACROSS] {
                    visit(a, b);
                }
                if ea.hi[ACROSS] + margin > eb.lo[ACROSS] {
                    visit(b, a);
                }
            });
        });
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
    pub(super) fn blocks(&self, d: Vec3, moving: &PartSet, staying: &PartSet) -> bool {
        if !self.motion.reaches_apart() {
            return false;
        }
        let angle = self.tolerance.angle();
        let indices = |parts: &PartSet| -> Vec<u32> {
            (0..self.pieces.len() as u32)
                .filter(|&k| parts.contains(self.pieces[k as usize].part))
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
                    && self.with_cone(m, s, |c| c.is_some_and(|c| c.contains(d, angle)))
            })
        })
    }

    /// `f` of the cone of piece `m` moving against piece `s` (`None` when it does
    /// not block), the cone computed once. `f` runs under the cache's read lock:
    /// no reference count is taken, as sweeps look cones up by the million from
    /// both threads.
    fn with_cone<R>(&self, m: u32, s: u32, f: impl FnOnce(Option<&Cone>) -> R) -> R {
        let shard = self.cones.shard(m, s);
        if let Some(c) = shard.read().expect("cone cache").get(&(m, s)) {
            return f(c.as_ref());
        }
        let (pm, ps) = (&self.pieces[m as usize], &self.pieces[s as usize]);
        let cone =
            match self
                .motion
                .relation(&pm.piece, &ps.piece, &self.tolerance, self.separation(m, s))
            {
                Some(PairRelation::Blocks(c)) => Some(c),
                _ => None,
            };
        let answer = f(cone.as_ref());
        shard.write().expect("cone cache").insert((m, s), cone);
        answer
    }
}

/// Cones of distant piece pairs, computed on first use from any thread: sharded so
/// that threads rarely share a lock, with a fast hash (lookups dominate the sweeps).
struct ConeCache {
    shards: Vec<RwLock<ConeMap>>,
}

type ConeMap = FastMap<(u32, u32), Option<Cone>>;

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
