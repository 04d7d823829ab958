//! A prismatic form-closure grasp of order 1 (Wilson & Latombe §6): point-plane
//! fingers, locked to each other, such that no subassembly can translate (even
//! infinitesimally) relative to the rest and the fingers. Placed greedily over the
//! NDBG of infinitesimal translations, as the paper does: in every DBG, a set of
//! parts that some part drags along without reaching a finger (a sink component)
//! gets a finger on a face of it whose outer normal is nearest the cell's direction;
//! the fingers are one more part (the gripper), so the arrangement gains each
//! finger's plane. Not minimal; a measure of what holding the product costs.

use super::direction::key;
use super::Context;
use crate::blocking::{Local, Ndbg, Pairs};
use crate::error::Result;
use crate::geom::{ConvexPiece, TriMesh, Vec3};
use crate::graph;
use crate::model::{Assembly, Intake, Part, PartId, PartSet};
use serde::Serialize;
use std::sync::Arc;

/// One finger: the part it touches, where, and the outer normal of the face there
/// (user coordinates).
#[derive(Clone, Debug, Serialize)]
pub struct Finger {
    pub part: String,
    pub point: [f64; 3],
    pub normal: [f64; 3],
}

/// The grasp; `complete` is false where some sink component had no free face
/// facing its direction (or the finger count reached its bound), so that the
/// fingers listed do not hold everything.
#[derive(Clone, Debug, Serialize)]
pub struct Grasp {
    pub fingers: Vec<Finger>,
    pub complete: bool,
}

/// At most this many fingers per part (beyond, the grasp is reported incomplete).
const FINGERS_PER_PART: usize = 6;

/// A face a finger can touch: a triangle of a part's piece that no piece covers.
struct Face {
    part: PartId,
    centroid: Vec3,
    normal: Vec3,
    area: f64,
    corners: [Vec3; 3],
}

/// A solid piece as the free-face test sees it: its box, and its facet planes (unit
/// normal, a point).
struct Solid {
    bounds: (Vec3, Vec3),
    planes: Vec<(Vec3, Vec3)>,
}

/// The grasp of `assembly`, `names` and `weights` as the planner's context has them.
pub fn grasp(assembly: &Assembly, names: &[String], weights: &[f64]) -> Result<Grasp> {
    let n = assembly.parts.len();
    let faces = free_faces(assembly);
    let mut used = vec![false; faces.len()];
    let mut fingers: Vec<usize> = Vec::new();
    let gripper = n as PartId;
    let (mut names, mut weights) = (names.to_vec(), weights.to_vec());
    names.push("fingers".into());
    weights.push(0.0);
    loop {
        let held = with_gripper(assembly, &faces, &fingers);
        let local = Ndbg::build_with(&held, held.tolerance, Pairs::Lazy, Arc::new(Local))?;
        let parts = if fingers.is_empty() { n } else { n + 1 };
        let ctx = Context::new(&local, &names[..parts], &weights[..parts]);
        let Some((d, sink)) = loose(&ctx, parts, gripper) else {
            return Ok(report(assembly, &faces, &fingers, true));
        };
        // The normal nearest the direction, then the largest face, each to a rounding
        // (so that a scale or a turn cannot reorder near-ties), then the first.
        let tol = assembly.tolerance.angle();
        let largest = faces.iter().map(|f| f.area).fold(0.0, f64::max);
        let best = (0..faces.len())
            .filter(|&k| !used[k] && sink.contains(faces[k].part))
            .filter(|&k| faces[k].normal.dot(d) > tol)
            .min_by_key(|&k| {
                let facing = (faces[k].normal.dot(d) / tol).round() as i64;
                let area = (faces[k].area / largest * 1e6).round() as i64;
                (-facing, -area, k)
            });
        match best {
            Some(k) if fingers.len() < FINGERS_PER_PART * n => {
                used[k] = true;
                fingers.push(k);
            }
            _ => return Ok(report(assembly, &faces, &fingers, false)),
        }
    }
}

/// A direction of a cell and the least set some part drags along it without
/// reaching the gripper (a sink component; before the first finger, the whole
/// product), if any: the least such set over the cells, then the least direction
/// (its rounded coordinates).
fn loose(ctx: &Context, parts: usize, gripper: PartId) -> Option<(Vec3, PartSet)> {
    let ndbg = ctx.ndbg();
    let all = PartSet::full(parts);
    ndbg.cells()
        .iter()
        .filter_map(|cell| {
            let arcs = ndbg.dbgs()[cell.dbg() as usize].arcs();
            let sink = all
                .iter()
                .filter(|&p| p != gripper)
                .map(|p| graph::reached(arcs, &all, p))
                .filter(|r| !r.contains(gripper))
                .min_by_key(|r| (r.len(), r.to_vec()))?;
            let d = cell.sites()[0]
                .witnesses(ndbg.tolerance())
                .into_iter()
                .next()?;
            Some((d, sink))
        })
        .min_by_key(|(d, sink)| (sink.len(), sink.to_vec(), key(d)))
}

/// Every face of a part's pieces that a finger can touch: the points a little out
/// from its centroid, and just beyond contact, lie within that little of no other
/// solid piece of the assembly (so faces where pieces or parts meet, that a sliver
/// of another piece covers, or that only an exact fit's gap reaches, are left out).
fn free_faces(assembly: &Assembly) -> Vec<Face> {
    let near = 4.0 * assembly.tolerance.contact();
    let solids: Vec<Option<Solid>> = assembly
        .parts
        .iter()
        .flat_map(|p| &p.pieces)
        .map(|q| {
            if q.is_flat() {
                return None;
            }
            let planes = q
                .triangles()
                .iter()
                .map(|t| {
                    let [a, b, c] = t.map(|i| q.vertices()[i as usize]);
                    ((b - a).cross(c - a).normalize_or_zero(), a)
                })
                .collect();
            Some(Solid {
                bounds: q.bounds(),
                planes,
            })
        })
        .collect();
    let covered = |x: Vec3, own: usize| {
        solids.iter().enumerate().any(|(k, q)| {
            q.as_ref().is_some_and(|q| {
                let (lo, hi) = q.bounds;
                k != own
                    && (lo - x).max(x - hi).max_element() < near
                    && q.planes.iter().all(|(n, a)| n.dot(x - *a) < near)
            })
        })
    };
    let heights = [2.0 * assembly.tolerance.contact(), 2.0 * near];
    let mut faces = Vec::new();
    let pieces = assembly
        .parts
        .iter()
        .enumerate()
        .flat_map(|(k, part)| part.pieces.iter().map(move |q| (k, q)));
    for (own, (k, q)) in pieces.enumerate() {
        for t in q.triangles() {
            let corners = t.map(|i| q.vertices()[i as usize]);
            let [a, b, c] = corners;
            let twice = (b - a).cross(c - a);
            let Some(normal) = twice.try_normalize() else {
                continue;
            };
            let centroid = (a + b + c) / 3.0;
            if !heights.iter().any(|&h| covered(centroid + normal * h, own)) {
                faces.push(Face {
                    part: k as PartId,
                    centroid,
                    normal,
                    area: twice.length() / 2.0,
                    corners,
                });
            }
        }
    }
    faces
}

/// The assembly with the fingers as one more part: each a tiny tetrahedron standing
/// on its face (the face shrunk about its centroid, nearly a point) within the free
/// room above it, touching it. A solid finger holds a surface's face
/// too, which a flat one lying in its plane would not.
fn with_gripper(assembly: &Assembly, faces: &[Face], fingers: &[usize]) -> Assembly {
    let mut held = assembly.clone();
    if fingers.is_empty() {
        return held;
    }
    // As high as the room checked free above the face, and a few times as wide.
    let height = 8.0 * assembly.tolerance.contact();
    let pieces: Vec<ConvexPiece> = fingers
        .iter()
        .filter_map(|&k| {
            let f = &faces[k];
            let wide = f
                .corners
                .iter()
                .map(|v| (*v - f.centroid).length())
                .fold(0.0, f64::max);
            let shrink = (4.0 * height / wide).min(0.01);
            let [a, b, c] = f.corners.map(|v| f.centroid + (v - f.centroid) * shrink);
            ConvexPiece::hull(&[a, b, c, f.centroid + f.normal * height])
        })
        .collect();
    let mut mesh = TriMesh::default();
    for piece in &pieces {
        mesh.append(&piece.as_mesh());
    }
    held.parts.push(Part {
        name: "fingers".into(),
        mesh,
        pieces,
        intake: Intake::Given,
        repairs: 0,
        axes: Vec::new(),
    });
    held.variation = None;
    held
}

fn report(assembly: &Assembly, faces: &[Face], fingers: &[usize], complete: bool) -> Grasp {
    Grasp {
        fingers: fingers
            .iter()
            .map(|&k| {
                let f = &faces[k];
                let mut point = assembly.frame.to_user(f.centroid);
                if assembly.planar {
                    point.z = 0.0;
                }
                Finger {
                    part: assembly.parts[f.part as usize].name.clone(),
                    point: point.to_array(),
                    normal: (f.normal + Vec3::ZERO).to_array(),
                }
            })
            .collect(),
        complete,
    }
}
