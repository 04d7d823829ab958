//! `assembly.json` manifests: a name and a list of parts, each with a mesh, optional
//! convex pieces, an optional pose and optional axes of revolution. Paths are
//! relative to the manifest.
//!
//! ```json
//! {"name": "demo", "parts": [
//!   {"name": "base", "mesh": "base.obj"},
//!   {"name": "peg", "mesh": "peg.stl", "convex_pieces": ["peg_0.obj", "peg_1.obj"],
//!    "pose": {"translation": [0, 0, 1], "quaternion": [0, 0, 0, 1]},
//!    "axes": [{"point": [0, 0, 0], "direction": [0, 0, 1], "pitch": 1.5}]}]}
//! ```
//! The quaternion is `[x, y, z, w]`; the pose maps the mesh (and the axes, given in
//! the mesh's coordinates) into the assembled pose. An axis is a line the part may
//! turn about (`plan --turn`), beside those found in its mesh; with a `pitch` (the
//! advance per revolution, positive for a right-handed thread), a thread it screws
//! along.

use super::{read_mesh_file, RawPart, Source};
use crate::error::{Error, Result};
use crate::geom::axis::{Axis, Screw};
use crate::geom::{TriMesh, Vec3};
use crate::model::Units;
use parry3d_f64::glamx::{DAffine3, DQuat};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

#[derive(Deserialize)]
struct Manifest {
    name: Option<String>,
    parts: Vec<ManifestPart>,
    /// The length unit of the coordinates (`mm`, `cm`, `m`, `in`).
    units: Option<String>,
    /// The parts' tolerances ([`crate::variation::spec`]).
    tolerances: Option<crate::variation::Spec>,
    /// Keys the reader does not know: provenance is welcome (and noted), a near-miss
    /// of a known key is a typo and an error.
    #[serde(flatten)]
    other: BTreeMap<String, serde_json::Value>,
}

const MANIFEST_KEYS: [&str; 4] = ["name", "parts", "units", "tolerances"];

#[derive(Deserialize)]
struct ManifestPart {
    name: String,
    mesh: String,
    #[serde(default)]
    convex_pieces: Vec<String>,
    pose: Option<ManifestPose>,
    #[serde(default)]
    axes: Vec<ManifestAxis>,
    #[serde(flatten)]
    other: BTreeMap<String, serde_json::Value>,
}

const PART_KEYS: [&str; 5] = ["name", "mesh", "convex_pieces", "pose", "axes"];

/// A line a part may turn about: a point on it and its direction (the mesh's
/// coordinates).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ManifestAxis {
    point: [f64; 3],
    direction: [f64; 3],
    #[serde(default)]
    pitch: f64,
}

/// A key that is no known key but within two edits of one (or one's prefix): a typo.
fn typo<'a>(key: &str, known: &[&'a str]) -> Option<&'a str> {
    let distance = |a: &str, b: &str| {
        let b: Vec<char> = b.chars().collect();
        let mut row: Vec<usize> = (0..=b.len()).collect();
        for (i, ca) in a.chars().enumerate() {
            let mut last = row[0];
            row[0] = i + 1;
            for (j, cb) in b.iter().enumerate() {
                let next = (last + usize::from(ca != *cb))
                    .min(row[j] + 1)
                    .min(row[j + 1] + 1);
                last = row[j + 1];
                row[j + 1] = next;
            }
        }
        row[b.len()]
    };
    known.iter().copied().find(|k| {
        distance(key, k) <= 2 || (key.len() >= 3 && (k.starts_with(key) || key.starts_with(k)))
    })
}

/// Checks the keys of one object: a typo is an error naming the known keys, other
/// unknown keys are returned (to be noted as not read).
fn unknown_keys(
    path: &Path,
    at: &str,
    other: &BTreeMap<String, serde_json::Value>,
    known: &[&str],
) -> Result<Vec<String>> {
    for key in other.keys() {
        if let Some(k) = typo(key, known) {
            return Err(Error::input(
                path,
                format!(
                    "{at}: unknown key '{key}' (did you mean '{k}'? known keys: {})",
                    known.join(", ")
                ),
            ));
        }
    }
    Ok(other.keys().cloned().collect())
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ManifestPose {
    #[serde(default)]
    translation: [f64; 3],
    #[serde(default = "identity")]
    quaternion: [f64; 4],
}

fn identity() -> [f64; 4] {
    [0.0, 0.0, 0.0, 1.0]
}

pub(super) fn read_manifest(path: &Path) -> Result<Source> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::input(path, e.to_string()))?;
    let manifest: Manifest = serde_json::from_str(&text)
        .map_err(|e| Error::input(path, format!("malformed manifest: {e}")))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let units = manifest
        .units
        .as_deref()
        .map(str::parse::<Units>)
        .transpose()
        .map_err(|e| Error::input(path, format!("\"units\": {e}")))?;
    let mut ignored = unknown_keys(path, "manifest", &manifest.other, &MANIFEST_KEYS)?;
    for (k, p) in manifest.parts.iter().enumerate() {
        let at = format!("part {} ('{}')", k + 1, p.name);
        for key in unknown_keys(path, &at, &p.other, &PART_KEYS)? {
            if !ignored.contains(&key) {
                ignored.push(key);
            }
        }
    }
    let notes = if ignored.is_empty() {
        Vec::new()
    } else {
        vec![format!(
            "{}: keys not read (no meaning to ndbg): {}",
            path.display(),
            ignored.join(", ")
        )]
    };
    let parts = manifest
        .parts
        .into_iter()
        .map(|p| {
            let pose = match &p.pose {
                Some(pose) => {
                    let [x, y, z, w] = pose.quaternion;
                    let q = DQuat::from_xyzw(x, y, z, w);
                    let valid = q.is_finite()
                        && q.length() > 0.0
                        && Vec3::from(pose.translation).is_finite();
                    if !valid {
                        return Err(Error::input(
                            path,
                            format!(
                                "part '{}': invalid pose (the quaternion must be finite and non-zero, the translation finite)",
                                p.name
                            ),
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
                raw.pieces_from_groups = false;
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
            for (j, a) in p.axes.iter().enumerate() {
                let (point, direction) = (Vec3::from(a.point), Vec3::from(a.direction));
                let big = direction.abs().max_element();
                if !(point.is_finite() && direction.is_finite() && big > 0.0) {
                    return Err(Error::input(
                        path,
                        format!(
                            "part '{}': axis {}: the point must be finite and the direction a finite non-zero vector",
                            p.name,
                            j + 1
                        ),
                    ));
                }
                let screw = Screw {
                    axis: Axis {
                        point,
                        direction: (direction / big).normalize(),
                    },
                    lead: a.pitch / std::f64::consts::TAU,
                };
                raw.axes.push(screw.moved(|v| pose.transform_point3(v)));
            }
            Ok(raw)
        })
        .collect::<Result<Vec<_>>>()?;
    let name = manifest.name.unwrap_or_else(|| super::mesh_file::stem(dir));
    Ok(Source {
        name,
        parts,
        notes,
        units,
        tolerances: manifest.tolerances,
    })
}
