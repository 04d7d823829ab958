//! A part that is no closed solid, as a surface: flat convex pieces (see
//! [`ConvexPiece::flat`]) that other parts may touch and slide along but never cross.
//! The blocking cone of two parts is then the union of their face pairs' cones
//! (Latombe & Wilson §8: a part sweeps into another only if a face of it sweeps across
//! a face of the other), so no decomposition is needed, for any triangle soup.
//!
//! Coplanar neighbouring triangles whose union is convex (a rectangle's two halves, a
//! panel's face) become one polygon: fewer pieces, the same surface.

use super::{ConvexPiece, FastMap, TriMesh, Vec3};
use crate::model::tolerance::{PARALLEL, UNIT_ROUNDING};
use crate::model::Tolerance;

/// The flat pieces of `mesh`: per group of edge-connected coplanar triangles, their
/// hull polygon if the group's union is convex (within the tolerance), else each
/// triangle; triangles of no area are left out (they block nothing), and counted.
pub fn surface_pieces(mesh: &TriMesh, tol: &Tolerance) -> (Vec<ConvexPiece>, usize) {
    let normal = |t: &[u32; 3]| {
        let p = t.map(|i| mesh.vertices[i as usize]);
        let n = (p[1] - p[0]).cross(p[2] - p[0]);
        let sides = (p[1] - p[0]).length() * (p[2] - p[0]).length();
        (n.length() > PARALLEL * sides).then(|| n.normalize())
    };
    let normals: Vec<Option<Vec3>> = mesh.triangles.iter().map(normal).collect();
    // Union-find over edges two coplanar triangles share.
    let mut parent: Vec<usize> = (0..mesh.triangles.len()).collect();
    fn root(parent: &mut [usize], mut x: usize) -> usize {
        while parent[x] != x {
            parent[x] = parent[parent[x]];
            x = parent[x];
        }
        x
    }
    let mut by_edge: FastMap<(u32, u32), Vec<usize>> = FastMap::default();
    for (k, t) in mesh.triangles.iter().enumerate() {
        for e in 0..3 {
            let (a, b) = (t[e], t[(e + 1) % 3]);
            by_edge.entry((a.min(b), a.max(b))).or_default().push(k);
        }
    }
    for users in by_edge.values() {
        if let [x, y] = users[..] {
            let coplanar = match (normals[x], normals[y]) {
                (Some(a), Some(b)) => (a - b).length() <= tol.angle().max(UNIT_ROUNDING),
                _ => false,
            };
            if coplanar {
                let (rx, ry) = (root(&mut parent, x), root(&mut parent, y));
                parent[rx] = ry;
            }
        }
    }
    let mut groups: FastMap<usize, Vec<usize>> = FastMap::default();
    for (k, n) in normals.iter().enumerate() {
        if n.is_some() {
            let r = root(&mut parent, k);
            groups.entry(r).or_default().push(k);
        }
    }
    let mut keys: Vec<usize> = groups.keys().copied().collect();
    keys.sort_unstable();
    let mut pieces = Vec::new();
    for key in keys {
        let members = &groups[&key];
        let n = normals[members[0]].expect("grouped triangles have normals");
        match convex_union(mesh, members, n, tol) {
            Some(polygon) => pieces.push(ConvexPiece::flat(&polygon, n)),
            None => pieces.extend(members.iter().map(|&k| {
                let p = mesh.triangles[k].map(|i| mesh.vertices[i as usize]);
                ConvexPiece::flat(&p, normals[k].expect("has a normal"))
            })),
        }
    }
    let flat = normals.iter().filter(|n| n.is_none()).count();
    (pieces, flat)
}

/// The hull polygon (counter-clockwise about `n`) of coplanar triangles, if their
/// union is it: every corner within the tolerance of the plane, and the hull's area
/// no more than the triangles' by a strip of the tolerance along its boundary.
fn convex_union(mesh: &TriMesh, members: &[usize], n: Vec3, tol: &Tolerance) -> Option<Vec<Vec3>> {
    if members.len() == 1 {
        return Some(
            mesh.triangles[members[0]]
                .map(|i| mesh.vertices[i as usize])
                .to_vec(),
        );
    }
    let (u, w) = crate::geom::basis(n);
    let corners: Vec<Vec3> = members
        .iter()
        .flat_map(|&k| mesh.triangles[k].map(|i| mesh.vertices[i as usize]))
        .collect();
    let level = n.dot(corners[0]);
    if corners
        .iter()
        .any(|c| (n.dot(*c) - level).abs() > tol.length())
    {
        return None;
    }
    let area: f64 = members
        .iter()
        .map(|&k| {
            let p = mesh.triangles[k].map(|i| mesh.vertices[i as usize]);
            (p[1] - p[0]).cross(p[2] - p[0]).dot(n) / 2.0
        })
        .sum();
    let flat: Vec<[f64; 2]> = corners.iter().map(|c| [c.dot(u), c.dot(w)]).collect();
    let hull: Vec<Vec3> = super::convex::hull_2d(&flat)
        .into_iter()
        .map(|k| corners[k])
        .collect();
    if hull.len() < 3 {
        return None;
    }
    let (mut hull_area, mut perimeter) = (0.0, 0.0);
    for k in 0..hull.len() {
        let (a, b) = (hull[k], hull[(k + 1) % hull.len()]);
        hull_area += (a.dot(u) * b.dot(w) - a.dot(w) * b.dot(u)) / 2.0;
        perimeter += (b - a).length();
    }
    (hull_area - area <= tol.length() * perimeter).then_some(hull)
}
