//! The model every layer shares: the assembly as loaded, parts by index and sets of
//! them, and the one tolerance policy.

mod parts;
pub mod tolerance;

pub use parts::{PartId, PartSet};
pub use tolerance::{Frame, Tolerance, DEFAULT_RELATIVE_TOLERANCE};

use crate::geom::{ConvexPiece, TriMesh, Vec3};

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
