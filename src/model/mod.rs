//! The model every layer shares: the assembly as loaded, parts by index and sets of
//! them, and the one tolerance policy.

mod parts;
pub mod tolerance;

pub use parts::{PartId, PartSet};
pub use tolerance::{show_length, Frame, Tolerance, Units, DEFAULT_RELATIVE_TOLERANCE};

use crate::geom::axis::Screw;
use crate::geom::{ConvexPiece, TriMesh, Vec3};
use parry3d_f64::glamx::{DQuat, EulerRot};

/// One part: its mesh as given and the convex pieces whose union it is.
#[derive(Clone, Debug)]
pub struct Part {
    pub name: String,
    pub mesh: TriMesh,
    pub pieces: Vec<ConvexPiece>,
    /// How the intake got the pieces.
    pub intake: Intake,
    /// How many kinds of repair the intake made to the mesh (each one a note).
    pub repairs: usize,
    /// Axes of revolution the input lists for it (a manifest's `axes`), each with its
    /// thread's lead (0 for none), which turns and screws may use beside the axes
    /// found in its mesh.
    pub axes: Vec<Screw>,
}

/// How a part got its convex pieces: what the intake made of its mesh.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Intake {
    /// Pieces came with it (OBJ groups, URDF collision elements, manifest pieces,
    /// polygons of a 2D assembly).
    Given,
    /// A closed solid, convex within the tolerance: one piece.
    Convex,
    /// A closed solid decomposed exactly.
    Decomposed,
    /// Decomposed by V-HACD (`--decompose approx`): its answers are approximate.
    Approximate,
    /// No closed solid, or one whose exact decomposition failed, or `--pieces faces`:
    /// its faces are its pieces.
    Surface,
}

impl Intake {
    pub fn name(self) -> &'static str {
        match self {
            Intake::Given => "given",
            Intake::Convex => "convex",
            Intake::Decomposed => "decomposed",
            Intake::Approximate => "approximate",
            Intake::Surface => "surface",
        }
    }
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
    /// The contact tolerance, fixed at loading from the pose-invariant model size.
    pub tolerance: Tolerance,
    /// Model coordinates (every vertex here) from the user's.
    pub frame: Frame,
    /// The parts' tolerances, where the input gives them.
    pub variation: Option<crate::variation::Variation>,
}

impl Assembly {
    /// Some part's pieces come from the approximate decomposition: every answer is
    /// approximate.
    pub fn approximate(&self) -> bool {
        self.parts.iter().any(|p| p.intake == Intake::Approximate)
    }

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

    /// Each part's volume, the sum of its solid pieces' (the planner's weights: the
    /// heaviest part stays put); a surface's (flat pieces only, whose volumes are
    /// rounding, of either sign at any scale) is that of its hull.
    pub fn part_volumes(&self) -> Vec<f64> {
        self.parts
            .iter()
            .map(|p| {
                let solid = p.pieces.iter().filter(|q| !q.is_flat());
                if p.pieces.iter().any(|q| !q.is_flat()) {
                    solid.map(|q| q.volume()).sum()
                } else {
                    ConvexPiece::hull(&p.mesh.vertices).map_or(0.0, |h| h.volume())
                }
            })
            .collect()
    }

    pub fn part_names(&self) -> Vec<String> {
        self.parts.iter().map(|p| p.name.clone()).collect()
    }

    /// The whole assembly turned by Euler angles in degrees (about x, then y, then z),
    /// e.g. to check that answers do not depend on orientation; a 2D assembly turns
    /// in its plane only.
    pub fn rotate(&mut self, degrees: [f64; 3]) -> crate::Result<()> {
        if degrees.iter().any(|x| !x.is_finite()) {
            return Err(crate::Error::Usage(format!(
                "rotation angles must be finite, got {degrees:?}"
            )));
        }
        let [x, y, z] = degrees;
        if self.planar && (x != 0.0 || y != 0.0) {
            return Err(crate::Error::Usage(
                "a 2D assembly turns in its plane only: rotate by (0, 0, RZ)".into(),
            ));
        }
        let q = DQuat::from_euler(
            EulerRot::XYZ,
            x.to_radians(),
            y.to_radians(),
            z.to_radians(),
        );
        self.map_vertices(|v| q * v);
        Ok(())
    }

    /// Applies a rigid motion to every vertex of every part and piece.
    pub fn map_vertices(&mut self, f: impl Fn(Vec3) -> Vec3 + Copy) {
        self.variation = self.variation.as_ref().map(|v| v.moved(f));
        for part in &mut self.parts {
            part.mesh.map_vertices(f);
            for piece in &mut part.pieces {
                *piece = piece.moved(f);
            }
            for axis in &mut part.axes {
                *axis = axis.moved(f);
            }
        }
    }
}
