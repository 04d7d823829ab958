//! The tolerance-aware decisions of the arrangement: which facets lie on one great
//! circle, and which crossings are one vertex (both within the angle tolerance, found
//! through a grid so that a decision never depends on input order beyond the first
//! representative).

use super::Vertex;
use crate::geom::grid::{cell_key, cells_near};
use crate::geom::{Cone, Vec3};
use crate::geom::{FastMap, FastSet};
use crate::model::tolerance::UNIT_ROUNDING;

/// Distinct great circles of the cones' facets: their unit normals, and the cones
/// with a facet on each.
type Circles = (Vec<Vec3>, Vec<Vec<u32>>);

/// Groups cone facets into distinct great circles (within `angle_tol`).
pub(super) fn distinct_circles(cones: &[&Cone], angle_tol: f64) -> Circles {
    let cell = angle_tol.max(UNIT_ROUNDING) * 4.0;
    let mut grid: FastMap<[i64; 3], Vec<u32>> = FastMap::default();
    let mut circles: Vec<Vec3> = Vec::new();
    let mut members: Vec<Vec<u32>> = Vec::new();
    for (k, cone) in cones.iter().enumerate() {
        for (m, _) in cone.facets() {
            let n = canonical_sign(m);
            let key = cell_key(n, cell);
            // Near a tie of components the canonical sign may flip: look on both sides.
            let found = [n, -n].into_iter().find_map(|s| {
                cells_near(s, cell, angle_tol).find_map(|g| {
                    grid.get(&g)?
                        .iter()
                        .copied()
                        .find(|&c| (circles[c as usize] - s).length() <= angle_tol)
                })
            });
            let c = found.unwrap_or_else(|| {
                circles.push(n);
                members.push(Vec::new());
                let c = circles.len() as u32 - 1;
                grid.entry(key).or_default().push(c);
                c
            });
            let list = &mut members[c as usize];
            if list.last() != Some(&(k as u32)) {
                list.push(k as u32);
            }
        }
    }
    (circles, members)
}

/// Merges intersection points closer than `angle_tol` into vertices.
pub(super) fn merge_vertices(raw: &[(Vec3, u32, u32)], angle_tol: f64) -> Vec<Vertex> {
    let cell = angle_tol.max(UNIT_ROUNDING) * 2.0;
    let mut grid: FastMap<[i64; 3], Vec<u32>> = FastMap::default();
    let mut vertices: Vec<Vertex> = Vec::new();
    let mut on: FastSet<(u32, u32)> = FastSet::default();
    for &(p, a, b) in raw {
        let key = cell_key(p, cell);
        let found = cells_near(p, cell, angle_tol).find_map(|g| {
            grid.get(&g)?
                .iter()
                .copied()
                .find(|&v| (vertices[v as usize].direction - p).length() <= angle_tol)
        });
        let v = found.unwrap_or_else(|| {
            vertices.push(Vertex {
                direction: p,
                circles: Vec::new(),
            });
            let v = vertices.len() as u32 - 1;
            grid.entry(key).or_default().push(v);
            v
        });
        // Hundreds of circles may pass through one vertex (the face pairs of
        // surfaces along a dowel's axis): membership is looked up, not scanned.
        for c in [a, b] {
            if on.insert((v, c)) {
                vertices[v as usize].circles.push(c);
            }
        }
    }
    vertices
}

/// The sign of a circle normal that makes its largest component positive.
fn canonical_sign(n: Vec3) -> Vec3 {
    let a = n.abs();
    let big = if a.x >= a.y && a.x >= a.z {
        n.x
    } else if a.y >= a.z {
        n.y
    } else {
        n.z
    };
    if big < 0.0 {
        -n
    } else {
        n
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crossings_within_the_angle_are_one_vertex_beyond_it_two() {
        let tol = 1e-6;
        let p = Vec3::new(1.0, 2.0, 3.0).normalize();
        let off = |t: f64| (p + Vec3::new(-2.0, 1.0, 0.0).normalize() * t).normalize();
        let merged = merge_vertices(&[(p, 0, 1), (off(0.5 * tol), 1, 2)], tol);
        assert_eq!(merged.len(), 1);
        assert_eq!(merged[0].circles, vec![0, 1, 2]);
        let apart = merge_vertices(&[(p, 0, 1), (off(3.0 * tol), 1, 2)], tol);
        assert_eq!(apart.len(), 2);
    }

    #[test]
    fn facets_within_the_angle_share_a_circle_of_either_sign() {
        let tol = 1e-6;
        let n = Vec3::new(0.3, -0.8, 0.5).normalize();
        let near = (n + Vec3::new(0.8, 0.3, 0.0).normalize() * 0.5 * tol).normalize();
        let far = (n + Vec3::new(0.8, 0.3, 0.0).normalize() * 3.0 * tol).normalize();
        let cone = |m: Vec3| Cone::from_normals(vec![m]);
        let (a, b, c) = (cone(n), cone(-near), cone(far));
        let (circles, members) = distinct_circles(&[&a, &b, &c], tol);
        assert_eq!(circles.len(), 2);
        assert_eq!(members, vec![vec![0, 1], vec![2]]);
    }

    #[test]
    fn a_circle_keeps_its_sign_across_component_ties() {
        // The largest component decides; at a tie of x and y either sign is one circle.
        let n = Vec3::new(1.0, -1.0, 0.0).normalize();
        assert_eq!(canonical_sign(n), n);
        assert_eq!(canonical_sign(-n), n);
        let tilted = Vec3::new(1.0 - 1e-9, -1.0, 0.0).normalize();
        let cone = |m: Vec3| Cone::from_normals(vec![m]);
        let (a, b) = (cone(n), cone(tilted));
        let (circles, _) = distinct_circles(&[&a, &b], 1e-6);
        assert_eq!(circles.len(), 1);
    }
}
