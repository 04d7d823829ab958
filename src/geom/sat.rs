//! The separating-axis test, the one routine every exact convex-pair query uses
//! (blocking cones, separations, the replay's sweep depths).
//!
//! For convex polytopes A (moving) and B (staying), M = B ⊖ A is convex, its facet
//! normals among B's facet normals, A's reversed and the cross products of an edge of
//! each. The support of M along `n`, h(n) = max_B n·y − min_A n·x, is negative along
//! some axis exactly when the two are apart; when they overlap, the least h over the
//! axes is the penetration depth.

use super::convex::PointHull;
use super::{ConvexPiece, Vec3};
use crate::model::tolerance::PARALLEL;

/// A convex polytope as the test sees it: vertices, facet normals and edge
/// directions (no faces needed, so a sweep's hull need never be built).
#[derive(Clone, Copy, Debug)]
pub struct Polytope<'a> {
    pub vertices: &'a [Vec3],
    pub normals: &'a [Vec3],
    pub edges: &'a [Vec3],
}

impl<'a> Polytope<'a> {
    /// The same polytope with only `edges` for cross products (those that can meet).
    pub fn with_edges(self, edges: &'a [Vec3]) -> Polytope<'a> {
        Polytope { edges, ..self }
    }
}

/// A candidate facet normal `n` of M with M's support h(n) (M lies on n·x ≤ h), and
/// the sine of its two edges for an edge product (1 for a facet's normal): how well
/// its direction is known, since each edge's is only to the angle tolerance.
#[derive(Clone, Copy, Debug)]
pub struct Axis {
    pub normal: Vec3,
    pub support: f64,
    pub sine: f64,
}

/// Every candidate axis: B's normals, A's reversed, then both signs of each edge
/// product. Products of edges within `parallel` (a sine) of each other are no axis:
/// their direction is rounding noise.
pub fn axis_supports(moving: Polytope, staying: Polytope, parallel: f64) -> Vec<Axis> {
    candidate_axes(moving, staying, parallel)
        .into_iter()
        .map(|(normal, sine)| Axis {
            normal,
            support: support(moving, staying, normal),
            sine,
        })
        .collect()
}

/// The candidate axes of [`axis_supports`], each with its sine, in that order.
fn candidate_axes(moving: Polytope, staying: Polytope, parallel: f64) -> Vec<(Vec3, f64)> {
    let mut axes: Vec<(Vec3, f64)> = staying.normals.iter().map(|n| (*n, 1.0)).collect();
    axes.extend(moving.normals.iter().map(|n| (-*n, 1.0)));
    for e in staying.edges {
        for f in moving.edges {
            let n = e.cross(*f);
            let sine = n.length();
            if sine > parallel.max(PARALLEL) {
                let n = n / sine;
                axes.extend([(n, sine), (-n, sine)]);
            }
        }
    }
    axes
}

/// Of [`axis_supports`], the first axis of least support and, in their order, every
/// axis whose support is at most `within`; the supports of the others are never
/// found. Curved pieces in contact have thousands of edge products, most far from
/// the contact (Chair_agam: 13 million axes, each support a pass over about 600
/// vertices). Along any unit `n`, the support over a few of each piece's vertices
/// (those extreme along fixed directions) is at most the support over all of them,
/// so the axes are taken by that lower bound, least first, until it is above both
/// the least support found and `within` (Chair_agam: 13 % of the supports found).
pub fn least_axes(
    moving: Polytope,
    staying: Polytope,
    parallel: f64,
    within: f64,
) -> Option<(Axis, Vec<Axis>)> {
    let axes = candidate_axes(moving, staying, parallel);
    // Where the extreme vertices are not much fewer than all, the bound costs what a
    // support does: every axis is taken, in order (a bound of −∞ never stops). Each
    // piece has one at least, so 8 vertices or fewer (two triangles) never pay.
    let total = moving.vertices.len() + staying.vertices.len();
    let sampled = (total > 8)
        .then(|| (extremes(moving.vertices), extremes(staying.vertices)))
        .filter(|(a, b)| 4 * (a.len() + b.len()) < total);
    let bound = |n: Vec3| match &sampled {
        Some((a, b)) => support(
            Polytope {
                vertices: a,
                ..moving
            },
            Polytope {
                vertices: b,
                ..staying
            },
            n,
        ),
        None => f64::NEG_INFINITY,
    };
    let mut order: Vec<(f64, u32)> = axes
        .iter()
        .enumerate()
        .map(|(k, (n, _))| (bound(*n), k as u32))
        .collect();
    if sampled.is_some() {
        order.sort_unstable_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
    }
    // The least support so far, with its axis's position (the first of equal ones).
    let mut least: Option<(f64, u32)> = None;
    let mut found: Vec<(u32, f64)> = Vec::new();
    for (bound, k) in order {
        if least.is_some_and(|(h, _)| bound > h.max(within)) {
            break;
        }
        let h = support(moving, staying, axes[k as usize].0);
        if least.is_none_or(|l| h.total_cmp(&l.0).then(k.cmp(&l.1)).is_lt()) {
            least = Some((h, k));
        }
        found.push((k, h));
    }
    let axis = |(k, support): (u32, f64)| {
        let (normal, sine) = axes[k as usize];
        Axis {
            normal,
            support,
            sine,
        }
    };
    found.sort_unstable_by_key(|f| f.0);
    let near = found
        .iter()
        .copied()
        .filter(|f| f.1 <= within)
        .map(axis)
        .collect();
    least.map(|(h, k)| (axis((k, h)), near))
}

/// The vertices of `points` extreme along 26 fixed directions (the axes, the face
/// diagonals and the corner diagonals of a cube, both ways), each once.
fn extremes(points: &[Vec3]) -> Vec<Vec3> {
    let mut kept: Vec<Vec3> = Vec::with_capacity(26);
    for i in 0..27 {
        let d = Vec3::new(
            (i % 3) as f64 - 1.0,
            (i / 3 % 3) as f64 - 1.0,
            (i / 9) as f64 - 1.0,
        );
        if d == Vec3::ZERO {
            continue;
        }
        let far = points.iter().max_by(|x, y| x.dot(d).total_cmp(&y.dot(d)));
        if let Some(&p) = far.filter(|p| !kept.contains(p)) {
            kept.push(p);
        }
    }
    kept
}

/// How far `moving` can translate along the unit direction `d` while it penetrates
/// `staying` by no more than `allowed`, stopping short of it by a margin: infinite
/// where it never comes so deep. Every candidate axis bounds M (n·x ≤ h), so the
/// translate t·d penetrates deeper than w exactly where t·(n·d) < h − w along every
/// axis: the least such t is where the interval of all of them starts. The stop
/// depth w is halfway from where the pair starts (the least support, 0 when apart)
/// to `allowed`, and at least `allowed` / 2: the end state is within `allowed` with
/// room to spare, a pair that starts interfering (accepted as contact) may move, and
/// rounding cannot stop a slide along a face (a margin of 0 would make that a ratio
/// of roundings). Axes lost to the parallel filter only make M larger, and the travel
/// shorter.
pub fn free_travel(moving: Polytope, staying: Polytope, d: Vec3, allowed: f64) -> f64 {
    let axes = axis_supports(moving, staying, PARALLEL);
    let start = axes
        .iter()
        .map(|a| a.support)
        .fold(f64::INFINITY, f64::min)
        .max(0.0);
    let within = (allowed / 2.0).max((start + allowed) / 2.0);
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for a in axes {
        let (rate, room) = (a.normal.dot(d), a.support - within);
        if rate > 0.0 {
            hi = hi.min(room / rate);
        } else if rate < 0.0 {
            lo = lo.max(room / rate);
        } else if room <= 0.0 {
            return f64::INFINITY;
        }
        if lo >= hi {
            return f64::INFINITY;
        }
    }
    if hi <= 0.0 {
        f64::INFINITY
    } else {
        lo.max(0.0)
    }
}

/// How many times GJK is asked again, the moving polytope moved by `within` along
/// the best direction so far.
const REFINEMENTS: usize = 3;

/// How deep the two interpenetrate, 0 when apart: exactly where that is more than
/// `within`, and where it is not, perhaps a bound between the depth and `within`.
/// The depth is the least support of M over the axes, and the support along any
/// unit direction bounds it, so a few directions are tried first, their support
/// found over every vertex: GJK's between the two (EPA's where they overlap), then
/// GJK's again with the moving one moved by `within` along the best so far (where
/// they only touch, EPA has no depth to go by, but so moved they are apart, and GJK
/// finds the plane between), and the one between their vertices' means. Every axis
/// is tried only when none of them bounds the depth by `within` (the edge products
/// are as many as the edge counts multiplied, too many on curved pieces of thousands
/// of edges).
pub fn penetration_depth(moving: Polytope, staying: Polytope, parallel: f64, within: f64) -> f64 {
    depth_bound(moving, staying, parallel, within, |_| 0.0)
}

/// [`penetration_depth`] of `moving` grown by a convex set whose support along a
/// unit normal n is `grow(n)` (a turning piece's bulge, [`super::axis::TurnSweep`]):
/// the least grown support over the same directions, so never less than the depth
/// of the grown set, and exact for `grow` = 0.
pub fn depth_bound(
    moving: Polytope,
    staying: Polytope,
    parallel: f64,
    within: f64,
    grow: impl Fn(Vec3) -> f64,
) -> f64 {
    // The least support found so far, and along which direction.
    let mut best = (f64::INFINITY, Vec3::ZERO);
    let bounded = |best: &mut (f64, Vec3), n: Vec3| {
        for n in [n, -n] {
            let h = support(moving, staying, n) + grow(n);
            if h < best.0 {
                *best = (h, n);
            }
        }
        best.0 <= within
    };
    let mut shift = Vec3::ZERO;
    for _ in 0..REFINEMENTS {
        let Some(n) = gjk_direction(moving.vertices, staying.vertices, shift) else {
            break;
        };
        if bounded(&mut best, n) {
            return best.0.max(0.0);
        }
        shift = best.1 * within;
    }
    let mean = |points: &[Vec3]| points.iter().sum::<Vec3>() / points.len() as f64;
    if let Some(n) = (mean(moving.vertices) - mean(staying.vertices)).try_normalize() {
        if bounded(&mut best, n) {
            return best.0.max(0.0);
        }
    }
    axis_supports(moving, staying, parallel)
        .into_iter()
        .map(|a| a.support + grow(a.normal))
        .fold(f64::INFINITY, f64::min)
        .max(0.0)
}

/// A convex piece swept along a translation `d`, as the test sees it: the piece's
/// vertices and their translates, its facets and those spanned by one of its edges
/// and `d` (facing either way), its edges and `d`. The hull of a long thin sweep is
/// ill-conditioned, so it is never built.
pub struct Swept {
    vertices: Vec<Vec3>,
    normals: Vec<Vec3>,
    edges: Vec<Vec3>,
}

impl Swept {
    pub fn of(piece: &ConvexPiece, d: Vec3) -> Swept {
        let vertices = piece.vertices().iter().flat_map(|v| [*v, *v + d]).collect();
        let along = d.normalize();
        let mut normals = piece.normals().to_vec();
        normals.extend(
            piece
                .edges()
                .iter()
                .map(|e| e.cross(along))
                .filter(|n| n.length() > PARALLEL)
                .flat_map(|n| [n.normalize(), -n.normalize()]),
        );
        let mut edges = piece.edges().to_vec();
        edges.push(along);
        Swept {
            vertices,
            normals,
            edges,
        }
    }

    pub fn polytope(&self) -> Polytope<'_> {
        Polytope {
            vertices: &self.vertices,
            normals: &self.normals,
            edges: &self.edges,
        }
    }
}

/// The support of M along `n`.
fn support(moving: Polytope, staying: Polytope, n: Vec3) -> f64 {
    let hi = staying.vertices.iter().map(|y| n.dot(*y));
    let lo = moving.vertices.iter().map(|x| n.dot(*x));
    hi.fold(f64::NEG_INFINITY, f64::max) - lo.fold(f64::INFINITY, f64::min)
}

/// The unit direction parry's GJK (and EPA) find between the hulls of two point sets,
/// the first moved by `shift`.
fn gjk_direction(a: &[Vec3], b: &[Vec3], shift: Vec3) -> Option<Vec3> {
    use parry3d_f64::query::contact::contact_support_map_support_map_with_params as contact;
    use parry3d_f64::query::gjk::{GJKResult, VoronoiSimplex};
    let (a, b) = (PointHull(a), PointHull(b));
    // Where the second is as seen from the first.
    let pose = parry3d_f64::math::Pose::from_translation(-shift);
    match contact(&pose, &a, &b, 0.0, &mut VoronoiSimplex::new(), None) {
        GJKResult::ClosestPoints(_, _, n) | GJKResult::NoIntersection(n) => n.try_normalize(),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::uniform;

    /// Random hulls of 6–40 points on ellipsoids, near each other (apart, touching or
    /// overlapping): the depth with a bound `within` is the full test's wherever that
    /// is deeper, and otherwise between the full test's and `within`.
    #[test]
    fn the_first_direction_bounds_the_depth_and_the_full_test_decides_the_rest() {
        let mut random = uniform(11);
        let mut hull = |centre: Vec3| ellipsoid_hull(&mut random, centre, 35);
        let (mut deep, mut shallow) = (0, 0);
        for k in 0..300 {
            let a = hull(Vec3::ZERO);
            let b = hull(Vec3::new(0.6 + 0.01 * (k % 150) as f64, 0.3, 0.0));
            let exact = penetration_depth(a.polytope(), b.polytope(), PARALLEL, f64::NEG_INFINITY);
            for within in [0.0, 0.05, 0.3] {
                let depth = penetration_depth(a.polytope(), b.polytope(), PARALLEL, within);
                if exact > within {
                    assert_eq!(depth, exact);
                    deep += 1;
                } else {
                    assert!(depth >= exact - 1e-12 && depth <= within, "{depth} {exact}");
                    shallow += 1;
                }
            }
        }
        assert!(
            deep > 100 && shallow > 100,
            "{deep} deep, {shallow} shallow"
        );
    }

    /// Random hulls apart, touching and overlapping, of few vertices and of many
    /// (where the axes are taken by their bound): the least axis and the axes within
    /// a bound are those of every axis's support.
    #[test]
    fn least_axes_are_those_of_every_axis() {
        let mut random = uniform(23);
        let mut hull = |centre: Vec3| ellipsoid_hull(&mut random, centre, 150);
        let (mut overlapping, mut bounded) = (0, 0);
        for k in 0..60 {
            let a = hull(Vec3::ZERO);
            let b = hull(Vec3::new(0.6 + 0.025 * k as f64, 0.3, 0.0));
            let (pa, pb) = (a.polytope(), b.polytope());
            let every = axis_supports(pa, pb, 1e-6);
            let first = every
                .iter()
                .min_by(|x, y| x.support.total_cmp(&y.support))
                .unwrap();
            for within in [f64::NEG_INFINITY, -0.05, 0.0, 0.05, 0.3] {
                let (least, near) = least_axes(pa, pb, 1e-6, within).unwrap();
                assert_eq!((least.normal, least.support), (first.normal, first.support));
                let expected: Vec<(Vec3, f64)> = every
                    .iter()
                    .filter(|x| x.support <= within)
                    .map(|x| (x.normal, x.support))
                    .collect();
                let near: Vec<(Vec3, f64)> = near.iter().map(|x| (x.normal, x.support)).collect();
                assert_eq!(near, expected);
            }
            overlapping += usize::from(first.support > 0.0);
            let sampled = extremes(pa.vertices).len() + extremes(pb.vertices).len();
            bounded += usize::from(4 * sampled < pa.vertices.len() + pb.vertices.len());
        }
        assert!(
            overlapping > 6 && overlapping < 54,
            "{overlapping} overlapping"
        );
        assert!(bounded > 15 && bounded < 54, "{bounded} taken by the bound");
    }

    /// The hull of 6 to 6 + `most` random points on an ellipsoid about `centre`.
    fn ellipsoid_hull(random: &mut impl FnMut() -> f64, centre: Vec3, most: usize) -> ConvexPiece {
        let count = 6 + (random() * most as f64) as usize;
        let axes = Vec3::new(0.2 + random(), 0.2 + random(), 0.2 + random());
        let points: Vec<Vec3> = (0..count)
            .map(|_| {
                let d = Vec3::new(random() - 0.5, random() - 0.5, random() - 0.5);
                centre + d.normalize() * axes
            })
            .collect();
        ConvexPiece::hull(&points).expect("a solid hull")
    }

    /// Tessellated spheres touching at one vertex, swept apart or into each other:
    /// where they only touch, EPA has no depth to go by; the bound is still within
    /// the tolerance, and the full test agrees.
    #[test]
    fn touching_round_pieces_are_bounded_as_the_full_test_finds() {
        let sphere = |centre: Vec3| {
            let mut points = vec![centre + Vec3::Z * 0.5, centre - Vec3::Z * 0.5];
            for i in 1..8 {
                let theta = std::f64::consts::PI * i as f64 / 8.0;
                for j in 0..16 {
                    let phi = std::f64::consts::TAU * j as f64 / 16.0;
                    let (st, ct) = if i == 4 { (1.0, 0.0) } else { theta.sin_cos() };
                    let (sp, cp) = [(0.0, 1.0), (1.0, 0.0), (0.0, -1.0), (-1.0, 0.0)]
                        .get(j / 4)
                        .copied()
                        .filter(|_| j % 4 == 0)
                        .unwrap_or_else(|| phi.sin_cos());
                    points.push(centre + 0.5 * Vec3::new(st * cp, st * sp, ct));
                }
            }
            ConvexPiece::hull(&points).expect("a solid hull")
        };
        let (a, b) = (sphere(Vec3::ZERO), sphere(Vec3::X));
        let within = 1e-9;
        for (d, apart) in [
            (-Vec3::X, true),
            (Vec3::new(-1.0, 1.0, 0.5), true),
            (Vec3::new(1.0, 1.0, 0.0), false),
        ] {
            let sweep = Swept::of(&a, d * 3.0);
            let swept = sweep.polytope();
            let exact = penetration_depth(swept, b.polytope(), PARALLEL, f64::NEG_INFINITY);
            let depth = penetration_depth(swept, b.polytope(), PARALLEL, within);
            assert_eq!(exact <= within, apart, "{d:?}: {exact}");
            if apart {
                assert!(
                    depth >= exact - 1e-12 && depth <= within,
                    "{d:?}: {depth} {exact}"
                );
            } else {
                assert_eq!(depth, exact);
            }
        }
    }
}
