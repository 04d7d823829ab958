//! Replaying a plan with parry: every moving piece is swept along its step's direction
//! (the hull of the piece and its far translate) and tested against every staying piece
//! of the same subassembly. Independent of the cones the plan was made from.

use crate::error::{Error, Result};
use crate::geom::{Assembly, ConvexPiece, Tolerance, Vec3};
use crate::plan::Step;
use parry3d_f64::{math::Pose, query, shape::ConvexPolyhedron};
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
            .ok_or_else(|| Error::Usage(format!("plan names part '{name}', which the assembly does not have")))
    };
    let reach = 3.0 * assembly.diagonal();
    let mut checks = Vec::new();
    for (k, step) in steps.iter().enumerate() {
        let from = step.from.iter().map(index).collect::<Result<Vec<_>>>()?;
        let moving = step.moving.iter().map(index).collect::<Result<Vec<_>>>()?;
        if moving.is_empty() || moving.len() >= from.len() || moving.iter().any(|m| !from.contains(m)) {
            return Err(Error::Usage(format!("step {k}: 'moving' must be a non-empty proper subset of 'from'")));
        }
        let d = Vec3::from(step.direction);
        if !d.is_finite() || d.length() < 1e-12 {
            return Err(Error::Usage(format!("step {k}: invalid direction {:?}", step.direction)));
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
            let depth = assembly.parts[m]
                .pieces
                .iter()
                .flat_map(|a| assembly.parts[s].pieces.iter().map(move |b| sweep_depth(a, d, b)))
                .fold(0.0, f64::max);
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

/// Penetration depth of piece `a` swept by `d` into piece `b` (0 when apart).
fn sweep_depth(a: &ConvexPiece, d: Vec3, b: &ConvexPiece) -> f64 {
    let swept: Vec<Vec3> = a.vertices.iter().flat_map(|v| [*v, *v + d]).collect();
    let (sl, sh) = crate::geom::convex::bounds(&swept);
    let (bl, bh) = b.bounds();
    if (bl - sh).max(sl - bh).max_element() > 0.0 {
        return 0.0;
    }
    let (Some(sa), Some(sb)) = (ConvexPolyhedron::from_convex_hull(&swept), ConvexPolyhedron::from_convex_hull(&b.vertices)) else {
        // Solid pieces always have hulls; fail loudly rather than pass silently.
        return f64::INFINITY;
    };
    match query::contact(&Pose::IDENTITY, &sa, &Pose::IDENTITY, &sb, 0.0) {
        Ok(Some(c)) => (-c.dist).max(0.0),
        Ok(None) => 0.0,
        Err(_) => f64::INFINITY,
    }
}
