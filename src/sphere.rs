//! The arrangement on the sphere of directions of the boundaries of open convex cones.
//!
//! Each cone facet lies on a great circle (its unit normal); facets of different cones
//! on the same circle (within the angle tolerance) share it. A vertex is a point where
//! arcs of two circles meet, an edge the part of a circle between consecutive vertices
//! that some cone's facet covers. Faces are counted with Euler's formula on the
//! sphere, V − E + F = 1 + C, and reached from the edges beside them.
//!
//! The arrangement knows nothing about parts: it sees cones and which of them form one
//! union, as CGAL's arrangements see curves.

use crate::geom::tolerance::{PARALLEL, UNIT_ROUNDING};
use crate::geom::{Cone, Tolerance, Vec3};
use rayon::prelude::*;
use std::collections::HashMap;
use std::f64::consts::PI;

/// A point where arcs of at least two circles meet.
#[derive(Clone, Debug)]
pub struct Vertex {
    pub direction: Vec3,
    pub circles: Vec<u32>,
}

/// A piece of a great circle between two consecutive vertices (equal for a loop).
#[derive(Clone, Debug)]
pub struct Edge {
    pub circle: u32,
    pub ends: [u32; 2],
    /// The point of the edge halfway between its ends.
    pub midpoint: Vec3,
    /// The angle the edge spans.
    pub length: f64,
}

#[derive(Clone, Debug, Default)]
pub struct Arrangement {
    /// Unit normals of the distinct great circles of the cones' facets.
    pub circles: Vec<Vec3>,
    pub vertices: Vec<Vertex>,
    pub edges: Vec<Edge>,
    /// Connected components of the graph of vertices and edges.
    pub components: usize,
    /// Restricted to one great circle (S¹): cells are vertices and arcs only, and the
    /// edges lie on that circle rather than on a facet circle ([`DIRECTION_CIRCLE`]).
    pub one_dimensional: bool,
}

/// The circle of the edges of a one-dimensional arrangement: the direction circle.
pub const DIRECTION_CIRCLE: u32 = u32::MAX;

/// A space of translation directions and the arrangement of cone boundaries in it: the
/// sphere S² for solids, one great circle S¹ of it for planar assemblies. Cells, their
/// DBGs and all planning above them are the same code for both, as parry shares its
/// queries between dimensions.
pub trait DirectionSpace: Sync {
    /// The arrangement of the boundaries of unions of cones: `union[k]` names the union
    /// cone `k` belongs to, and only the boundary of each union counts (an arc of one
    /// cone inside another of its union separates nothing).
    fn arrange(&self, cones: &[&Cone], union: &[u32], tol: &Tolerance) -> Arrangement;
}

/// All directions of space.
pub struct Sphere;

/// The directions in the plane with this unit normal.
pub struct Circle(pub Vec3);

impl Arrangement {
    /// Faces, from Euler's formula on the sphere.
    pub fn face_count(&self) -> usize {
        if self.one_dimensional {
            0
        } else if self.vertices.is_empty() {
            1
        } else {
            1 + self.components + self.edges.len() - self.vertices.len()
        }
    }
}

impl DirectionSpace for Sphere {
    /// Vertices where union boundaries on two circles meet; edges the boundary arcs
    /// between consecutive vertices on a circle, in order along it.
    fn arrange(&self, cones: &[&Cone], union: &[u32], tol: &Tolerance) -> Arrangement {
        let angle_tol = tol.angle();
        let b = Boundaries::of(cones, union, tol);
        let (circles, frames, arcs) = (&b.circles, &b.frames, &b.arcs);
        let on_arc = |c: usize, p: Vec3| b.on_arc(c, p);
        // Arcs meet only where their boxes overlap: pair circles by sweep and prune.
        let margin = Vec3::splat(tol.box_margin());
        let boxes: Vec<[Vec3; 2]> = b
            .bounds
            .iter()
            .map(|[lo, hi]| [*lo - margin, *hi + margin])
            .collect();
        let mut by_x: Vec<usize> = (0..circles.len()).collect();
        by_x.sort_by(|&a, &b| boxes[a][0].x.total_cmp(&boxes[b][0].x));
        let raw: Vec<(Vec3, u32, u32)> = (0..by_x.len())
            .into_par_iter()
            .flat_map_iter(|i| {
                let (on_arc, circles, boxes, by_x) = (&on_arc, &circles, &boxes, &by_x);
                let a = by_x[i];
                by_x[i + 1..]
                    .iter()
                    .take_while(move |&&b| boxes[b][0].x <= boxes[a][1].x)
                    .filter(move |&&b| {
                        let ([la, ha], [lb, hb]) = (boxes[a], boxes[b]);
                        la.y <= hb.y && lb.y <= ha.y && la.z <= hb.z && lb.z <= ha.z
                    })
                    .flat_map(move |&b| {
                        let x = circles[a].cross(circles[b]);
                        let len = x.length();
                        let points = if len > angle_tol {
                            vec![x / len, -x / len]
                        } else {
                            Vec::new()
                        };
                        let inside = move |p: &Vec3| {
                            [a, b]
                                .iter()
                                .all(|&c| p.cmpge(boxes[c][0]).all() && p.cmple(boxes[c][1]).all())
                        };
                        points
                            .into_iter()
                            .filter(move |p| inside(p) && on_arc(a, *p) && on_arc(b, *p))
                            .map(move |p| (p, a.min(b) as u32, a.max(b) as u32))
                    })
            })
            .collect();
        let mut vertices = merge_vertices(&raw, angle_tol);

        let mut on_circle: Vec<Vec<u32>> = vec![Vec::new(); circles.len()];
        for (i, v) in vertices.iter().enumerate() {
            for &c in &v.circles {
                on_circle[c as usize].push(i as u32);
            }
        }
        let mut edges = Vec::new();
        for c in 0..circles.len() {
            let (u, w) = frames[c];
            let at = |a: f64| u * a.cos() + w * a.sin();
            let mut around: Vec<(f64, u32)> = on_circle[c]
                .iter()
                .map(|&i| {
                    let d = vertices[i as usize].direction;
                    (d.dot(w).atan2(d.dot(u)), i)
                })
                .collect();
            if around.is_empty() {
                // No other boundary meets this circle's arcs: a half-space's boundary
                // (the whole circle, given one vertex), or arcs whose ends no crossing
                // marks (they end within the tolerance of another circle), whose ends
                // become vertices of this circle alone. (Slivers a few tolerances
                // wide, where a cone's closure meets the interior of another of its
                // union, are no arcs.)
                for a in arcs[c].ends(tol.sliver()) {
                    let d = at(a);
                    vertices.push(Vertex {
                        direction: d,
                        circles: vec![c as u32],
                    });
                    around.push((d.dot(w).atan2(d.dot(u)), vertices.len() as u32 - 1));
                }
                if around.is_empty() {
                    continue;
                }
            }
            around.sort_by(|a, b| a.0.total_cmp(&b.0));
            for k in 0..around.len() {
                let (a0, v0) = around[k];
                let (mut a1, v1) = around[(k + 1) % around.len()];
                if k + 1 == around.len() {
                    a1 += std::f64::consts::TAU;
                }
                let mid = at((a0 + a1) / 2.0);
                if on_arc(c, mid) {
                    edges.push(Edge {
                        circle: c as u32,
                        ends: [v0, v1],
                        midpoint: mid,
                        length: a1 - a0,
                    });
                }
            }
        }
        let components = count_components(vertices.len(), &edges);
        Arrangement {
            circles: b.circles,
            vertices,
            edges,
            components,
            one_dimensional: false,
        }
    }
}

/// The union boundaries on each distinct circle of the cones' facets.
struct Boundaries {
    circles: Vec<Vec3>,
    /// Per circle, a box holding its facets' arcs.
    bounds: Vec<[Vec3; 2]>,
    /// Per circle, the frame its angles are measured in.
    frames: Vec<(Vec3, Vec3)>,
    /// Per circle, where it bounds the union of some cone with a facet on it.
    arcs: Vec<Arcs>,
}

impl Boundaries {
    fn of(cones: &[&Cone], union: &[u32], tol: &Tolerance) -> Boundaries {
        let angle_tol = tol.angle();
        let (circles, members, bounds) = distinct_circles(cones, angle_tol);
        let frames: Vec<(Vec3, Vec3)> = circles.iter().map(|n| basis(*n)).collect();
        let mut by_union: HashMap<u32, Vec<u32>> = HashMap::new();
        for (k, &g) in union.iter().enumerate() {
            by_union.entry(g).or_default().push(k as u32);
        }
        let regions: Vec<[Vec3; 2]> = cones.iter().map(|c| c.region_bounds(angle_tol)).collect();
        let arcs: Vec<Arcs> = (0..circles.len())
            .into_par_iter()
            .map(|c| {
                union_boundary(
                    cones,
                    union,
                    &by_union,
                    &regions,
                    &members[c],
                    frames[c],
                    tol,
                )
            })
            .collect();
        Boundaries {
            circles,
            bounds,
            frames,
            arcs,
        }
    }

    fn on_arc(&self, c: usize, p: Vec3) -> bool {
        let (u, w) = self.frames[c];
        self.arcs[c].contains(p.dot(w).atan2(p.dot(u)))
    }
}

impl DirectionSpace for Circle {
    /// Vertices where a union boundary crosses the circle, edges the arcs between
    /// consecutive vertices in order around it (every arc is a cell in one dimension;
    /// a circle no boundary crosses is one loop edge).
    fn arrange(&self, cones: &[&Cone], union: &[u32], tol: &Tolerance) -> Arrangement {
        let angle_tol = tol.angle();
        let normal = self.0;
        let b = Boundaries::of(cones, union, tol);
        let raw: Vec<(Vec3, u32, u32)> = (0..b.circles.len())
            .flat_map(|c| {
                let x = b.circles[c].cross(normal);
                let len = x.length();
                let points = if len > angle_tol {
                    vec![x / len, -x / len]
                } else {
                    Vec::new()
                };
                let b = &b;
                points
                    .into_iter()
                    .filter(move |p| b.on_arc(c, *p))
                    .map(move |p| (p, c as u32, c as u32))
            })
            .collect();
        let mut vertices = merge_vertices(&raw, angle_tol);
        let (u, w) = basis(normal);
        if vertices.is_empty() {
            // Nothing crosses the circle: it is one loop cell (with a vertex, as on S²).
            vertices.push(Vertex {
                direction: u,
                circles: Vec::new(),
            });
        }
        let at = |a: f64| u * a.cos() + w * a.sin();
        let mut around: Vec<(f64, u32)> = vertices
            .iter()
            .enumerate()
            .map(|(i, v)| (v.direction.dot(w).atan2(v.direction.dot(u)), i as u32))
            .collect();
        around.sort_by(|a, b| a.0.total_cmp(&b.0));
        let edges = (0..around.len())
            .map(|k| {
                let (a0, v0) = around[k];
                let (mut a1, v1) = around[(k + 1) % around.len()];
                if k + 1 == around.len() {
                    a1 += std::f64::consts::TAU;
                }
                Edge {
                    circle: DIRECTION_CIRCLE,
                    ends: [v0, v1],
                    midpoint: at((a0 + a1) / 2.0),
                    length: a1 - a0,
                }
            })
            .collect::<Vec<_>>();
        Arrangement {
            circles: b.circles,
            vertices,
            edges,
            components: 1,
            one_dimensional: true,
        }
    }
}

/// Distinct great circles of the cones' facets: their unit normals, the cones with a
/// facet on each, and a box holding those facets' arcs.
type Circles = (Vec<Vec3>, Vec<Vec<u32>>, Vec<[Vec3; 2]>);

/// Groups cone facets into distinct great circles (within `angle_tol`).
fn distinct_circles(cones: &[&Cone], angle_tol: f64) -> Circles {
    let cell = angle_tol.max(UNIT_ROUNDING) * 4.0;
    let mut grid: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
    let mut circles: Vec<Vec3> = Vec::new();
    let mut members: Vec<Vec<u32>> = Vec::new();
    let mut bounds: Vec<[Vec3; 2]> = Vec::new();
    for (k, cone) in cones.iter().enumerate() {
        for (&m, arc) in cone.normals.iter().zip(&cone.arc_bounds) {
            let n = canonical_sign(m);
            let key = (n / cell).floor().as_i64vec3().to_array();
            // Near a tie of components the canonical sign may flip: look on both sides.
            let found = [n, -n].into_iter().find_map(|s| {
                let key = (s / cell).floor().as_i64vec3().to_array();
                neighbours(key).find_map(|g| {
                    grid.get(&g)?
                        .iter()
                        .copied()
                        .find(|&c| (circles[c as usize] - s).length() <= angle_tol)
                })
            });
            let c = found.unwrap_or_else(|| {
                circles.push(n);
                members.push(Vec::new());
                bounds.push([Vec3::splat(f64::INFINITY), Vec3::splat(f64::NEG_INFINITY)]);
                let c = circles.len() as u32 - 1;
                grid.entry(key).or_default().push(c);
                c
            });
            let b = &mut bounds[c as usize];
            *b = [b[0].min(arc[0]), b[1].max(arc[1])];
            let list = &mut members[c as usize];
            if list.last() != Some(&(k as u32)) {
                list.push(k as u32);
            }
        }
    }
    (circles, members, bounds)
}

/// Merges intersection points closer than `angle_tol` into vertices.
fn merge_vertices(raw: &[(Vec3, u32, u32)], angle_tol: f64) -> Vec<Vertex> {
    let cell = angle_tol.max(UNIT_ROUNDING) * 2.0;
    let mut grid: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
    let mut vertices: Vec<Vertex> = Vec::new();
    for &(p, a, b) in raw {
        let key = (p / cell).floor().as_i64vec3().to_array();
        let found = neighbours(key).find_map(|g| {
            grid.get(&g)?
                .iter()
                .copied()
                .find(|&v| (vertices[v as usize].direction - p).length() <= angle_tol)
        });
        let v = found.unwrap_or_else(|| {
            vertices.push(Vertex {
                direction: p,
                circles: Vec::new(),
            });
            let v = vertices.len() as u32 - 1;
            grid.entry(key).or_default().push(v);
            v
        });
        let circles = &mut vertices[v as usize].circles;
        for c in [a, b] {
            if !circles.contains(&c) {
                circles.push(c);
            }
        }
    }
    vertices
}

fn neighbours(key: [i64; 3]) -> impl Iterator<Item = [i64; 3]> {
    (0..27).map(move |i| {
        [
            key[0] + i % 3 - 1,
            key[1] + (i / 3) % 3 - 1,
            key[2] + i / 9 - 1,
        ]
    })
}

/// The sign of a circle normal that makes its largest component positive.
fn canonical_sign(n: Vec3) -> Vec3 {
    let a = n.abs();
    let big = if a.x >= a.y && a.x >= a.z {
        n.x
    } else if a.y >= a.z {
        n.y
    } else {
        n.z
    };
    if big < 0.0 {
        -n
    } else {
        n
    }
}

/// Two unit vectors completing `n` to a right-handed orthonormal frame.
pub fn basis(n: Vec3) -> (Vec3, Vec3) {
    let u = n.any_orthonormal_vector();
    (u, n.cross(u))
}

fn count_components(n: usize, edges: &[Edge]) -> usize {
    let mut parent: Vec<usize> = (0..n).collect();
    fn find(p: &mut [usize], mut x: usize) -> usize {
        while p[x] != x {
            p[x] = p[p[x]];
            x = p[x];
        }
        x
    }
    for e in edges {
        let (a, b) = (
            find(&mut parent, e.ends[0] as usize),
            find(&mut parent, e.ends[1] as usize),
        );
        parent[a] = b;
    }
    (0..n).filter(|&x| find(&mut parent, x) == x).count()
}

/// A cube-map grid over the sphere listing, per grid cell, the cones that may meet it:
/// point queries then test a few cones instead of all of them.
pub struct ConeIndex {
    resolution: usize,
    cells: Vec<Vec<u32>>,
}

const CUBE_FACES: [(Vec3, Vec3, Vec3); 6] = [
    (Vec3::X, Vec3::Y, Vec3::Z),
    (Vec3::NEG_X, Vec3::Y, Vec3::Z),
    (Vec3::Y, Vec3::Z, Vec3::X),
    (Vec3::NEG_Y, Vec3::Z, Vec3::X),
    (Vec3::Z, Vec3::X, Vec3::Y),
    (Vec3::NEG_Z, Vec3::X, Vec3::Y),
];

impl ConeIndex {
    pub fn build(cones: &[&Cone], tol: &Tolerance) -> ConeIndex {
        let resolution = ((cones.len() as f64 / 8.0).sqrt() as usize).clamp(2, 48);
        let g = resolution as f64;
        let caps: Vec<(Vec3, f64)> = (0..6 * resolution * resolution)
            .map(|i| {
                let (f, r, c) = (
                    i / (resolution * resolution),
                    (i / resolution) % resolution,
                    i % resolution,
                );
                let at = |u: f64, v: f64| {
                    let (axis, a, b) = CUBE_FACES[f];
                    (axis + a * (2.0 * u / g - 1.0) + b * (2.0 * v / g - 1.0)).normalize()
                };
                let centre = at(r as f64 + 0.5, c as f64 + 0.5);
                let radius = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)]
                    .iter()
                    .map(|(du, dv)| {
                        centre
                            .dot(at(r as f64 + du, c as f64 + dv))
                            .clamp(-1.0, 1.0)
                            .acos()
                    })
                    .fold(0.0, f64::max);
                (centre, (radius + PARALLEL).sin() + tol.box_margin())
            })
            .collect();
        let per_cone: Vec<Vec<u32>> = cones
            .par_iter()
            .map(|cone| {
                caps.iter()
                    .enumerate()
                    .filter(|(_, (c, s))| cone.normals.iter().all(|m| m.dot(*c) > -s))
                    .map(|(i, _)| i as u32)
                    .collect()
            })
            .collect();
        let mut cells = vec![Vec::new(); caps.len()];
        for (k, list) in per_cone.iter().enumerate() {
            for &i in list {
                cells[i as usize].push(k as u32);
            }
        }
        ConeIndex { resolution, cells }
    }

    /// The cones that may contain or touch `d` (a superset).
    pub fn near(&self, d: Vec3) -> &[u32] {
        &self.cells[self.cell_of(d)]
    }

    /// The grid cell holding direction `d`.
    fn cell_of(&self, d: Vec3) -> usize {
        let a = d.abs();
        let (face, u, v) = if a.x >= a.y && a.x >= a.z {
            (if d.x >= 0.0 { 0 } else { 1 }, d.y / a.x, d.z / a.x)
        } else if a.y >= a.z {
            (if d.y >= 0.0 { 2 } else { 3 }, d.z / a.y, d.x / a.y)
        } else {
            (if d.z >= 0.0 { 4 } else { 5 }, d.x / a.z, d.y / a.z)
        };
        let g = self.resolution;
        let cell = |t: f64| (((t + 1.0) / 2.0 * g as f64) as usize).min(g - 1);
        face * g * g + cell(u) * g + cell(v)
    }
}

/// A closed subset of a circle, as sorted disjoint angle intervals within [−π, π].
#[derive(Clone, Debug, Default)]
struct Arcs(Vec<(f64, f64)>);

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
    fn remove_open(&self, other: &Arcs) -> Arcs {
        let mut pieces = self.0.clone();
        for &(o0, o1) in &other.0 {
            // ±π are one point: an end there is where the interval wraps, not an end.
            let o0 = if o0 <= -PI { f64::NEG_INFINITY } else { o0 };
            let o1 = if o1 >= PI { f64::INFINITY } else { o1 };
            pieces = pieces
                .into_iter()
                .flat_map(|(a0, a1)| {
                    if o1 <= a0 || o0 >= a1 {
                        return vec![(a0, a1)];
                    }
                    // The ends o0, o1 are not in the open set: they stay.
                    [(a0, o0), (o1, a1)]
                        .into_iter()
                        .filter(|(lo, hi)| lo <= hi)
                        .collect()
                })
                .collect();
        }
        Arcs(pieces)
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
    fn ends(&self, min_len: f64) -> Vec<f64> {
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

    fn contains(&self, theta: f64) -> bool {
        let k = self.0.partition_point(|x| x.0 <= theta);
        (k > 0 && theta <= self.0[k - 1].1)
            || (theta >= PI && self.0.first().is_some_and(|x| x.0 <= -PI))
    }
}

/// The part of the circle with frame (`u`, `w`) on the boundary of the union of some cone
/// with a facet on it: in that cone's closure, and in no other cone of its union.
fn union_boundary(
    cones: &[&Cone],
    union: &[u32],
    by_union: &HashMap<u32, Vec<u32>>,
    regions: &[[Vec3; 2]],
    members: &[u32],
    (u, w): (Vec3, Vec3),
    tol: &Tolerance,
) -> Arcs {
    let angle_tol = tol.angle();
    let on_circle = |cone: &Cone, level: f64| {
        cone.normals.iter().fold(Arcs::full(), |acc, m| {
            acc.intersect(&Arcs::where_above(m.dot(u), m.dot(w), level))
        })
    };
    // Interiors on this circle, shared by the members of one union.
    let mut interiors: HashMap<u32, Arcs> = HashMap::new();
    let mut total = Arcs::default();
    for &k in members {
        let mut arc = on_circle(cones[k as usize], -angle_tol);
        if arc.0.is_empty() {
            continue;
        }
        let [lo, hi] = regions[k as usize];
        let margin = Vec3::splat(tol.box_margin());
        // Mates whose region box meets this one's and reaches the circle's plane.
        let normal = u.cross(w);
        let mates = by_union[&union[k as usize]].iter().filter(|&&o| {
            let [a, b] = regions[o as usize];
            let (a, b) = (a - margin, b + margin);
            let centre = (a + b) / 2.0;
            let reach = ((b - a) / 2.0).dot(normal.abs());
            o != k && a.cmple(hi).all() && lo.cmple(b).all() && normal.dot(centre).abs() <= reach
        });
        for &o in mates {
            let inside = interiors
                .entry(o)
                .or_insert_with(|| on_circle(cones[o as usize], angle_tol));
            arc = arc.remove_open(inside);
        }
        total = total.union(arc);
    }
    total
}
