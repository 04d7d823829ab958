//! The arrangement on the sphere of directions of the boundaries of open convex cones.
//!
//! Each cone facet lies on a great circle (its unit normal); facets of different cones
//! on the same circle (within the angle tolerance) share it. A vertex is a point where
//! arcs of two circles meet, an edge the part of a circle between consecutive vertices
//! that some cone's facet covers. Faces are records: the boundary cycles of the
//! half-edges ([`topology`]), counted against Euler's formula on the sphere,
//! V − E + F = 1 + C.
//!
//! The arrangement knows nothing about parts: it sees cones and which of them form one
//! union, as CGAL's arrangements see curves.

mod boundary;
mod index;
mod predicates;
mod s1;
mod s2;
pub mod topology;

pub use index::{cube_order, ConeIndex};
pub use topology::HalfEdge;

use crate::geom::{Cone, Vec3};
use crate::model::Tolerance;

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

/// The arrangement of cone boundaries in a direction space: built by
/// [`DirectionSpace::arrange`] only, so that vertices, edges and faces agree.
#[derive(Clone, Debug, Default)]
pub struct Arrangement {
    circles: Vec<Vec3>,
    vertices: Vec<Vertex>,
    edges: Vec<Edge>,
    components: usize,
    faces: Vec<Vec<HalfEdge>>,
    /// The union boundaries it was built from, and where they cross (on S²), for an
    /// arrangement of more cones.
    boundaries: std::sync::Arc<boundary::Boundaries>,
    crossings: Vec<Crossing>,
}

/// Where the boundaries on two circles cross, with the two circles (the lower first).
type Crossing = (Vec3, u32, u32);

/// The circle of the edges of a one-dimensional arrangement: the direction circle.
pub const DIRECTION_CIRCLE: u32 = u32::MAX;

/// A space of translation directions and the arrangement of cone boundaries in it: the
/// sphere S² for solids, one great circle S¹ of it for planar assemblies. Cells, their
/// DBGs and all planning above them are the same code for both, as parry shares its
/// queries between dimensions.
pub trait DirectionSpace: Sync {
    /// The arrangement of the boundaries of unions of cones: `union[k]` names the union
    /// cone `k` belongs to, and only the boundary of each union counts (an arc of one
    /// cone inside another of its union separates nothing). `earlier`, an arrangement
    /// of a prefix of the cones (with the same unions), saves the work it did.
    fn arrange(
        &self,
        cones: &[&Cone],
        union: &[u32],
        tol: &Tolerance,
        earlier: Option<&Arrangement>,
    ) -> Arrangement;
}

/// All directions of space.
pub struct Sphere;

/// The directions in the plane with this unit normal.
pub struct Circle(pub Vec3);

impl Arrangement {
    /// Unit normals of the distinct great circles of the cones' facets.
    pub fn circles(&self) -> &[Vec3] {
        &self.circles
    }

    pub fn vertices(&self) -> &[Vertex] {
        &self.vertices
    }

    /// Grouped by circle, in order along it.
    pub fn edges(&self) -> &[Edge] {
        &self.edges
    }

    /// Connected components of the graph of vertices and edges.
    pub fn components(&self) -> usize {
        self.components
    }

    /// The faces' boundary cycles ([`topology::face_cycles`]): none on S¹, where cells
    /// are vertices and arcs only; one without a boundary on a sphere without edges.
    pub fn faces(&self) -> &[Vec<HalfEdge>] {
        &self.faces
    }

    /// Faces, from Euler's formula on the sphere (none on S¹).
    pub fn face_count(&self) -> usize {
        if self.faces.is_empty() {
            0
        } else if self.vertices.is_empty() {
            1
        } else {
            1 + self.components + self.edges.len() - self.vertices.len()
        }
    }
}

/// Connected components of the graph of `n` vertices and `edges`.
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
