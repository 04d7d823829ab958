//! Geometry of record: parts as triangle meshes plus convex pieces, the contact
//! tolerance, and the blocking cone of a pair of pieces.
//!
//! Start at [`Assembly`]; [`cone::blocking_cone`] is the one geometric query the
//! blocking graphs are built from.

pub mod cone;
pub mod convex;
pub mod decompose;
pub mod mesh;
pub mod surface;
pub mod tolerance;

pub use cone::{
    blocking_cone, blocking_cone_apart, separation, separation_by_axes, Cone, PairRelation,
    Separation,
};
pub use convex::ConvexPiece;
pub use mesh::TriMesh;
pub use tolerance::{Frame, Tolerance};

/// Vectors and points (f64), the type parry uses.
pub type Vec3 = parry3d_f64::math::Vector;

/// Hash maps and sets with a fast, fixed hash: geometry keys (vertex bits, index
/// pairs) need no protection against adversarial collisions.
pub type FastMap<K, V> = std::collections::HashMap<K, V, foldhash::fast::FixedState>;
pub type FastSet<K> = std::collections::HashSet<K, foldhash::fast::FixedState>;

/// The default length tolerance, relative to the model size ([`tolerance`]).
pub const DEFAULT_RELATIVE_TOLERANCE: f64 = 1e-6;

/// One part: its mesh as given and the convex pieces whose union it is.
#[derive(Clone, Debug)]
pub struct Part {
    pub name: String,
    pub mesh: TriMesh,
    pub pieces: Vec<ConvexPiece>,
}

/// An assembled product: parts in their assembled pose.
#[derive(Clone, Debug)]
pub struct Assembly {
    pub name: String,
    pub parts: Vec<Part>,
    /// Things the loader chose on the user's behalf (e.g. joints taken at zero).
    pub notes: Vec<String>,
    /// A 2D assembly (polygons as prisms): motions stay in the xy-plane, directions
    /// on the circle S¹.
    pub planar: bool,
    /// Some part's pieces come from the approximate decomposition: every answer is
    /// approximate.
    pub approximate: bool,
    /// The contact tolerance, fixed at loading from the pose-invariant model size.
    pub tolerance: Tolerance,
    /// Model coordinates (every vertex here) from the user's.
    pub frame: Frame,
}

impl Assembly {
    /// Axis-aligned bounds of every piece, in the user's coordinates.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        let (lo, hi) = self
            .parts
            .iter()
            .flat_map(|p| p.pieces.iter())
            .map(|p| p.bounds())
            .fold(
                (Vec3::splat(f64::INFINITY), Vec3::splat(f64::NEG_INFINITY)),
                |(lo, hi), (a, b)| (lo.min(a), hi.max(b)),
            );
        (self.frame.to_user(lo), self.frame.to_user(hi))
    }

    pub fn piece_count(&self) -> usize {
        self.parts.iter().map(|p| p.pieces.len()).sum()
    }

    pub fn triangle_count(&self) -> usize {
        self.parts.iter().map(|p| p.mesh.triangles.len()).sum()
    }

    /// Each part's volume, the sum of its pieces' (the planner's weights: the heaviest
    /// part stays put); a surface's (flat pieces) is that of its hull.
    pub fn part_volumes(&self) -> Vec<f64> {
        self.parts
            .iter()
            .map(|p| {
                let solid: f64 = p.pieces.iter().map(|q| q.volume()).sum();
                if solid > 0.0 {
                    solid
                } else {
                    ConvexPiece::hull(&p.mesh.vertices).map_or(0.0, |h| h.volume())
                }
            })
            .collect()
    }

    pub fn part_names(&self) -> Vec<String> {
        self.parts.iter().map(|p| p.name.clone()).collect()
    }

    /// Applies a rigid motion to every vertex of every part and piece.
    pub fn map_vertices(&mut self, f: impl Fn(Vec3) -> Vec3 + Copy) {
        for part in &mut self.parts {
            part.mesh.map_vertices(f);
            for piece in &mut part.pieces {
                *piece = piece.moved(f);
            }
        }
    }
}
