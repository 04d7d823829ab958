//! Blocking over all instances: the strong NDBG's (Latombe & Wilson §4–§5), where a
//! piece pair blocks along every direction in which it blocks in some instance, and
//! the weak NDBG's (§6), where it blocks only where it blocks in every instance.
//!
//! Strong: the cone over the region the pair's Minkowski difference sweeps as the
//! parameters span their zones.
//! For pieces `a` (moving, of part i) and `b` (of part j), the difference is
//! `b(δ) + τj(δ) − a(δ) − τi(δ)`, every vertex of it linear in δ. The parameters
//! split three ways: those of the pieces' own planes that do not move the parts and
//! only grow them (J: their largest values hold every instance),
//! those that only move the parts (K: the difference sweeps along a zonotope), and
//! the others, which move the parts or move a plane inward (a datum's opposite face)
//! (L, coupled: the region is the hull over their extreme
//! values, since each vertex's positions are convex combinations of its positions
//! there). So the swept region is `hull(∪_L-corners D(c)) ⊕ W_K`, exactly where
//! the union is convex, and a region holding it always.

use super::{Linear, Variation};
use crate::blocking::{Motion, Region};
use crate::geom::convex::convex_hull;
use crate::geom::{
    difference_relation, enclosing_cone, Cone, ConvexPiece, PairRelation, Separation, Vec3,
};
use crate::model::tolerance::PARALLEL;
use crate::model::{Assembly, Tolerance};
use std::sync::Arc;

/// Coupled parameters beyond this many are taken as if uncoupled (each vertex within a
/// cube as wide as its moves, the part over its zone): a larger region, still holding
/// every instance's, of 2^this corners at most.
const COUPLED: usize = 10;

/// Up to this many points, a swept difference is kept as points (support queries
/// scan them); beyond, as its hull's vertices.
const HULLED_BEYOND: usize = 256;

/// A product's pieces with their variation, as the motions over its instances ask.
struct Instances {
    variation: Arc<Variation>,
    /// Per piece of the assembly, its part and its index there.
    owners: Vec<(usize, usize)>,
    /// How much nearer than nominal any two pieces' points come in any instance.
    reach: f64,
}

impl Instances {
    fn of(assembly: &Assembly) -> Option<Instances> {
        let variation = Arc::new(assembly.variation.clone()?);
        let owners = assembly
            .parts
            .iter()
            .enumerate()
            .flat_map(|(i, p)| (0..p.pieces.len()).map(move |k| (i, k)))
            .collect();
        let zones: Vec<f64> = variation
            .parameters
            .iter()
            .map(|p| p.zone.lo.abs().max(p.zone.hi.abs()))
            .collect();
        let farthest = |l: &Linear| -> f64 {
            l.columns()
                .iter()
                .map(|&(p, c)| c.length() * zones[p as usize])
                .sum()
        };
        let mut vertex: f64 = 0.0;
        for (i, part) in assembly.parts.iter().enumerate() {
            for (k, piece) in part.pieces.iter().enumerate() {
                for v in 0..piece.vertices().len() {
                    vertex = vertex.max(farthest(variation.vertex(i, k, v)));
                }
            }
        }
        let position = (0..assembly.parts.len())
            .map(|i| farthest(variation.position(i)))
            .fold(0.0, f64::max);
        Some(Instances {
            variation,
            owners,
            reach: 2.0 * (vertex + position),
        })
    }

    /// How part `b` moves relative to part `a`.
    fn relative(&self, a: usize, b: usize) -> Linear {
        let v = &self.variation;
        v.position(b).plus(&v.position(a).scaled(-1.0))
    }
}

/// Which instances a piece pair must block in to block.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Over {
    /// Some instance: the strong NDBG, whose plans work for every instance.
    Some,
    /// Every instance: the weak NDBG, where no plan means no instance comes apart.
    Every,
}

/// Translations to infinity over the instances a product's tolerances allow.
pub struct Toleranced {
    instances: Instances,
    over: Over,
}

impl Toleranced {
    /// The blocking of `assembly`'s instances `over` some or every instance (`None`
    /// without tolerances).
    pub fn of(assembly: &Assembly, over: Over) -> Option<Toleranced> {
        Instances::of(assembly).map(|instances| Toleranced { instances, over })
    }

    /// The strong NDBG's motion ([`Over::Some`]).
    pub fn strong(assembly: &Assembly) -> Option<Toleranced> {
        Toleranced::of(assembly, Over::Some)
    }

    /// The weak NDBG's motion ([`Over::Every`]).
    pub fn weak(assembly: &Assembly) -> Option<Toleranced> {
        Toleranced::of(assembly, Over::Every)
    }

    /// Points whose hull holds every instance's Minkowski difference of piece
    /// `moving` (at `a`) and piece `staying` (at `b`).
    pub fn swept_difference(
        &self,
        (a, moving): ((usize, usize), &ConvexPiece),
        (b, staying): ((usize, usize), &ConvexPiece),
    ) -> Vec<Vec3> {
        let v = &self.instances.variation;
        let zone = |p: u32| v.parameters[p as usize].zone;
        // Per parameter of the two pieces' planes, whether it only grows them (no
        // plane moves inward with it: a datum's opposite face does).
        let mut own: Vec<(u32, bool)> = [(a, moving), (b, staying)]
            .iter()
            .flat_map(|&((part, piece), c)| {
                (0..c.normals().len()).flat_map(move |f| {
                    v.plane_form(part, piece, f)
                        .iter()
                        .map(|&(p, k)| (p, k > 0.0))
                })
            })
            .collect();
        own.sort_unstable();
        own.dedup_by(|x, y| {
            x.0 == y.0 && {
                y.1 &= x.1;
                true
            }
        });
        let delta = self.instances.relative(a.0, b.0);
        let moves = |p: u32| delta.columns().iter().any(|c| c.0 == p);
        let coupled_here = |&(p, grows): &(u32, bool)| moves(p) || !grows;
        let mut coupled: Vec<(u32, bool)> = own.iter().copied().filter(coupled_here).collect();
        let grown: Vec<u32> = own
            .iter()
            .filter(|x| !coupled_here(x))
            .map(|x| x.0)
            .collect();
        let mut sliding: Vec<u32> = delta
            .columns()
            .iter()
            .map(|c| c.0)
            .filter(|p| own.binary_search_by_key(p, |x| x.0).is_err())
            .collect();
        // Beyond the corners' budget, a parameter's vertex moves sweep a cube each way
        // (as far as any vertex of either piece moves with it), its part's along its
        // column.
        let mut widen = 0.0;
        if coupled.len() > COUPLED {
            for (p, _) in coupled.split_off(COUPLED) {
                let z = zone(p);
                let reach = |(part, piece): (usize, usize), c: &ConvexPiece| {
                    (0..c.vertices().len())
                        .flat_map(|k| {
                            v.vertex(part, piece, k)
                                .columns()
                                .iter()
                                .filter(|x| x.0 == p)
                                .map(|x| x.1.length())
                        })
                        .fold(0.0, f64::max)
                };
                widen += (reach(a, moving) + reach(b, staying)) * z.lo.abs().max(z.hi.abs());
                sliding.push(p);
            }
        }
        let coupled: Vec<u32> = coupled.into_iter().map(|x| x.0).collect();
        let mut values = vec![0.0; v.parameter_count()];
        for &p in &grown {
            values[p as usize] = zone(p).hi;
        }
        let coupled_delta = Linear::of(
            delta
                .columns()
                .iter()
                .copied()
                .filter(|c| coupled.contains(&c.0)),
        );
        let mut points: Vec<Vec3> = Vec::new();
        for corner in 0..1usize << coupled.len() {
            for (k, &p) in coupled.iter().enumerate() {
                let z = zone(p);
                values[p as usize] = if corner >> k & 1 == 1 { z.hi } else { z.lo };
            }
            let at = |(part, piece): (usize, usize), c: &ConvexPiece| -> Vec<Vec3> {
                c.vertices()
                    .iter()
                    .enumerate()
                    .map(|(k, x)| *x + v.vertex(part, piece, k).at(&values))
                    .collect()
            };
            let shift = coupled_delta.at(&values);
            let (va, vb) = (at(a, moving), at(b, staying));
            points.extend(
                vb.iter()
                    .flat_map(|y| va.iter().map(move |x| *y - *x + shift)),
            );
        }
        points = hull_points(points);
        // The zonotope, its parallel segments (a stack's thicknesses) summed into one.
        let mut segments: Vec<(Vec3, f64, f64)> = Vec::new();
        for p in sliding {
            let Some(&(_, column)) = delta.columns().iter().find(|c| c.0 == p) else {
                continue;
            };
            let length = column.length();
            let mut u = column / length;
            if u.x < 0.0 || (u.x == 0.0 && (u.y < 0.0 || (u.y == 0.0 && u.z < 0.0))) {
                u = -u;
            }
            let z = zone(p);
            let (t0, t1) = (column.dot(u) * z.lo, column.dot(u) * z.hi);
            match segments.iter_mut().find(|s| (s.0 - u).length() <= PARALLEL) {
                Some(s) => (s.1, s.2) = (s.1 + t0.min(t1), s.2 + t0.max(t1)),
                None => segments.push((u, t0.min(t1), t0.max(t1))),
            }
        }
        for axis in [Vec3::X, Vec3::Y, Vec3::Z] {
            if widen > 0.0 {
                segments.push((axis, -widen, widen));
            }
        }
        for (u, lo, hi) in segments {
            let mut swept: Vec<Vec3> = points.iter().map(|x| *x + u * lo).collect();
            swept.extend(points.iter().map(|x| *x + u * hi));
            points = hull_points(swept);
        }
        points
    }
}

/// Points whose hull is that of `points`: its vertices where there are many (the
/// points themselves where they span no volume).
fn hull_points(points: Vec<Vec3>) -> Vec<Vec3> {
    if points.len() <= HULLED_BEYOND {
        return points;
    }
    match convex_hull(&points) {
        Some((vertices, _)) => vertices,
        None => points,
    }
}

/// ±1 by bit `bit` of `k`.
fn corner(k: usize, bit: usize) -> f64 {
    if k & bit == 0 {
        -1.0
    } else {
        1.0
    }
}

impl Toleranced {
    /// The vertices of what every instance's Minkowski difference of piece `moving`
    /// (at `a`) and piece `staying` (at `b`) holds (none where that has no volume).
    /// With the pieces' shapes kept, the difference keeps its facet normals and each
    /// facet's support is linear in δ, so that region is the difference with every
    /// facet at its least support over the zones. Where several pieces of a part
    /// block in different instances and none in all, the weak blocking has no arc
    /// (fewer arcs than the paper's weak NDBG): a plan of every instance is still a
    /// plan of it, so where it has none, no instance can be taken apart.
    pub fn common_difference(
        &self,
        (a, moving): ((usize, usize), &ConvexPiece),
        (b, staying): ((usize, usize), &ConvexPiece),
        tol: &Tolerance,
    ) -> Vec<Vec3> {
        let v = &self.instances.variation;
        let points: Vec<Vec3> = staying
            .vertices()
            .iter()
            .flat_map(|y| moving.vertices().iter().map(move |x| *y - *x))
            .collect();
        let Some(nominal) = ConvexPiece::hull(&points) else {
            return Vec::new();
        };
        let delta = self.instances.relative(a.0, b.0);
        let farthest = |c: &ConvexPiece, n: Vec3| {
            (0..c.vertices().len())
                .max_by(|&i, &j| n.dot(c.vertices()[i]).total_cmp(&n.dot(c.vertices()[j])))
                .expect("a piece has vertices")
        };
        let planes: Vec<(Vec3, f64)> = nominal
            .normals()
            .iter()
            .map(|&n| {
                let (y, x) = (farthest(staying, n), farthest(moving, -n));
                let h = n.dot(staying.vertices()[y] - moving.vertices()[x]);
                let motion = v
                    .vertex(b.0, b.1, y)
                    .plus(&delta)
                    .plus(&v.vertex(a.0, a.1, x).scaled(-1.0));
                let least: f64 = motion
                    .columns()
                    .iter()
                    .map(|&(p, c)| {
                        let z = v.parameters[p as usize].zone;
                        (n.dot(c) * z.lo).min(n.dot(c) * z.hi)
                    })
                    .sum();
                (n, h + least)
            })
            .collect();
        vertices_of(&planes, tol)
    }
}

/// The vertices of `{x : n·x <= h}` over `planes` (bounded), from every three planes
/// meeting in one point inside the others.
fn vertices_of(planes: &[(Vec3, f64)], tol: &Tolerance) -> Vec<Vec3> {
    let mut out = Vec::new();
    let k = planes.len();
    for i in 0..k {
        for j in i + 1..k {
            for l in j + 1..k {
                let [(a, ha), (b, hb), (c, hc)] = [planes[i], planes[j], planes[l]];
                let m = parry3d_f64::glamx::DMat3::from_cols(a, b, c).transpose();
                if m.determinant().abs() < super::INDEPENDENT {
                    continue;
                }
                let x = m.inverse() * Vec3::new(ha, hb, hc);
                if planes.iter().all(|(n, h)| n.dot(x) <= h + tol.length()) {
                    out.push(x);
                }
            }
        }
    }
    out
}

impl Motion for Toleranced {
    /// Strong: the cone over the swept difference (from support queries alone where
    /// the pieces lie apart along the nominal gap's direction in every instance).
    /// Weak: the cone over the common difference (none where it has no volume).
    fn relation(
        &self,
        (a, b): (u32, u32),
        moving: &ConvexPiece,
        staying: &ConvexPiece,
        tol: &Tolerance,
        separation: Separation,
    ) -> Option<PairRelation> {
        let pieces = (
            (self.instances.owners[a as usize], moving),
            (self.instances.owners[b as usize], staying),
        );
        match self.over {
            Over::Some => {
                let points = self.swept_difference(pieces.0, pieces.1);
                if let Separation::Apart(s) = separation {
                    if let Some(cone) = enclosing_cone(&[Vec3::ZERO], &points, tol, s) {
                        return Some(PairRelation::Blocks(cone));
                    }
                }
                difference_relation(&ConvexPiece::hull(&points)?, tol)
            }
            Over::Every => {
                match ConvexPiece::hull(&self.common_difference(pieces.0, pieces.1, tol)) {
                    Some(common) => difference_relation(&common, tol),
                    None => Some(PairRelation::Free),
                }
            }
        }
    }

    /// Strong: the nominal bound with the staying points widened by the reach every
    /// way (a cube holding the ball of that radius), which holds every instance's
    /// difference. Weak: the nominal bound (what blocks in every instance blocks in
    /// the nominal one).
    fn bound(
        &self,
        moving: &[Vec3],
        staying: &[Vec3],
        tol: &Tolerance,
        towards: Vec3,
    ) -> Option<Cone> {
        let r = self.reach();
        let widened: Vec<Vec3> = staying
            .iter()
            .flat_map(|p| {
                (0..8).map(move |k| *p + Vec3::new(corner(k, 1), corner(k, 2), corner(k, 4)) * r)
            })
            .collect();
        enclosing_cone(moving, &widened, tol, towards)
    }

    fn reaches_apart(&self) -> bool {
        true
    }

    fn reach(&self) -> f64 {
        match self.over {
            Over::Some => self.instances.reach,
            Over::Every => 0.0,
        }
    }

    fn shares_translates(&self) -> bool {
        false
    }

    /// Weak, in the plane: the large cones, exactly ([`super::large`]).
    fn part_regions(&self, assembly: &Assembly, tol: &Tolerance) -> Vec<Region> {
        match self.over {
            Over::Every if assembly.planar => {
                super::large::large_cone_regions(&self.instances.variation, assembly, tol)
            }
            _ => Vec::new(),
        }
    }
}
