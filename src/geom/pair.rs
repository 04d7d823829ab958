//! The blocking cone of a pair of convex pieces: what one translation to infinity
//! of one piece meets of the other.
//!
//! Piece `a` translated along `d` to infinity meets the interior of piece `b` iff the ray
//! `t·d, t > 0` meets the interior of the Minkowski difference `M = b ⊖ a`, the hull of
//! the vertex differences. Those directions form the open cone over `M`.
//! When the origin is on `M` (contact), the cone is `M`'s tangent cone there: the facets
//! of `M` through the origin give a half-space (face contact), a wedge (edge contact) or
//! a pointed cone (vertex contact). With a gap, the cone's facets come from the 2D hull
//! of `M` projected along a separating direction, found from support queries.
//!
//! The one tolerance rule: facets of `M` passing within the length tolerance of the
//! origin count as through it, so pieces that are apart or interfere (a CAD overlap) by
//! at most the tolerance are in contact.

use super::convex::{Points, Support};
use super::sat::{least_axes, Axis};
use super::{Cone, ConvexPiece, Vec3};
use crate::model::tolerance::{PARALLEL, UNIT_ROUNDING};
use crate::model::Tolerance;

/// What a pair of pieces is to each other.
#[derive(Clone, Debug)]
pub enum PairRelation {
    /// The directions in which the moving piece is blocked.
    Blocks(Cone),
    /// The pieces interpenetrate by more than the tolerance.
    Overlap { depth: f64 },
    /// The moving piece is blocked in no direction: pieces apart under a motion they
    /// do not hinder ([`crate::blocking::Local`]), or pieces in contact whose contact
    /// planes leave no direction ([`Cone::essential`]).
    Free,
}

/// How two pieces lie, as a distance query tells: apart by more than the tolerance
/// (with a unit direction from the moving piece towards the staying one along which
/// they separate), or within it.
#[derive(Clone, Copy, Debug)]
pub enum Separation {
    Apart(Vec3),
    Near,
}

/// Edge-direction products beyond which a distance query first pays off.
pub(super) const FULL_SAT_AXES: usize = 256;

/// The relation of `moving` to `staying` under the contact tolerance.
/// Returns `None` only for degenerate (flat) input.
pub fn blocking_cone(
    moving: &ConvexPiece,
    staying: &ConvexPiece,
    tol: &Tolerance,
) -> Option<PairRelation> {
    if moving.edges().len() * staying.edges().len() <= FULL_SAT_AXES {
        return separating_axes(moving, staying, moving.edges(), staying.edges(), tol);
    }
    let separation = separation(&moving.parry()?, &staying.parry()?, Vec3::ZERO, tol);
    blocking_cone_apart(moving, staying, tol, separation)
}

/// [`blocking_cone`] for pieces whose [`Separation`] is known. Apart, the cone is the
/// one over the vertex differences; near, only edges within reach of the other piece
/// can carry a facet of M through the origin (or the axis of least interference).
pub fn blocking_cone_apart(
    moving: &ConvexPiece,
    staying: &ConvexPiece,
    tol: &Tolerance,
    separation: Separation,
) -> Option<PairRelation> {
    let length_tol = tol.contact();
    match separation {
        // The distance query's direction must separate M from the origin by more than
        // the tolerance; where its own rounding leaves it short, the separating axes
        // decide (they find any gap exactly).
        Separation::Apart(s) if separates(moving, staying, s, length_tol) => {
            Some(PairRelation::Blocks(pointed_cone(moving, staying, s)))
        }
        Separation::Apart(_) => {
            separating_axes(moving, staying, moving.edges(), staying.edges(), tol)
        }
        Separation::Near if moving.edges().len() * staying.edges().len() <= FULL_SAT_AXES => {
            separating_axes(moving, staying, moving.edges(), staying.edges(), tol)
        }
        Separation::Near => {
            let reach = tol.contact_reach();
            separating_axes(
                moving,
                staying,
                &near_edges(moving, staying, reach),
                &near_edges(staying, moving, reach),
                tol,
            )
        }
    }
}

/// The cone over M = hull(staying) ⊖ hull(moving) of two point sets, where
/// `towards` separates M from the origin by more than the tolerance (`None`
/// otherwise): every direction in which anything inside the moving hull translated
/// to infinity meets anything inside the staying one, since the Minkowski difference
/// of subsets lies inside M. The bound two groups of pieces give their pairs.
pub fn enclosing_cone(
    moving: &[Vec3],
    staying: &[Vec3],
    tol: &Tolerance,
    towards: Vec3,
) -> Option<Cone> {
    let (moving, staying) = (Points(moving), Points(staying));
    separates(&moving, &staying, towards, tol.contact())
        .then(|| pointed_cone(&moving, &staying, towards))
}

/// The relation of a point at the origin moving against `difference`, a Minkowski
/// difference given whole (swept over a product's tolerances): where a pair whose
/// differences all lie inside it can block.
pub fn difference_relation(difference: &ConvexPiece, tol: &Tolerance) -> Option<PairRelation> {
    let origin = ConvexPiece::point(Vec3::ZERO);
    separating_axes(&origin, difference, &[], difference.edges(), tol)
}

/// The separation of two parry shapes, `a` (where it is) moving towards `b` moved
/// by `shift`.
pub fn separation(
    a: &parry3d_f64::shape::ConvexPolyhedron,
    b: &parry3d_f64::shape::ConvexPolyhedron,
    shift: Vec3,
    tol: &Tolerance,
) -> Separation {
    let length_tol = tol.contact();
    use parry3d_f64::{math::Pose, query};
    let at = Pose::from_translation(shift);
    match query::closest_points(&Pose::IDENTITY, a, &at, b, f64::MAX) {
        Ok(query::ClosestPoints::WithinMargin(pa, pb)) if (pb - pa).length() > length_tol => {
            Separation::Apart((pb - pa).normalize())
        }
        _ => Separation::Near,
    }
}

/// The separation of two pieces by the separating-axis test over every axis (for
/// flat pieces, which parry's distance queries do not take, and small ones).
pub fn separation_by_axes(
    moving: &ConvexPiece,
    staying: &ConvexPiece,
    tol: &Tolerance,
) -> Separation {
    let least = least_axes(
        moving.polytope(),
        staying.polytope(),
        tol.angle(),
        f64::NEG_INFINITY,
    );
    match least {
        Some((a, _)) if a.support < -tol.contact() => Separation::Apart(-a.normal),
        _ => Separation::Near,
    }
}

/// Whether every point of M = staying ⊖ moving lies beyond `length_tol` along `s`.
fn separates(moving: &impl Support, staying: &impl Support, s: Vec3, length_tol: f64) -> bool {
    let (a, b) = (moving.support(s, 0), staying.support(-s, 0));
    s.dot(staying.points()[b as usize] - moving.points()[a as usize]) > length_tol
}

/// The directions of the edges of `piece` that may come within `reach` of `other`:
/// some point of the edge is within `reach` of each of `other`'s facet planes (the
/// edge's nearer end, for each plane). Necessary for touching, also for two edges
/// crossing in an X whose ends are all far from the other piece.
pub(super) fn near_edges(piece: &ConvexPiece, other: &ConvexPiece, reach: f64) -> Vec<Vec3> {
    let planes: Vec<(Vec3, f64)> = other
        .normals()
        .iter()
        .map(|n| {
            let h = other
                .vertices()
                .iter()
                .map(|v| n.dot(*v))
                .fold(f64::NEG_INFINITY, f64::max);
            (*n, h)
        })
        .collect();
    let mut edges = super::convex::DirectionSet::new(true);
    for t in piece.triangles() {
        for k in 0..3 {
            let (a, b) = (
                piece.vertices()[t[k] as usize],
                piece.vertices()[t[(k + 1) % 3] as usize],
            );
            if planes
                .iter()
                .all(|(n, h)| n.dot(a).min(n.dot(b)) - h <= reach)
            {
                edges.insert((b - a).normalize_or_zero());
            }
        }
    }
    edges.items
}

/// The separating-axis test over both pieces' facet normals and the cross products
/// of the given edge directions.
fn separating_axes(
    moving: &ConvexPiece,
    staying: &ConvexPiece,
    moving_edges: &[Vec3],
    staying_edges: &[Vec3],
    tol: &Tolerance,
) -> Option<PairRelation> {
    let length_tol = tol.contact();
    let (nearest, contact) = least_axes(
        moving.polytope().with_edges(moving_edges),
        staying.polytope().with_edges(staying_edges),
        tol.angle(),
        length_tol,
    )?;
    let (nearest, outside) = (nearest.normal, nearest.support);
    if outside >= -length_tol {
        // The origin is on M (within the tolerance) or inside it, by `outside`.
        if outside > length_tol {
            return Some(PairRelation::Overlap { depth: outside });
        }
        let contact = contact.iter().collect();
        let cone = Cone::from_normals(dedup(contact, tol.angle())).essential(tol.angle());
        return Some(cone.map_or(PairRelation::Free, PairRelation::Blocks));
    }
    // A gap: -nearest separates, every point of M has (-nearest)·x >= -outside > tol.
    Some(PairRelation::Blocks(pointed_cone(
        moving, staying, -nearest,
    )))
}

/// The cone over M = staying ⊖ moving, all of it strictly on the positive side of
/// `s`. Centrally projected onto the plane s·x = 1, M becomes a convex polygon whose
/// edges span the cone's facets with the origin. Its vertices are found from M's
/// support function alone (a vertex of each piece per direction), never from all
/// Va·Vb vertex differences: starting from the extremes along the frame's axes, each
/// edge asks for the farthest point beyond it, and splits if one lies outside (exact
/// orientation predicates, beyond rounding), as quickhull does in 2D.
fn pointed_cone(moving: &impl Support, staying: &impl Support, s: Vec3) -> Cone {
    let (u, w) = crate::geom::basis(s);
    // Support queries start where the last one ended: neighbouring edges ask nearby
    // directions.
    let mut from = (0, 0);
    let mut extreme = |d: (f64, f64)| {
        let x = projected_support(moving, staying, s, u * d.0 + w * d.1, &mut from);
        let y = x / s.dot(x);
        (
            robust::Coord {
                x: y.dot(u),
                y: y.dot(w),
            },
            x,
        )
    };
    // Room for the hull of a box's difference without growing.
    let mut hull: Vec<(robust::Coord<f64>, Vec3)> = Vec::with_capacity(16);
    hull.extend([(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)].map(&mut extreme));
    hull.dedup_by(|a, b| a.1 == b.1);
    if hull.len() > 1 && hull[0].1 == hull[hull.len() - 1].1 {
        hull.pop();
    }
    // Counter-clockwise: an edge p → q is final when nothing lies to its right.
    let mut k = 0;
    while hull.len() > 1 && k < hull.len() {
        let (p, q) = (hull[k].0, hull[(k + 1) % hull.len()].0);
        let r = extreme((q.y - p.y, p.x - q.x));
        // Beyond the edge by more than rounding: points on its line (ties of the
        // support, which may lie past the edge's ends) are no new vertices.
        let (dx, dy) = (q.x - p.x, q.y - p.y);
        let scale = [p, q, r.0]
            .iter()
            .map(|c| c.x.abs().max(c.y.abs()))
            .fold(0.0, f64::max);
        // A point already on the hull is no new vertex either: the support of a
        // sliver may say so past rounding, and each vertex difference comes in once.
        if robust::orient2d(p, q, r.0) < -UNIT_ROUNDING * dx.hypot(dy) * scale
            && !hull.iter().any(|h| h.1 == r.1)
        {
            hull.insert(k + 1, r);
        } else {
            k += 1;
        }
    }
    let centre = hull.iter().map(|h| h.1.normalize()).sum::<Vec3>();
    // Room for the arcs too: the cone keeps them after the normals.
    let mut normals = Vec::with_capacity(3 * hull.len());
    let mut arc_bounds = Vec::with_capacity(hull.len());
    for k in 0..hull.len() {
        let (a, b) = (hull[k].1, hull[(k + 1) % hull.len()].1);
        let m = a.cross(b);
        let len = m.length();
        if len <= UNIT_ROUNDING * a.length() * b.length() {
            continue;
        }
        let m = if m.dot(centre) < 0.0 {
            -m / len
        } else {
            m / len
        };
        let (p, q) = (a.normalize(), b.normalize());
        // The arc bulges from its chord by at most the sagitta, below |p − q|²/2.
        let bulge = Vec3::splat((p - q).length_squared() / 2.0 + PARALLEL);
        normals.push(m);
        arc_bounds.push([p.min(q) - bulge, p.max(q) + bulge]);
    }
    Cone::with_arcs(normals, arc_bounds)
}

/// The point x of M = staying ⊖ moving (a vertex difference) maximising g·x / s·x,
/// where s·x > 0 on M: the farthest point of M's central projection along g. By
/// Dinkelbach's iteration, each step a support query of M, that is of each piece.
fn projected_support(
    moving: &impl Support,
    staying: &impl Support,
    s: Vec3,
    g: Vec3,
    from: &mut (u32, u32),
) -> Vec3 {
    let mut support = |n: Vec3| {
        *from = (moving.support(-n, from.0), staying.support(n, from.1));
        staying.points()[from.1 as usize] - moving.points()[from.0 as usize]
    };
    let mut x = support(g);
    let mut t = g.dot(x) / s.dot(x);
    // Each step strictly increases the ratio over M's finitely many vertices (s·x > 0
    // on M, checked by the caller), so the loop ends; the count is a guard only.
    let vertex_pairs = moving.points().len() * staying.points().len();
    for _ in 0..vertex_pairs {
        let y = support(g - s * t);
        let ty = g.dot(y) / s.dot(y);
        if ty <= t {
            return x;
        }
        (x, t) = (y, ty);
    }
    x
}

/// The normals of the `contact` planes, the best known first (by falling sine):
/// planes within the angle of each other are one plane (the rule for directions), so
/// noisy tessellations of one face give one facet; and an edge product's direction is
/// known only to the angle over its sine (each edge's to the angle), so a product of
/// nearly parallel edges within that of a plane taken is that plane, not a sliver of
/// a wedge beside it that rounding turns one way or the other.
pub(super) fn dedup(mut contact: Vec<&Axis>, angle: f64) -> Vec<Vec3> {
    contact.sort_by(|a, b| b.sine.total_cmp(&a.sine));
    let mut out: Vec<Vec3> = Vec::new();
    for a in contact {
        let m = -a.normal;
        let within = (angle / a.sine).max(UNIT_ROUNDING);
        if !out.iter().any(|o| (*o - m).length() <= within) {
            out.push(m);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::sat::axis_supports;

    /// Reproducible numbers in [−0.5, 0.5).
    fn uniform(s: u64) -> impl FnMut() -> f64 {
        let mut next = crate::geom::uniform(s);
        move || next() - 0.5
    }

    fn random_piece(rnd: &mut impl FnMut() -> f64, centre: Vec3) -> ConvexPiece {
        let points: Vec<Vec3> = (0..40)
            .map(|_| centre + Vec3::new(rnd(), rnd(), rnd()))
            .collect();
        ConvexPiece::hull(&points).unwrap()
    }

    /// Apart pieces: every vertex difference lies in the closure of the cone found
    /// from support queries, and every extreme ray of the cone is a vertex difference
    /// on its boundary (so the cone is the cone over M, no more, no less); for flat
    /// pieces also the same cone, reversed, whichever of them moves.
    #[test]
    fn the_cone_of_apart_pieces_is_the_cone_over_all_differences() {
        let mut rnd = uniform(11);
        // Random hulls, and boxes with sides and offsets in thirds (ties everywhere,
        // coordinates that round, collinear points).
        let cube = |c: Vec3, size: Vec3| {
            let corners: Vec<Vec3> = (0..8)
                .map(|k| {
                    let corner = Vec3::new((k & 1) as f64, (k >> 1 & 1) as f64, (k >> 2) as f64);
                    (c + corner * size) / 3.0
                })
                .collect();
            ConvexPiece::hull(&corners).unwrap()
        };
        // A flat triangle and quad nearly in one plane (corners off it by up to 1e-6, as
        // a surface's merged faces are), apart within it: their difference is a sliver
        // along the plane through the origin, whose cone's facets come from supports
        // along directions near the pieces' normal.
        let sliver = |rnd: &mut dyn FnMut() -> f64| {
            let n = Vec3::new(rnd(), rnd(), rnd()).normalize();
            let (u, w) = crate::geom::basis(n);
            let along = (u * rnd() + w * rnd()).normalize() * (0.3 + 0.2 * rnd());
            let mut polygon = |at: Vec3, sides: usize| {
                let corners: Vec<Vec3> = (0..sides)
                    .map(|k| {
                        let phi =
                            2.0 * std::f64::consts::PI * (k as f64 + 0.3 * rnd()) / sides as f64;
                        at + (u * phi.cos() + w * phi.sin()) * 0.05 + n * (2e-6 * rnd())
                    })
                    .collect();
                ConvexPiece::flat(&corners, n)
            };
            (polygon(Vec3::ZERO, 3), polygon(along, 4))
        };
        for k in 0..900 {
            let (a, b) = if k % 3 == 2 {
                let (a, b) = sliver(&mut rnd);
                let tol = Tolerance::new(1e-9, 1.0, 1.0);
                let there = blocking_cone_apart(&a, &b, &tol, separation_by_axes(&a, &b, &tol));
                let back = blocking_cone_apart(&b, &a, &tol, separation_by_axes(&b, &a, &tol));
                let (Some(PairRelation::Blocks(there)), Some(PairRelation::Blocks(back))) =
                    (there, back)
                else {
                    panic!("flat pieces apart block");
                };
                // The same cone either way round, reversed.
                for _ in 0..200 {
                    let d = Vec3::new(rnd(), rnd(), rnd()).normalize();
                    assert_eq!(there.contains(d, 1e-9), back.contains(-d, 1e-9));
                }
                (a, b)
            } else if k % 3 == 0 {
                let a = random_piece(&mut rnd, Vec3::ZERO);
                let dir = Vec3::new(rnd(), rnd(), rnd()).normalize();
                let far = 1.1 + 2.0 * rnd().abs();
                (a, random_piece(&mut rnd, dir * far))
            } else {
                let mut third = || Vec3::new(rnd(), rnd(), rnd());
                let (sa, sb) = (
                    (third() * 6.0).round().abs() + 1.0,
                    (third() * 6.0).round().abs() + 1.0,
                );
                (cube(Vec3::ZERO, sa), cube((third() * 24.0).round(), sb))
            };
            let tol = Tolerance::new(1e-9, 1.0, 1.0);
            let relation = if a.is_flat() {
                blocking_cone_apart(&a, &b, &tol, separation_by_axes(&a, &b, &tol))
            } else {
                blocking_cone(&a, &b, &tol)
            };
            let Some(PairRelation::Blocks(cone)) = relation else {
                continue;
            };
            let differences: Vec<Vec3> = b
                .vertices()
                .iter()
                .flat_map(|y| {
                    a.vertices()
                        .iter()
                        .map(move |x| (*y - *x).normalize_or_zero())
                })
                .filter(|d| *d != Vec3::ZERO)
                .collect();
            for d in &differences {
                assert!(cone.touches(*d, 1e-9), "a difference outside the cone");
            }
            // Each facet holds at least two differences (its extreme rays).
            for m in cone.normals() {
                let on = differences
                    .iter()
                    .filter(|d| m.dot(**d).abs() < 1e-9)
                    .count();
                assert!(on >= 2, "a facet through {on} differences");
            }
        }
    }

    /// Two groups of points apart: their enclosing cone holds every direction in which
    /// a piece of one (the hull of some of its points) meets a piece of the other,
    /// also for flat groups, whose hulls quickhull cannot build.
    #[test]
    fn the_enclosing_cone_holds_the_cones_of_the_pieces_within() {
        let mut rnd = uniform(23);
        let tol = Tolerance::new(1e-9, 1.0, 1.0);
        let mut tested = 0;
        for k in 0..300 {
            let flat = k % 3 == 0;
            let dir = Vec3::new(rnd(), rnd(), rnd()).normalize();
            let far = dir * (1.2 + rnd().abs());
            let mut cloud = |centre: Vec3| -> Vec<Vec3> {
                (0..24)
                    .map(|_| {
                        let z = if flat { 0.0 } else { rnd() };
                        centre + Vec3::new(rnd(), rnd(), z)
                    })
                    .collect()
            };
            let (a, b) = (cloud(Vec3::ZERO), cloud(far));
            let Some(bound) = enclosing_cone(&a, &b, &tol, dir) else {
                continue;
            };
            // Pieces: the hulls of the groups' halves; of flat groups, triangles.
            let piece = |points: &[Vec3]| {
                if flat {
                    let t = &points[..3];
                    let n = (t[1] - t[0]).cross(t[2] - t[0]).normalize();
                    ConvexPiece::flat(t, n)
                } else {
                    ConvexPiece::hull(points).unwrap()
                }
            };
            for (pa, pb) in [
                (&a[..12], &b[..12]),
                (&a[12..], &b[..12]),
                (&a[..12], &b[12..]),
            ] {
                let Some(PairRelation::Blocks(cone)) = blocking_cone(&piece(pa), &piece(pb), &tol)
                else {
                    continue;
                };
                tested += 1;
                for _ in 0..200 {
                    let d = Vec3::new(rnd(), rnd(), rnd()).normalize();
                    if cone.contains(d, 0.0) {
                        assert!(bound.touches(d, PARALLEL), "{d:?} outside the bound");
                    }
                }
            }
        }
        assert!(tested > 300, "only {tested} piece pairs");
    }

    /// A block on a block turned by 0.05 rad about the contact's normal, the lower
    /// one's top corners off its plane by 1/50 of the tolerance: the products of the
    /// two faces' edges point up to 1e-5 from the normal (more than the angle
    /// tolerance, less than it over their sine) with M within the tolerance of their
    /// planes. They are the face's plane: the contact cone is one half-space, not a
    /// wedge of slivers beside it that rounding turns one way or the other.
    #[test]
    fn edge_products_near_a_face_contact_are_its_plane() {
        let tol = Tolerance::new(1e-6, 1.0, 1.0);
        let (sin, cos) = 0.05f64.sin_cos();
        let turn = |v: Vec3| Vec3::new(v.x * cos - v.y * sin, v.x * sin + v.y * cos, v.z);
        let block = |z: f64, off: [f64; 4]| -> Vec<Vec3> {
            (0..8)
                .map(|k| {
                    let top = k & 4 != 0;
                    let h = if top { z + 0.2 } else { z };
                    let h = if top && z < 0.0 { h + off[k % 4] } else { h };
                    Vec3::new((k & 1) as f64 * 0.2, (k >> 1 & 1) as f64 * 0.2, h)
                })
                .collect()
        };
        let upper = ConvexPiece::hull(&block(0.0, [0.0; 4])).unwrap();
        let lower: Vec<Vec3> = block(-0.2, [2e-8, -2e-8, -2e-8, 2e-8])
            .into_iter()
            .map(|v| turn(v - Vec3::new(0.1, 0.1, 0.0)) + Vec3::new(0.1, 0.1, 0.0))
            .collect();
        let lower = ConvexPiece::hull(&lower).unwrap();
        let Some(PairRelation::Blocks(cone)) = blocking_cone(&upper, &lower, &tol) else {
            panic!("a face contact blocks");
        };
        assert_eq!(cone.normals().len(), 1, "{:?}", cone.normals());
        assert!((cone.normals()[0] + Vec3::Z).length() < 1e-5);
    }

    /// Touching pieces with many edges: the cone from the edges near the contact is
    /// the cone from all edge pairs.
    #[test]
    fn near_edges_give_the_full_contact_cone() {
        let mut rnd = uniform(7);
        let tol = 1e-9;
        let mut tested = 0;
        for _ in 0..200 {
            let a = random_piece(&mut rnd, Vec3::ZERO);
            let dir = Vec3::new(rnd(), rnd(), rnd()).normalize();
            let mut b = random_piece(&mut rnd, dir * 1.5);
            // Slide b back along the separating axis until the pieces touch.
            let Some(PairRelation::Blocks(_)) =
                separating_axes(&a, &b, a.edges(), b.edges(), &Tolerance::new(tol, 1.0, 1.0))
            else {
                continue;
            };
            let gap = |b: &ConvexPiece| {
                axis_supports(a.polytope(), b.polytope(), 0.0)
                    .into_iter()
                    .map(|a| (a.support, a.normal))
                    .min_by(|x, y| x.0.total_cmp(&y.0))
                    .unwrap()
            };
            // Each step closes the widest gap the axes show (vertex contacts may need
            // several, the axes bound the distance from below).
            let mut touching = false;
            for _ in 0..50 {
                let (h, n) = gap(&b);
                if h >= -1e-12 {
                    touching = h <= 1e-12;
                    break;
                }
                b = b.moved(|v| v + n * -h);
            }
            if !touching {
                continue;
            }
            tested += 1;
            let full = separating_axes(
                &a,
                &b,
                a.edges(),
                b.edges(),
                &Tolerance::new(1e-7, 1.0, 1.0),
            );
            let near =
                blocking_cone_apart(&a, &b, &Tolerance::new(1e-7, 1.0, 1.0), Separation::Near);
            let (Some(PairRelation::Blocks(full)), Some(PairRelation::Blocks(near))) = (full, near)
            else {
                panic!("touching pieces must block");
            };
            for _ in 0..200 {
                let d = Vec3::new(rnd(), rnd(), rnd()).normalize();
                if full
                    .normals()
                    .iter()
                    .chain(near.normals())
                    .any(|m| m.dot(d).abs() < 1e-6)
                {
                    continue;
                }
                assert_eq!(full.contains(d, 0.0), near.contains(d, 0.0), "{d:?}");
            }
        }
        assert!(tested > 100, "only {tested} touching pairs");
    }
}
