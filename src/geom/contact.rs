//! Where two convex pieces in contact meet, and which infinitesimal twists about a
//! line (turning and advancing along it at once, Wilson & Latombe §5.2) the contact
//! lets the moving piece make.
//!
//! A contact plane is a facet of the Minkowski difference through the origin (within
//! the length tolerance), as for translations; its region is the polygon where the two
//! pieces meet in it: the hull of each piece's vertices on the plane, intersected. A
//! twist moves a point p at the velocity v(p) = cos φ · a × (p − c) + sin φ · ℓ a (a
//! turn about the line through c along a, an advance along it, ℓ the model size so
//! that both are lengths); φ runs round the twist circle: 0 turns right-handed, π/2
//! advances, and a screw of lead λ (advance per radian) is at tan φ = λ / ℓ. The moving
//! piece leaves the plane's contact, to first order, where v(p)·n ≥ 0 at each corner of
//! the region (v·n is affine in p); within the angle tolerance of that, it slides. A
//! pair is free for a twist where one of its planes leaves it so: the closed arcs
//! [`Arcs`] of the circle.

use super::pair::{dedup, near_edges, FULL_SAT_AXES};
use super::sat::least_axes;
use super::{basis, ConvexPiece, Vec3};
use crate::geom::axis::Axis;
use crate::model::Tolerance;
use std::f64::consts::{PI, TAU};

/// A contact plane of two pieces: its unit normal (out of the Minkowski difference,
/// the moving piece on its positive side) and the corners of the region where they meet.
#[derive(Clone, Debug)]
pub struct Contact {
    pub normal: Vec3,
    pub region: Vec<Vec3>,
}

/// The contacts of `moving` and `staying`: none where they are apart, or
/// interpenetrate, by more than the contact tolerance.
pub fn contacts(moving: &ConvexPiece, staying: &ConvexPiece, tol: &Tolerance) -> Vec<Contact> {
    let length_tol = tol.contact();
    let reach = tol.contact_reach();
    let (me, se) = if moving.edges().len() * staying.edges().len() <= FULL_SAT_AXES {
        (moving.edges().to_vec(), staying.edges().to_vec())
    } else {
        (
            near_edges(moving, staying, reach),
            near_edges(staying, moving, reach),
        )
    };
    let Some((nearest, touching)) = least_axes(
        moving.polytope().with_edges(&me),
        staying.polytope().with_edges(&se),
        tol.angle(),
        length_tol,
    ) else {
        return Vec::new();
    };
    if nearest.support.abs() > length_tol {
        return Vec::new();
    }
    let touching = touching.iter().collect();
    // The blocking cone's normals are the planes' reversed.
    dedup(touching, tol.angle())
        .into_iter()
        .map(|m| Contact {
            normal: -m,
            region: region(moving, staying, -m, length_tol),
        })
        .collect()
}

/// The corners of the region where the pieces meet in the plane across `n`: each
/// piece's vertices within `eps` of it, hulled in the plane, intersected (the moving
/// piece's alone where rounding leaves them apart: more corners only constrain more).
fn region(moving: &ConvexPiece, staying: &ConvexPiece, n: Vec3, eps: f64) -> Vec<Vec3> {
    let low = moving
        .vertices()
        .iter()
        .map(|v| n.dot(*v))
        .fold(f64::INFINITY, f64::min);
    let high = staying
        .vertices()
        .iter()
        .map(|v| n.dot(*v))
        .fold(f64::NEG_INFINITY, f64::max);
    let (u, w) = basis(n);
    let flat = |piece: &ConvexPiece, on: &dyn Fn(f64) -> bool| -> Vec<[f64; 2]> {
        let points: Vec<[f64; 2]> = piece
            .vertices()
            .iter()
            .filter(|v| on(n.dot(**v)))
            .map(|v| [v.dot(u), v.dot(w)])
            .collect();
        polygon(&points)
    };
    let a = flat(moving, &|h| h <= low + eps);
    let b = flat(staying, &|h| h >= high - eps);
    let mut corners = meet(&a, &b, eps);
    if corners.is_empty() {
        corners = a;
    }
    let height = (low + high) / 2.0;
    corners
        .into_iter()
        .map(|[x, y]| u * x + w * y + n * height)
        .collect()
}

/// The convex polygon of points of the plane, counter-clockwise; for points on one
/// line, its two ends; one point alone.
fn polygon(points: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let hull = super::convex::hull_2d(points);
    if hull.len() >= 3 {
        return hull.into_iter().map(|k| points[k]).collect();
    }
    let Some(&first) = points.first() else {
        return Vec::new();
    };
    let far = |from: [f64; 2]| {
        *points
            .iter()
            .max_by(|p, q| distance(**p, from).total_cmp(&distance(**q, from)))
            .expect("points")
    };
    let a = far(first);
    let b = far(a);
    if a == b {
        vec![a]
    } else {
        vec![a, b]
    }
}

fn distance(p: [f64; 2], q: [f64; 2]) -> f64 {
    (p[0] - q[0]).hypot(p[1] - q[1])
}

/// Points of the intersection of two convex polygons (each a polygon, a segment or
/// a point), among them all its corners: each polygon's corners within `eps` of the
/// other, and where their edges cross.
fn meet(a: &[[f64; 2]], b: &[[f64; 2]], eps: f64) -> Vec<[f64; 2]> {
    let mut out: Vec<[f64; 2]> = a.iter().filter(|p| inside(**p, b, eps)).copied().collect();
    out.extend(b.iter().filter(|p| inside(**p, a, eps)));
    for (p, q) in sides(a) {
        for (r, s) in sides(b) {
            let (d, e) = ([q[0] - p[0], q[1] - p[1]], [s[0] - r[0], s[1] - r[1]]);
            let det = d[0] * e[1] - d[1] * e[0];
            if det.abs() <= f64::EPSILON * distance(p, q) * distance(r, s) {
                continue;
            }
            let f = [r[0] - p[0], r[1] - p[1]];
            let (t, v) = (
                (f[0] * e[1] - f[1] * e[0]) / det,
                (f[0] * d[1] - f[1] * d[0]) / det,
            );
            if (0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&v) {
                out.push([p[0] + t * d[0], p[1] + t * d[1]]);
            }
        }
    }
    out
}

/// The sides of a polygon (one for a segment, none for a point).
fn sides(p: &[[f64; 2]]) -> Vec<([f64; 2], [f64; 2])> {
    match p.len() {
        0 | 1 => Vec::new(),
        2 => vec![(p[0], p[1])],
        n => (0..n).map(|k| (p[k], p[(k + 1) % n])).collect(),
    }
}

/// Whether `p` lies within `eps` of the polygon (segment, point) `poly`.
fn inside(p: [f64; 2], poly: &[[f64; 2]], eps: f64) -> bool {
    let to_segment = |a: [f64; 2], b: [f64; 2]| {
        let (d, f) = ([b[0] - a[0], b[1] - a[1]], [p[0] - a[0], p[1] - a[1]]);
        let t = ((f[0] * d[0] + f[1] * d[1]) / (d[0] * d[0] + d[1] * d[1])).clamp(0.0, 1.0);
        distance(p, [a[0] + t * d[0], a[1] + t * d[1]])
    };
    match poly.len() {
        0 => false,
        1 => distance(p, poly[0]) <= eps,
        2 => to_segment(poly[0], poly[1]) <= eps,
        _ => sides(poly).into_iter().all(|(a, b)| {
            let (d, f) = ([b[0] - a[0], b[1] - a[1]], [p[0] - a[0], p[1] - a[1]]);
            d[0] * f[1] - d[1] * f[0] >= -eps * distance(a, b)
        }),
    }
}

/// A closed subset of the twist circle: disjoint closed arcs, each `[start, end]` in
/// radians with `start` in [0, 2π) and `end` past it by at most 2π, sorted by start.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Arcs(Vec<[f64; 2]>);

impl Arcs {
    /// The whole circle.
    pub fn full() -> Arcs {
        Arcs(vec![[0.0, TAU]])
    }

    /// Whether `angle` (radians) lies on an arc.
    pub fn contains(&self, angle: f64) -> bool {
        let a = angle.rem_euclid(TAU);
        self.0
            .iter()
            .any(|&[s, e]| (s <= a && a <= e) || (s <= a + TAU && a + TAU <= e))
    }

    /// The arcs' ends, each in [0, 2π), none for the whole circle.
    pub fn ends(&self) -> Vec<f64> {
        if self.0.iter().any(|[s, e]| e - s >= TAU) {
            return Vec::new();
        }
        self.0
            .iter()
            .flat_map(|&[s, e]| [s, e.rem_euclid(TAU)])
            .collect()
    }

    /// The arcs turned half a revolution: what the other piece may make, as the
    /// moving one's twist reversed is.
    pub fn reversed(&self) -> Arcs {
        let mut arcs: Vec<[f64; 2]> = self
            .0
            .iter()
            .map(|&[s, e]| {
                let t = (s + PI).rem_euclid(TAU);
                [t, t + (e - s)]
            })
            .collect();
        arcs.sort_by(|a, b| a[0].total_cmp(&b[0]));
        Arcs(arcs)
    }

    /// The points on both.
    fn intersect(&self, other: &Arcs) -> Arcs {
        // Unrolled onto [0, 4π): an arc of each, and its turn by 2π.
        let unrolled = |a: &Arcs| -> Vec<[f64; 2]> {
            let mut v: Vec<[f64; 2]> =
                a.0.iter()
                    .flat_map(|&[s, e]| [[s, e], [s + TAU, e + TAU]])
                    .collect();
            v.sort_by(|a, b| a[0].total_cmp(&b[0]));
            v
        };
        let (x, y) = (unrolled(self), unrolled(other));
        let mut out: Vec<[f64; 2]> = Vec::new();
        for &[s, e] in &x {
            for &[t, f] in &y {
                let (lo, hi) = (s.max(t), e.min(f));
                if lo <= hi {
                    let turns = (lo / TAU).floor() * TAU;
                    out.push([lo - turns, hi - turns]);
                }
            }
        }
        Arcs::merged(out)
    }

    /// The points on either.
    fn union(&self, other: &Arcs) -> Arcs {
        Arcs::merged(self.0.iter().chain(&other.0).copied().collect())
    }

    /// Arcs that overlap as one, the last joined to the first across 2π.
    fn merged(mut arcs: Vec<[f64; 2]>) -> Arcs {
        arcs.sort_by(|a, b| a[0].total_cmp(&b[0]));
        let mut out: Vec<[f64; 2]> = Vec::new();
        for [s, e] in arcs {
            match out.last_mut() {
                Some(last) if s <= last[1] => last[1] = last[1].max(e),
                _ => out.push([s, e]),
            }
        }
        // Arcs reaching past 2π may cover the first ones' start.
        while out.len() > 1 {
            let end = out[out.len() - 1][1];
            if end < out[0][0] + TAU {
                break;
            }
            let first = out.remove(0);
            let last = out.last_mut().expect("two arcs");
            last[1] = last[1].max(first[1] + TAU);
        }
        if let Some(last) = out.last_mut() {
            last[1] = last[1].min(last[0] + TAU);
        }
        Arcs(out)
    }
}

/// Where the screw of `lead` (advance per radian) lies on the twist circle of a
/// model of `size`: tan φ = lead / size.
pub fn twist_angle(lead: f64, size: f64) -> f64 {
    lead.atan2(size)
}

/// The twists about `axis` that leave `contacts` (of one moving piece against one
/// staying piece, [`contacts`]) free to first order: the union over planes of the arc
/// where every corner of the region leaves or slides. `size` scales the advance (the
/// model size), `angle` is the angle tolerance.
pub fn free_twists(contacts: &[Contact], axis: &Axis, size: f64, angle: f64) -> Arcs {
    let widen = angle.asin();
    contacts.iter().fold(Arcs::default(), |free, c| {
        let advance = size * c.normal.dot(axis.direction);
        let plane = c.region.iter().fold(Arcs::full(), |arcs, p| {
            let turn = c.normal.dot(axis.direction.cross(*p - axis.point));
            // The velocity's component along the normal is (cos φ, sin φ)·(turn,
            // advance): at least 0 on the half-circle about that vector.
            if turn.hypot(advance) <= angle * size {
                return arcs;
            }
            let centre = advance.atan2(turn);
            let start = (centre - PI / 2.0 - widen).rem_euclid(TAU);
            arcs.intersect(&Arcs(vec![[start, start + PI + 2.0 * widen]]))
        });
        free.union(&plane)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::block;
    use parry3d_f64::glamx::DQuat;

    /// Whether the twist at `degrees` is free, the circle's ends aside.
    fn free(arcs: &Arcs, degrees: f64) -> bool {
        arcs.contains(degrees.to_radians())
    }

    /// A cube resting on a slab, in every pose and scale: turning about the vertical
    /// line through it slides (either way, and advancing up), down is blocked; about
    /// its bottom edge it tips up one way only; about a line across the middle of
    /// its bottom face only the advances along that line (sliding) are free.
    #[test]
    fn a_resting_cube_turns_as_its_contact_lets_it() {
        let mut rnd = crate::geom::uniform(5);
        for (k, scale) in [1e-6, 1.0, 1e6].into_iter().enumerate() {
            let q = DQuat::from_axis_angle(
                Vec3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5).normalize(),
                6.0 * rnd(),
            );
            let place = |v: Vec3| q * v * scale;
            let cube = block(Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, 1.0, 2.0)).moved(place);
            let slab = block(Vec3::new(-3.0, -3.0, -1.0), Vec3::new(3.0, 3.0, 0.0)).moved(place);
            let tol = Tolerance::new(1e-6, 6.0 * scale, 1.0);
            let touching = contacts(&cube, &slab, &tol);
            assert_eq!(touching.len(), 1, "{k}");
            assert!((touching[0].normal - q * Vec3::Z).length() < 1e-9);
            assert_eq!(touching[0].region.len(), 4, "{:?}", touching[0].region);
            assert!(contacts(
                &cube,
                &block(Vec3::splat(5.0), Vec3::splat(6.0)).moved(place),
                &tol
            )
            .is_empty());
            let line = |point: Vec3, direction: Vec3| Axis {
                point: place(point),
                direction: q * direction,
            };
            let twists = |axis: Axis| free_twists(&touching, &axis, tol.size(), tol.angle());
            let upright = twists(line(Vec3::ZERO, Vec3::Z));
            for (degrees, is_free) in [
                (0.0, true),
                (90.0, true),
                (180.0, true),
                (270.0, false),
                (200.0, false),
            ] {
                assert_eq!(
                    free(&upright, degrees),
                    is_free,
                    "{k}: upright {degrees}°: {upright:?}"
                );
            }
            let edge = twists(line(Vec3::new(0.0, -1.0, 0.0), Vec3::X));
            for (degrees, is_free) in [
                (0.0, true),
                (89.0, true),
                (91.0, false),
                (180.0, false),
                (271.0, true),
            ] {
                assert_eq!(
                    free(&edge, degrees),
                    is_free,
                    "{k}: edge {degrees}°: {edge:?}"
                );
            }
            let middle = twists(line(Vec3::ZERO, Vec3::X));
            for (degrees, is_free) in [
                (90.0, true),
                (270.0, true),
                (0.0, false),
                (89.0, false),
                (180.0, false),
            ] {
                assert_eq!(
                    free(&middle, degrees),
                    is_free,
                    "{k}: middle {degrees}°: {middle:?}"
                );
            }
            assert_eq!(middle.ends().len(), 4, "{middle:?}");
        }
    }

    /// Arcs joined across 2π, intersected into two, and reversed.
    #[test]
    fn arcs_meet_and_join_round_the_circle() {
        let a = Arcs(vec![[6.0, 7.0]]);
        let b = Arcs(vec![[0.1, 0.5]]);
        let both = a.intersect(&b);
        assert!(
            both.contains(0.3) && !both.contains(0.6) && !both.contains(6.1),
            "{both:?}"
        );
        let either = a.union(&b);
        assert!(either.contains(6.2) && either.contains(0.4) && !either.contains(1.0));
        assert_eq!(either.0.len(), 1, "{either:?}");
        let halves = Arcs(vec![[0.0, PI]]).intersect(&Arcs(vec![[PI, TAU]]));
        assert!(
            halves.contains(0.0) && halves.contains(PI) && !halves.contains(1.0),
            "{halves:?}"
        );
        let back = b.reversed();
        assert!(back.contains(0.3 + PI) && !back.contains(0.3));
    }
}
