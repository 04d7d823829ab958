//! `assembly.json` manifests: a name and a list of parts, each with a mesh, optional
//! convex pieces and an optional pose. Paths are relative to the manifest.
//!
//! ```json
//! {"name": "demo", "parts": [
//!   {"name": "base", "mesh": "base.obj"},
//!   {"name": "peg", "mesh": "peg.stl", "convex_pieces": ["peg_0.obj", "peg_1.obj"],
//!    "pose": {"translation": [0, 0, 1], "quaternion": [0, 0, 0, 1]}}]}
//! ```
//! The quaternion is `[x, y, z, w]`; the pose maps the mesh into the assembled pose.

use super::{read_mesh_file, RawPart};
use crate::error::{Error, Result};
use crate::geom::{TriMesh, Vec3};
use parry3d_f64::glamx::{DAffine3, DQuat};
use serde::Deserialize;
use std::path::Path;

#[derive(Deserialize)]
struct Manifest {
    name: Option<String>,
    parts: Vec<ManifestPart>,
}

#[derive(Deserialize)]
struct ManifestPart {
    name: String,
    mesh: String,
    #[serde(default)]
    convex_pieces: Vec<String>,
    pose: Option<ManifestPose>,
}

#[derive(Deserialize)]
struct ManifestPose {
    #[serde(default)]
    translation: [f64; 3],
    #[serde(default = "identity")]
    quaternion: [f64; 4],
}

fn identity() -> [f64; 4] {
    [0.0, 0.0, 0.0, 1.0]
}

pub fn read_manifest(path: &Path) -> Result<(String, Vec<RawPart>, Vec<String>)> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::input(path, e.to_string()))?;
    let manifest: Manifest = serde_json::from_str(&text)
        .map_err(|e| Error::input(path, format!("malformed manifest: {e}")))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let parts = manifest
        .parts
        .into_iter()
        .map(|p| {
            let pose = match &p.pose {
                Some(pose) => {
                    let [x, y, z, w] = pose.quaternion;
                    let q = DQuat::from_xyzw(x, y, z, w);
                    let valid = q.is_finite()
                        && q.length() > 1e-12
                        && Vec3::from(pose.translation).is_finite();
                    if !valid {
                        return Err(Error::input(
                            path,
                            format!("part '{}': invalid pose", p.name),
                        ));
                    }
                    DAffine3::from_rotation_translation(q.normalize(), pose.translation.into())
                }
                None => DAffine3::IDENTITY,
            };
            let place = |m: &mut TriMesh| m.map_vertices(|v| pose.transform_point3(v));
            let mesh_path = dir.join(&p.mesh);
            let mut raw = RawPart::from_groups(
                p.name.clone(),
                mesh_path.clone(),
                read_mesh_file(&mesh_path)?,
            );
            if !p.convex_pieces.is_empty() {
                raw.pieces = p
                    .convex_pieces
                    .iter()
                    .map(|f| {
                        let file = dir.join(f);
                        let mut mesh = TriMesh::default();
                        for g in read_mesh_file(&file)? {
                            mesh.append(&g.mesh);
                        }
                        Ok(mesh)
                    })
                    .collect::<Result<Vec<_>>>()?;
            }
            place(&mut raw.mesh);
            raw.pieces.iter_mut().for_each(place);
            Ok(raw)
        })
        .collect::<Result<Vec<_>>>()?;
    let name = manifest.name.unwrap_or_else(|| super::mesh_file::stem(dir));
    Ok((name, parts, Vec::new()))
}
