//! The arrangement on the sphere S²: crossings of union boundaries on distinct
//! circles, and the boundary arcs between them.

use super::boundary::Boundaries;
use super::predicates::merge_vertices;
use super::topology::face_cycles;
use super::{count_components, Arrangement, DirectionSpace, Edge, Sphere, Vertex};
use crate::geom::{Cone, Vec3};
use crate::model::Tolerance;
use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::partitioning::{Bvh, BvhBuildStrategy};
use rayon::prelude::*;
use std::sync::Arc;

impl DirectionSpace for Sphere {
    /// Vertices where union boundaries on two circles meet; edges the boundary arcs
    /// between consecutive vertices on a circle, in order along it.
    fn arrange(
        &self,
        cones: &[&Cone],
        union: &[u32],
        tol: &Tolerance,
        earlier: Option<&Arrangement>,
    ) -> Arrangement {
        let b = Boundaries::of(cones, union, tol, earlier.map(|e| &*e.boundaries));
        let mut vertices = merge_vertices(&crossings(&b, tol), tol.angle());
        let mut on_circle: Vec<Vec<u32>> = vec![Vec::new(); b.circles.len()];
        for (i, v) in vertices.iter().enumerate() {
            for &c in &v.circles {
                on_circle[c as usize].push(i as u32);
            }
        }
        let mut edges = Vec::new();
        for (c, on) in on_circle.iter().enumerate() {
            edges.extend(edges_along(&b, c, on, &mut vertices, tol));
        }
        let components = count_components(vertices.len(), &edges);
        let mut arrangement = Arrangement {
            circles: b.circles.clone(),
            vertices,
            edges,
            components,
            faces: Vec::new(),
            boundaries: Arc::new(b),
        };
        arrangement.faces = face_cycles(&arrangement);
        debug_assert!(
            euler_holds(&arrangement),
            "face cycles against Euler's formula"
        );
        arrangement
    }
}

/// Whether the face cycles number F + C − 1 over the C components with edges
/// ([`super::topology`]).
fn euler_holds(a: &Arrangement) -> bool {
    let mut on_edge = vec![false; a.vertices.len()];
    for e in &a.edges {
        on_edge[e.ends[0] as usize] = true;
        on_edge[e.ends[1] as usize] = true;
    }
    let with_edges = a.components - on_edge.iter().filter(|x| !**x).count();
    a.edges.is_empty() || a.faces.len() + 1 == a.face_count() + with_edges
}

/// Every point where the boundary arcs of two circles meet, with the two circles, in
/// the order of the circles (merging takes the first of near points as the vertex: it
/// must not depend on how the boxes lie). Arcs meet only where their boxes overlap:
/// each arc's box is looked up in a tree over all of them, so that the cost follows
/// the pairs of arcs that come near, not the pairs of circles.
fn crossings(b: &Boundaries, tol: &Tolerance) -> Vec<(Vec3, u32, u32)> {
    let angle_tol = tol.angle();
    let circles = &b.circles;
    let margin = Vec3::splat(tol.box_margin());
    let (boxes, of_box): (Vec<Aabb>, Vec<u32>) = b
        .boxes
        .iter()
        .enumerate()
        .flat_map(|(c, arcs)| {
            arcs.iter()
                .map(move |[lo, hi]| (Aabb::new(*lo - margin, *hi + margin), c as u32))
        })
        .unzip();
    let tree = Bvh::from_leaves(BvhBuildStrategy::Binned, &boxes);
    let inside = |k: usize, p: &Vec3| boxes[k].contains_local_point(*p);
    let meet = |i: usize, k: usize| {
        let (a, c) = (of_box[i] as usize, of_box[k] as usize);
        let x = circles[a].cross(circles[c]);
        let len = x.length();
        [x / len, -x / len]
            .into_iter()
            .filter(move |p| {
                len > angle_tol
                    && inside(i, p)
                    && inside(k, p)
                    && b.on_arc(a, *p)
                    && b.on_arc(c, *p)
            })
            .map(move |p| (p, a as u32, c as u32))
    };
    let (tree, boxes, of_box, meet) = (&tree, &boxes, &of_box, &meet);
    let mut found = (0..boxes.len())
        .into_par_iter()
        .flat_map_iter(|i| {
            tree.intersect_aabb(&boxes[i])
                .filter(move |&k| of_box[k as usize] > of_box[i])
                .flat_map(move |k| meet(i, k as usize))
        })
        .collect::<Vec<_>>();
    found.sort_by(|x, y| {
        (x.1, x.2)
            .cmp(&(y.1, y.2))
            .then_with(|| x.0.to_array().partial_cmp(&y.0.to_array()).expect("finite"))
    });
    // A point near the end of two arcs of one circle is found from both their boxes.
    found.dedup();
    found
}

/// The edges on circle `c` between consecutive vertices `on` it, where a boundary arc
/// covers the midpoint. A circle no other boundary meets gets vertices of its own:
/// a half-space's boundary (the whole circle, given one vertex), or arcs whose ends
/// no crossing marks (they end within the tolerance of another circle), whose ends
/// become vertices of this circle alone. (Slivers a few tolerances wide, where a
/// cone's closure meets the interior of another of its union, are no arcs.)
fn edges_along(
    b: &Boundaries,
    c: usize,
    on: &[u32],
    vertices: &mut Vec<Vertex>,
    tol: &Tolerance,
) -> Vec<Edge> {
    let (u, w) = b.frames[c];
    let at = |a: f64| u * a.cos() + w * a.sin();
    let angle_of = |d: Vec3| d.dot(w).atan2(d.dot(u));
    let mut around: Vec<(f64, u32)> = on
        .iter()
        .map(|&i| (angle_of(vertices[i as usize].direction), i))
        .collect();
    if around.is_empty() {
        for a in b.arcs[c].ends(tol.sliver()) {
            let d = at(a);
            vertices.push(Vertex {
                direction: d,
                circles: vec![c as u32],
            });
            around.push((angle_of(d), vertices.len() as u32 - 1));
        }
    }
    around.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut edges = Vec::new();
    for k in 0..around.len() {
        let (a0, v0) = around[k];
        let (mut a1, v1) = around[(k + 1) % around.len()];
        if k + 1 == around.len() {
            a1 += std::f64::consts::TAU;
        }
        let mid = at((a0 + a1) / 2.0);
        if b.on_arc(c, mid) {
            edges.push(Edge {
                circle: c as u32,
                ends: [v0, v1],
                midpoint: mid,
                length: a1 - a0,
            });
        }
    }
    edges
}
