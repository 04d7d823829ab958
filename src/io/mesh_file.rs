//! Reading STL (ASCII and binary) and OBJ files into triangle meshes.

use crate::error::{Error, Result};
use crate::geom::{TriMesh, Vec3};
use std::path::Path;

/// A named group of triangles from a mesh file (an OBJ object/group, or a whole STL).
pub struct MeshGroup {
    pub name: String,
    pub mesh: TriMesh,
}

/// Reads a mesh file, one group per OBJ object or group (one for STL).
pub fn read_mesh_file(path: &Path) -> Result<Vec<MeshGroup>> {
    if !path.is_file() {
        return Err(Error::input(path, "no such file"));
    }
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase());
    let groups = match ext.as_deref() {
        Some("stl") => vec![read_stl(path)?],
        Some("obj") => read_obj(path)?,
        _ => {
            return Err(Error::input(
                path,
                "unsupported mesh format (expected .stl or .obj)",
            ))
        }
    };
    for g in &groups {
        if let Some(t) = g
            .mesh
            .triangles
            .iter()
            .flatten()
            .find(|&&i| i as usize >= g.mesh.vertices.len())
        {
            return Err(Error::input(
                path,
                format!("triangle refers to missing vertex {}", t + 1),
            ));
        }
    }
    if groups.iter().all(|g| g.mesh.triangles.is_empty()) {
        return Err(Error::input(path, "mesh has no triangles"));
    }
    Ok(groups)
}

/// Three numbers as a user wrote them.
fn fmt_point(p: [f64; 3]) -> String {
    format!("{} {} {}", p[0], p[1], p[2])
}

fn read_stl(path: &Path) -> Result<MeshGroup> {
    let bytes = std::fs::read(path).map_err(|e| Error::input(path, e.to_string()))?;
    let ascii = bytes.trim_ascii_start().starts_with(b"solid")
        && std::str::from_utf8(&bytes).is_ok_and(|t| t.contains("facet"));
    if ascii {
        check_ascii_stl(path, std::str::from_utf8(&bytes).expect("checked"))?;
    } else {
        if bytes.len() < 84 {
            return Err(Error::input(
                path,
                format!(
                    "truncated STL: {} bytes, a binary STL has an 84-byte header",
                    bytes.len()
                ),
            ));
        }
        let n = u32::from_le_bytes(bytes[80..84].try_into().expect("4 bytes")) as usize;
        let expected = 84 + 50 * n;
        if bytes.len() < expected {
            return Err(Error::input(
                path,
                format!(
                    "truncated binary STL: the header announces {n} triangles ({expected} bytes) but the file has {} bytes ({} whole triangles)",
                    bytes.len(),
                    (bytes.len() - 84) / 50
                ),
            ));
        }
    }
    let stl = stl_io::read_stl(&mut std::io::Cursor::new(&bytes))
        .map_err(|e| Error::input(path, format!("malformed STL: {e}")))?;
    for (k, f) in stl.faces.iter().enumerate() {
        if let Some(&v) = f
            .vertices
            .iter()
            .find(|&&v| stl.vertices[v].0.iter().any(|x| !x.is_finite()))
        {
            return Err(Error::input(
                path,
                format!(
                    "triangle {} has a vertex that is not finite ({})",
                    k + 1,
                    fmt_point(stl.vertices[v].0.map(f64::from))
                ),
            ));
        }
    }
    let mesh = TriMesh {
        vertices: stl
            .vertices
            .iter()
            .map(|v| Vec3::new(v.0[0] as f64, v.0[1] as f64, v.0[2] as f64))
            .collect(),
        triangles: stl
            .faces
            .iter()
            .map(|f| f.vertices.map(|i| i as u32))
            .collect(),
    };
    Ok(MeshGroup {
        name: stem(path),
        mesh: mesh.welded(),
    })
}

/// Line-numbered errors for an ASCII STL: every `vertex` line has three numbers.
fn check_ascii_stl(path: &Path, text: &str) -> Result<()> {
    for (k, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        if words.next() == Some("vertex") {
            let coords: Vec<f64> = words.filter_map(|w| w.parse().ok()).collect();
            if coords.len() != 3 {
                return Err(Error::input(
                    path,
                    format!(
                        "line {}: a vertex needs three numbers: '{}'",
                        k + 1,
                        line.trim()
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// Line-numbered errors for an OBJ, with vertex numbers 1-based as in the file:
/// every `v` has three finite numbers, every `f` names vertices defined before it.
fn check_obj(path: &Path) -> Result<()> {
    let text = std::fs::read(path).map_err(|e| Error::input(path, e.to_string()))?;
    let text = String::from_utf8_lossy(&text);
    let mut vertices = 0i64;
    for (k, line) in text.lines().enumerate() {
        let at = |m: String| Error::input(path, format!("line {}: {m}", k + 1));
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => {
                vertices += 1;
                let coords: Vec<f64> = words.take(3).map_while(|w| w.parse().ok()).collect();
                if coords.len() != 3 {
                    return Err(at(format!(
                        "vertex {vertices} needs three numbers: '{}'",
                        line.trim()
                    )));
                }
                if coords.iter().any(|x| !x.is_finite()) {
                    return Err(at(format!(
                        "vertex {vertices} is not finite ({})",
                        fmt_point([coords[0], coords[1], coords[2]])
                    )));
                }
            }
            Some("f") => {
                for w in words {
                    let index = w.split('/').next().unwrap_or_default();
                    let i: i64 = index
                        .parse()
                        .map_err(|_| at(format!("face corner '{w}' is not a vertex number")))?;
                    let resolved = if i < 0 { vertices + 1 + i } else { i };
                    if i == 0 || resolved < 1 || resolved > vertices {
                        return Err(at(format!(
                            "face refers to vertex {i}, but {vertices} vertices are defined before it"
                        )));
                    }
                }
            }
            _ => {}
        }
    }
    Ok(())
}

fn read_obj(path: &Path) -> Result<Vec<MeshGroup>> {
    check_obj(path)?;
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ..Default::default()
    };
    let (models, _) = tobj::load_obj(path, &options)
        .map_err(|e| Error::input(path, format!("malformed OBJ: {e}")))?;
    let mut groups: Vec<MeshGroup> = Vec::new();
    for model in models {
        let m = &model.mesh;
        if m.indices.is_empty() {
            continue;
        }
        let mesh = TriMesh {
            vertices: m
                .positions
                .chunks_exact(3)
                .map(|c| Vec3::new(c[0], c[1], c[2]))
                .collect(),
            triangles: m
                .indices
                .chunks_exact(3)
                .map(|c| [c[0], c[1], c[2]])
                .collect(),
        };
        match groups.last_mut() {
            // `o x` followed by `g x` names one group twice.
            Some(last) if last.name == model.name => last.mesh.append(&mesh),
            _ => groups.push(MeshGroup {
                name: model.name,
                mesh,
            }),
        }
    }
    Ok(groups)
}

/// The file name without its extension.
pub fn stem(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}
