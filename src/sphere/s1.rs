//! The arrangement on one great circle S¹ (planar assemblies): where union
//! boundaries cross it, and the arcs between.

use super::boundary::Boundaries;
use super::predicates::merge_vertices;
use super::{Arrangement, Circle, DirectionSpace, Edge, Vertex, DIRECTION_CIRCLE};
use crate::geom::{basis, Cone, Vec3};
use crate::model::Tolerance;
use std::sync::Arc;

impl DirectionSpace for Circle {
    /// Vertices where a union boundary crosses the circle, edges the arcs between
    /// consecutive vertices in order around it (every arc is a cell in one dimension;
    /// a circle no boundary crosses is one loop edge).
    fn arrange(
        &self,
        cones: &[&Cone],
        union: &[u32],
        tol: &Tolerance,
        earlier: Option<&Arrangement>,
    ) -> Arrangement {
        let angle_tol = tol.angle();
        let normal = self.0;
        let b = Boundaries::of(cones, union, tol, earlier.map(|e| &*e.boundaries));
        let raw: Vec<(Vec3, u32, u32)> = (0..b.circles.len())
            .flat_map(|c| {
                let x = b.circles[c].cross(normal);
                let len = x.length();
                let points = if len > angle_tol {
                    vec![x / len, -x / len]
                } else {
                    Vec::new()
                };
                let b = &b;
                points
                    .into_iter()
                    .filter(move |p| b.on_arc(c, *p))
                    .map(move |p| (p, c as u32, c as u32))
            })
            .collect();
        let mut vertices = merge_vertices(&raw, angle_tol);
        let (u, w) = basis(normal);
        if vertices.is_empty() {
            // Nothing crosses the circle: it is one loop cell (with a vertex, as on S²).
            vertices.push(Vertex {
                direction: u,
                circles: Vec::new(),
            });
        }
        let at = |a: f64| u * a.cos() + w * a.sin();
        let mut around: Vec<(f64, u32)> = vertices
            .iter()
            .enumerate()
            .map(|(i, v)| (v.direction.dot(w).atan2(v.direction.dot(u)), i as u32))
            .collect();
        around.sort_by(|a, b| a.0.total_cmp(&b.0));
        let edges = (0..around.len())
            .map(|k| {
                let (a0, v0) = around[k];
                let (mut a1, v1) = around[(k + 1) % around.len()];
                if k + 1 == around.len() {
                    a1 += std::f64::consts::TAU;
                }
                Edge {
                    circle: DIRECTION_CIRCLE,
                    ends: [v0, v1],
                    midpoint: at((a0 + a1) / 2.0),
                    length: a1 - a0,
                }
            })
            .collect::<Vec<_>>();
        Arrangement {
            crossings: Vec::new(),
            circles: b.circles.clone(),
            vertices,
            edges,
            components: 1,
            faces: Vec::new(),
            boundaries: Arc::new(b),
        }
    }
}
