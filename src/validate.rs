//! Replaying a plan: every moving piece is swept along its step's direction (the hull of
//! the piece and its far translate) and its exact penetration depth
//! into every staying piece of the same subassembly is found by the separating-axis
//! theorem. Independent of the cones the plan was made from. (parry's EPA depth was
//! tried first and reports 0 for long sweeps that do intersect.)

use crate::error::{Error, Result};
use crate::geom::{Assembly, ConvexPiece, Tolerance, Vec3};
use crate::plan::Step;
use rayon::prelude::*;
use serde::Serialize;

/// A step whose motion interpenetrates a staying part deeper than the tolerance.
#[derive(Clone, Debug, Serialize)]
pub struct Failure {
    pub step: usize,
    pub moving: String,
    pub staying: String,
    pub depth: f64,
}

/// Replays `steps`; returns the failures (empty when the plan is clean).
pub fn replay(assembly: &Assembly, steps: &[Step], tolerance: Tolerance) -> Result<Vec<Failure>> {
    let index = |name: &String| {
        assembly
            .parts
            .iter()
            .position(|p| &p.name == name)
            .ok_or_else(|| {
                Error::Usage(format!(
                    "plan names part '{name}', which the assembly does not have"
                ))
            })
    };
    let reach = 3.0 * assembly.diagonal();
    let mut checks = Vec::new();
    for (k, step) in steps.iter().enumerate() {
        let from = step.from.iter().map(index).collect::<Result<Vec<_>>>()?;
        let moving = step.moving.iter().map(index).collect::<Result<Vec<_>>>()?;
        if moving.is_empty()
            || moving.len() >= from.len()
            || moving.iter().any(|m| !from.contains(m))
        {
            return Err(Error::Usage(format!(
                "step {k}: 'moving' must be a non-empty proper subset of 'from'"
            )));
        }
        let d = Vec3::from(step.direction);
        if !d.is_finite() || d.length() < 1e-12 {
            return Err(Error::Usage(format!(
                "step {k}: invalid direction {:?}",
                step.direction
            )));
        }
        let d = d.normalize() * reach;
        for &m in &moving {
            for &s in from.iter().filter(|s| !moving.contains(s)) {
                checks.push((k, m, s, d));
            }
        }
    }
    let failures: Vec<Option<Failure>> = checks
        .par_iter()
        .map(|&(k, m, s, d)| {
            let depth = part_sweep_depth(assembly, m, s, d);
            (depth > tolerance.length).then(|| Failure {
                step: k,
                moving: assembly.parts[m].name.clone(),
                staying: assembly.parts[s].name.clone(),
                depth,
            })
        })
        .collect();
    Ok(failures.into_iter().flatten().collect())
}

/// The deepest penetration of part `moving` swept by `d` (a translation vector) into
/// part `staying`, over all their piece pairs.
pub fn part_sweep_depth(assembly: &Assembly, moving: usize, staying: usize, d: Vec3) -> f64 {
    assembly.parts[moving]
        .pieces
        .iter()
        .flat_map(|a| {
            assembly.parts[staying]
                .pieces
                .iter()
                .map(move |b| sweep_depth(a, d, b))
        })
        .fold(0.0, f64::max)
}

/// Penetration depth of piece `a` swept by `d` into piece `b` (0 when apart). The
/// swept hull is never built (a hull of a long thin sweep is ill-conditioned): its
/// facets are `a`'s and those spanned by an edge of `a` and `d`, its edges `a`'s
/// and `d`, which is all the separating-axis test needs.
fn sweep_depth(a: &ConvexPiece, d: Vec3, b: &ConvexPiece) -> f64 {
    let vertices: Vec<Vec3> = a.vertices.iter().flat_map(|v| [*v, *v + d]).collect();
    let (sl, sh) = crate::geom::convex::bounds(&vertices);
    let (bl, bh) = b.bounds();
    if (bl - sh).max(sl - bh).max_element() > 0.0 {
        return 0.0;
    }
    let along = d.normalize();
    let mut normals = a.normals.clone();
    normals.extend(
        a.edges
            .iter()
            .map(|e| e.cross(along))
            .filter(|n| n.length() > 1e-9)
            .map(|n| n.normalize()),
    );
    let mut edges = a.edges.clone();
    edges.push(along);
    let swept = ConvexPiece {
        vertices,
        triangles: Vec::new(),
        normals,
        edges,
        neighbours: Default::default(),
    };
    penetration_depth(&swept, b)
}

/// The exact penetration depth of two convex polytopes by the separating-axis theorem:
/// the smallest overlap of their projections over facet normals and edge-edge cross
/// products (0 when some axis separates them).
fn penetration_depth(a: &ConvexPiece, b: &ConvexPiece) -> f64 {
    let span = |pts: &[Vec3], n: Vec3| {
        pts.iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                let x = p.dot(n);
                (lo.min(x), hi.max(x))
            })
    };
    let cross: Vec<Vec3> = a
        .edges
        .iter()
        .flat_map(|e| b.edges.iter().map(move |f| e.cross(*f)))
        .filter(|n| n.length() > 1e-9)
        .map(|n| n.normalize())
        .collect();
    a.normals
        .iter()
        .chain(&b.normals)
        .chain(&cross)
        .map(|&n| {
            let ((al, ah), (bl, bh)) = (span(&a.vertices, n), span(&b.vertices, n));
            (ah - bl).min(bh - al)
        })
        .fold(f64::INFINITY, f64::min)
        .max(0.0)
}
