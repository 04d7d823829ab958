//! A picture of the sphere of directions (SVG): where one subassembly can leave the
//! rest of a subassembly. Each hemisphere is a disc (azimuthal equidistant about its
//! pole, the other seen from below); faces are sampled on a grid, each sample
//! coloured by the exact DBG there; the arrangement's edges are drawn as arcs and its
//! vertices as points, each coloured by its own DBG, so the exact fits — free edges
//! and vertices between blocked faces — show as green arcs and dots. A 2D assembly's
//! circle of directions is drawn as a ring.

use crate::blocking::Ndbg;
use crate::geom::Vec3;
use crate::model::PartSet;
use rayon::prelude::*;
use std::fmt::Write;

/// Disc radius and sample size, in SVG units.
const RADIUS: f64 = 90.0;
const SAMPLE: f64 = 3.0;
const FREE: &str = "#9be39b";
const BLOCKED: &str = "#e3e3e8";
const FREE_LINE: &str = "#0a8f2a";
const BLOCKED_LINE: &str = "#9a9aa6";

/// The centre of disc `disc` (0 upper, 1 lower).
fn centre(disc: usize) -> (f64, f64) {
    (
        RADIUS + 10.0 + disc as f64 * (2.0 * RADIUS + 30.0),
        RADIUS + 24.0,
    )
}

/// Where `d` is drawn: the disc (0 upper, 1 lower) and the point in it.
fn project(d: Vec3) -> (usize, f64, f64) {
    let (disc, z, x) = if d.z >= 0.0 {
        (0, d.z, d.x)
    } else {
        (1, -d.z, -d.x)
    };
    let r = z.clamp(-1.0, 1.0).acos() / std::f64::consts::FRAC_PI_2 * RADIUS;
    let a = d.y.atan2(x);
    let (cx, cy) = centre(disc);
    (disc, cx + r * a.cos(), cy - r * a.sin())
}

/// The direction drawn at (x, y) of `disc`, if inside it.
fn unproject(disc: usize, x: f64, y: f64) -> Option<Vec3> {
    let (cx, cy) = centre(disc);
    let (u, v) = (x - cx, cy - y);
    let r = (u * u + v * v).sqrt() / RADIUS;
    (r <= 1.0).then(|| {
        let polar = r * std::f64::consts::FRAC_PI_2;
        let a = v.atan2(u);
        let (s, z) = (polar.sin(), polar.cos());
        let d = Vec3::new(s * a.cos(), s * a.sin(), z);
        if disc == 0 {
            d
        } else {
            Vec3::new(-d.x, d.y, -d.z)
        }
    })
}

/// The SVG of where `moving` can leave the rest of `within`, the direction `marked`
/// (a step's) shown as a ring, titled `title`.
pub fn svg(
    ndbg: &Ndbg,
    planar: bool,
    moving: &PartSet,
    within: &PartSet,
    marked: Option<Vec3>,
    title: &str,
) -> String {
    let staying = within.minus(moving);
    let free = |d: Vec3| !ndbg.blocks(d, moving, &staying);
    let (w, h) = (4.0 * RADIUS + 50.0, 2.0 * RADIUS + 48.0);
    let mut s = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {w} {h}" width="{w}" height="{h}" font-family="sans-serif" font-size="11"><title>{}</title>"#,
        super::escape_html(title)
    );
    let arrangement = ndbg.arrangement();
    if planar {
        // The circle of directions in the xy-plane, as a ring in the first disc.
        let steps = 720;
        let (cx, cy) = centre(0);
        let arcs: Vec<bool> = (0..steps)
            .into_par_iter()
            .map(|k| {
                let a = (k as f64 + 0.5) / steps as f64 * std::f64::consts::TAU;
                free(Vec3::new(a.cos(), a.sin(), 0.0))
            })
            .collect();
        for (k, f) in arcs.iter().enumerate() {
            let [a0, a1] = [k, k + 1].map(|j| j as f64 / steps as f64 * std::f64::consts::TAU);
            let colour = if *f { FREE_LINE } else { BLOCKED_LINE };
            let [x0, y0, x1, y1] = [
                cx + RADIUS * f64::cos(a0),
                cy - RADIUS * f64::sin(a0),
                cx + RADIUS * f64::cos(a1),
                cy - RADIUS * f64::sin(a1),
            ];
            let _ = write!(
                s,
                r#"<line x1="{x0:.1}" y1="{y0:.1}" x2="{x1:.1}" y2="{y1:.1}" stroke="{colour}" stroke-width="6"/>"#
            );
        }
        for v in arrangement.vertices() {
            let d = v.direction;
            let (x, y) = (cx + RADIUS * d.x, cy - RADIUS * d.y);
            let colour = if free(d) { FREE_LINE } else { BLOCKED_LINE };
            let _ = write!(
                s,
                r#"<circle cx="{x:.1}" cy="{y:.1}" r="4" fill="{colour}" stroke="white"/>"#
            );
        }
        if let Some(d) = marked {
            let (x, y) = (cx + RADIUS * d.x, cy - RADIUS * d.y);
            let _ = write!(
                s,
                r##"<circle cx="{x:.1}" cy="{y:.1}" r="8" fill="none" stroke="#ff7a00" stroke-width="2.5"/>"##
            );
        }
        let _ = write!(
            s,
            r#"<text x="{}" y="14">directions in the plane</text>"#,
            10
        );
    } else {
        for disc in 0..2 {
            let (cx, cy) = centre(disc);
            let n = (2.0 * RADIUS / SAMPLE) as usize;
            let samples: Vec<(f64, f64, bool)> = (0..n * n)
                .into_par_iter()
                .filter_map(|k| {
                    let (x, y) = (
                        cx - RADIUS + (k % n) as f64 * SAMPLE,
                        cy - RADIUS + (k / n) as f64 * SAMPLE,
                    );
                    let d = unproject(disc, x + SAMPLE / 2.0, y + SAMPLE / 2.0)?;
                    Some((x, y, free(d)))
                })
                .collect();
            // Runs of equal samples along each row, one rectangle each.
            let mut k = 0;
            while k < samples.len() {
                let (x, y, f) = samples[k];
                let mut end = k + 1;
                while end < samples.len() && samples[end].1 == y && samples[end].2 == f {
                    end += 1;
                }
                let width = samples[end - 1].0 + SAMPLE - x;
                let colour = if f { FREE } else { BLOCKED };
                let _ = write!(
                    s,
                    r#"<rect x="{x:.1}" y="{y:.1}" width="{width:.1}" height="{SAMPLE}" fill="{colour}"/>"#
                );
                k = end;
            }
            let _ = write!(
                s,
                r##"<circle cx="{cx}" cy="{cy}" r="{RADIUS}" fill="none" stroke="#666"/>"##
            );
            let label = if disc == 0 {
                "z ≥ 0, seen from +z"
            } else {
                "z ≤ 0, seen from −z"
            };
            let _ = write!(s, r#"<text x="{}" y="14">{label}</text>"#, cx - RADIUS);
        }
        let circles = arrangement.circles();
        let vertices = arrangement.vertices();
        let edges: Vec<(Vec<Vec3>, bool)> = arrangement
            .edges()
            .par_iter()
            .map(|e| {
                let normal = circles[e.circle as usize];
                let start = vertices[e.ends[0] as usize].direction;
                let points = arc(start, e.midpoint, normal, e.length);
                (points, free(e.midpoint))
            })
            .collect();
        for (points, f) in &edges {
            let (colour, width) = if *f {
                (FREE_LINE, 2.5)
            } else {
                (BLOCKED_LINE, 0.8)
            };
            for run in runs(points) {
                let _ = write!(
                    s,
                    r#"<polyline fill="none" stroke="{colour}" stroke-width="{width}" points="{run}"/>"#
                );
            }
        }
        let points: Vec<(Vec3, bool)> = vertices
            .par_iter()
            .map(|v| (v.direction, free(v.direction)))
            .collect();
        for (d, f) in points {
            let (_, x, y) = project(d);
            let (colour, r) = if f {
                (FREE_LINE, 3.0)
            } else {
                (BLOCKED_LINE, 1.5)
            };
            let _ = write!(
                s,
                r#"<circle cx="{x:.1}" cy="{y:.1}" r="{r}" fill="{colour}"/>"#
            );
        }
        if let Some(d) = marked {
            let (_, x, y) = project(d.normalize());
            let _ = write!(
                s,
                r##"<circle cx="{x:.1}" cy="{y:.1}" r="7" fill="none" stroke="#ff7a00" stroke-width="2.5"/>"##
            );
        }
    }
    let legend = format!(
        r##"<text x="10" y="{}"><tspan fill="{FREE_LINE}">■ free</tspan>  <tspan fill="#888">■ blocked</tspan>  <tspan fill="#ff7a00">○ the step's direction</tspan></text>"##,
        h - 6.0
    );
    s.push_str(&legend);
    s.push_str("</svg>");
    s
}

/// Points along the edge of `length` from `a` through `m` on the circle `normal` (the
/// whole circle for a loop), about one per degree.
fn arc(a: Vec3, m: Vec3, normal: Vec3, length: f64) -> Vec<Vec3> {
    let n = ((length.to_degrees()).ceil() as usize).clamp(2, 360);
    // Turning about the circle's normal from a (by the edge's length, through m).
    let side = normal.cross(a).normalize_or_zero();
    let sign = if side.dot(m) >= 0.0 { 1.0 } else { -1.0 };
    (0..=n)
        .map(|k| {
            let t = sign * length * k as f64 / n as f64;
            a * t.cos() + side * t.sin()
        })
        .collect()
}

/// `points` as SVG polyline point lists, split where they cross between discs.
fn runs(points: &[Vec3]) -> Vec<String> {
    let mut out = Vec::new();
    let mut current = String::new();
    let mut disc = None;
    for p in points {
        let (d, x, y) = project(*p);
        if disc.is_some_and(|k| k != d) && !current.is_empty() {
            out.push(std::mem::take(&mut current));
        }
        disc = Some(d);
        let _ = write!(current, "{x:.1},{y:.1} ");
    }
    if !current.is_empty() {
        out.push(current);
    }
    out
}
