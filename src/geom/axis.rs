//! Axes of revolution and turns about them: where a part's mesh tessellates a
//! cylinder (a shaft, a hole, a cap's wall), the line it can turn about, found from
//! the facets themselves (Wilson & Latombe §5.2's suggested rotations); the threads
//! about such a line, by their leads ([`thread_leads`], the suggested screws); and
//! the region a convex piece sweeps turning about a line ([`TurnSweep`]), bounded
//! conservatively for the separating-axis test.
//!
//! **Detection.** A tessellated cylinder's facets all contain lines parallel to its
//! axis, so many of the mesh's edges are parallel: each direction shared by at least
//! [`MIN_FACETS`] edges is a candidate. Seen along a candidate, the facets parallel
//! to it are chords, and consecutive chords of one cylinder share an endpoint: each
//! pair of chords meeting at a point gives the circle through their three ends. A
//! circle that at least [`MIN_FACETS`] chords lie on is a cylinder, its centre line an
//! axis. The chords' ends lie on the circle however unevenly it was tessellated.

use super::sat::depth_bound;
use super::{basis, ConvexPiece, FastMap, FastSet, TriMesh, Vec3};
use crate::model::tolerance::{Tolerance, PARALLEL};
use parry3d_f64::glamx::{DAffine3, DQuat};

/// A cylinder needs this many facets on one circle (a box's four sides are on the
/// circle round its corners, and a hexagonal nut turns in no hexagonal socket).
pub const MIN_FACETS: usize = 8;

/// Edge directions within this (a sine) are one candidate axis.
const SAME_DIRECTION: f64 = 1e-4;

/// A facet is parallel to a candidate axis when its normal's component along it is
/// below this.
const PARALLEL_FACET: f64 = 1e-4;

/// Chords seen along an axis: each by its two ends' grid keys.
type Chord = ([i64; 2], [i64; 2]);

/// A line: a point on it and its unit direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Axis {
    pub point: Vec3,
    pub direction: Vec3,
}

impl Axis {
    /// The rigid motion turning by `angle` radians about the line (right-handed).
    pub fn turn(&self, angle: f64) -> DAffine3 {
        let q = DQuat::from_axis_angle(self.direction, angle);
        DAffine3::from_rotation_translation(q, self.point - q * self.point)
    }

    /// The line moved by the rigid motion (or uniform scaling) `f`.
    pub fn moved(&self, f: impl Fn(Vec3) -> Vec3) -> Axis {
        let point = f(self.point);
        Axis {
            point,
            direction: (f(self.point + self.direction) - point).normalize(),
        }
    }

    /// The screw motion about the line with no lead: a plain turn.
    pub fn plain(self) -> Screw {
        Screw {
            axis: self,
            lead: 0.0,
        }
    }

    /// How far `p` is from the line.
    pub fn distance(&self, p: Vec3) -> f64 {
        let r = p - self.point;
        (r - self.direction * r.dot(self.direction)).length()
    }

    /// Whether `other` is the same line, to within `tolerance`'s
    /// [`Tolerance::coaxial`] (either way along it).
    pub fn coincides(&self, other: &Axis, tolerance: &Tolerance) -> bool {
        let slack = tolerance.coaxial();
        self.direction.cross(other.direction).length() * tolerance.size() <= slack
            && self.distance(other.point) <= slack
    }

    /// The same line with its point the foot of `p` on it and its direction with a
    /// positive largest component: one form for one line, whoever detected it.
    pub fn canonical(&self, p: Vec3) -> Axis {
        let d = self.direction;
        let big = d.abs().max_element();
        let sign = if d.to_array().iter().find(|x| x.abs() == big) > Some(&0.0) {
            1.0
        } else {
            -1.0
        };
        let foot = self.point + d * (p - self.point).dot(d);
        Axis {
            point: foot,
            direction: d * sign,
        }
    }
}

/// A screw motion: turning by θ radians about `axis` (right-handed) advances by
/// `lead` · θ along its direction (a thread's pitch over 2π; 0 for a plain turn).
/// The sign of the lead is the thread's hand, the same whichever way the axis
/// points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Screw {
    pub axis: Axis,
    pub lead: f64,
}

impl Screw {
    /// Where the motion by `angle` radians takes a point.
    pub fn pose(&self, angle: f64) -> DAffine3 {
        DAffine3::from_translation(self.axis.direction * (self.lead * angle))
            * self.axis.turn(angle)
    }

    /// Whether `other` is the same motion: one line, and advances over a revolution
    /// within [`Tolerance::coaxial`] of each other.
    pub fn same(&self, other: &Screw, tolerance: &Tolerance) -> bool {
        self.axis.coincides(&other.axis, tolerance)
            && (self.lead - other.lead).abs() * std::f64::consts::TAU <= tolerance.coaxial()
    }

    /// The screw moved by the rigid motion (or uniform scaling) `f`: its lead scales
    /// as lengths do.
    pub fn moved(&self, f: impl Fn(Vec3) -> Vec3) -> Screw {
        let stretch = (f(self.axis.point + self.axis.direction) - f(self.axis.point)).length();
        Screw {
            axis: self.axis.moved(f),
            lead: self.lead * stretch,
        }
    }
}

/// The axes of the cylinders `mesh` tessellates (its coordinates those of the model,
/// `tolerance` the model's), each once, the point on it nearest `centre`.
pub fn cylinder_axes(mesh: &TriMesh, tolerance: &Tolerance, centre: Vec3) -> Vec<Axis> {
    let mut found: Vec<Axis> = Vec::new();
    for direction in parallel_edge_directions(mesh) {
        for point in circle_centres(mesh, direction, tolerance) {
            let axis = Axis { point, direction }.canonical(centre);
            if !found.iter().any(|a| a.coincides(&axis, tolerance)) {
                found.push(axis);
            }
        }
    }
    found
}

/// Directions that at least [`MIN_FACETS`] of the mesh's edges share (each edge
/// once, by its end vertices), the mean of those edges' unit directions.
fn parallel_edge_directions(mesh: &TriMesh) -> Vec<Vec3> {
    let mut edges: FastSet<(u32, u32)> = FastSet::default();
    for t in &mesh.triangles {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            edges.insert((a.min(b), a.max(b)));
        }
    }
    let mut groups: FastMap<[i64; 3], (Vec3, usize)> = FastMap::default();
    for (a, b) in edges {
        let Some(d) = (mesh.vertices[b as usize] - mesh.vertices[a as usize]).try_normalize()
        else {
            continue;
        };
        let big = d.abs().max_element();
        let d = if d.to_array().iter().find(|x| x.abs() == big) > Some(&0.0) {
            d
        } else {
            -d
        };
        let key = d.to_array().map(|x| (x / SAME_DIRECTION).round() as i64);
        let group = groups.entry(key).or_insert((Vec3::ZERO, 0));
        group.0 += d;
        group.1 += 1;
    }
    let mut directions: Vec<(usize, Vec3)> = groups
        .into_values()
        .filter(|&(_, count)| count >= MIN_FACETS)
        .map(|(sum, count)| (count, sum.normalize()))
        .collect();
    // Most shared first, ties by coordinates: the same order in every run.
    directions.sort_by(|a, b| {
        b.0.cmp(&a.0)
            .then(a.1.to_array().partial_cmp(&b.1.to_array()).expect("finite"))
    });
    directions.into_iter().map(|(_, d)| d).collect()
}

/// The centres (in 3D, on the plane through the origin across `direction`) of the
/// circles at least [`MIN_FACETS`] facets parallel to `direction` are chords of.
fn circle_centres(mesh: &TriMesh, direction: Vec3, tolerance: &Tolerance) -> Vec<Vec3> {
    let (u, w) = basis(direction);
    // Points of the plane within the weld of each other are one (keys rounded to it).
    let grid = tolerance.coaxial();
    let key = |p: [f64; 2]| p.map(|x| (x / grid).round() as i64);
    let mut chords: FastSet<Chord> = FastSet::default();
    // Per end (its key): the chords there, from that end (exact) to the other.
    let mut ends: FastMap<[i64; 2], Vec<[[f64; 2]; 2]>> = FastMap::default();
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| mesh.vertices[i as usize]);
        let Some(n) = (b - a).cross(c - a).try_normalize() else {
            continue;
        };
        if n.dot(direction).abs() > PARALLEL_FACET {
            continue;
        }
        // Seen along the axis the triangle is a segment: its two farthest points.
        let flat = [a, b, c].map(|v| [v.dot(u), v.dot(w)]);
        let along = n.cross(direction);
        let (lo, hi) = (0..3).fold((0, 0), |(lo, hi), k| {
            let s = |i: usize| flat[i][0] * along.dot(u) + flat[i][1] * along.dot(w);
            (
                if s(k) < s(lo) { k } else { lo },
                if s(k) > s(hi) { k } else { hi },
            )
        });
        let (p, q) = (flat[lo], flat[hi]);
        let (kp, kq) = (key(p), key(q));
        if kp == kq || !chords.insert((kp.min(kq), kp.max(kq))) {
            continue;
        }
        ends.entry(kp).or_default().push([p, q]);
        ends.entry(kq).or_default().push([q, p]);
    }
    // Circles through each two chords that meet, by centre and radius, with the chords
    // on them.
    let mut circles: FastMap<[i64; 3], FastSet<Chord>> = FastMap::default();
    let mut centres: FastMap<[i64; 3], [f64; 2]> = FastMap::default();
    for meeting in ends.values() {
        for (i, &[shared, p]) in meeting.iter().enumerate() {
            for &[_, q] in &meeting[i + 1..] {
                let Some((centre, radius)) = circle_through(p, shared, q) else {
                    continue;
                };
                let [cx, cy] = key(centre);
                let k = [cx, cy, (radius / grid).round() as i64];
                let on = circles.entry(k).or_default();
                for end in [p, q] {
                    let (a, b) = (key(shared), key(end));
                    on.insert((a.min(b), a.max(b)));
                }
                centres.entry(k).or_insert(centre);
            }
        }
    }
    let mut found: Vec<([i64; 3], Vec3)> = circles
        .into_iter()
        .filter(|(_, on)| on.len() >= MIN_FACETS)
        .map(|(k, _)| {
            let [x, y] = centres[&k];
            (k, u * x + w * y)
        })
        .collect();
    found.sort_by_key(|(k, _)| *k);
    found.into_iter().map(|(_, c)| c).collect()
}

/// The leads of the threads `mesh` tessellates about `axis` (Wilson & Latombe
/// §5.2's helical contacts), each once: a thread's facets meet along helices, so
/// its edges step about the axis at one radius, turning by δθ and advancing by δz
/// with one ratio, the lead δz/δθ. An edge counts when it turns by at most a
/// [`MIN_FACETS`]th of a revolution, advances, and bounds a facet that is not
/// parallel to the axis (a flank): a cylinder's facets are all parallel to it, so the
/// diagonals of its quads, helical as they may be, never count. A lead is a thread
/// where at least [`MIN_FACETS`] of its edges continue another (a strand of steps),
/// leads whose advances over a revolution differ by at most
/// [`Tolerance::coaxial`] being one.
pub fn thread_leads(mesh: &TriMesh, axis: &Axis, tolerance: &Tolerance) -> Vec<f64> {
    let grid = tolerance.coaxial();
    let d = axis.direction;
    let (u, w) = basis(d);
    let key = |p: Vec3| p.to_array().map(|x| (x / grid).round() as i64);
    // Each helical step once, by its ends' keys, from the lower angle to the higher.
    let mut steps: FastMap<([i64; 3], [i64; 3]), f64> = FastMap::default();
    for t in &mesh.triangles {
        let corners = t.map(|i| mesh.vertices[i as usize]);
        let [a, b, c] = corners;
        let Some(n) = (b - a).cross(c - a).try_normalize() else {
            continue;
        };
        if n.dot(d).abs() <= PARALLEL_FACET {
            continue;
        }
        for k in 0..3 {
            let (p, q) = (corners[k], corners[(k + 1) % 3]);
            let at = |v: Vec3| {
                let r = v - axis.point;
                let (x, y) = (r.dot(u), r.dot(w));
                (x.hypot(y), y.atan2(x), r.dot(d))
            };
            let ((rp, tp, zp), (rq, tq, zq)) = (at(p), at(q));
            let turn = (tq - tp + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                - std::f64::consts::PI;
            let (from, to, turn, advance) = if turn < 0.0 {
                (q, p, -turn, zp - zq)
            } else {
                (p, q, turn, zq - zp)
            };
            let steps_round =
                turn <= std::f64::consts::TAU / MIN_FACETS as f64 * (1.0 + SAME_DIRECTION);
            if (rp - rq).abs() > grid
                || rp.min(rq) * turn <= grid
                || advance.abs() <= grid
                || !steps_round
            {
                continue;
            }
            steps.insert((key(from), key(to)), advance / turn);
        }
    }
    let mut steps: Vec<(f64, [i64; 3], [i64; 3])> = steps
        .into_iter()
        .map(|((f, t), lead)| (lead, f, t))
        .collect();
    steps.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    let mut leads = Vec::new();
    let mut first = 0;
    while first < steps.len() {
        let lead = steps[first].0;
        let end = first
            + steps[first..]
                .iter()
                .take_while(|s| (s.0 - lead) * std::f64::consts::TAU <= grid)
                .count();
        let group = &steps[first..end];
        let starts: FastSet<[i64; 3]> = group.iter().map(|s| s.1).collect();
        let ends: FastSet<[i64; 3]> = group.iter().map(|s| s.2).collect();
        let strands = group
            .iter()
            .filter(|s| ends.contains(&s.1) || starts.contains(&s.2))
            .count();
        if strands >= MIN_FACETS {
            leads.push(group[group.len() / 2].0);
        }
        first = end;
    }
    leads
}

/// The circle through three points of the plane, if they are not on one line.
fn circle_through(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> Option<([f64; 2], f64)> {
    let (bx, by) = (b[0] - a[0], b[1] - a[1]);
    let (cx, cy) = (c[0] - a[0], c[1] - a[1]);
    let det = 2.0 * (bx * cy - by * cx);
    let scale = (bx * bx + by * by) * (cx * cx + cy * cy);
    if det.abs() <= PARALLEL * scale.sqrt() {
        return None;
    }
    let (b2, c2) = (bx * bx + by * by, cx * cx + cy * cy);
    let ox = (cy * b2 - by * c2) / det;
    let oy = (bx * c2 - cx * b2) / det;
    Some(([a[0] + ox, a[1] + oy], (ox * ox + oy * oy).sqrt()))
}

/// The region a convex piece sweeps by a screw motion (a turn, where its lead is 0)
/// from one angle to another (radians, at most a quarter turn apart), as the
/// separating-axis test bounds it: the sweep lies within the hull of the two poses
/// grown by the sagitta s of the farthest vertex's arc, and only across the axis
/// (each point moves on a helix about it, whose advance is linear in the angle as
/// the chord's is), so along a unit normal n the growth is s·|n × axis|, and a face
/// sliding on a plane across the axis keeps its contact exactly.
pub struct TurnSweep<'a> {
    piece: &'a ConvexPiece,
    axis: Axis,
    start: DAffine3,
    sagitta: f64,
    points: Vec<Vec3>,
    bounds: (Vec3, Vec3),
    hull: std::cell::OnceCell<ConvexPiece>,
}

impl<'a> TurnSweep<'a> {
    pub fn of(piece: &'a ConvexPiece, screw: &Screw, (from, to): (f64, f64)) -> TurnSweep<'a> {
        let (start, end) = (screw.pose(from), screw.pose(to));
        let axis = &screw.axis;
        let radius = piece
            .vertices()
            .iter()
            .map(|&v| axis.distance(v))
            .fold(0.0, f64::max);
        let points: Vec<Vec3> = piece
            .vertices()
            .iter()
            .flat_map(|&v| [start.transform_point3(v), end.transform_point3(v)])
            .collect();
        TurnSweep {
            piece,
            axis: *axis,
            start,
            sagitta: radius * (1.0 - ((to - from) / 2.0).cos()),
            bounds: super::convex::bounds(&points),
            points,
            hull: std::cell::OnceCell::new(),
        }
    }

    /// How deep the sweep may penetrate `staying`: 0 when apart; never less than
    /// the truth, and exact where deeper than `within` up to the arc's bulge.
    pub fn depth(&self, staying: &ConvexPiece, within: f64) -> f64 {
        let (lo, hi) = self.bounds;
        let (bl, bh) = staying.bounds();
        if (bl - hi).max(lo - bh).max_element() > self.sagitta + within {
            return 0.0;
        }
        let swept = self.hull.get_or_init(|| self.two_poses());
        let grow = |n: Vec3| self.sagitta * n.cross(self.axis.direction).length();
        depth_bound(swept.polytope(), staying.polytope(), PARALLEL, within, grow)
    }

    /// The hull of the piece's two poses: a flat piece turning in its own plane
    /// stays flat, its polygon's hull in that plane.
    fn two_poses(&self) -> ConvexPiece {
        ConvexPiece::hull(&self.points).unwrap_or_else(|| {
            let n = self.piece.normals().first().copied().unwrap_or(Vec3::Z);
            let n = self.start.transform_vector3(n);
            let (u, w) = basis(n);
            let flat: Vec<[f64; 2]> = self.points.iter().map(|p| [p.dot(u), p.dot(w)]).collect();
            let ring: Vec<Vec3> = super::convex::hull_2d(&flat)
                .into_iter()
                .map(|k| self.points[k])
                .collect();
            ConvexPiece::flat(&ring, n)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::block;

    /// A regular `n`-gon prism about `axis` (through `at`), radius `r`, as a mesh.
    fn prism(n: usize, r: f64, at: Vec3, axis: Vec3, phase: f64) -> TriMesh {
        let (u, w) = basis(axis);
        let mut vertices = Vec::new();
        for h in [0.0, 2.0] {
            for k in 0..n {
                let t = phase + std::f64::consts::TAU * k as f64 / n as f64;
                vertices.push(at + (u * t.cos() + w * t.sin()) * r + axis * h);
            }
        }
        let n32 = n as u32;
        let mut triangles = Vec::new();
        for k in 0..n32 {
            let j = (k + 1) % n32;
            triangles.push([k, j, n32 + j]);
            triangles.push([k, n32 + j, n32 + k]);
        }
        for k in 1..n32 - 1 {
            triangles.push([0, k + 1, k]);
            triangles.push([n32, n32 + k, n32 + k + 1]);
        }
        TriMesh {
            vertices,
            triangles,
        }
    }

    /// Prisms of 8 to 40 facets about tilted axes are found on their axis; a box and
    /// a hexagonal prism are no cylinders.
    #[test]
    fn tessellated_cylinders_give_their_axes_and_boxes_none() {
        let tolerance = Tolerance::new(1e-6, 4.0, 1.0);
        for (k, n) in [8, 13, 24, 40].into_iter().enumerate() {
            let axis = Vec3::new(0.3, -0.5 + 0.2 * k as f64, 0.8).normalize();
            let at = Vec3::new(0.1 * k as f64, 0.7, -0.2);
            let found = cylinder_axes(&prism(n, 0.9, at, axis, 0.37 * k as f64), &tolerance, at);
            assert_eq!(found.len(), 1, "{n} facets: {found:?}");
            let line = Axis {
                point: at,
                direction: axis,
            };
            assert!(found[0].coincides(&line, &tolerance), "{n}: {:?}", found[0]);
            assert!(found[0].distance(at) < 1e-9);
        }
        for n in [4, 6] {
            let found = cylinder_axes(
                &prism(n, 1.0, Vec3::ZERO, Vec3::Z, 0.1),
                &tolerance,
                Vec3::ZERO,
            );
            assert!(found.is_empty(), "{n} facets: {found:?}");
        }
    }

    /// A square thread's ridge about `axis` through `at`: `per_turn` steps a
    /// revolution over `turns`, between radii `r` (inner, outer), `height` high,
    /// rising by `pitch` a revolution. With `pitch` 0 and many `turns`, a ring of
    /// stacked bands.
    fn ridge(at: Vec3, axis: Vec3, per_turn: usize, turns: usize, pitch: f64) -> TriMesh {
        let (u, w) = basis(axis);
        let (r, height) = ([0.9, 1.3], 0.4);
        let steps = per_turn * turns;
        let mut vertices = Vec::new();
        for k in 0..=steps {
            let t = std::f64::consts::TAU * k as f64 / per_turn as f64;
            let rise = pitch * k as f64 / per_turn as f64;
            for (radius, up) in [(r[0], 0.0), (r[1], 0.0), (r[1], height), (r[0], height)] {
                vertices.push(at + (u * t.cos() + w * t.sin()) * radius + axis * (rise + up));
            }
        }
        let mut triangles = Vec::new();
        for k in 0..steps as u32 {
            let (a, b) = (4 * k, 4 * k + 4);
            for side in 0..4 {
                let (p, q) = (side, (side + 1) % 4);
                triangles.push([a + p, b + p, b + q]);
                triangles.push([a + p, b + q, a + q]);
            }
        }
        let last = 4 * steps as u32;
        triangles.extend([
            [0, 2, 1],
            [0, 3, 2],
            [last, last + 1, last + 2],
            [last, last + 2, last + 3],
        ]);
        TriMesh {
            vertices,
            triangles,
        }
    }

    /// A tessellated thread gives its lead (its hand kept, whichever way the axis
    /// points) about tilted axes at every scale; a cylinder whose quads' diagonals
    /// climb from band to band, and a thread of 6 steps a revolution (chords, not a
    /// helix), give none.
    #[test]
    fn threads_give_their_lead_and_cylinders_none() {
        for (k, scale) in [1e-6, 1.0, 1e6].into_iter().enumerate() {
            let tolerance = Tolerance::new(1e-6, 4.0 * scale, 1.0);
            let direction = Vec3::new(0.3, -0.5 + 0.3 * k as f64, 0.8).normalize();
            let at = Vec3::new(0.1 * k as f64, 0.7, -0.2) * scale;
            for (hand, pitch) in [(1.0, 0.5), (-1.0, 0.7)] {
                let mesh = ridge(at / scale, direction, 24, 2, hand * pitch);
                let mesh = TriMesh {
                    vertices: mesh.vertices.iter().map(|&v| v * scale).collect(),
                    triangles: mesh.triangles,
                };
                for sense in [1.0, -1.0] {
                    let axis = Axis {
                        point: at,
                        direction: direction * sense,
                    };
                    let leads = thread_leads(&mesh, &axis, &tolerance);
                    let lead = hand * pitch * scale / std::f64::consts::TAU;
                    assert_eq!(leads.len(), 1, "{scale} {pitch}: {leads:?}");
                    assert!((leads[0] - lead).abs() <= 1e-9 * scale, "{leads:?} {lead}");
                }
            }
        }
        let tolerance = Tolerance::new(1e-6, 4.0, 1.0);
        let axis = Axis {
            point: Vec3::ZERO,
            direction: Vec3::Z,
        };
        // Bands 0.4 high stacked 0.4 apart: their diagonals form climbing strands.
        let bands = ridge(Vec3::ZERO, Vec3::Z, 24, 1, 0.0);
        let mut stacked = TriMesh {
            vertices: Vec::new(),
            triangles: Vec::new(),
        };
        for level in 0..10 {
            let base = stacked.vertices.len() as u32;
            let up = Vec3::Z * (0.4 * level as f64);
            stacked
                .vertices
                .extend(bands.vertices.iter().map(|&v| v + up));
            stacked
                .triangles
                .extend(bands.triangles.iter().map(|t| t.map(|i| i + base)));
        }
        assert!(thread_leads(&stacked, &axis, &tolerance).is_empty());
        assert!(thread_leads(&ridge(Vec3::ZERO, Vec3::Z, 6, 3, 0.5), &axis, &tolerance).is_empty());
    }

    /// A cube turning about an axis through its centre: its sweep into a slab
    /// below it, which it rests on, is contact at every step (the growth is across
    /// the axis only), and into a block beside it, as deep as a corner reaches.
    #[test]
    fn a_turning_face_keeps_its_contact_and_a_corner_reaches_as_far_as_it_turns() {
        let cube = block(Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, 1.0, 2.0));
        let axis = Axis {
            point: Vec3::ZERO,
            direction: Vec3::Z,
        };
        let slab = block(Vec3::new(-3.0, -3.0, -1.0), Vec3::new(3.0, 3.0, 0.0));
        for k in 1..=6 {
            let to = 0.25 * k as f64;
            assert!(
                TurnSweep::of(&cube, &axis.plain(), (to - 0.25, to)).depth(&slab, 1e-9) <= 1e-9
            );
        }
        // A wall at x = 1.2: the corner at radius √2 reaches x = √2 at 45°.
        let wall = block(Vec3::new(1.2, -3.0, 0.5), Vec3::new(2.0, 3.0, 1.5));
        let depth =
            |from: f64, to: f64| TurnSweep::of(&cube, &axis.plain(), (from, to)).depth(&wall, 1e-9);
        assert_eq!(depth(0.0, 0.1), 0.0);
        let deepest = depth(0.7, 0.9);
        let truth = 2f64.sqrt() - 1.2;
        assert!(deepest >= truth && deepest < truth + 0.01, "{deepest}");
    }
}
