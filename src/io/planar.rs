//! 2D assemblies: a JSON file of parts made of convex polygons.
//!
//! ```json
//! {"dimension": 2, "name": "puzzle", "parts": [
//!   {"name": "a", "polygons": [[[0, 0], [2, 0], [2, 1], [0, 1]]]}]}
//! ```
//! Each polygon becomes a prism of the same height for every part, so that the 3D
//! machinery restricted to directions in the plane is exactly the 2D one: a ray in the
//! plane meets a prism pair's Minkowski difference inside iff it meets the polygons'.

use super::RawPart;
use crate::error::{Error, Result};
use crate::geom::{TriMesh, Vec3};
use crate::variation::Spec;
use serde::Deserialize;
use std::path::Path;

#[derive(Deserialize)]
struct PlanarFile {
    name: Option<String>,
    parts: Vec<PlanarPart>,
    /// The parts' tolerances ([`crate::variation::spec`]), edges and vertices also
    /// named by polygon.
    tolerances: Option<Spec>,
}

#[derive(Deserialize)]
struct PlanarPart {
    name: String,
    polygons: Vec<Vec<[f64; 2]>>,
}

/// Whether a JSON text is a 2D assembly (`"dimension": 2`).
pub fn is_planar(text: &str) -> bool {
    serde_json::from_str::<serde_json::Value>(text)
        .ok()
        .and_then(|v| v.get("dimension")?.as_u64())
        == Some(2)
}

pub fn read_planar(path: &Path, text: &str) -> Result<(String, Vec<RawPart>, Option<Spec>)> {
    let mut file: PlanarFile = serde_json::from_str(text)
        .map_err(|e| Error::input(path, format!("malformed 2D assembly: {e}")))?;
    if let Some(spec) = &mut file.tolerances {
        named_by_polygon(spec, &file.parts).map_err(|m| Error::input(path, m))?;
    }
    let all: Vec<[f64; 2]> = file
        .parts
        .iter()
        .flat_map(|p| p.polygons.iter().flatten().copied())
        .collect();
    if all.iter().flatten().any(|x| !x.is_finite()) {
        return Err(Error::input(path, "a polygon coordinate is not finite"));
    }
    let (lo, hi) = all.iter().fold(
        ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]),
        |(lo, hi), p| {
            (
                [lo[0].min(p[0]), lo[1].min(p[1])],
                [hi[0].max(p[0]), hi[1].max(p[1])],
            )
        },
    );
    let height = (hi[0] - lo[0]).hypot(hi[1] - lo[1]).max(1.0);
    let parts = file
        .parts
        .into_iter()
        .map(|p| {
            let pieces = p
                .polygons
                .iter()
                .enumerate()
                .map(|(k, poly)| {
                    prism(poly, height).map_err(|why| {
                        Error::part(&p.name, format!("polygon {k}: {why} ({})", path.display()))
                    })
                })
                .collect::<Result<Vec<_>>>()?;
            let mut mesh = TriMesh::default();
            pieces.iter().for_each(|m| mesh.append(m));
            if pieces.is_empty() {
                return Err(Error::part(
                    &p.name,
                    format!("no polygons ({})", path.display()),
                ));
            }
            Ok(RawPart {
                name: p.name,
                source: path.to_path_buf(),
                mesh,
                // One polygon: the part is that piece (checked convex like any part).
                pieces: if pieces.len() > 1 { pieces } else { Vec::new() },
                pieces_from_groups: false,
                axes: Vec::new(),
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok((
        file.name.unwrap_or_else(|| super::mesh_file::stem(path)),
        parts,
        file.tolerances,
    ))
}

/// Edges and vertices named by polygon turned into normals and points, from the
/// polygons as the file gives them.
fn named_by_polygon(spec: &mut Spec, parts: &[PlanarPart]) -> std::result::Result<(), String> {
    let polygons = |name: &str, at: &str| {
        parts
            .iter()
            .find(|p| p.name == name)
            .map(|p| &p.polygons)
            .ok_or(format!("{at}: no part '{name}'"))
    };
    for (name, part) in &mut spec.parts {
        let at = format!("tolerances of part '{name}'");
        let rings = polygons(name, &at)?;
        for (k, face) in part.faces.iter_mut().enumerate() {
            face.face
                .resolve_polygon(rings)
                .map_err(|m| format!("{at}, face {}: {m}", k + 1))?;
        }
    }
    for (r, relation) in spec.relations.iter_mut().enumerate() {
        let at = format!("tolerances, relation {}", r + 1);
        for (c, constraint) in relation.constraints.iter_mut().enumerate() {
            for (feature, name) in constraint.features_mut().iter_mut().zip(&relation.parts) {
                feature
                    .resolve_polygon(polygons(name, &at)?)
                    .map_err(|m| format!("{at}, constraint {}: {m}", c + 1))?;
            }
        }
    }
    Ok(())
}

/// The prism over a convex polygon (either orientation), `0 <= z <= height`.
fn prism(poly: &[[f64; 2]], height: f64) -> std::result::Result<TriMesh, String> {
    if poly.len() < 3 {
        return Err("fewer than 3 vertices".into());
    }
    let c = |p: [f64; 2]| robust::Coord { x: p[0], y: p[1] };
    let n = poly.len();
    let turns: Vec<f64> = (0..n)
        .map(|i| robust::orient2d(c(poly[i]), c(poly[(i + 1) % n]), c(poly[(i + 2) % n])))
        .collect();
    let ccw = if turns.iter().all(|&t| t > 0.0) {
        true
    } else if turns.iter().all(|&t| t < 0.0) {
        false
    } else {
        return Err("not strictly convex".into());
    };
    let ring: Vec<[f64; 2]> = if ccw {
        poly.to_vec()
    } else {
        poly.iter().rev().copied().collect()
    };
    let mut m = TriMesh::default();
    for z in [0.0, height] {
        m.vertices
            .extend(ring.iter().map(|p| Vec3::new(p[0], p[1], z)));
    }
    let n = n as u32;
    for i in 1..n - 1 {
        m.triangles.push([0, i + 1, i]);
        m.triangles.push([n, n + i, n + i + 1]);
    }
    for i in 0..n {
        let j = (i + 1) % n;
        m.triangles.push([i, j, n + j]);
        m.triangles.push([i, n + j, n + i]);
    }
    Ok(m)
}
