//! A part that is no closed solid, as a surface: flat convex pieces (see
//! [`ConvexPiece::flat`]) that other parts may touch and slide along but never cross.
//! The blocking cone of two parts is then the union of their face pairs' cones
//! (Latombe & Wilson §8: a part sweeps into another only if a face of it sweeps across
//! a face of the other), so no decomposition is needed, for any triangle soup.
//!
//! Coplanar neighbouring triangles whose union is convex (a rectangle's two halves, a
//! panel's face) become one polygon: fewer pieces, the same surface.

use super::{ConvexPiece, FastMap, FastSet, TriMesh, Vec3};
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
            None => pieces.extend(
                convex_cover(mesh, members, n, tol)
                    .iter()
                    .map(|polygon| ConvexPiece::flat(polygon, n)),
            ),
        }
    }
    let flat = normals.iter().filter(|n| n.is_none()).count();
    (pieces, flat)
}

/// The root of `x` in the union-find forest `parent` (paths halved on the way).
fn root(parent: &mut [usize], mut x: usize) -> usize {
    while parent[x] != x {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    x
}

/// Convex polygons that together are a coplanar group whose union is not convex (a
/// panel's face around a hole, an L): its triangles merged greedily across the edges
/// they share, each merge kept where the union stays convex, as Hertel and Mehlhorn
/// merge a triangulation. Only triangles that run a shared edge opposite ways are
/// merged: two convex polygons on either side of one edge do not overlap, so the
/// area test of [`convex_union`] is exact for them. A panel's face of a hundred
/// triangles becomes a few pieces, not a hundred.
fn convex_cover(mesh: &TriMesh, members: &[usize], n: Vec3, tol: &Tolerance) -> Vec<Vec<Vec3>> {
    let mut by_edge: FastMap<(u32, u32), usize> = FastMap::default();
    for (i, &k) in members.iter().enumerate() {
        let t = mesh.triangles[k];
        for e in 0..3 {
            by_edge.insert((t[e], t[(e + 1) % 3]), i);
        }
    }
    // Union-find over the members; a root's slot holds its group's triangles and
    // their polygon.
    let mut parent: Vec<usize> = (0..members.len()).collect();
    let mut merged: Vec<Option<(Vec<usize>, Vec<Vec3>)>> = members
        .iter()
        .map(|&k| {
            Some((
                vec![k],
                mesh.triangles[k]
                    .map(|i| mesh.vertices[i as usize])
                    .to_vec(),
            ))
        })
        .collect();
    for (i, &k) in members.iter().enumerate() {
        let t = mesh.triangles[k];
        for e in 0..3 {
            let Some(&j) = by_edge.get(&(t[(e + 1) % 3], t[e])) else {
                continue;
            };
            let (ri, rj) = (root(&mut parent, i), root(&mut parent, j));
            if ri == rj {
                continue;
            }
            let group = |r: usize| &merged[r].as_ref().expect("a root has its group").0;
            let union: Vec<usize> = group(ri).iter().chain(group(rj)).copied().collect();
            if let Some(polygon) = convex_union(mesh, &union, n, tol) {
                parent[rj] = ri;
                merged[ri] = Some((union, polygon));
                merged[rj] = None;
            }
        }
    }
    merged
        .into_iter()
        .flatten()
        .map(|(_, polygon)| polygon)
        .collect()
}

/// The hull polygon (counter-clockwise about `n`) of coplanar triangles, if their
/// union is it within the tolerance: every corner within the tolerance of the plane,
/// the hull's area no more than the triangles' by a strip of the tolerance along its
/// boundary, and the triangles' boundary on the hull's ([`boundary_on_hull`]).
fn convex_union(mesh: &TriMesh, members: &[usize], n: Vec3, tol: &Tolerance) -> Option<Vec<Vec3>> {
    let vertex = |i: u32| mesh.vertices[i as usize];
    if members.len() == 1 {
        return Some(mesh.triangles[members[0]].map(vertex).to_vec());
    }
    let (u, w) = crate::geom::basis(n);
    let corners: Vec<Vec3> = members
        .iter()
        .flat_map(|&k| mesh.triangles[k].map(vertex))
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
            let p = mesh.triangles[k].map(vertex);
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
    (hull_area - area <= tol.length() * perimeter && boundary_on_hull(mesh, members, &hull, tol))
        .then_some(hull)
}

/// Whether every edge of the boundary of coplanar triangles (one that no other of
/// them runs the other way) lies within the tolerance of an edge of their `hull`, or
/// inside, along edges that run it the other way (a T-junction: one triangle's edge
/// beside two of the next). Then what the hull holds beyond the triangles is a strip
/// along its boundary, or all of it within the strip, which the area test rules out;
/// the area alone lets a notch deeper than the tolerance pass where it is narrow.
fn boundary_on_hull(mesh: &TriMesh, members: &[usize], hull: &[Vec3], tol: &Tolerance) -> bool {
    let runs: FastSet<(u32, u32)> = members
        .iter()
        .flat_map(|&k| {
            let t = mesh.triangles[k];
            (0..3).map(move |e| (t[e], t[(e + 1) % 3]))
        })
        .collect();
    let boundary: Vec<(Vec3, Vec3)> = runs
        .iter()
        .filter(|(a, b)| !runs.contains(&(*b, *a)))
        .map(|&(a, b)| (mesh.vertices[a as usize], mesh.vertices[b as usize]))
        .collect();
    let near_line = |(a, b): (Vec3, Vec3), p: Vec3| {
        (p - a).cross(b - a).length() <= tol.length() * (b - a).length()
    };
    let on_hull = |(p, q): (Vec3, Vec3)| {
        (0..hull.len()).any(|k| {
            let line = (hull[k], hull[(k + 1) % hull.len()]);
            near_line(line, p) && near_line(line, q)
        })
    };
    // Whether edges along (p, q) the other way cover it, but for gaps of the tolerance.
    let inside = |(p, q): (Vec3, Vec3)| {
        let along = (q - p).normalize();
        let mut spans: Vec<(f64, f64)> = boundary
            .iter()
            .filter(|&&(r, s)| (s - r).dot(along) < 0.0)
            .filter(|&&(r, s)| near_line((p, q), r) && near_line((p, q), s))
            .map(|&(r, s)| {
                let (x, y) = ((r - p).dot(along), (s - p).dot(along));
                (x.min(y), x.max(y))
            })
            .collect();
        spans.sort_by(|x, y| x.0.total_cmp(&y.0));
        let mut covered = 0.0;
        for (from, to) in spans {
            if from > covered + tol.length() {
                break;
            }
            covered = f64::max(covered, to);
        }
        covered + tol.length() >= (q - p).length()
    };
    boundary.iter().all(|&edge| on_hull(edge) || inside(edge))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::{basis, uniform, unit_vector};

    /// The mesh of `squares` (unit grid squares by their least corner, each two
    /// triangles), in the plane through `origin` spanned by `u`, `w` and scaled by
    /// `scale`; vertices shared where squares meet.
    fn grid(squares: &[(u32, u32)], origin: Vec3, (u, w): (Vec3, Vec3), scale: f64) -> TriMesh {
        let mut index: FastMap<(u32, u32), u32> = FastMap::default();
        let mut mesh = TriMesh {
            vertices: Vec::new(),
            triangles: Vec::new(),
        };
        let mut at = |p: (u32, u32), mesh: &mut TriMesh| {
            *index.entry(p).or_insert_with(|| {
                let v = origin + (u * p.0 as f64 + w * p.1 as f64) * scale;
                mesh.vertices.push(v);
                mesh.vertices.len() as u32 - 1
            })
        };
        for &(x, y) in squares {
            let c = [(x, y), (x + 1, y), (x + 1, y + 1), (x, y + 1)].map(|p| at(p, &mut mesh));
            mesh.triangles.push([c[0], c[1], c[2]]);
            mesh.triangles.push([c[0], c[2], c[3]]);
        }
        mesh
    }

    /// Whether `p` is strictly inside the flat convex piece (its polygon,
    /// counter-clockwise about `n`).
    fn holds(piece: &ConvexPiece, n: Vec3, p: Vec3) -> bool {
        let v = piece.vertices();
        (0..v.len()).all(|k| {
            let (a, b) = (v[k], v[(k + 1) % v.len()]);
            (b - a).cross(p - a).dot(n) > 0.0
        })
    }

    fn area(piece: &ConvexPiece, n: Vec3) -> f64 {
        let v = piece.vertices();
        (1..v.len() - 1)
            .map(|k| (v[k] - v[0]).cross(v[k + 1] - v[0]).dot(n) / 2.0)
            .sum()
    }

    /// A square frame of 12 grid squares around a hole of 4, in random planes and at
    /// scales from 1e-6 to 1e6: a few convex pieces, not its 24 triangles, covering
    /// its area once (no overlap, nothing left out) and no point of the hole.
    #[test]
    fn a_frame_around_a_hole_is_a_few_convex_pieces_that_leave_the_hole_open() {
        let mut rnd = uniform(0x51f1_5eed_0000_0001);
        let frame: Vec<(u32, u32)> = (0..4)
            .flat_map(|x| (0..4).map(move |y| (x, y)))
            .filter(|&(x, y)| !(1..3).contains(&x) || !(1..3).contains(&y))
            .collect();
        for scale in [1e-6, 1e-3, 1.0, 1e3, 1e6] {
            let n = unit_vector(&mut rnd);
            let (u, w) = basis(n);
            let origin = unit_vector(&mut rnd) * scale;
            let mesh = grid(&frame, origin, (u, w), scale);
            let tol = Tolerance::new(1e-6, 4.0 * 2f64.sqrt() * scale, 1.0);
            let (pieces, flat) = surface_pieces(&mesh, &tol);
            assert_eq!(flat, 0);
            assert!(
                pieces.len() <= 8,
                "{} pieces at scale {scale}",
                pieces.len()
            );
            let total: f64 = pieces.iter().map(|p| area(p, n).abs()).sum();
            assert!(
                (total / (scale * scale) - 12.0).abs() < 1e-9,
                "area {total}"
            );
            for _ in 0..200 {
                let (a, b) = (1.0 + 2.0 * rnd(), 1.0 + 2.0 * rnd());
                let p = origin + (u * a + w * b) * scale;
                assert!(pieces.iter().all(|q| !holds(q, n, p)));
            }
        }
    }

    /// A strip of ten squares whose top edge has one vertex pushed in by five
    /// tolerances: narrow enough that the hull's extra area is within the area test's
    /// strip, but deeper than the tolerance, so no piece covers the notch; on the
    /// line, the strip is one piece. Triangles split along an edge inside (a
    /// T-junction) are one piece too.
    #[test]
    fn a_notch_deeper_than_the_tolerance_stays_open_and_a_t_junction_closes() {
        let squares: Vec<(u32, u32)> = (0..10).map(|x| (x, 0)).collect();
        let (u, w) = (Vec3::X, Vec3::Y);
        let tol = Tolerance::new(1e-3, 10.0, 1.0);
        let mut mesh = grid(&squares, Vec3::ZERO, (u, w), 1.0);
        let (pieces, _) = surface_pieces(&mesh, &tol);
        assert_eq!(pieces.len(), 1);
        let top = mesh
            .vertices
            .iter()
            .position(|v| *v == Vec3::new(5.0, 1.0, 0.0))
            .expect("a top vertex");
        mesh.vertices[top].y -= 5.0 * tol.length();
        let (pieces, _) = surface_pieces(&mesh, &tol);
        assert!(pieces.len() > 1);
        let notch = Vec3::new(5.0, 1.0 - 3.0 * tol.length(), 0.0);
        assert!(pieces.iter().all(|q| !holds(q, Vec3::Z, notch)));
        // A square: one triangle above its diagonal, two below it meeting at its middle.
        let square = TriMesh {
            vertices: vec![
                Vec3::ZERO,
                Vec3::new(2.0, 0.0, 0.0),
                Vec3::new(2.0, 2.0, 0.0),
                Vec3::new(0.0, 2.0, 0.0),
                Vec3::new(1.0, 1.0, 0.0),
            ],
            triangles: vec![[0, 2, 3], [0, 1, 4], [4, 1, 2]],
        };
        let hull = convex_union(&square, &[0, 1, 2], Vec3::Z, &tol).expect("one square");
        assert_eq!(hull.len(), 4);
    }
}
