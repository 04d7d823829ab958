//! The cone index: which cones may meet a direction, by a cube-map grid.

use crate::geom::{Cone, Vec3};
use crate::model::tolerance::PARALLEL;
use std::sync::OnceLock;

/// A cube-map grid over the sphere listing, per grid cell, the cones that may meet it:
/// point queries then test a few cones instead of all of them. A cell's list is made
/// on its first query (queries often touch few cells: a plan on a grid of cubes asks
/// about a thousand of 13,824), from the cones' facet normals kept in one flat list.
/// Of those, the cones whose boundary may pass near the cell are listed apart: a
/// large cone (a curved part's, of hundreds of facets) holds most cells it meets
/// deep inside, and a query there need not test its facets one by one.
pub struct ConeIndex {
    resolution: usize,
    /// Per cell, its cap: the centre and the sine of its angular radius.
    caps: Vec<(Vec3, f64)>,
    /// How far (a sine) outside a cone a cell may be and still be listed as meeting it.
    margin: f64,
    /// How deep inside every facet a cone must hold a cell not to be listed as
    /// crossing it.
    depth: f64,
    /// The cones' facet normals, cone `k`'s at `normals[offsets[k]..offsets[k + 1]]`.
    normals: Vec<Vec3>,
    offsets: Vec<u32>,
    cells: Vec<OnceLock<Vec<u32>>>,
    crossing: Vec<OnceLock<Vec<u32>>>,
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
    /// or lie inside it, and for those within `depth` (a sine) of its boundary.
    pub fn build(cones: &[&Cone], margin: f64, depth: f64) -> ConeIndex {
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
                (centre, (radius + PARALLEL).sin())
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
            crossing: (0..caps.len()).map(|_| OnceLock::new()).collect(),
            caps,
            margin,
            depth,
            normals,
            offsets,
        }
    }

    /// The cones that may contain or touch `d` (a superset), ascending.
    pub fn near(&self, d: Vec3) -> &[u32] {
        self.near_cell(self.cell_of(d))
    }

    /// Of [`ConeIndex::near`], the cones that may have `d` within `depth` of their
    /// boundary, or outside (a superset), ascending; the others hold `d` deeper than
    /// `depth` inside every facet. A cell's cap of angular radius θ about `c` lies
    /// that deep inside a facet with normal `m` where `m·c > sin θ + depth`, which
    /// is at least `sin(θ + asin depth)`.
    pub fn crossing(&self, d: Vec3) -> &[u32] {
        let i = self.cell_of(d);
        self.crossing[i].get_or_init(|| {
            let (c, sine) = self.caps[i];
            let bound = sine + self.depth;
            self.near_cell(i)
                .iter()
                .copied()
                .filter(|&k| self.facets(k).iter().any(|m| m.dot(c) <= bound))
                .collect()
        })
    }

    fn near_cell(&self, i: usize) -> &[u32] {
        self.cells[i].get_or_init(|| {
            let (c, sine) = self.caps[i];
            let s = sine + self.margin;
            (0..self.offsets.len() as u32 - 1)
                .filter(|&k| self.facets(k).iter().all(|m| m.dot(c) > -s))
                .collect()
        })
    }

    fn facets(&self, k: u32) -> &[Vec3] {
        &self.normals[self.offsets[k as usize] as usize..self.offsets[k as usize + 1] as usize]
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::{ring_of_normals, uniform, unit_vector};

    /// Round cones of many sizes and facets: every cone whose closure holds a
    /// direction (within the margin) is near it, and every near cone not listed as
    /// crossing it holds it deeper than the depth inside every facet.
    #[test]
    fn cones_left_off_the_crossing_list_hold_the_direction_deep_inside() {
        let mut rnd = uniform(0x2545_f491_4f6c_dd1d);
        let cones: Vec<Cone> = (0..300)
            .map(|_| {
                let axis = unit_vector(&mut rnd);
                let tilt = 0.05 + 1.45 * rnd();
                let sides = 3 + (rnd() * 200.0) as usize;
                Cone::from_normals(ring_of_normals(&mut rnd, axis, tilt, sides, 0.5))
            })
            .collect();
        let refs: Vec<&Cone> = cones.iter().collect();
        let (margin, depth) = (0.02, 0.05);
        let index = ConeIndex::build(&refs, margin, depth);
        let (mut deep, mut crossing) = (0, 0);
        for _ in 0..4000 {
            let d = unit_vector(&mut rnd);
            let near = index.near(d);
            let listed = index.crossing(d);
            assert!(listed.iter().all(|k| near.contains(k)));
            for (k, cone) in cones.iter().enumerate() {
                let k = k as u32;
                if cone.touches(d, margin) {
                    assert!(near.contains(&k), "cone {k} holds {d:?} but is not near it");
                }
                if near.contains(&k) && !listed.contains(&k) {
                    assert!(cone.normals().iter().all(|m| m.dot(d) > depth));
                    deep += 1;
                } else if listed.contains(&k) {
                    crossing += 1;
                }
            }
        }
        // Both lists are exercised.
        assert!(deep > 0 && crossing > 0, "{deep} deep, {crossing} crossing");
    }
}
