//! Faces as records: the boundary cycles of the arrangement's half-edges, traced from
//! the order of the edges around each vertex.
//!
//! Edge `e` on circle `n` runs from `ends[0]` to `ends[1]` with the angle about `n`
//! increasing, so its tangent at a point `p` is `n × p` and the face on its left
//! (seen from outside the sphere) is the one on the side `+n`: half-edge `(e, true)`
//! bounds the face towards `+n`, `(e, false)` the one towards `−n`. Leaving a vertex,
//! a face's boundary turns into the next edge clockwise from the one it came in on.
//!
//! Each connected component of the edges is a connected graph on the sphere, whose
//! faces have one boundary cycle each; a face of the whole arrangement that holds
//! other components has one cycle per component around it. So the cycles number
//! `F + C − 1` over the `C` components with edges, by Euler's formula
//! (`V − E + F = 1 + C` counting isolated vertices as components): the check
//! [`face_cycles`] is tested against.

use super::{Arrangement, Vertex};
use crate::geom::{basis, Vec3};

/// A half-edge: an edge and the side of its circle the face it bounds lies on (`true`
/// for `+n`).
pub type HalfEdge = (u32, bool);

/// The boundary cycles of the faces of an arrangement on S², each listed from its
/// least half-edge (edges by index, `+n` before `−n`), ordered by it; without edges,
/// the one face (the sphere less any isolated vertices) has an empty boundary.
pub fn face_cycles(arrangement: &Arrangement) -> Vec<Vec<HalfEdge>> {
    let edges = &arrangement.edges;
    let m = edges.len();
    // Half-edge h = 2e (+n, from ends[0]) or 2e + 1 (−n, from ends[1]), by its origin.
    let origin = |h: usize| edges[h / 2].ends[h % 2] as usize;
    let tangent = |h: usize| {
        let e = &edges[h / 2];
        let n = arrangement.circles[e.circle as usize];
        let p = vertex(&arrangement.vertices, origin(h));
        if h.is_multiple_of(2) {
            n.cross(p)
        } else {
            -n.cross(p)
        }
    };
    // Per vertex, its outgoing half-edges counter-clockwise seen from outside.
    let mut around: Vec<Vec<(f64, usize)>> = vec![Vec::new(); arrangement.vertices.len()];
    for h in 0..2 * m {
        let v = origin(h);
        let (a, b) = basis(vertex(&arrangement.vertices, v));
        let t = tangent(h);
        around[v].push((t.dot(b).atan2(t.dot(a)), h));
    }
    let mut position = vec![0usize; 2 * m];
    for list in &mut around {
        list.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
        for (k, &(_, h)) in list.iter().enumerate() {
            position[h] = k;
        }
    }
    // The half-edge after h: at h's end, the first clockwise from h's twin (the
    // twin of h leaves h's end).
    let next = |h: usize| {
        let twin = h ^ 1;
        let list = &around[origin(twin)];
        list[(position[twin] + list.len() - 1) % list.len()].1
    };
    if m == 0 {
        return vec![Vec::new()];
    }
    let mut seen = vec![false; 2 * m];
    let mut cycles = Vec::new();
    for start in 0..2 * m {
        if seen[start] {
            continue;
        }
        let mut cycle = Vec::new();
        let mut h = start;
        while !seen[h] {
            seen[h] = true;
            cycle.push(((h / 2) as u32, h % 2 == 0));
            h = next(h);
        }
        cycles.push(cycle);
    }
    cycles
}

fn vertex(vertices: &[Vertex], v: usize) -> Vec3 {
    vertices[v].direction
}
