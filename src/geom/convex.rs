//! Convex pieces: the unit of every interference decision.

use super::{TriMesh, Vec3};
use crate::model::tolerance::{COORDINATE_ROUNDING, PARALLEL, UNIT_ROUNDING};
use parry3d_f64::transformation::try_convex_hull;

/// A convex polytope given by its hull vertices and hull triangles, with the unit
/// facet normals and edge directions (up to sign) that separating-axis tests need.
#[derive(Clone, Debug)]
pub struct ConvexPiece {
    vertices: Vec<Vec3>,
    triangles: Vec<[u32; 3]>,
    normals: Vec<Vec3>,
    edges: Vec<Vec3>,
    /// Per vertex, the vertices it shares a hull triangle with: support queries climb
    /// them instead of scanning every vertex. Built on the first query (loading never
    /// needs them).
    pub(crate) neighbours: std::sync::OnceLock<Neighbours>,
}

/// Vertex adjacency in one flat list: the neighbours of vertex `v` are
/// `adjacent[offsets[v]..offsets[v + 1]]`.
#[derive(Clone, Debug, Default)]
pub(crate) struct Neighbours {
    offsets: Vec<u32>,
    adjacent: Vec<u32>,
}

impl Neighbours {
    /// The adjacency of a triangle mesh over `vertex_count` vertices.
    fn of(vertex_count: usize, triangles: &[[u32; 3]]) -> Neighbours {
        let mut pairs: Vec<(u32, u32)> = triangles
            .iter()
            .flat_map(|t| (0..3).map(move |k| (t[k], t[(k + 1) % 3])))
            .flat_map(|(a, b)| [(a, b), (b, a)])
            .collect();
        pairs.sort_unstable();
        pairs.dedup();
        let mut offsets = vec![0u32; vertex_count + 1];
        for &(a, _) in &pairs {
            offsets[a as usize + 1] += 1;
        }
        for v in 0..vertex_count {
            offsets[v + 1] += offsets[v];
        }
        Neighbours {
            offsets,
            adjacent: pairs.into_iter().map(|p| p.1).collect(),
        }
    }

    fn of_vertex(&self, v: u32) -> &[u32] {
        &self.adjacent[self.offsets[v as usize] as usize..self.offsets[v as usize + 1] as usize]
    }
}

impl ConvexPiece {
    /// The hull's vertices.
    pub fn vertices(&self) -> &[Vec3] {
        &self.vertices
    }

    /// The hull's triangles (outward, counter-clockwise).
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// The facets' outward unit normals, one per distinct plane.
    pub fn normals(&self) -> &[Vec3] {
        &self.normals
    }

    /// The edge directions, one per direction up to sign.
    pub fn edges(&self) -> &[Vec3] {
        &self.edges
    }

    /// The convex hull of `points`, or `None` when they span no volume.
    pub fn hull(points: &[Vec3]) -> Option<ConvexPiece> {
        let (vertices, triangles) = convex_hull(points)?;
        let mut normals = DirectionSet::new(false);
        let mut edges = DirectionSet::new(true);
        let mut facet_of_edge = super::FastMap::default();
        let centre = vertices.iter().copied().sum::<Vec3>() / vertices.len().max(1) as f64;
        for t in &triangles {
            let [p, q, r] = t.map(|i| vertices[i as usize]);
            let cross = (q - p).cross(r - p);
            // Quickhull keeps collinear points: their needle triangles have no normal
            // of their own (rounding points it anywhere, even inward).
            let needle = cross.length() <= PARALLEL * (q - p).length() * (r - p).length();
            let n = cross.normalize_or_zero();
            if !needle && n.dot(centre - p) < 0.0 {
                normals.insert(n);
            }
            for k in 0..3 {
                let (a, b) = (t[k].min(t[(k + 1) % 3]), t[k].max(t[(k + 1) % 3]));
                if let Some(m) = facet_of_edge.insert((a, b), n) {
                    // A real edge between two facets, not a diagonal of a flat face.
                    if m.dot(n) < 1.0 - PARALLEL {
                        edges.insert(
                            (vertices[b as usize] - vertices[a as usize]).normalize_or_zero(),
                        );
                    }
                }
            }
        }
        let piece = ConvexPiece {
            neighbours: Default::default(),
            vertices,
            triangles,
            normals: normals.items,
            edges: edges.items,
        };
        (piece.volume() > 0.0).then_some(piece)
    }

    /// A flat convex polygon (counter-clockwise about its unit normal `n`) as a piece
    /// of zero volume: both sides are facets, its sides are the edges. What a surface
    /// is made of where a part is no closed solid: two such pieces block each other
    /// only where one crosses the other, never where they lie in one plane.
    pub fn flat(polygon: &[Vec3], n: Vec3) -> ConvexPiece {
        let k = polygon.len() as u32;
        let mut triangles: Vec<[u32; 3]> = (1..k - 1).map(|i| [0, i, i + 1]).collect();
        triangles.extend((1..k - 1).map(|i| [0, i + 1, i]));
        let mut edges = DirectionSet::new(true);
        for (i, &a) in polygon.iter().enumerate() {
            edges.insert((polygon[(i + 1) % polygon.len()] - a).normalize_or_zero());
        }
        ConvexPiece {
            neighbours: Default::default(),
            vertices: polygon.to_vec(),
            triangles,
            normals: vec![n, -n],
            edges: edges.items,
        }
    }

    /// One point as a piece: the moving side when a Minkowski difference is given
    /// whole (the difference of any piece and a point at the origin is the piece).
    pub fn point(p: Vec3) -> ConvexPiece {
        ConvexPiece {
            neighbours: Default::default(),
            vertices: vec![p],
            triangles: Vec::new(),
            normals: Vec::new(),
            edges: Vec::new(),
        }
    }

    /// The piece moved by the rigid motion `f`: the same hull, its vertices moved and
    /// its directions turned (no new hull, which rounding could flatten).
    pub fn moved(&self, f: impl Fn(Vec3) -> Vec3) -> ConvexPiece {
        let o = self.vertices[0];
        let turn = |d: &Vec3| (f(o + *d) - f(o)).normalize();
        // A face's two sides stay exactly opposite.
        let normals = if self.is_flat() {
            let n = turn(&self.normals[0]);
            vec![n, -n]
        } else {
            self.normals.iter().map(turn).collect()
        };
        ConvexPiece {
            neighbours: Default::default(),
            vertices: self.vertices.iter().map(|v| f(*v)).collect(),
            triangles: self.triangles.clone(),
            normals,
            edges: self.edges.iter().map(turn).collect(),
        }
    }

    /// The piece as the separating-axis test sees it.
    pub fn polytope(&self) -> super::sat::Polytope<'_> {
        super::sat::Polytope {
            vertices: &self.vertices,
            normals: &self.normals,
            edges: &self.edges,
        }
    }

    /// Whether the piece is a flat polygon of a surface ([`ConvexPiece::flat`]).
    pub fn is_flat(&self) -> bool {
        self.normals.len() == 2 && self.normals[0] == -self.normals[1]
    }

    /// The index of a vertex farthest along `n`, climbing from vertex `from` to better
    /// neighbours: on a convex polytope, a vertex none of its neighbours improves on is
    /// a farthest one. A flat polygon's corners lie in its plane only within the
    /// tolerance (a surface's merged faces), so along a direction near its normal a
    /// corner may beat its neighbours and not the corner across: its corners are
    /// scanned, all of them.
    pub fn support(&self, n: Vec3, from: u32) -> u32 {
        debug_assert!(!self.triangles.is_empty(), "support needs hull triangles");
        if self.is_flat() {
            return Points(&self.vertices).support(n, from);
        }
        let neighbours = self
            .neighbours
            .get_or_init(|| Neighbours::of(self.vertices.len(), &self.triangles));
        let mut at = from;
        let mut best = n.dot(self.vertices[at as usize]);
        'climb: loop {
            for &v in neighbours.of_vertex(at) {
                let h = n.dot(self.vertices[v as usize]);
                if h > best {
                    (at, best) = (v, h);
                    continue 'climb;
                }
            }
            return at;
        }
    }

    /// The polytope bounded by convex faces, each an outward unit normal and its
    /// polygon: the hull of their points, whose facet normals also include exactly the
    /// faces' planes (those spanning more than `eps`), which a hull of a thin polytope
    /// would only approximate.
    pub fn from_faces<'a>(
        faces: impl Iterator<Item = (Vec3, &'a [Vec3])> + Clone,
        eps: f64,
    ) -> Option<ConvexPiece> {
        let points: Vec<Vec3> = faces.clone().flat_map(|(_, p)| p.iter().copied()).collect();
        let mut piece = ConvexPiece::hull(&points)?;
        let (mut normals, mut edges) = (DirectionSet::new(false), DirectionSet::new(true));
        for &n in &piece.normals {
            normals.insert(n);
        }
        for &e in &piece.edges {
            edges.insert(e);
        }
        for (n, polygon) in faces {
            let mut spans = false;
            for (k, &a) in polygon.iter().enumerate() {
                let b = polygon[(k + 1) % polygon.len()];
                if (b - a).length() > eps {
                    edges.insert((b - a).normalize());
                    spans |= (a - polygon[0]).cross(b - polygon[0]).length() > eps * eps;
                }
            }
            if spans {
                normals.insert(n);
            }
        }
        piece.normals = normals.items;
        piece.edges = edges.items;
        Some(piece)
    }

    pub fn volume(&self) -> f64 {
        self.as_mesh().volume()
    }

    /// The piece as parry's convex polyhedron, for distance queries (`None` for a
    /// flat piece: separating axes decide those).
    pub fn parry(&self) -> Option<parry3d_f64::shape::ConvexPolyhedron> {
        if self.is_flat() {
            return None;
        }
        use parry3d_f64::shape::ConvexPolyhedron;
        ConvexPolyhedron::from_convex_mesh(self.vertices.clone(), &self.triangles)
            .or_else(|| ConvexPolyhedron::from_convex_hull(&self.vertices))
    }

    /// The mean of the hull vertices: an interior point.
    pub fn centroid(&self) -> Vec3 {
        self.vertices.iter().copied().sum::<Vec3>() / self.vertices.len() as f64
    }

    pub fn as_mesh(&self) -> TriMesh {
        TriMesh {
            vertices: self.vertices.clone(),
            triangles: self.triangles.clone(),
        }
    }

    /// Axis-aligned bounds.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        bounds(&self.vertices)
    }
}

/// A convex set by its support function: the index of one of its points farthest
/// along a direction, asked from the point of the last answer.
pub trait Support {
    fn points(&self) -> &[Vec3];
    fn support(&self, n: Vec3, from: u32) -> u32;
}

impl Support for ConvexPiece {
    fn points(&self) -> &[Vec3] {
        &self.vertices
    }

    fn support(&self, n: Vec3, from: u32) -> u32 {
        ConvexPiece::support(self, n, from)
    }
}

/// The hull of points, by a scan of them all: exact for any points, with no hull to
/// compute (or to come out wrong where they lie nearly in a plane).
pub struct Points<'a>(pub &'a [Vec3]);

impl Support for Points<'_> {
    fn points(&self) -> &[Vec3] {
        self.0
    }

    fn support(&self, n: Vec3, _: u32) -> u32 {
        let (mut best, mut most) = (0, f64::NEG_INFINITY);
        for (k, p) in self.0.iter().enumerate() {
            let h = n.dot(*p);
            if h > most {
                (best, most) = (k, h);
            }
        }
        best as u32
    }
}

/// The hull of some points (at least one), as a support function for parry's GJK.
pub struct PointHull<'a>(pub &'a [Vec3]);

impl parry3d_f64::shape::SupportMap for PointHull<'_> {
    fn local_support_point(&self, dir: Vec3) -> Vec3 {
        self.0
            .iter()
            .copied()
            .max_by(|a, b| a.dot(dir).total_cmp(&b.dot(dir)))
            .expect("a hull of points has one")
    }
}

/// Quickhull, with degenerate input reported as `None` rather than a panic.
pub fn convex_hull(points: &[Vec3]) -> Option<(Vec<Vec3>, Vec<[u32; 3]>)> {
    // Quickhull goes wrong on points a rounding error apart (the same corner computed
    // from two faces): keep one of each cluster, on a grid relative to the extent.
    let (lo, hi) = bounds(points);
    let cell = (hi - lo).max_element() * COORDINATE_ROUNDING;
    let mut seen = super::FastSet::default();
    let distinct: Vec<Vec3> = points
        .iter()
        .copied()
        .filter(|p| cell > 0.0 && seen.insert(((*p - lo) / cell).round().as_i64vec3().to_array()))
        .collect();
    // Quickhull's thresholds are not relative to a hull's thickness: the hull of a
    // needle wedge can come out inside out, or without two of its corners. Then it
    // runs again on the points mapped to a frame of their own in which the hull is as
    // thick as it is long (an affine map, which keeps the hull's combinatorics), and
    // answers with the points themselves.
    let slack = (hi - lo).max_element() * COORDINATE_ROUNDING;
    let direct = quickhull(&distinct);
    if direct.as_ref().is_some_and(|h| holds(h, &distinct, slack)) {
        return direct;
    }
    let in_frame = || {
        let frame = Frame::of(&distinct)?;
        let mapped: Vec<Vec3> = distinct.iter().map(|&p| frame.map(p)).collect();
        let (vertices, triangles) = quickhull(&mapped)?;
        let index: super::FastMap<[u64; 3], usize> = mapped
            .iter()
            .enumerate()
            .map(|(k, p)| (p.to_array().map(f64::to_bits), k))
            .collect();
        let vertices = vertices
            .iter()
            .map(|v| {
                index
                    .get(&v.to_array().map(f64::to_bits))
                    .map(|&k| distinct[k])
            })
            .collect::<Option<Vec<Vec3>>>()?;
        Some((vertices, triangles)).filter(|h| holds(h, &distinct, slack))
    };
    in_frame().or(direct)
}

/// Up to how many point-facet tests a hull is checked to hold its points; a bigger
/// one is only checked to face out.
const HOLD_TESTS: usize = 50_000;

/// Whether no point lies more than `slack` outside a facet of the hull, as far as
/// [`HOLD_TESTS`] tests go.
fn holds((vertices, triangles): &(Vec<Vec3>, Vec<[u32; 3]>), points: &[Vec3], slack: f64) -> bool {
    if points.len() * triangles.len() > HOLD_TESTS {
        return true;
    }
    triangles.iter().all(|t| {
        let [a, b, c] = t.map(|i| vertices[i as usize]);
        let n = (b - a).cross(c - a);
        let limit = slack * n.length();
        points.iter().all(|&p| n.dot(p - a) <= limit)
    })
}

/// Parry's quickhull, `None` where it panics, fails or gives no closed outward hull.
fn quickhull(points: &[Vec3]) -> Option<(Vec<Vec3>, Vec<[u32; 3]>)> {
    std::panic::catch_unwind(|| try_convex_hull(points).ok())
        .ok()
        .flatten()
        // A solid hull has four facets at least; fewer means quickhull took it for flat.
        .filter(|(v, t)| t.len() >= 4 && outward(v, t))
}

/// Whether triangles over `vertices` enclose a positive volume (about their centre,
/// so that far-off coordinates cancel nothing).
fn outward(vertices: &[Vec3], triangles: &[[u32; 3]]) -> bool {
    let centre = vertices.iter().copied().sum::<Vec3>() / vertices.len().max(1) as f64;
    let volume: f64 = triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| vertices[i as usize] - centre);
            a.dot(b.cross(c))
        })
        .sum();
    volume > 0.0
}

/// Three of `points` spread apart, chosen from the points alone (so the same in
/// every pose): `start`, a point farthest from it, and a point farthest from the line
/// through those two (`None` for no points).
pub(crate) fn spread_apart(points: &[Vec3], start: Vec3) -> Option<[Vec3; 3]> {
    let farthest = |from: &dyn Fn(Vec3) -> f64| {
        points
            .iter()
            .copied()
            .max_by(|p, q| from(*p).total_cmp(&from(*q)))
    };
    let far = farthest(&|p| (p - start).length_squared())?;
    let line = (far - start).normalize_or_zero();
    let third = farthest(&|p| (p - start).cross(line).length_squared())?;
    Some([start, far, third])
}

/// An orthonormal frame of a point set, scaled along each axis by its extent: the
/// first two axes along the [`spread_apart`] points from a point farthest from the
/// centroid, the third across both. Chosen from the points alone, so the same in
/// every pose.
struct Frame {
    origin: Vec3,
    axes: [Vec3; 3],
}

impl Frame {
    fn of(points: &[Vec3]) -> Option<Frame> {
        let centroid = points.iter().copied().sum::<Vec3>() / points.len().max(1) as f64;
        let outmost = points.iter().copied().max_by(|p, q| {
            (*p - centroid)
                .length_squared()
                .total_cmp(&(*q - centroid).length_squared())
        })?;
        let [a, b, c] = spread_apart(points, outmost)?;
        let u = (b - a).try_normalize()?;
        let v = (c - a).reject_from_normalized(u).try_normalize()?;
        let axes = [u, v, u.cross(v)];
        let extent = |n: Vec3| {
            let (lo, hi) = points
                .iter()
                .map(|&p| n.dot(p - a))
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| {
                    (l.min(x), h.max(x))
                });
            hi - lo
        };
        let scaled = axes.map(|n| {
            let e = extent(n);
            (e > 0.0).then(|| n / e)
        });
        Some(Frame {
            origin: a,
            axes: [scaled[0]?, scaled[1]?, scaled[2]?],
        })
    }

    fn map(&self, p: Vec3) -> Vec3 {
        let d = p - self.origin;
        Vec3::new(
            self.axes[0].dot(d),
            self.axes[1].dot(d),
            self.axes[2].dot(d),
        )
    }
}

/// Andrew's monotone chain: the indices of the corners of the convex hull of
/// `points` in the plane, counter-clockwise, points on its edges left out (exact
/// orientation predicates).
pub fn hull_2d(points: &[[f64; 2]]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| {
        let (p, q) = (points[a], points[b]);
        p[0].total_cmp(&q[0]).then(p[1].total_cmp(&q[1]))
    });
    order.dedup_by(|a, b| points[*a] == points[*b]);
    let coord = |k: usize| robust::Coord {
        x: points[k][0],
        y: points[k][1],
    };
    let mut hull: Vec<usize> = Vec::new();
    for pass in 0..2 {
        let start = hull.len();
        let chain: Vec<usize> = if pass == 0 {
            order.clone()
        } else {
            order.iter().rev().copied().collect()
        };
        for k in chain {
            while hull.len() >= start + 2
                && robust::orient2d(
                    coord(hull[hull.len() - 2]),
                    coord(hull[hull.len() - 1]),
                    coord(k),
                ) <= 0.0
            {
                hull.pop();
            }
            hull.push(k);
        }
        hull.pop();
    }
    hull
}

/// Axis-aligned bounds of a point set (`(+inf, -inf)` when empty).
pub fn bounds(points: &[Vec3]) -> (Vec3, Vec3) {
    points.iter().fold(
        (Vec3::splat(f64::INFINITY), Vec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    )
}

/// How far a mesh is from its hull: the largest distance by which a face of the mesh
/// lies inside the hull, i.e. over every face plane (with a well-defined normal) the
/// smaller of the hull's reach beyond it on either side. A face of a convex mesh lies
/// on the hull's boundary, so one side has no reach and the defect is ~0, whatever the
/// winding; a notch or a cavity is as deep as its face is from the hull. Compare with
/// [`crate::Tolerance::convexity_slack`].
pub fn convexity_defect(mesh: &TriMesh, hull: &ConvexPiece) -> f64 {
    let mut from = (0, 0);
    let mut defect = 0.0f64;
    for t in &mesh.triangles {
        let [p, q, r] = t.map(|i| mesh.vertices[i as usize]);
        let cross = (q - p).cross(r - p);
        if cross.length() <= PARALLEL * (q - p).length() * (r - p).length() {
            continue;
        }
        let n = cross.normalize();
        let (lo, hi) = [p, q, r]
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(n.dot(*v)), hi.max(n.dot(*v)))
            });
        from = (hull.support(n, from.0), hull.support(-n, from.1));
        let ahead = n.dot(hull.vertices[from.0 as usize]) - hi;
        let behind = lo - n.dot(hull.vertices[from.1 as usize]);
        defect = defect.max(ahead.min(behind));
    }
    defect
}

/// A set of unit vectors, equal within [`UNIT_ROUNDING`] (and, if `up_to_sign`, up to sign),
/// hashed on a grid so that large hulls dedupe in linear time.
pub struct DirectionSet {
    up_to_sign: bool,
    grid: super::FastMap<[i64; 3], Vec<u32>>,
    pub items: Vec<Vec3>,
}

impl DirectionSet {
    pub fn new(up_to_sign: bool) -> DirectionSet {
        DirectionSet {
            up_to_sign,
            grid: Default::default(),
            items: Vec::new(),
        }
    }

    /// Adds `u` unless an equal direction is there; zero vectors are ignored.
    pub fn insert(&mut self, u: Vec3) {
        if u == Vec3::ZERO {
            return;
        }
        let signs: &[f64] = if self.up_to_sign {
            &[1.0, -1.0]
        } else {
            &[1.0]
        };
        for &sign in signs {
            let v = u * sign;
            if self.cells_near(v).any(|g| {
                self.grid.get(&g).is_some_and(|list| {
                    list.iter()
                        .any(|&j| (self.items[j as usize] - v).length() < Self::SAME)
                })
            }) {
                return;
            }
        }
        let k = (u / Self::CELL).floor().as_i64vec3().to_array();
        self.grid
            .entry(k)
            .or_default()
            .push(self.items.len() as u32);
        self.items.push(u);
    }

    /// Grid cells of a thousand roundings: neighbours hold every near match.
    const CELL: f64 = 1e3 * UNIT_ROUNDING;
    const SAME: f64 = UNIT_ROUNDING;

    /// The grid cells within `SAME` of `v`: its own, and a neighbour along each axis
    /// where `v` is that close to the cell's side.
    fn cells_near(&self, v: Vec3) -> impl Iterator<Item = [i64; 3]> {
        let near = Self::SAME / Self::CELL;
        // Per axis: the cell, and the neighbour on the close side if there is one.
        let axis = |x: f64| {
            let (base, frac) = (x.floor() as i64, x - x.floor());
            match (frac < near, frac > 1.0 - near) {
                (true, _) => ([base, base - 1], 2),
                (_, true) => ([base, base + 1], 2),
                _ => ([base, base], 1),
            }
        };
        let [(x, nx), (y, ny), (z, nz)] = (v / Self::CELL).to_array().map(axis);
        (0..nx)
            .flat_map(move |i| (0..ny).flat_map(move |j| (0..nz).map(move |k| [x[i], y[j], z[k]])))
    }
}
