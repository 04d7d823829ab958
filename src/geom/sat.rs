//! The separating-axis test, the one routine every exact convex-pair query uses
//! (blocking cones, separations, the replay's sweep depths).
//!
//! For convex polytopes A (moving) and B (staying), M = B ⊖ A is convex, its facet
//! normals among B's facet normals, A's reversed and the cross products of an edge of
//! each. The support of M along `n`, h(n) = max_B n·y − min_A n·x, is negative along
//! some axis exactly when the two are apart; when they overlap, the least h over the
//! axes is the penetration depth.

use super::Vec3;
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

/// Each candidate facet normal `n` of M with M's support h(n) (M lies on n·x ≤ h):
/// B's normals, A's reversed, then both signs of each edge product. Products of edges
/// within `parallel` (a sine) of each other are no axis: their direction is rounding
/// noise.
pub fn axis_supports(moving: Polytope, staying: Polytope, parallel: f64) -> Vec<(Vec3, f64)> {
    let mut axes: Vec<Vec3> = staying.normals.to_vec();
    axes.extend(moving.normals.iter().map(|n| -*n));
    for e in staying.edges {
        for f in moving.edges {
            let n = e.cross(*f);
            if n.length() > parallel.max(PARALLEL) {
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
    axes.into_iter().map(|n| (n, support(n))).collect()
}

/// How deep the two interpenetrate: the least support of M over the axes, 0 when
/// some axis separates them.
pub fn penetration_depth(moving: Polytope, staying: Polytope, parallel: f64) -> f64 {
    axis_supports(moving, staying, parallel)
        .into_iter()
        .map(|(_, h)| h)
        .fold(f64::INFINITY, f64::min)
        .max(0.0)
}
