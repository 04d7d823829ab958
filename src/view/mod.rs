//! Pictures of a plan: an HTML page ([`html`], drawn by three.js in a browser) and a
//! glTF 2.0 file ([`gltf`], for Blender or any glTF viewer), both the assembly as an
//! exploded view that takes the plan's steps one after another. Both slide each
//! step by its [`reach`] (after its first leg or turn), in model coordinates (centred, about unit size: the
//! single precision of browsers and glTF holds at any scale and any origin).

pub mod gltf;
pub mod html;
pub mod sphere;

use crate::blocking::Ndbg;
use crate::error::{Error, Result};
use crate::geom::Vec3;
use crate::model::{Assembly, PartSet};
use crate::plan::{First, MotionKind, Plan};
use parry3d_f64::glamx::DAffine3;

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

/// Each step's motion before its last translation, where it has one, in model
/// coordinates (as the plan gives it: a plan that does not replay is still shown).
pub fn first_motions(assembly: &Assembly, plan: &Plan) -> Vec<Option<First>> {
    let tolerance = assembly.tolerance;
    plan.steps
        .iter()
        .map(|s| match (s.first, s.rotation) {
            (Some(f), _) => Some(First::Translate {
                direction: Vec3::from(f.direction).normalize_or_zero(),
                distance: tolerance.to_model(f.distance),
            }),
            (None, Some(r)) => Some(First::Turn {
                screw: r.screw(assembly, Vec3::from(r.axis).normalize_or_zero()),
                angle: r.angle,
            }),
            (None, None) => None,
        })
        .collect()
}

/// A turn is drawn in keyframes at most this far apart (10°), so that the glTF's
/// linear interpolation of positions stays near the arc.
const TURN_FRAME: f64 = std::f64::consts::PI / 18.0;

/// The exploded view's keyframes: at each time (step k runs from k to k + 1), each
/// part's pose, a rigid motion from its assembled place. A step moves its side
/// within the subassembly it splits (whose parts share one pose) and slides it by
/// its [`reach`]; a motion with a first leg (a translation or a turn) goes it in the
/// first half of its time. A part the plan names that the assembly lacks is left
/// out (a plan for another assembly moves nothing here).
pub struct Keyframes {
    pub times: Vec<f32>,
    pub poses: Vec<Vec<DAffine3>>,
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
            poses: vec![vec![DAffine3::IDENTITY; assembly.parts.len()]],
            starts: Vec::new(),
        };
        let firsts = first_motions(assembly, plan);
        for (k, (step, r)) in plan.steps.iter().zip(reach(assembly, plan)).enumerate() {
            frames.starts.push(frames.times.len() - 1);
            let moving: Vec<usize> = step
                .moving
                .iter()
                .filter_map(|m| index.get(m.as_str()).copied())
                .collect();
            let before = frames.poses[frames.poses.len() - 1].clone();
            let mut push = |time: f64, motion: DAffine3| {
                let mut next = before.clone();
                for &p in &moving {
                    next[p] = before[p] * motion;
                }
                frames.times.push(time as f32);
                frames.poses.push(next);
            };
            let at = k as f64;
            let first = firsts[k].map_or(DAffine3::IDENTITY, |f| f.pose());
            match firsts[k] {
                Some(First::Turn { screw, angle }) => {
                    let count = (angle.abs() / TURN_FRAME).ceil().max(1.0);
                    for j in 1..=count as usize {
                        let f = j as f64 / count;
                        push(at + 0.5 * f, screw.pose(angle * f));
                    }
                }
                Some(First::Translate { .. }) => push(at + 0.5, first),
                None => {}
            }
            let along = Vec3::from(step.direction).normalize_or_zero() * r;
            push(at + 1.0, DAffine3::from_translation(along) * first);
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
            // A two-leg motion's direction is the end state's, not this sphere's.
            let d = match step.motion {
                MotionKind::Translate => Some(Vec3::from(step.direction)),
                _ => {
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
