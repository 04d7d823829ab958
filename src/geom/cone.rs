//! The blocking cone of a pair of convex pieces.
//!
//! Piece `a` translated along `d` to infinity meets the interior of piece `b` iff the ray
//! `t·d, t > 0` meets the interior of the Minkowski difference `M = b ⊖ a`, the hull of
//! the vertex differences. Those directions form the open cone over `M`, whose facets
//! through the origin are the facets of `conv(M ∪ {0})` that contain the origin: one
//! computation covers gaps (a pointed cone), face contact (a half-space), edge contact
//! (a wedge) and vertex contact (a tangent cone).
//!
//! The one tolerance rule: facets passing within the length tolerance of the origin
//! count as through it, so pieces whose only interference is a graze (or a CAD overlap)
//! of at most the tolerance are in contact, not blocking.

use super::{convex::convex_hull, ConvexPiece, Vec3};
use std::collections::HashSet;

/// An open convex cone `{d : m·d > 0 for every normal m}` of blocked directions.
#[derive(Clone, Debug, PartialEq)]
pub struct Cone {
    pub normals: Vec<Vec3>,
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

    /// The cone of the reversed pair (`b` moving, `a` staying): `-C`.
    pub fn reversed(&self) -> Cone {
        Cone {
            normals: self.normals.iter().map(|m| -*m).collect(),
        }
    }
}

/// The relation of `moving` to `staying`, with `length_tol` the contact tolerance.
/// Returns `None` only for degenerate (flat) input.
pub fn blocking_cone(moving: &ConvexPiece, staying: &ConvexPiece, length_tol: f64) -> Option<PairRelation> {
    let mut seen = HashSet::with_capacity(moving.vertices.len() * staying.vertices.len() + 1);
    let mut points = vec![Vec3::ZERO];
    seen.insert(key(Vec3::ZERO));
    for b in &staying.vertices {
        for a in &moving.vertices {
            let d = *b - *a;
            if seen.insert(key(d)) {
                points.push(d);
            }
        }
    }
    let (vertices, triangles) = convex_hull(&points)?;
    let mut normals: Vec<Vec3> = Vec::new();
    let mut depth = f64::INFINITY;
    for t in &triangles {
        let [p, q, r] = t.map(|i| vertices[i as usize]);
        let n = (q - p).cross(r - p);
        let len = n.length();
        if len == 0.0 || !len.is_finite() {
            continue;
        }
        let n = n / len;
        // The hull lies on n·x <= h; the origin is inside, so h >= 0 up to rounding.
        let h = (n.dot(p) + n.dot(q) + n.dot(r)) / 3.0;
        depth = depth.min(h);
        if h <= length_tol {
            let m = -n;
            if !normals.iter().any(|o| (*o - m).length() < 1e-12) {
                normals.push(m);
            }
        }
    }
    if normals.is_empty() {
        return Some(PairRelation::Overlap { depth });
    }
    Some(PairRelation::Blocks(Cone { normals }))
}

fn key(v: Vec3) -> [u64; 3] {
    [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()]
}
