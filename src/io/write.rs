//! Writing an assembly back out as input ndbg (and any tool) reads: a 2D assembly as
//! its polygons, a 3D one as a manifest with one OBJ per part, its convex pieces as
//! the OBJ's groups. Coordinates are the user's.

use crate::error::{Error, Result};
use crate::geom::{ConvexPiece, Vec3};
use crate::model::Assembly;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// `assembly` written into folder `dir` (made if missing); returns the file to load.
pub fn write_assembly(assembly: &Assembly, dir: &Path) -> Result<PathBuf> {
    std::fs::create_dir_all(dir).map_err(|e| Error::input(dir, e.to_string()))?;
    let save = |path: PathBuf, text: String| -> Result<PathBuf> {
        std::fs::write(&path, text).map_err(|e| Error::input(&path, e.to_string()))?;
        Ok(path)
    };
    let user = |v: Vec3| assembly.frame.to_user(v).to_array();
    if assembly.planar {
        let parts: Vec<serde_json::Value> = assembly
            .parts
            .iter()
            .map(|p| {
                let polygons: Vec<Vec<[f64; 2]>> = p
                    .pieces
                    .iter()
                    .map(|c| {
                        bottom_ring(c)
                            .into_iter()
                            .map(|v| {
                                let [x, y, _] = user(v);
                                [x, y]
                            })
                            .collect()
                    })
                    .collect();
                serde_json::json!({"name": p.name, "polygons": polygons})
            })
            .collect();
        let file = serde_json::json!({"dimension": 2, "name": assembly.name, "parts": parts});
        return save(dir.join("assembly.json"), pretty(&file));
    }
    let mut parts = Vec::new();
    for (k, p) in assembly.parts.iter().enumerate() {
        let file: String = p
            .name
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '-' {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        let file = format!("{:03}_{file}.obj", k + 1);
        let mut obj = String::new();
        let mut base = 1;
        for (g, c) in p.pieces.iter().enumerate() {
            writeln!(obj, "o piece_{}", g + 1).expect("a string");
            for v in c.vertices() {
                let [x, y, z] = user(*v);
                writeln!(obj, "v {x:?} {y:?} {z:?}").expect("a string");
            }
            for t in c.triangles() {
                let [a, b, c] = t.map(|i| i as usize + base);
                writeln!(obj, "f {a} {b} {c}").expect("a string");
            }
            base += c.vertices().len();
        }
        save(dir.join(&file), obj)?;
        parts.push(serde_json::json!({"name": p.name, "mesh": file}));
    }
    let mut manifest = serde_json::json!({"name": assembly.name, "parts": parts});
    if let Some(u) = assembly.tolerance.units() {
        manifest["units"] = u.name().into();
    }
    save(dir.join("assembly.json"), pretty(&manifest))
}

fn pretty(v: &serde_json::Value) -> String {
    serde_json::to_string_pretty(v).expect("JSON") + "\n"
}

/// The polygon a 2D prism stands on, counter-clockwise: its vertices on its lowest
/// plane.
fn bottom_ring(piece: &ConvexPiece) -> Vec<Vec3> {
    let low = piece
        .vertices()
        .iter()
        .map(|v| v.z)
        .fold(f64::INFINITY, f64::min);
    let high = piece
        .vertices()
        .iter()
        .map(|v| v.z)
        .fold(f64::NEG_INFINITY, f64::max);
    let mut ring: Vec<Vec3> = piece
        .vertices()
        .iter()
        .copied()
        .filter(|v| v.z - low < (high - low) / 2.0)
        .collect();
    let c = ring.iter().sum::<Vec3>() / ring.len().max(1) as f64;
    ring.sort_by(|a, b| {
        (a.y - c.y)
            .atan2(a.x - c.x)
            .total_cmp(&(b.y - c.y).atan2(b.x - c.x))
    });
    ring
}
