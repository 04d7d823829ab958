//! Pictures of a plan: an HTML page ([`html`], drawn by three.js in a browser) and a
//! glTF 2.0 file ([`gltf`], for Blender or any glTF viewer), both the assembly as an
//! exploded view that takes the plan's steps one after another. Both slide each
//! step by its [`reach`], in model coordinates (centred, about unit size: the
//! single precision of browsers and glTF holds at any scale and any origin).

pub mod gltf;
pub mod html;
pub mod sphere;

use crate::blocking::Ndbg;
use crate::error::{Error, Result};
use crate::geom::Vec3;
use crate::model::{Assembly, PartSet};
use crate::plan::Plan;

/// Per step of `plan`, the distance its subassembly slides (model units): past the
/// whole assembly, the first step twice as far as the last, so that parts leaving
/// the same way stay apart.
pub fn reach(assembly: &Assembly, plan: &Plan) -> Vec<f64> {
    let (lo, hi) = assembly
        .parts
        .iter()
        .flat_map(|p| &p.mesh.vertices)
        .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(*v), hi.max(*v))
        });
    let size = (hi - lo).length();
    let n = plan.steps.len();
    let last = n.saturating_sub(1).max(1) as f64;
    (0..n)
        .map(|k| 1.2 * size * (1.0 + (n - 1 - k) as f64 / last))
        .collect()
}

/// Each step's first leg, for a two-step motion: the moving side's shift before it
/// slides on (model units).
pub fn first_legs(assembly: &Assembly, plan: &Plan) -> Vec<Option<Vec3>> {
    plan.steps
        .iter()
        .map(|s| {
            let f = s.first?;
            let d = Vec3::from(f.direction).normalize_or_zero();
            Some(d * assembly.tolerance.to_model(f.distance))
        })
        .collect()
}

/// The exploded view's keyframes: at each time (step k runs from k to k + 1), each
/// part's offset from its assembled place. A step slides its side by its [`reach`];
/// a two-step motion goes its first leg in the first half of its time. A part the
/// plan names that the assembly lacks is left out (a plan for another assembly
/// moves nothing here).
pub struct Keyframes {
    pub times: Vec<f32>,
    pub offsets: Vec<Vec<Vec3>>,
    /// Per step, the index of its first keyframe; its last is the next step's first.
    pub starts: Vec<usize>,
}

impl Keyframes {
    pub fn of(assembly: &Assembly, plan: &Plan) -> Keyframes {
        let index: std::collections::HashMap<&str, usize> = assembly
            .parts
            .iter()
            .enumerate()
            .map(|(k, p)| (p.name.as_str(), k))
            .collect();
        let mut frames = Keyframes {
            times: vec![0.0],
            offsets: vec![vec![Vec3::ZERO; assembly.parts.len()]],
            starts: Vec::new(),
        };
        let legs = first_legs(assembly, plan);
        for (k, (step, r)) in plan.steps.iter().zip(reach(assembly, plan)).enumerate() {
            frames.starts.push(frames.times.len() - 1);
            let moving: Vec<usize> = step
                .moving
                .iter()
                .filter_map(|m| index.get(m.as_str()).copied())
                .collect();
            let along = Vec3::from(step.direction).normalize_or_zero() * r;
            let mut push = |time: f32, by: Vec3| {
                let mut next = frames.offsets[frames.offsets.len() - 1].clone();
                for &p in &moving {
                    next[p] += by;
                }
                frames.times.push(time);
                frames.offsets.push(next);
            };
            if let Some(first) = legs[k] {
                push(k as f32 + 0.5, first);
            }
            push(k as f32 + 1.0, along);
        }
        frames
    }
}

/// Part `k`'s colour as linear RGB (glTF's colour factors): hues a golden angle
/// apart, muted, as the page draws them.
pub fn colour(k: usize) -> [f32; 3] {
    let (h, s, l): (f64, f64, f64) = ((k as f64 * 0.618_034).fract(), 0.35, 0.62);
    let a = s * l.min(1.0 - l);
    let channel = |n: f64| {
        let x = (n + h * 12.0) % 12.0;
        let srgb = l - a * (x - 3.0).min(9.0 - x).clamp(-1.0, 1.0);
        let linear = if srgb <= 0.04045 {
            srgb / 12.92
        } else {
            ((srgb + 0.055) / 1.055).powf(2.4)
        };
        linear as f32
    };
    [channel(0.0), channel(8.0), channel(4.0)]
}

/// Text safe in HTML and SVG.
fn escape_html(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Steps whose spheres of directions a page carries (each some tens of kB).
pub const MAX_SPHERES: usize = 64;

/// The parts named, as a set of `assembly`'s; an unknown name is an error.
pub fn part_set(assembly: &Assembly, names: &[String]) -> Result<PartSet> {
    let n = assembly.parts.len();
    names
        .iter()
        .map(|name| {
            assembly
                .parts
                .iter()
                .position(|p| &p.name == name)
                .map(|k| k as u32)
                .ok_or_else(|| {
                    Error::Usage(format!("no part '{name}' in assembly '{}'", assembly.name))
                })
        })
        .collect::<Result<Vec<_>>>()
        .map(|members| PartSet::of(n, members))
}

/// The sphere of directions of each of the first [`MAX_SPHERES`] steps of `plan`:
/// where its moving subassembly leaves the rest of the subassembly it splits, its
/// direction marked.
pub fn step_spheres(ndbg: &Ndbg, assembly: &Assembly, plan: &Plan) -> Result<Vec<String>> {
    plan.steps
        .iter()
        .take(MAX_SPHERES)
        .enumerate()
        .map(|(k, step)| {
            let moving = part_set(assembly, &step.moving)?;
            let from = part_set(assembly, &step.from)?;
            let mut title = format!("step {}: where {} can leave", k + 1, step.moving.join(", "));
            // A two-step motion's direction is the end state's, not this sphere's.
            let d = match step.first {
                None => Some(Vec3::from(step.direction)),
                Some(_) => {
                    title.push_str(" at once (none: it goes two ways)");
                    None
                }
            };
            Ok(sphere::svg(
                ndbg,
                assembly.planar,
                &moving,
                &from,
                d,
                &title,
            ))
        })
        .collect()
}
