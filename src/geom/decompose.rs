//! Exact convex decomposition of a closed polyhedral mesh: cut along the plane of a
//! face beside a reflex edge until every piece is convex. The pieces' union is the part
//! and their interiors are disjoint: each cut is one plane, and each side is capped by a
//! constrained Delaunay triangulation (spade) of its open boundary in that plane. A cut
//! never creates a reflex edge, so each cut removes one. The pieces' volumes must add
//! up to the part's (relative 1e-9), or the decomposition is refused.

use super::{convex::convexity_defect, ConvexPiece, TriMesh, Vec3};
use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};
use std::collections::HashMap;

/// Pieces beyond this mean the mesh is too finely curved for exact decomposition.
pub const MAX_PIECES: usize = 4096;

/// Decomposes `mesh` (closed, outward triangles) into convex pieces; `length_tol` is
/// the contact tolerance. Fails with a reason when the cuts do not close up exactly.
pub fn exact_convex_decomposition(
    mesh: &TriMesh,
    length_tol: f64,
) -> Result<Vec<ConvexPiece>, String> {
    let mut todo = components(&mesh.welded());
    let mut pieces = Vec::new();
    while let Some(m) = todo.pop() {
        if pieces.len() + todo.len() > MAX_PIECES {
            return Err(format!("more than {MAX_PIECES} convex pieces needed"));
        }
        let hull = ConvexPiece::hull(&m.vertices).ok_or("a cut left a flat sliver")?;
        let cuts = reflex_cuts(&m, length_tol);
        if cuts.is_empty() {
            if convexity_defect(&m, &hull) <= length_tol {
                pieces.push(hull);
                continue;
            }
            return Err(format!(
                "a piece with no reflex edge is not convex (defect {:.3e}; {}): open or self-intersecting mesh?",
                convexity_defect(&m, &hull),
                m.check_closed_manifold().err().unwrap_or_else(|| "closed".into())
            ));
        }
        // Near-tangent planes can make a degenerate cap: try the next reflex edge.
        let mut last = String::new();
        let sides = cuts.iter().take(16).find_map(|&(n, b)| {
            split_by_plane(&m, n, b, length_tol)
                .map_err(|e| last = e)
                .ok()
        });
        let Some(sides) = sides else { return Err(last) };
        todo.extend(sides);
    }
    let total: f64 = pieces.iter().map(|p| p.volume()).sum();
    let volume = mesh.volume();
    if ((total - volume) / volume).abs() > 1e-9 {
        return Err(format!(
            "pieces hold volume {total} but the mesh {volume}: the cuts are not exact"
        ));
    }
    Ok(pieces)
}

/// Cutting planes through reflex edges, most reflex first, as (unit normal, offset):
/// the plane through the edge that bisects its two faces, so that it contains neither
/// face (a plane through a face would leave coplanar triangles on the cut).
fn reflex_cuts(m: &TriMesh, length_tol: f64) -> Vec<(Vec3, f64)> {
    let mut by_edge: HashMap<(u32, u32), usize> = HashMap::new();
    for (k, t) in m.triangles.iter().enumerate() {
        for i in 0..3 {
            by_edge.insert((t[i], t[(i + 1) % 3]), k);
        }
    }
    let normal = |t: &[u32; 3]| {
        let [a, b, c] = t.map(|i| m.vertices[i as usize]);
        (b - a).cross(c - a).normalize_or_zero()
    };
    let mut cuts: Vec<(f64, Vec3, f64)> = Vec::new();
    for t in &m.triangles {
        for i in 0..3 {
            let (a, b) = (t[i], t[(i + 1) % 3]);
            // Each edge once, from the triangle that has it as a < b.
            let Some(&other) = by_edge.get(&(b, a)).filter(|_| a < b) else {
                continue;
            };
            let u = &m.triangles[other];
            let Some(&far) = u.iter().find(|v| !t.contains(v)) else {
                continue;
            };
            let (n1, n2) = (normal(t), normal(u));
            let p = m.vertices[a as usize];
            // The neighbour rises above this face's plane: the edge is reflex.
            let rise = n1.dot(m.vertices[far as usize] - p);
            let n = (m.vertices[b as usize] - p)
                .normalize_or_zero()
                .cross(n1 + n2)
                .normalize_or_zero();
            if rise > length_tol && n != Vec3::ZERO {
                cuts.push((rise, n, n.dot(p)));
            }
        }
    }
    cuts.sort_by(|x, y| y.0.total_cmp(&x.0));
    cuts.into_iter().map(|(_, n, b)| (n, b)).collect()
}

/// Splits a welded mesh into components joined across manifold edges (one use each
/// way): solids that touch along an edge or at a vertex come apart.
fn components(m: &TriMesh) -> Vec<TriMesh> {
    let mut uses: HashMap<(u32, u32), Vec<usize>> = HashMap::new();
    for (k, t) in m.triangles.iter().enumerate() {
        for i in 0..3 {
            uses.entry((t[i], t[(i + 1) % 3])).or_default().push(k);
        }
    }
    let mut parent: Vec<usize> = (0..m.triangles.len()).collect();
    fn find(p: &mut [usize], mut x: usize) -> usize {
        while p[x] != x {
            p[x] = p[p[x]];
            x = p[x];
        }
        x
    }
    for (&(a, b), here) in &uses {
        if let (Some(there), 1) = (uses.get(&(b, a)), here.len()) {
            if there.len() == 1 {
                let (x, y) = (find(&mut parent, here[0]), find(&mut parent, there[0]));
                parent[x] = y;
            }
        }
    }
    let mut groups: HashMap<usize, (TriMesh, HashMap<u32, u32>)> = HashMap::new();
    let mut order = Vec::new();
    for (k, t) in m.triangles.iter().enumerate() {
        let root = find(&mut parent, k);
        let (g, remap) = groups.entry(root).or_insert_with(|| {
            order.push(root);
            (TriMesh::default(), HashMap::new())
        });
        let tri = t.map(|v| {
            *remap.entry(v).or_insert_with(|| {
                g.vertices.push(m.vertices[v as usize]);
                g.vertices.len() as u32 - 1
            })
        });
        g.triangles.push(tri);
    }
    order
        .into_iter()
        .filter_map(|r| groups.remove(&r).map(|g| g.0))
        .collect()
}

/// Splits a closed mesh by the plane `n·x = bias` into its closed negative and positive
/// parts. Vertices within `eps` of the plane are on it; a triangle lying in the plane
/// goes to the side its normal faces away from.
fn split_by_plane(m: &TriMesh, n: Vec3, bias: f64, eps: f64) -> Result<Vec<TriMesh>, String> {
    let dist: Vec<f64> = m
        .vertices
        .iter()
        .map(|v| {
            let d = n.dot(*v) - bias;
            if d.abs() <= eps {
                0.0
            } else {
                d
            }
        })
        .collect();
    let mut vertices = m.vertices.clone();
    let mut crossing: HashMap<(u32, u32), u32> = HashMap::new();
    let mut cut = |a: u32, b: u32, vertices: &mut Vec<Vec3>| {
        let key = (a.min(b), a.max(b));
        *crossing.entry(key).or_insert_with(|| {
            let (pa, pb) = (m.vertices[key.0 as usize], m.vertices[key.1 as usize]);
            let (da, db) = (dist[key.0 as usize], dist[key.1 as usize]);
            vertices.push(pa + (pb - pa) * (da / (da - db)));
            vertices.len() as u32 - 1
        })
    };
    let mut sides: [Vec<[u32; 3]>; 2] = [Vec::new(), Vec::new()];
    for t in &m.triangles {
        let d = t.map(|i| dist[i as usize]);
        let side_of = |x: f64| usize::from(x > 0.0);
        if d.iter().all(|&x| x == 0.0) {
            let [a, b, c] = t.map(|i| m.vertices[i as usize]);
            sides[usize::from((b - a).cross(c - a).dot(n) < 0.0)].push(*t);
        } else if d.iter().all(|&x| x <= 0.0) || d.iter().all(|&x| x >= 0.0) {
            let s = if d.iter().any(|&x| x > 0.0) { 1 } else { 0 };
            sides[s].push(*t);
        } else {
            // Rotate so that t[0] is alone on its side (or on the plane).
            let k = (0..3)
                .find(|&k| {
                    let (x, y, z) = (d[k], d[(k + 1) % 3], d[(k + 2) % 3]);
                    x == 0.0 || (x * y < 0.0 && x * z < 0.0)
                })
                .expect("a crossing triangle has a lone vertex");
            let [a, b, c] = [t[k], t[(k + 1) % 3], t[(k + 2) % 3]];
            let (da, db, dc) = (d[k], d[(k + 1) % 3], d[(k + 2) % 3]);
            if da == 0.0 {
                // The plane runs through a and across bc.
                let x = cut(b, c, &mut vertices);
                sides[side_of(db)].push([a, b, x]);
                sides[side_of(dc)].push([a, x, c]);
            } else {
                // a alone on one side, b and c strictly on the other.
                let (ab, ac) = (cut(a, b, &mut vertices), cut(a, c, &mut vertices));
                sides[side_of(da)].push([a, ab, ac]);
                sides[side_of(db)].push([ab, b, c]);
                sides[side_of(db)].push([ab, c, ac]);
            }
        }
    }
    let (u, w) = crate::sphere::basis(n);
    let mut out = [TriMesh::default(), TriMesh::default()];
    for (s, triangles) in sides.into_iter().enumerate() {
        // The side's open edges lie in the plane and outline its cap.
        let mut count: std::collections::BTreeMap<(u32, u32), i32> = Default::default();
        for t in &triangles {
            for i in 0..3 {
                let (a, b) = (t[i], t[(i + 1) % 3]);
                *count.entry((a.min(b), a.max(b))).or_insert(0) += if a < b { 1 } else { -1 };
            }
        }
        let open: Vec<(u32, u32)> = count
            .iter()
            .filter(|(_, &c)| c != 0)
            .map(|(&(a, b), &c)| if c > 0 { (a, b) } else { (b, a) })
            .collect();
        let mut tris = triangles;
        if !open.is_empty() {
            let flat = |i: u32| {
                let p = vertices[i as usize];
                (p.dot(u), p.dot(w))
            };
            let mut cdt: ConstrainedDelaunayTriangulation<Point2<f64>> =
                ConstrainedDelaunayTriangulation::new();
            let mut handle = HashMap::new();
            let mut back = HashMap::new();
            for &(a, b) in &open {
                for i in [a, b] {
                    if let std::collections::hash_map::Entry::Vacant(e) = handle.entry(i) {
                        let (x, y) = flat(i);
                        let h = cdt
                            .insert(Point2::new(x, y))
                            .map_err(|e| format!("cap: {e:?}"))?;
                        e.insert(h);
                        back.insert(h, i);
                    }
                }
            }
            for &(a, b) in &open {
                if handle[&a] == handle[&b] || cdt.exists_constraint(handle[&a], handle[&b]) {
                    continue;
                }
                if !cdt.can_add_constraint(handle[&a], handle[&b]) {
                    return Err("a cap outline crosses itself".into());
                }
                cdt.add_constraint(handle[&a], handle[&b]);
            }
            for face in cdt.inner_faces() {
                let hs = face.vertices().map(|v| v.fix());
                let pts = face.vertices().map(|v| v.position());
                // Collinear outline points (exact in 3D, rounded in the projection) give
                // slivers just outside the outline: they are no part of the cap.
                let (e1, e2) = (
                    (pts[1].x - pts[0].x, pts[1].y - pts[0].y),
                    (pts[2].x - pts[0].x, pts[2].y - pts[0].y),
                );
                let area2 = (e1.0 * e2.1 - e1.1 * e2.0).abs();
                if area2 <= 1e-9 * (e1.0.hypot(e1.1) * e2.0.hypot(e2.1)) {
                    continue;
                }
                let c = (
                    (pts[0].x + pts[1].x + pts[2].x) / 3.0,
                    (pts[0].y + pts[1].y + pts[2].y) / 3.0,
                );
                let winding: i32 = open
                    .iter()
                    .map(|&(a, b)| crossing_sign(flat(a), flat(b), c))
                    .sum();
                if winding == 0 {
                    continue;
                }
                let Some(idx) = hs
                    .iter()
                    .map(|h| back.get(h).copied())
                    .collect::<Option<Vec<u32>>>()
                else {
                    return Err("a cap vertex was merged by the triangulation".into());
                };
                let mut tri = [idx[0], idx[1], idx[2]];
                let [a, b, c] = tri.map(|i| vertices[i as usize]);
                // The negative side's cap faces +n, the positive side's -n.
                let faces_plus = (b - a).cross(c - a).dot(n) > 0.0;
                if faces_plus != (s == 0) {
                    tri.swap(1, 2);
                }
                tris.push(tri);
            }
        }
        out[s] = TriMesh {
            vertices: vertices.clone(),
            triangles: tris,
        };
    }
    if out.iter().any(|m| m.triangles.is_empty()) {
        return Err("a reflex-edge plane did not cut the mesh".into());
    }
    let pieces: Vec<TriMesh> = out
        .iter()
        .flat_map(|side| components(&side.welded()))
        .collect();
    for p in &pieces {
        p.check_closed_manifold()
            .map_err(|e| format!("a cut left a piece {e}"))?;
    }
    Ok(pieces)
}

/// The winding contribution of the directed edge `a → b` around point `q`.
fn crossing_sign(a: (f64, f64), b: (f64, f64), q: (f64, f64)) -> i32 {
    let side = robust::orient2d(
        robust::Coord { x: a.0, y: a.1 },
        robust::Coord { x: b.0, y: b.1 },
        robust::Coord { x: q.0, y: q.1 },
    );
    if a.1 <= q.1 && b.1 > q.1 && side > 0.0 {
        1
    } else if a.1 > q.1 && b.1 <= q.1 && side < 0.0 {
        -1
    } else {
        0
    }
}
