//! A blocking region on the sphere of directions: an open convex cone, as the
//! arrangement and the blocking graphs see it (facets on great circles, membership
//! within the angle tolerance). Every kind of region so far is one (a pair's cone over
//! its Minkowski difference, a contact's half-space) or a union of them, which the
//! arrangement takes as such ([`crate::sphere::DirectionSpace::arrange`]).

use super::Vec3;
use crate::model::tolerance::{PARALLEL, UNIT_ROUNDING};

/// An open convex cone `{d : m·d > 0 for every normal m}` of blocked directions.
#[derive(Clone, Debug, PartialEq)]
pub struct Cone {
    normals: Vec<Vec3>,
    /// Per facet, a box (min, max corners) holding the facet's arc on the unit sphere:
    /// the arc between two extreme rays for a pointed cone, the whole circle otherwise.
    arc_bounds: Vec<[Vec3; 2]>,
}

impl Cone {
    /// The facets' inward unit normals.
    pub fn normals(&self) -> &[Vec3] {
        &self.normals
    }

    /// Each facet's normal with a box (min, max corners) holding its arc on the unit
    /// sphere.
    pub fn facets(&self) -> impl Iterator<Item = (Vec3, [Vec3; 2])> + '_ {
        self.normals
            .iter()
            .copied()
            .zip(self.arc_bounds.iter().copied())
    }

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

    /// How far `d` is from the nearest of the cone's facet planes: a lower bound on
    /// the angle from `d` to the cone's boundary.
    pub fn boundary_distance(&self, d: Vec3) -> f64 {
        self.normals
            .iter()
            .map(|m| m.dot(d).abs())
            .fold(f64::INFINITY, f64::min)
    }

    /// How far `d` is outside the cone: the largest `-m·d` (negative when inside).
    pub fn clearance(&self, d: Vec3) -> f64 {
        self.normals
            .iter()
            .map(|m| -m.dot(d))
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// Whether two cones have the same facets (to [`UNIT_ROUNDING`]), in any order.
    pub fn same_as(&self, other: &Cone) -> bool {
        let covers = |a: &Cone, b: &Cone| {
            a.normals
                .iter()
                .all(|m| b.normals.iter().any(|n| (*m - *n).length() < UNIT_ROUNDING))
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
    pub(crate) fn with_arcs(normals: Vec<Vec3>, arc_bounds: Vec<[Vec3; 2]>) -> Cone {
        debug_assert_eq!(normals.len(), arc_bounds.len());
        Cone {
            normals,
            arc_bounds,
        }
    }

    /// A cone whose facets' arcs are not known: each may span its whole circle.
    pub fn from_normals(normals: Vec<Vec3>) -> Cone {
        let arc_bounds = normals.iter().map(|m| circle_bounds(*m)).collect();
        Cone {
            normals,
            arc_bounds,
        }
    }
}

/// The box holding the great circle with unit normal `n`.
fn circle_bounds(n: Vec3) -> [Vec3; 2] {
    let e = (Vec3::ONE - n * n).max(Vec3::ZERO).powf(0.5) + Vec3::splat(PARALLEL);
    [-e, e]
}
