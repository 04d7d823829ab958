//! URDF: every link with collision geometry (or visual, when it has none) is a part.
//! Link poses follow the joint tree from the root with every joint at zero.

use super::{primitives, read_mesh_file, LoadOptions, RawPart, Source};
use crate::error::{Error, Result};
use crate::geom::TriMesh;
use crate::model::Units;
use parry3d_f64::glamx::{DAffine3, DQuat, DVec3, EulerRot};
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use urdf_rs::{Geometry, JointType, Pose};

pub(super) fn read_urdf(path: &Path, options: &LoadOptions) -> Result<Source> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::input(path, e.to_string()))?;
    let robot = urdf_rs::read_from_string(&text)
        .map_err(|e| Error::input(path, format!("malformed URDF: {e}")))?;
    let notes = robot.joints.iter().filter_map(joint_note).collect();
    let pose_of = link_poses(path, &robot)?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut parts = Vec::new();
    for link in &robot.links {
        let Some(link_pose) = pose_of.get(link.name.as_str()) else {
            return Err(Error::input(
                path,
                format!("link '{}' is in a joint cycle", link.name),
            ));
        };
        let elements: Vec<(&Pose, &Geometry)> = if link.collision.is_empty() {
            link.visual
                .iter()
                .map(|v| (&v.origin, &v.geometry))
                .collect()
        } else {
            link.collision
                .iter()
                .map(|c| (&c.origin, &c.geometry))
                .collect()
        };
        if elements.is_empty() {
            continue;
        }
        let mut pieces = Vec::new();
        for (origin, geometry) in elements {
            let pose = *link_pose * affine(origin);
            for mut mesh in geometry_meshes(path, dir, &link.name, geometry, options)? {
                mesh.map_vertices(|v| pose.transform_point3(v));
                pieces.push(mesh);
            }
        }
        let mut mesh = TriMesh::default();
        for p in &pieces {
            mesh.append(p);
        }
        // One element with one group: the part must be convex itself (or decomposed).
        if pieces.len() == 1 {
            pieces.clear();
        }
        parts.push(RawPart {
            name: link.name.clone(),
            source: path.to_path_buf(),
            mesh,
            pieces,
            pieces_from_groups: false,
            axes: Vec::new(),
        });
    }
    Ok(Source {
        name: robot.name.clone(),
        parts,
        notes,
        // URDF lengths are metres.
        units: Some(Units::M),
        tolerances: None,
    })
}

/// What taking a moving joint at zero means, said (nothing for a fixed joint).
fn joint_note(j: &urdf_rs::Joint) -> Option<String> {
    if j.joint_type == JointType::Fixed {
        return None;
    }
    let kind = format!("{:?}", j.joint_type).to_lowercase();
    let (lo, hi) = (j.limit.lower, j.limit.upper);
    let outside = matches!(j.joint_type, JointType::Revolute | JointType::Prismatic)
        && lo <= hi
        && (lo > 0.0 || hi < 0.0);
    Some(if outside {
        format!(
            "joint '{}' ({kind}) taken at its zero position, which is outside its limits [{lo}, {hi}]",
            j.name
        )
    } else {
        format!("joint '{}' ({kind}) taken at its zero position", j.name)
    })
}

/// Each link's pose down the joint tree from the roots, every joint at zero; joints
/// must name known links and form a tree.
fn link_poses<'a>(path: &Path, robot: &'a urdf_rs::Robot) -> Result<HashMap<&'a str, DAffine3>> {
    let link_names: HashSet<&str> = robot.links.iter().map(|l| l.name.as_str()).collect();
    let mut children: HashMap<&str, Vec<&urdf_rs::Joint>> = HashMap::new();
    let mut has_parent = HashSet::new();
    for j in &robot.joints {
        for end in [&j.parent.link, &j.child.link] {
            if !link_names.contains(end.as_str()) {
                return Err(Error::input(
                    path,
                    format!("joint '{}' refers to unknown link '{end}'", j.name),
                ));
            }
        }
        children.entry(j.parent.link.as_str()).or_default().push(j);
        has_parent.insert(j.child.link.as_str());
    }
    let mut pose_of: HashMap<&str, DAffine3> = HashMap::new();
    let mut stack: Vec<(&str, DAffine3)> = robot
        .links
        .iter()
        .filter(|l| !has_parent.contains(l.name.as_str()))
        .map(|l| (l.name.as_str(), DAffine3::IDENTITY))
        .collect();
    while let Some((link, pose)) = stack.pop() {
        if pose_of.insert(link, pose).is_some() {
            return Err(Error::input(
                path,
                format!("link '{link}' is reached twice: the joints do not form a tree"),
            ));
        }
        for j in children.get(link).into_iter().flatten() {
            stack.push((j.child.link.as_str(), pose * affine(&j.origin)));
        }
    }
    Ok(pose_of)
}

fn affine(pose: &Pose) -> DAffine3 {
    let [r, p, y] = pose.rpy.0;
    DAffine3::from_rotation_translation(
        DQuat::from_euler(EulerRot::ZYX, y, p, r),
        DVec3::from(pose.xyz.0),
    )
}

fn geometry_meshes(
    urdf: &Path,
    dir: &Path,
    link: &str,
    g: &Geometry,
    options: &LoadOptions,
) -> Result<Vec<TriMesh>> {
    let n = options.segments;
    if n < 3 {
        return Err(Error::Usage(format!(
            "a tessellation needs 3 segments at least, got {n}"
        )));
    }
    Ok(match g {
        Geometry::Box { size } => vec![primitives::cuboid(size.0)],
        Geometry::Cylinder { radius, length } => vec![primitives::cylinder(*radius, *length, n)],
        Geometry::Capsule { radius, length } => vec![primitives::capsule(*radius, *length, n)],
        Geometry::Sphere { radius } => vec![primitives::sphere(*radius, n)],
        Geometry::Mesh { filename, scale } => {
            let file = resolve(urdf, dir, link, filename, options)?;
            let s = DVec3::from(scale.as_ref().map(|s| s.0).unwrap_or([1.0; 3]));
            read_mesh_file(&file)
                .map_err(|e| Error::input(urdf, format!("link '{link}', mesh '{filename}': {e}")))?
                .into_iter()
                .map(|g| {
                    let mut m = g.mesh;
                    m.map_vertices(|v| v * s);
                    if s.x * s.y * s.z < 0.0 {
                        m.triangles.iter_mut().for_each(|t| t.swap(1, 2));
                    }
                    m
                })
                .collect()
        }
    })
}

/// Resolves a mesh `filename`: relative to the URDF, `file://`, or `package://NAME/…`
/// through `--package NAME=DIR` or a folder NAME found upward from the URDF.
fn resolve(
    urdf: &Path,
    dir: &Path,
    link: &str,
    filename: &str,
    options: &LoadOptions,
) -> Result<PathBuf> {
    if let Some(rest) = filename.strip_prefix("package://") {
        let (package, sub) = rest.split_once('/').unwrap_or((rest, ""));
        if let Some((_, root)) = options.packages.iter().find(|(n, _)| n == package) {
            return Ok(root.join(sub));
        }
        let mut up = Some(dir);
        while let Some(d) = up {
            let candidate = d.join(package);
            if candidate.is_dir() {
                return Ok(candidate.join(sub));
            }
            if d.file_name().map(|f| f == package).unwrap_or(false) {
                return Ok(d.join(sub));
            }
            up = d.parent();
        }
        return Err(Error::input(
            urdf,
            format!("link '{link}': cannot resolve '{filename}': no folder '{package}' above the URDF; use --package {package}=DIR"),
        ));
    }
    let plain = filename.strip_prefix("file://").unwrap_or(filename);
    Ok(dir.join(plain))
}
