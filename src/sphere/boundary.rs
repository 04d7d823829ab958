//! Where each distinct circle bounds a union of cones: closed sets of angles on a
//! circle, and the union boundary built from them.

use super::predicates::distinct_circles;
use crate::geom::{basis, Cone, Vec3};
use crate::model::Tolerance;
use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::partitioning::{Bvh, BvhBuildStrategy, BvhNode};
use rayon::prelude::*;
use std::collections::HashMap;
use std::f64::consts::PI;

/// The union boundaries on each distinct circle of the cones' facets.
#[derive(Debug, Default)]
pub(super) struct Boundaries {
    pub(super) circles: Vec<Vec3>,
    /// Per circle, a box about each of its boundary arcs: one box per circle would
    /// span a circle's arcs of opposite cones (a pair's two orders), on opposite
    /// sides of the sphere, and meet every other box.
    pub(super) boxes: Vec<Vec<[Vec3; 2]>>,
    /// Per circle, the frame its angles are measured in.
    pub(super) frames: Vec<(Vec3, Vec3)>,
    /// Per circle, where it bounds the union of some cone with a facet on it.
    pub(super) arcs: Vec<Arcs>,
    /// Per circle, the cones with a facet on it, and what of each one's closure on
    /// it no other cone of its union covers: where the boundaries of more cones
    /// start from.
    members: Vec<Vec<u32>>,
    residues: Vec<Vec<Arcs>>,
    cone_count: usize,
}

impl Boundaries {
    /// The boundaries of `cones`, starting from those of `earlier` where it holds
    /// the boundaries of a prefix of them (with the same unions): a cone's residue
    /// there loses only what the cones after the prefix cover. Circles are found in
    /// the cones' order, so the prefix's circles and members come first.
    pub(super) fn of(
        cones: &[&Cone],
        union: &[u32],
        tol: &Tolerance,
        earlier: Option<&Boundaries>,
    ) -> Boundaries {
        let angle_tol = tol.angle();
        let (circles, members) = distinct_circles(cones, angle_tol);
        let frames: Vec<(Vec3, Vec3)> = circles.iter().map(|n| basis(*n)).collect();
        let regions: Vec<[Vec3; 2]> = cones.iter().map(|c| c.region_bounds(angle_tol)).collect();
        let earlier = earlier.filter(|e| e.cone_count <= cones.len());
        let unions = Unions::of(union, &regions, tol, earlier.map_or(0, |e| e.cone_count));
        let (arcs, residues): (Vec<Arcs>, Vec<Vec<Arcs>>) = (0..circles.len())
            .into_par_iter()
            .map_init(Coverers::default, |coverers, c| {
                let start = earlier
                    .filter(|e| c < e.circles.len() && e.circles[c] == circles[c])
                    .map(|e| Start {
                        members: &e.members[c],
                        residues: &e.residues[c],
                        first_new: e.cone_count as u32,
                    });
                let circle = Circle {
                    members: &members[c],
                    frame: frames[c],
                };
                union_boundary(cones, &unions, &regions, circle, start, coverers, tol)
            })
            .unzip();
        let boxes = arcs
            .iter()
            .zip(&frames)
            .map(|(a, &frame)| a.boxes(frame).collect())
            .collect();
        Boundaries {
            circles,
            boxes,
            frames,
            arcs,
            members,
            residues,
            cone_count: cones.len(),
        }
    }

    /// Whether circle `c` is one of `earlier`'s with the same boundary arcs: its
    /// crossings with another such circle are those `earlier` found.
    pub(super) fn kept_from(&self, earlier: &Boundaries, c: usize) -> bool {
        c < earlier.circles.len()
            && earlier.circles[c] == self.circles[c]
            && earlier.arcs[c].0 == self.arcs[c].0
    }

    pub(super) fn on_arc(&self, c: usize, p: Vec3) -> bool {
        let (u, w) = self.frames[c];
        self.arcs[c].contains(p.dot(w).atan2(p.dot(u)))
    }
}

/// A closed subset of a circle, as sorted disjoint angle intervals within [−π, π].
#[derive(Clone, Debug, Default)]
pub(super) struct Arcs(Vec<(f64, f64)>);

impl Arcs {
    fn full() -> Arcs {
        Arcs(vec![(-PI, PI)])
    }

    /// The closure of the angles θ with `a cos θ + b sin θ > level`, where |level| is
    /// small: one interval around the direction (a, b), or everything or nothing.
    fn where_above(a: f64, b: f64, level: f64) -> Arcs {
        let r = a.hypot(b);
        if r <= level.abs() {
            return if level < 0.0 {
                Arcs::full()
            } else {
                Arcs::default()
            };
        }
        let (phi, alpha) = (b.atan2(a), (level / r).clamp(-1.0, 1.0).acos());
        Arcs::wrapped(phi - alpha, phi + alpha)
    }

    /// Where the circle with frame (`u`, `w`) is above `level` for every normal of
    /// `cone`: its closure there for a small negative level, its interior for a
    /// positive one. A normal above both `level` and 0 by `room` at both ends of
    /// every interval found so far, each shorter than π, leaves them as they are:
    /// such an interval lies in the half-circle where the normal is positive, and
    /// the normal is least at one of its ends. That takes two products where the
    /// intersection takes angles, and most facets of a many-sided (curved) cone are
    /// far from a given circle. The normals are taken in a golden-ratio stride, not
    /// in their order: a curved cone's come around it in order, and would cut a
    /// facet's arc a little more at every step towards it.
    fn in_cone(cone: &Cone, (u, w): (Vec3, Vec3), level: f64, room: f64) -> Arcs {
        let at = |a: f64| Arcs::point((u, w), a);
        let above = level.max(0.0) + room;
        let normals = cone.normals();
        let n = normals.len();
        let gcd = |mut a: usize, mut b: usize| {
            while b != 0 {
                (a, b) = (b, a % b);
            }
            a
        };
        let stride = (n * 618 / 1000..n).find(|&s| gcd(s, n) == 1).unwrap_or(1);
        let mut arcs = Arcs::full();
        // The ends of every interval, while all are shorter than π: found after a
        // cut only while the normals left outnumber them (an end costs about what
        // a cut does).
        let mut ends: Option<Vec<Vec3>> = None;
        for (i, m) in (0..n).map(|i| (i, &normals[i * stride % n])) {
            if ends.is_none()
                && n - i > 2 * arcs.0.len()
                && arcs.0.iter().all(|(a0, a1)| a1 - a0 < 3.0)
            {
                ends = Some(
                    arcs.0
                        .iter()
                        .flat_map(|&(a0, a1)| [at(a0), at(a1)])
                        .collect(),
                );
            }
            if ends
                .as_ref()
                .is_some_and(|e| e.iter().all(|p| m.dot(*p) > above))
            {
                continue;
            }
            arcs = arcs.intersect(&Arcs::where_above(m.dot(u), m.dot(w), level));
            ends = None;
        }
        arcs
    }

    /// The point at angle `a` on the circle with frame (`u`, `w`).
    fn point((u, w): (Vec3, Vec3), a: f64) -> Vec3 {
        let (sin, cos) = a.sin_cos();
        u * cos + w * sin
    }

    /// The interval [lo, hi] (length at most 2π) folded into [−π, π].
    fn wrapped(lo: f64, hi: f64) -> Arcs {
        if hi - lo >= 2.0 * PI {
            return Arcs::full();
        }
        let shift = (lo + PI).div_euclid(2.0 * PI) * 2.0 * PI;
        let (lo, hi) = (lo - shift, hi - shift);
        if hi <= PI {
            Arcs(vec![(lo, hi)])
        } else {
            Arcs(vec![(-PI, hi - 2.0 * PI), (lo, PI)])
        }
    }

    fn intersect(&self, other: &Arcs) -> Arcs {
        let mut out = Vec::new();
        for &(a0, a1) in &self.0 {
            for &(b0, b1) in &other.0 {
                let (lo, hi) = (a0.max(b0), a1.min(b1));
                if lo <= hi {
                    out.push((lo, hi));
                }
            }
        }
        out.sort_by(|x, y| x.0.total_cmp(&y.0));
        Arcs(out)
    }

    /// Removes the open set `other` (given by its closure's intervals, ends excluded).
    /// Most mates tried on an arc miss it: they leave it as it is, with no copy.
    fn remove_open(mut self, other: &Arcs) -> Arcs {
        for &(o0, o1) in &other.0 {
            // ±π are one point: an end there is where the interval wraps, not an end.
            let o0 = if o0 <= -PI { f64::NEG_INFINITY } else { o0 };
            let o1 = if o1 >= PI { f64::INFINITY } else { o1 };
            let apart = |&(a0, a1): &(f64, f64)| o1 <= a0 || o0 >= a1;
            if self.0.iter().all(apart) {
                continue;
            }
            let mut pieces = Vec::with_capacity(self.0.len() + 1);
            for &(a0, a1) in &self.0 {
                if apart(&(a0, a1)) {
                    pieces.push((a0, a1));
                    continue;
                }
                // The ends o0, o1 are not in the open set: they stay.
                if a0 <= o0 {
                    pieces.push((a0, o0));
                }
                if o1 <= a1 {
                    pieces.push((o1, a1));
                }
            }
            self.0 = pieces;
        }
        self
    }

    fn union(mut self, other: Arcs) -> Arcs {
        self.0.extend(other.0);
        self.0.sort_by(|x, y| x.0.total_cmp(&y.0));
        let mut out: Vec<(f64, f64)> = Vec::new();
        for (lo, hi) in self.0 {
            match out.last_mut() {
                Some(last) if lo <= last.1 => last.1 = last.1.max(hi),
                _ => out.push((lo, hi)),
            }
        }
        Arcs(out)
    }

    /// The ends of the intervals longer than `min_len`, one interval that wraps
    /// around ±π counted once; a whole circle's one end is angle 0.
    pub(super) fn ends(&self, min_len: f64) -> Vec<f64> {
        let mut spans = self.0.clone();
        if spans.len() > 1 && spans[0].0 <= -PI && spans[spans.len() - 1].1 >= PI {
            let first = spans.remove(0);
            let last = spans.last_mut().expect("more than one interval");
            last.1 = first.1 + 2.0 * PI;
        }
        spans
            .iter()
            .filter(|(lo, hi)| hi - lo > min_len)
            .flat_map(|&(lo, hi)| {
                if hi - lo >= 2.0 * PI {
                    vec![0.0]
                } else {
                    vec![lo, hi]
                }
            })
            .collect()
    }

    /// A box about each interval on the circle with frame (`u`, `w`): its ends and
    /// the extremes of each coordinate within it.
    fn boxes(&self, (u, w): (Vec3, Vec3)) -> impl Iterator<Item = [Vec3; 2]> + '_ {
        let at = move |a: f64| Arcs::point((u, w), a);
        self.0.iter().map(move |&(a0, a1)| {
            let (mut lo, mut hi) = (at(a0).min(at(a1)), at(a0).max(at(a1)));
            // Coordinate i is |(u_i, w_i)| cos(θ − φ_i): extreme at φ_i and φ_i + π.
            for i in 0..3 {
                let phi = w[i].atan2(u[i]);
                for extreme in [phi, phi + PI, phi - PI, phi - 2.0 * PI] {
                    if (a0..=a1).contains(&extreme) {
                        lo = lo.min(at(extreme));
                        hi = hi.max(at(extreme));
                    }
                }
            }
            [lo, hi]
        })
    }

    /// A box holding all the arcs (empty, lo > hi, for none).
    fn bounds(&self, frame: (Vec3, Vec3)) -> [Vec3; 2] {
        let empty = [Vec3::splat(f64::INFINITY), Vec3::splat(f64::NEG_INFINITY)];
        self.boxes(frame)
            .fold(empty, |[lo, hi], [l, h]| [lo.min(l), hi.max(h)])
    }

    fn contains(&self, theta: f64) -> bool {
        let k = self.0.partition_point(|x| x.0 <= theta);
        (k > 0 && theta <= self.0[k - 1].1)
            || (theta >= PI && self.0.first().is_some_and(|x| x.0 <= -PI))
    }
}

/// The cones of each union, indexed by their region boxes (grown by the box margin),
/// so that a cone's mates are found by the boxes they meet, not by a scan: deep
/// overlaps accepted as contact give thousands of cones to one part pair. The cones
/// from `first_new` on (those after an earlier arrangement's) are indexed apart too:
/// a residue that arrangement found loses only what they cover, and a round adds a
/// few cones to unions of thousands.
struct Unions<'a> {
    union: &'a [u32],
    /// Per union, the tree over its cones' boxes, and the cones by leaf.
    trees: HashMap<u32, (Bvh, Vec<u32>)>,
    /// The same over the cones from `first_new` on.
    newer: HashMap<u32, (Bvh, Vec<u32>)>,
}

impl<'a> Unions<'a> {
    fn of(
        union: &'a [u32],
        regions: &[[Vec3; 2]],
        tol: &Tolerance,
        first_new: usize,
    ) -> Unions<'a> {
        let margin = Vec3::splat(tol.box_margin());
        let trees = |from: usize| {
            let mut members: HashMap<u32, Vec<u32>> = HashMap::new();
            for (k, &g) in union.iter().enumerate().skip(from) {
                members.entry(g).or_default().push(k as u32);
            }
            members
                .into_iter()
                .map(|(g, ks)| {
                    // Leaves numbered from 0: parry's small trees assume it.
                    let boxes: Vec<Aabb> = ks
                        .iter()
                        .map(|&k| {
                            let [lo, hi] = regions[k as usize];
                            Aabb::new(lo - margin, hi + margin)
                        })
                        .collect();
                    (g, (Bvh::from_leaves(BvhBuildStrategy::Binned, &boxes), ks))
                })
                .collect()
        };
        Unions {
            union,
            trees: trees(0),
            newer: if first_new > 0 {
                trees(first_new)
            } else {
                HashMap::new()
            },
        }
    }

    /// The other cones of `k`'s union (only the new ones, for `newer`) whose boxes
    /// meet `near` (a box about `k`'s arcs), found as they are needed: most arcs are
    /// covered by the first few.
    fn mates(&self, k: u32, near: [Vec3; 2], newer: bool) -> impl Iterator<Item = u32> + '_ {
        let query = BvhNode::leaf(Aabb::new(near[0], near[1]), 0);
        let trees = if newer { &self.newer } else { &self.trees };
        trees
            .get(&self.union[k as usize])
            .into_iter()
            .flat_map(move |(tree, cones)| {
                tree.leaves(move |node| node.intersects(&query))
                    .map(|leaf| cones[leaf as usize])
            })
            .filter(move |&o| o != k)
    }
}

/// Per union, the cones that last covered a member's whole arc, most recent first,
/// tried before the union's tree: where deep overlaps accepted as contact make a
/// union cover nearly the whole sphere, a few large cones cover most arcs of
/// neighbouring circles. Removing open sets in any order leaves the same arcs, so
/// the order they are tried in changes nothing but the time.
#[derive(Default)]
struct Coverers(HashMap<u32, Vec<u32>>);

impl Coverers {
    const KEPT: usize = 8;
}

/// A circle of the arrangement: the cones with a facet on it, and its frame.
struct Circle<'a> {
    members: &'a [u32],
    frame: (Vec3, Vec3),
}

/// What an earlier arrangement of the first `first_new` cones found on a circle:
/// its members then, and their residues.
struct Start<'a> {
    members: &'a [u32],
    residues: &'a [Arcs],
    first_new: u32,
}

/// The part of `circle` on the boundary of the union of some cone with a facet on
/// it (in that cone's closure, and in no other cone of its union), and each
/// member's residue: its closure on the circle less the interiors of its union's
/// other cones. A member `start` knows loses only what the newer cones cover.
fn union_boundary(
    cones: &[&Cone],
    unions: &Unions,
    regions: &[[Vec3; 2]],
    circle: Circle,
    start: Option<Start>,
    coverers: &mut Coverers,
    tol: &Tolerance,
) -> (Arcs, Vec<Arcs>) {
    let angle_tol = tol.angle();
    let (u, w) = circle.frame;
    let on_circle = |cone: &Cone, level: f64| Arcs::in_cone(cone, (u, w), level, angle_tol);
    // Interiors on this circle, shared by the members of one union.
    let mut interiors: HashMap<u32, Arcs> = HashMap::new();
    let mut total = Arcs::default();
    let mut residues = Vec::with_capacity(circle.members.len());
    let normal = u.cross(w);
    let margin = Vec3::splat(tol.box_margin());
    for (i, &k) in circle.members.iter().enumerate() {
        let known = start
            .as_ref()
            .filter(|s| s.members.get(i) == Some(&k))
            .map(|s| (s.residues[i].clone(), s.first_new));
        let (mut arc, first_mate) =
            known.unwrap_or_else(|| (on_circle(cones[k as usize], -angle_tol), 0));
        // Removes what mate `o` covers, if its region box reaches the circle's plane.
        let mut remove = |o: u32, arc: &mut Arcs| {
            if o == k || o < first_mate {
                return;
            }
            let [a, b] = regions[o as usize];
            let (a, b) = (a - margin, b + margin);
            let reach = ((b - a) / 2.0).dot(normal.abs());
            if normal.dot((a + b) / 2.0).abs() > reach {
                return;
            }
            let inside = interiors
                .entry(o)
                .or_insert_with(|| on_circle(cones[o as usize], angle_tol));
            *arc = std::mem::take(arc).remove_open(inside);
        };
        if !arc.0.is_empty() {
            let recent = coverers.0.entry(unions.union[k as usize]).or_default();
            if let Some(j) = recent.iter().position(|&o| {
                remove(o, &mut arc);
                arc.0.is_empty()
            }) {
                recent[..=j].rotate_right(1);
            } else {
                // Mates whose region box meets this one's arcs.
                for o in unions.mates(k, arc.bounds((u, w)), first_mate > 0) {
                    if recent.contains(&o) {
                        continue;
                    }
                    remove(o, &mut arc);
                    if arc.0.is_empty() {
                        recent.insert(0, o);
                        recent.truncate(Coverers::KEPT);
                        break;
                    }
                }
            }
        }
        total = total.union(arc.clone());
        residues.push(arc);
    }
    (total, residues)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::{ring_cones, ring_of_normals, uniform, unit_vector};

    /// Boundaries built on those of a prefix of the cones (an earlier round's) are
    /// the boundaries built from scratch: a residue loses only what the newer cones
    /// cover, and removing open sets from a closed one in any order leaves the same.
    #[test]
    fn boundaries_grown_from_a_prefix_are_those_from_scratch() {
        let tol = Tolerance::new(1e-6, 1.0, 1.0);
        let mut rnd = uniform(0x2545_f491_4f6c_dd1d);
        let cones = ring_cones(&mut rnd, 150, (1.25, 0.25), (3, 3));
        let union: Vec<u32> = (0..cones.len() as u32).map(|k| k % 3).collect();
        let all: Vec<&Cone> = cones.iter().collect();
        let scratch = Boundaries::of(&all, &union, &tol, None);
        let prefix = Boundaries::of(&all[..90], &union[..90], &tol, None);
        let grown = Boundaries::of(&all, &union, &tol, Some(&prefix));
        assert_eq!(scratch.circles, grown.circles);
        for (a, b) in scratch.arcs.iter().zip(&grown.arcs) {
            assert_eq!(a.0, b.0);
        }
        // And they are what every other cone of a union removes, tried in order with
        // no boxes and no coverers first.
        let angle = tol.angle();
        for (c, arcs) in scratch.arcs.iter().enumerate() {
            let (u, w) = scratch.frames[c];
            let on_circle = |k: u32, level: f64| {
                all[k as usize]
                    .normals()
                    .iter()
                    .fold(Arcs::full(), |acc, m| {
                        acc.intersect(&Arcs::where_above(m.dot(u), m.dot(w), level))
                    })
            };
            let brute = scratch.members[c]
                .iter()
                .fold(Arcs::default(), |total, &k| {
                    let mates = (0..all.len() as u32)
                        .filter(|&o| o != k && union[o as usize] == union[k as usize]);
                    total.union(mates.fold(on_circle(k, -angle), |arc, o| {
                        arc.remove_open(&on_circle(o, angle))
                    }))
                });
            assert_eq!(arcs.0, brute.0, "circle {c}");
        }
        // Unions overlap: some arcs are cut by others, some wholly covered.
        let kept = scratch.arcs.iter().filter(|a| !a.0.is_empty()).count();
        assert!(
            kept > 100 && kept < scratch.circles.len(),
            "{kept} of {}",
            scratch.circles.len()
        );
    }

    #[test]
    fn an_interval_across_pi_wraps_into_two() {
        let a = Arcs::wrapped(3.0, 3.5);
        assert_eq!(a.0.len(), 2);
        assert!(a.contains(3.2) && a.contains(PI) && a.contains(-PI));
        assert!(a.contains(3.5 - 2.0 * PI) && !a.contains(0.0) && !a.contains(2.9));
        // Its two pieces are one interval: two ends, not four.
        assert_eq!(a.ends(0.0).len(), 2);
        assert!(Arcs::wrapped(-1.0, 2.0 * PI).ends(0.0) == vec![0.0]);
    }

    #[test]
    fn removing_an_open_set_keeps_its_ends() {
        let a = Arcs::wrapped(-1.0, 1.0).remove_open(&Arcs::wrapped(-0.5, 0.5));
        assert!(a.contains(-0.5) && a.contains(0.5) && !a.contains(0.0));
        // An open set across ±π takes the wrap point with it, but not its own ends.
        let b = Arcs::full().remove_open(&Arcs::wrapped(3.0, 3.5));
        assert!(!b.contains(PI) && !b.contains(-PI) && b.contains(3.0) && b.contains(0.0));
        assert!(b.contains(3.5 - 2.0 * PI));
    }

    #[test]
    fn arc_boxes_hold_their_arcs_tightly() {
        let frame = (Vec3::X, Vec3::Y);
        let a = Arcs::wrapped(-0.3, 2.0);
        let [lo, hi] = a.bounds(frame);
        for k in 0..=100 {
            let t = -0.3 + 2.3 * k as f64 / 100.0;
            let p = Vec3::new(t.cos(), t.sin(), 0.0);
            assert!(
                p.cmpge(lo - 1e-12).all() && p.cmple(hi + 1e-12).all(),
                "{t}"
            );
        }
        // The arc passes θ = 0 and π/2, the extremes of x and y, and ends at 2.0.
        assert!((hi.x - 1.0).abs() < 1e-12 && (hi.y - 1.0).abs() < 1e-12);
        assert!((lo.x - 2f64.cos()).abs() < 1e-12 && (lo.y - (-0.3f64).sin()).abs() < 1e-12);
        // Across ±π: the box of both pieces, through θ = π.
        let [lo, _] = Arcs::wrapped(3.0, 3.5).bounds(frame);
        assert!((lo.x + 1.0).abs() < 1e-12);
        let [lo, hi] = Arcs::default().bounds(frame);
        assert!(lo.x > hi.x, "no arcs, an empty box");
        // A box per interval: the two pieces across ±π, each tight about its own.
        let pieces: Vec<[Vec3; 2]> = Arcs::wrapped(3.0, 3.5).boxes(frame).collect();
        assert_eq!(pieces.len(), 2);
        assert!(pieces
            .iter()
            .all(|[lo, hi]| (lo.x + 1.0).abs() < 1e-12 && hi.x < -0.9));
        assert!(pieces[0][1].y < 1e-12 && pieces[1][0].y > -1e-12);
    }

    /// A many-sided cone (a curved part's) on circles through it, near it and far
    /// from it: the intervals are those of intersecting every facet's half-circle.
    #[test]
    fn a_cone_on_a_circle_is_every_facets_half_circle() {
        let mut rnd = uniform(0x853c_49e6_748f_ea9b);
        let angle = 1e-6;
        let mut cut = 0;
        for _ in 0..60 {
            let axis = unit_vector(&mut rnd);
            let tilt = 0.1 + 1.4 * rnd();
            let sides = 3 + (rnd() * 300.0) as usize;
            let normals = ring_of_normals(&mut rnd, axis, tilt, sides, 0.3);
            let cone = Cone::from_normals(normals.clone());
            let circles = normals
                .iter()
                .copied()
                .chain((0..20).map(|_| unit_vector(&mut rnd)));
            for c in circles {
                let frame = basis(c);
                for level in [-angle, angle] {
                    let every = cone.normals().iter().fold(Arcs::full(), |acc, m| {
                        acc.intersect(&Arcs::where_above(m.dot(frame.0), m.dot(frame.1), level))
                    });
                    let arcs = Arcs::in_cone(&cone, frame, level, angle);
                    assert_eq!(arcs.0, every.0, "{sides} sides, level {level}");
                    cut += usize::from(!every.0.is_empty() && every.0 != Arcs::full().0);
                }
            }
        }
        assert!(cut > 1000, "{cut} circles cut by the cones");
    }

    #[test]
    fn half_planes_on_a_circle() {
        // cos θ > 0: the closed half circle about θ = 0; a level beyond the radius
        // gives all or nothing.
        let a = Arcs::where_above(1.0, 0.0, 0.0);
        assert!(a.contains(0.0) && a.contains(PI / 2.0) && !a.contains(PI));
        assert!(Arcs::where_above(0.0, 0.0, -1e-9).contains(PI));
        assert!(Arcs::where_above(0.0, 0.0, 1e-9).0.is_empty());
        let both = Arcs::wrapped(-0.2, 0.2).union(Arcs::wrapped(0.1, 0.4));
        assert_eq!(both.0, vec![(-0.2, 0.4)]);
        assert_eq!(both.intersect(&Arcs::wrapped(0.3, 1.0)).0, vec![(0.3, 0.4)]);
    }
}
