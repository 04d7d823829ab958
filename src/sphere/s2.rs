//! The arrangement on the sphere S²: crossings of union boundaries on distinct
//! circles, and the boundary arcs between them.

use super::boundary::Boundaries;
use super::predicates::merge_vertices;
use super::topology::face_cycles;
use super::{count_components, Arrangement, Crossing, DirectionSpace, Edge, Sphere, Vertex};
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
        let crossings = crossings(&b, tol, earlier);
        let mut vertices = merge_vertices(&crossings, tol.angle());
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
            crossings,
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
/// the pairs of arcs that come near, not the pairs of circles. Two circles `earlier`
/// had with the same arcs cross where they did there: only the arcs of the others
/// are looked up (a round adds a few cones, and changes the arcs of a few circles).
fn crossings(b: &Boundaries, tol: &Tolerance, earlier: Option<&Arrangement>) -> Vec<Crossing> {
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
    let kept: Vec<bool> = (0..circles.len())
        .map(|c| earlier.is_some_and(|e| b.kept_from(&e.boundaries, c)))
        .collect();
    let (tree, boxes, of_box, meet, kept) = (&tree, &boxes, &of_box, &meet, &kept);
    // Each pair of arcs once, from the lower circle's unless only the other changed.
    let mut found = (0..boxes.len())
        .into_par_iter()
        .filter(|&i| !kept[of_box[i] as usize])
        .flat_map_iter(|i| {
            tree.intersect_aabb(&boxes[i]).filter_map(move |k| {
                let (a, c) = (of_box[i], of_box[k as usize]);
                match (a < c, kept[c as usize]) {
                    (true, _) => Some((i, k as usize)),
                    (false, true) if a > c => Some((k as usize, i)),
                    _ => None,
                }
            })
        })
        .flat_map_iter(|(i, k)| meet(i, k))
        .collect::<Vec<_>>();
    let order = |x: &Crossing, y: &Crossing| {
        (x.1, x.2)
            .cmp(&(y.1, y.2))
            .then_with(|| x.0.to_array().partial_cmp(&y.0.to_array()).expect("finite"))
    };
    found.sort_by(order);
    if let Some(e) = earlier {
        let before = e
            .crossings
            .iter()
            .filter(|x| kept[x.1 as usize] && kept[x.2 as usize]);
        found = merged(before.copied(), found, order);
    }
    // A point near the end of two arcs of one circle is found from both their boxes.
    found.dedup();
    found
}

/// Two sorted lists as one.
fn merged<T>(
    a: impl Iterator<Item = T>,
    b: Vec<T>,
    order: impl Fn(&T, &T) -> std::cmp::Ordering,
) -> Vec<T> {
    let mut out = Vec::with_capacity(b.len());
    let (mut a, mut b) = (a.peekable(), b.into_iter().peekable());
    while let (Some(x), Some(y)) = (a.peek(), b.peek()) {
        let next = if order(x, y).is_le() {
            a.next()
        } else {
            b.next()
        };
        out.extend(next);
    }
    out.extend(a);
    out.extend(b);
    out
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::{ring_cones, uniform};

    /// An arrangement of more cones built on an earlier one (whose crossings of
    /// circles with unchanged arcs it keeps) is the arrangement built from scratch,
    /// to the bit: the same crossings, so the same vertices and edges.
    #[test]
    fn an_arrangement_grown_from_an_earlier_one_is_that_from_scratch() {
        let tol = Tolerance::new(1e-6, 1.0, 1.0);
        let mut rnd = uniform(0x9e37_79b9_7f4a_7c15);
        let cones = ring_cones(&mut rnd, 160, (1.2, 0.3), (3, 4));
        let union: Vec<u32> = (0..cones.len() as u32).map(|k| k % 5).collect();
        let all: Vec<&Cone> = cones.iter().collect();
        let scratch = Sphere.arrange(&all, &union, &tol, None);
        for first in [100, 150, 158] {
            let earlier = Sphere.arrange(&all[..first], &union[..first], &tol, None);
            let grown = Sphere.arrange(&all, &union, &tol, Some(&earlier));
            let kept = (0..grown.circles.len())
                .filter(|&c| grown.boundaries.kept_from(&earlier.boundaries, c))
                .count();
            assert!(3 * kept > grown.circles.len(), "{kept} circles kept");
            assert_eq!(scratch.crossings, grown.crossings, "{first} cones first");
            let bits = |v: Vec3| v.to_array().map(f64::to_bits);
            let vertices = |a: &Arrangement| {
                let v = a.vertices.iter();
                v.map(|v| (bits(v.direction), v.circles.clone()))
                    .collect::<Vec<_>>()
            };
            let edges = |a: &Arrangement| {
                let e = a.edges.iter();
                e.map(|e| (e.circle, e.ends, bits(e.midpoint)))
                    .collect::<Vec<_>>()
            };
            assert_eq!(vertices(&scratch), vertices(&grown));
            assert_eq!(edges(&scratch), edges(&grown));
        }
    }
}
