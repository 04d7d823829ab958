//! The cone index: which cones may meet a direction, by a cube-map grid.

use crate::geom::{Cone, Vec3};
use crate::model::tolerance::PARALLEL;
use std::sync::OnceLock;

/// A cube-map grid over the sphere listing, per grid cell, the cones that may meet it:
/// point queries then test a few cones instead of all of them. A cell's list is made
/// on its first query (queries often touch few cells: a plan on a grid of cubes asks
/// about a thousand of 13,824), from the cones' facet normals kept in one flat list.
pub struct ConeIndex {
    resolution: usize,
    /// Per cell, its cap: the centre and the sine bound a cone must reach to meet it.
    caps: Vec<(Vec3, f64)>,
    /// The cones' facet normals, cone `k`'s at `normals[offsets[k]..offsets[k + 1]]`.
    normals: Vec<Vec3>,
    offsets: Vec<u32>,
    cells: Vec<OnceLock<Vec<u32>>>,
}

const CUBE_FACES: [(Vec3, Vec3, Vec3); 6] = [
    (Vec3::X, Vec3::Y, Vec3::Z),
    (Vec3::NEG_X, Vec3::Y, Vec3::Z),
    (Vec3::Y, Vec3::Z, Vec3::X),
    (Vec3::NEG_Y, Vec3::Z, Vec3::X),
    (Vec3::Z, Vec3::X, Vec3::Y),
    (Vec3::NEG_Z, Vec3::X, Vec3::Y),
];

impl ConeIndex {
    /// The index of `cones` for directions that touch a cone within `margin` (a sine)
    /// or lie inside it.
    pub fn build(cones: &[&Cone], margin: f64) -> ConeIndex {
        let resolution = ((cones.len() as f64 / 8.0).sqrt() as usize).clamp(2, 48);
        let g = resolution as f64;
        let caps: Vec<(Vec3, f64)> = (0..6 * resolution * resolution)
            .map(|i| {
                let (f, r, c) = (
                    i / (resolution * resolution),
                    (i / resolution) % resolution,
                    i % resolution,
                );
                let at = |u: f64, v: f64| {
                    let (axis, a, b) = CUBE_FACES[f];
                    (axis + a * (2.0 * u / g - 1.0) + b * (2.0 * v / g - 1.0)).normalize()
                };
                let centre = at(r as f64 + 0.5, c as f64 + 0.5);
                let radius = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)]
                    .iter()
                    .map(|(du, dv)| {
                        centre
                            .dot(at(r as f64 + du, c as f64 + dv))
                            .clamp(-1.0, 1.0)
                            .acos()
                    })
                    .fold(0.0, f64::max);
                (centre, (radius + PARALLEL).sin() + margin)
            })
            .collect();
        let mut offsets = vec![0u32];
        let mut normals = Vec::new();
        for cone in cones {
            normals.extend_from_slice(cone.normals());
            offsets.push(normals.len() as u32);
        }
        ConeIndex {
            resolution,
            cells: (0..caps.len()).map(|_| OnceLock::new()).collect(),
            caps,
            normals,
            offsets,
        }
    }

    /// The cones that may contain or touch `d` (a superset), ascending.
    pub fn near(&self, d: Vec3) -> &[u32] {
        let i = self.cell_of(d);
        self.cells[i].get_or_init(|| {
            let (c, s) = self.caps[i];
            (0..self.offsets.len() - 1)
                .filter(|&k| {
                    let facets =
                        &self.normals[self.offsets[k] as usize..self.offsets[k + 1] as usize];
                    facets.iter().all(|m| m.dot(c) > -s)
                })
                .map(|k| k as u32)
                .collect()
        })
    }

    /// The grid cell holding direction `d`.
    fn cell_of(&self, d: Vec3) -> usize {
        let a = d.abs();
        let (face, u, v) = if a.x >= a.y && a.x >= a.z {
            (if d.x >= 0.0 { 0 } else { 1 }, d.y / a.x, d.z / a.x)
        } else if a.y >= a.z {
            (if d.y >= 0.0 { 2 } else { 3 }, d.z / a.y, d.x / a.y)
        } else {
            (if d.z >= 0.0 { 4 } else { 5 }, d.x / a.z, d.y / a.z)
        };
        let g = self.resolution;
        let cell = |t: f64| (((t + 1.0) / 2.0 * g as f64) as usize).min(g - 1);
        face * g * g + cell(u) * g + cell(v)
    }
}
