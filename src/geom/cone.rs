//! The blocking cone of a pair of convex pieces.
//!
//! Piece `a` translated along `d` to infinity meets the interior of piece `b` iff the ray
//! `t·d, t > 0` meets the interior of the Minkowski difference `M = b ⊖ a`, the hull of
//! the vertex differences. Those directions form the open cone over `M`, whose facets
//! When the origin is on `M` (contact), the cone is `M`'s tangent cone there: the facets
//! of `M` through the origin give a half-space (face contact), a wedge (edge contact) or
//! a pointed cone (vertex contact). With a gap, the cone's facets come from the 2D hull
//! of `M`'s vertices projected along a separating direction.
//!
//! The one tolerance rule: facets of `M` passing within the length tolerance of the
//! origin count as through it, so pieces that are apart or interfere (a CAD overlap) by
//! at most the tolerance are in contact.

use super::{ConvexPiece, Vec3};

/// An open convex cone `{d : m·d > 0 for every normal m}` of blocked directions.
#[derive(Clone, Debug, PartialEq)]
pub struct Cone {
    pub normals: Vec<Vec3>,
    /// Per facet, a box (min, max corners) holding the facet's arc on the unit sphere:
    /// the arc between two extreme rays for a pointed cone, the whole circle otherwise.
    pub arc_bounds: Vec<[Vec3; 2]>,
}

/// What a pair of pieces is to each other.
#[derive(Clone, Debug)]
pub enum PairRelation {
    /// The directions in which the moving piece is blocked.
    Blocks(Cone),
    /// The pieces interpenetrate by more than the tolerance.
    Overlap { depth: f64 },
}

impl Cone {
    /// Whether `d` is blocked, deeper than `angle_tol` inside every facet.
    pub fn contains(&self, d: Vec3, angle_tol: f64) -> bool {
        self.normals.iter().all(|m| m.dot(d) > angle_tol)
    }

    /// Whether `d + δ·s` is blocked for every small enough δ > 0: facets on which `d`
    /// lies (within `angle_tol`) are decided by the side `s`. This is the crossing rule
    /// that gives the cell beside an edge or vertex.
    pub fn contains_beside(&self, d: Vec3, s: Vec3, angle_tol: f64) -> bool {
        self.normals.iter().all(|m| {
            let v = m.dot(d);
            v > angle_tol || (v >= -angle_tol && m.dot(s) > 0.0)
        })
    }

    /// Whether `d` is in the closure of the cone (within `angle_tol`).
    pub fn touches(&self, d: Vec3, angle_tol: f64) -> bool {
        self.normals.iter().all(|m| m.dot(d) >= -angle_tol)
    }

    /// How far `d` is outside the cone: the largest `-m·d` (negative when inside).
    pub fn clearance(&self, d: Vec3) -> f64 {
        self.normals
            .iter()
            .map(|m| -m.dot(d))
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// Whether two cones have the same facets (to 1e-12), in any order.
    pub fn same_as(&self, other: &Cone) -> bool {
        let covers = |a: &Cone, b: &Cone| {
            a.normals
                .iter()
                .all(|m| b.normals.iter().any(|n| (*m - *n).length() < 1e-12))
        };
        covers(self, other) && covers(other, self)
    }

    /// A box holding the cone's directions on the unit sphere: its facets' arcs, and
    /// the axis directions it contains (where a region's extent is not on its boundary).
    pub fn region_bounds(&self, angle_tol: f64) -> [Vec3; 2] {
        let mut lo = Vec3::splat(f64::INFINITY);
        let mut hi = Vec3::splat(f64::NEG_INFINITY);
        for [a, b] in &self.arc_bounds {
            lo = lo.min(*a);
            hi = hi.max(*b);
        }
        for axis in [
            Vec3::X,
            Vec3::Y,
            Vec3::Z,
            Vec3::NEG_X,
            Vec3::NEG_Y,
            Vec3::NEG_Z,
        ] {
            if self.touches(axis, angle_tol) {
                lo = lo.min(axis);
                hi = hi.max(axis);
            }
        }
        [lo, hi]
    }

    /// The cone of the reversed pair (`b` moving, `a` staying): `-C`.
    pub fn reversed(&self) -> Cone {
        Cone {
            normals: self.normals.iter().map(|m| -*m).collect(),
            arc_bounds: self
                .arc_bounds
                .iter()
                .map(|[lo, hi]| [-*hi, -*lo])
                .collect(),
        }
    }

    /// A cone whose facets' arcs are not known: each may span its whole circle.
    fn from_normals(normals: Vec<Vec3>) -> Cone {
        let arc_bounds = normals.iter().map(|m| circle_bounds(*m)).collect();
        Cone {
            normals,
            arc_bounds,
        }
    }
}

/// The relation of `moving` to `staying`, with `length_tol` the contact tolerance.
/// Returns `None` only for degenerate (flat) input.
pub fn blocking_cone(
    moving: &ConvexPiece,
    staying: &ConvexPiece,
    length_tol: f64,
) -> Option<PairRelation> {
    // By the separating-axis theorem, M's facet normals are among the pieces' facet
    // normals and the cross products of their edges; each candidate n supports M at
    // offset h(n) = max_b n·y − min_a n·x (M lies on n·x <= h).
    let mut axes: Vec<Vec3> = staying.normals.clone();
    axes.extend(moving.normals.iter().map(|n| -*n));
    for e in &staying.edges {
        for f in &moving.edges {
            let n = e.cross(*f);
            if n.length() > 1e-9 {
                let n = n.normalize();
                axes.extend([n, -n]);
            }
        }
    }
    let support = |n: Vec3| {
        let hi = staying
            .vertices
            .iter()
            .map(|y| n.dot(*y))
            .fold(f64::NEG_INFINITY, f64::max);
        let lo = moving
            .vertices
            .iter()
            .map(|x| n.dot(*x))
            .fold(f64::INFINITY, f64::min);
        hi - lo
    };
    let facets: Vec<(Vec3, f64)> = axes.into_iter().map(|n| (n, support(n))).collect();
    let (nearest, outside) = facets.iter().copied().min_by(|a, b| a.1.total_cmp(&b.1))?;
    if outside >= -length_tol {
        // The origin is on M (within the tolerance) or inside it, by `outside`.
        if outside > length_tol {
            return Some(PairRelation::Overlap { depth: outside });
        }
        let normals = dedup(facets.iter().filter(|f| f.1 <= length_tol).map(|f| -f.0));
        return Some(PairRelation::Blocks(Cone::from_normals(normals)));
    }
    // A gap: -nearest separates, every point of M has (-nearest)·x >= -outside > tol.
    let differences: Vec<Vec3> = staying
        .vertices
        .iter()
        .flat_map(|b| moving.vertices.iter().map(move |a| *b - *a))
        .collect();
    Some(PairRelation::Blocks(pointed_cone(&differences, -nearest)))
}

/// The facets of the cone over `points`, all strictly on the positive side of `s`:
/// project them onto the plane s·x = 1 and take their 2D hull (exact orientation
/// predicates); each hull edge spans one facet with the origin.
fn pointed_cone(points: &[Vec3], s: Vec3) -> Cone {
    let (u, w) = crate::sphere::basis(s);
    let mut projected: Vec<(robust::Coord<f64>, Vec3)> = points
        .iter()
        .map(|x| {
            let y = *x / s.dot(*x);
            (
                robust::Coord {
                    x: y.dot(u),
                    y: y.dot(w),
                },
                *x,
            )
        })
        .collect();
    projected.sort_by(|a, b| a.0.x.total_cmp(&b.0.x).then(a.0.y.total_cmp(&b.0.y)));
    projected.dedup_by(|a, b| a.0.x == b.0.x && a.0.y == b.0.y);
    // Andrew's monotone chain, counter-clockwise, collinear points dropped.
    let mut hull: Vec<(robust::Coord<f64>, Vec3)> = Vec::new();
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &(robust::Coord<f64>, Vec3)>> = if pass == 0 {
            Box::new(projected.iter())
        } else {
            Box::new(projected.iter().rev())
        };
        for p in iter {
            while hull.len() >= start + 2
                && robust::orient2d(hull[hull.len() - 2].0, hull[hull.len() - 1].0, p.0) <= 0.0
            {
                hull.pop();
            }
            hull.push(*p);
        }
        hull.pop();
    }
    let centre = hull.iter().map(|h| h.1.normalize()).sum::<Vec3>();
    let mut normals = Vec::new();
    let mut arc_bounds = Vec::new();
    for k in 0..hull.len() {
        let (a, b) = (hull[k].1, hull[(k + 1) % hull.len()].1);
        let m = a.cross(b);
        let len = m.length();
        if len <= 1e-12 * a.length() * b.length() {
            continue;
        }
        let m = if m.dot(centre) < 0.0 {
            -m / len
        } else {
            m / len
        };
        let (p, q) = (a.normalize(), b.normalize());
        // The arc bulges from its chord by at most the sagitta, below |p − q|²/2.
        let bulge = Vec3::splat((p - q).length_squared() / 2.0 + 1e-9);
        normals.push(m);
        arc_bounds.push([p.min(q) - bulge, p.max(q) + bulge]);
    }
    Cone {
        normals,
        arc_bounds,
    }
}

/// The box holding the great circle with unit normal `n`.
fn circle_bounds(n: Vec3) -> [Vec3; 2] {
    let e = (Vec3::ONE - n * n).max(Vec3::ZERO).powf(0.5) + Vec3::splat(1e-9);
    [-e, e]
}

fn dedup(normals: impl Iterator<Item = Vec3>) -> Vec<Vec3> {
    let mut out: Vec<Vec3> = Vec::new();
    for m in normals {
        if !out.iter().any(|o| (*o - m).length() < 1e-12) {
            out.push(m);
        }
    }
    out
}
