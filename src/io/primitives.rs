//! Tessellated URDF primitives; each is convex, so it is one convex piece.

use crate::geom::{ConvexPiece, TriMesh, Vec3};
use std::f64::consts::TAU;

fn hull_mesh(points: &[Vec3]) -> TriMesh {
    ConvexPiece::hull(points)
        .map(|p| p.as_mesh())
        .unwrap_or_default()
}

/// An axis-aligned box centred at the origin.
pub fn cuboid(size: [f64; 3]) -> TriMesh {
    let h = Vec3::from(size) / 2.0;
    let corners: Vec<Vec3> = (0..8)
        .map(|i| Vec3::new(sign(i & 1) * h.x, sign(i & 2) * h.y, sign(i & 4) * h.z))
        .collect();
    hull_mesh(&corners)
}

/// A cylinder along z centred at the origin, with `segments` sides (circumscribed
/// polygon vertices on the circle).
pub fn cylinder(radius: f64, length: f64, segments: usize) -> TriMesh {
    let points: Vec<Vec3> = (0..segments)
        .flat_map(|k| {
            let a = TAU * k as f64 / segments as f64;
            let (s, c) = a.sin_cos();
            [-0.5, 0.5].map(|z| Vec3::new(radius * c, radius * s, z * length))
        })
        .collect();
    hull_mesh(&points)
}

/// A UV sphere with `segments` meridians and `segments / 2` parallels.
pub fn sphere(radius: f64, segments: usize) -> TriMesh {
    capsule(radius, 0.0, segments)
}

/// A capsule along z: two hemispheres whose centres are `length` apart.
pub fn capsule(radius: f64, length: f64, segments: usize) -> TriMesh {
    let rings = 2 * (segments / 4).max(1);
    let mut points = Vec::new();
    for r in 0..=rings {
        let (sp, cp) = (std::f64::consts::PI * r as f64 / rings as f64).sin_cos();
        let offsets: &[f64] = match 2 * r {
            x if x < rings => &[0.5],
            x if x > rings => &[-0.5],
            _ => &[0.5, -0.5],
        };
        for off in offsets {
            let z = radius * cp + off * length;
            if r == 0 || r == rings {
                points.push(Vec3::new(0.0, 0.0, z));
                continue;
            }
            for k in 0..segments {
                let (s, c) = (TAU * k as f64 / segments as f64).sin_cos();
                points.push(Vec3::new(radius * sp * c, radius * sp * s, z));
            }
        }
    }
    hull_mesh(&points)
}

fn sign(bit: usize) -> f64 {
    if bit == 0 {
        -1.0
    } else {
        1.0
    }
}
