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
        if let Some(i) = g.mesh.non_finite_vertex() {
            return Err(Error::input(
                path,
                format!("vertex {} is not finite ({:?})", i + 1, g.mesh.vertices[i]),
            ));
        }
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

fn read_stl(path: &Path) -> Result<MeshGroup> {
    let mut file = std::fs::File::open(path).map_err(|e| Error::input(path, e.to_string()))?;
    let stl = stl_io::read_stl(&mut file)
        .map_err(|e| Error::input(path, format!("malformed STL: {e}")))?;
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

fn read_obj(path: &Path) -> Result<Vec<MeshGroup>> {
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
