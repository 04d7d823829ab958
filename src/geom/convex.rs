//! Convex pieces: the unit of every interference decision.

use super::{TriMesh, Vec3};
use parry3d_f64::transformation::try_convex_hull;

/// A convex polytope given by its hull vertices and hull triangles, with the unit
/// facet normals and edge directions (up to sign) that separating-axis tests need.
#[derive(Clone, Debug)]
pub struct ConvexPiece {
    pub vertices: Vec<Vec3>,
    pub triangles: Vec<[u32; 3]>,
    pub normals: Vec<Vec3>,
    pub edges: Vec<Vec3>,
}

impl ConvexPiece {
    /// The convex hull of `points`, or `None` when they span no volume.
    pub fn hull(points: &[Vec3]) -> Option<ConvexPiece> {
        let (vertices, triangles) = convex_hull(points)?;
        let mut normals = Vec::new();
        let mut edges = Vec::new();
        let mut facet_of_edge = std::collections::HashMap::new();
        for t in &triangles {
            let [p, q, r] = t.map(|i| vertices[i as usize]);
            let n = (q - p).cross(r - p).normalize_or_zero();
            push_direction(&mut normals, n, false);
            for k in 0..3 {
                let (a, b) = (t[k].min(t[(k + 1) % 3]), t[k].max(t[(k + 1) % 3]));
                if let Some(m) = facet_of_edge.insert((a, b), n) {
                    // A real edge between two facets, not a diagonal of a flat face.
                    if m.dot(n) < 1.0 - 1e-9 {
                        push_direction(
                            &mut edges,
                            (vertices[b as usize] - vertices[a as usize]).normalize_or_zero(),
                            true,
                        );
                    }
                }
            }
        }
        let piece = ConvexPiece {
            vertices,
            triangles,
            normals,
            edges,
        };
        (piece.volume() > 0.0).then_some(piece)
    }

    pub fn volume(&self) -> f64 {
        self.as_mesh().volume()
    }

    pub fn as_mesh(&self) -> TriMesh {
        TriMesh {
            vertices: self.vertices.clone(),
            triangles: self.triangles.clone(),
        }
    }

    /// Axis-aligned bounds.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        bounds(&self.vertices)
    }
}

/// Quickhull, with degenerate input reported as `None` rather than a panic.
pub fn convex_hull(points: &[Vec3]) -> Option<(Vec<Vec3>, Vec<[u32; 3]>)> {
    std::panic::catch_unwind(|| try_convex_hull(points).ok())
        .ok()
        .flatten()
        .filter(|(_, t)| !t.is_empty())
}

/// Axis-aligned bounds of a point set (`(+inf, -inf)` when empty).
pub fn bounds(points: &[Vec3]) -> (Vec3, Vec3) {
    points.iter().fold(
        (Vec3::splat(f64::INFINITY), Vec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    )
}

/// How far a closed mesh is from its hull: the volume gap divided by the hull's
/// surface area, i.e. the mean thickness of the missing material. A convex mesh gives
/// ~0; compare with the length tolerance.
pub fn convexity_defect(mesh: &TriMesh, hull: &ConvexPiece) -> f64 {
    let hull_mesh = hull.as_mesh();
    let area: f64 = hull_mesh
        .triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| hull_mesh.vertices[i as usize]);
            (b - a).cross(c - a).length() / 2.0
        })
        .sum();
    (hull.volume() - mesh.volume()).abs() / area.max(f64::MIN_POSITIVE)
}

/// Adds unit vector `u` unless it is there already (or its opposite, if `up_to_sign`).
pub fn push_direction(list: &mut Vec<Vec3>, u: Vec3, up_to_sign: bool) {
    if u == Vec3::ZERO {
        return;
    }
    let same = |w: &Vec3| {
        let c = w.dot(u);
        c > 1.0 - 1e-12 || (up_to_sign && c < -1.0 + 1e-12)
    };
    if !list.iter().any(same) {
        list.push(u);
    }
}
