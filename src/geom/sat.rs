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
    axes.into_iter()
        .map(|(normal, sine)| Axis {
            normal,
            support: support(normal),
            sine,
        })
        .collect()
}

/// How deep the two interpenetrate: the least support of M over the axes, 0 when
/// some axis separates them.
pub fn penetration_depth(moving: Polytope, staying: Polytope, parallel: f64) -> f64 {
    axis_supports(moving, staying, parallel)
        .into_iter()
        .map(|a| a.support)
        .fold(f64::INFINITY, f64::min)
        .max(0.0)
}
