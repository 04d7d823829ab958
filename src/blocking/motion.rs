//! The motion an NDBG is built for: what a piece pair blocks under it, and whether
//! pieces apart can block at all. The seam for motion types and kinds of blocking
//! region: every layer above (the arrangement, the DBGs, the planners) takes whatever
//! cones a motion gives, since each region kind so far is a convex cone of directions
//! or a union of them (Wilson & Latombe §4–§5).

use super::Region;
use crate::geom::{
    blocking_cone_apart, enclosing_cone, Cone, ConvexPiece, PairRelation, Separation, Vec3,
};
use crate::model::{Assembly, Tolerance};

/// A kind of motion of one subassembly relative to the rest.
pub trait Motion: Send + Sync {
    /// What piece `moving` so moved meets of piece `staying`, the pieces lying as
    /// `separation` says; `None` only for degenerate input. `pieces` are their
    /// indices among the assembly's pieces (parts in order, each part's pieces in
    /// order; for translates, where [`Motion::shares_translates`], the pieces they
    /// stand for).
    fn relation(
        &self,
        pieces: (u32, u32),
        moving: &ConvexPiece,
        staying: &ConvexPiece,
        tol: &Tolerance,
        separation: Separation,
    ) -> Option<PairRelation>;

    /// A cone holding every direction in which anything inside the hull of points
    /// `moving` so moved meets anything inside the hull of `staying` (groups of
    /// pieces), which `towards` may separate: the pairs of pieces of the two groups
    /// need no test along a direction outside it. `None` where there is no such bound.
    fn bound(
        &self,
        moving: &[Vec3],
        staying: &[Vec3],
        tol: &Tolerance,
        towards: Vec3,
    ) -> Option<Cone>;

    /// Whether pieces apart (beyond the tolerance) can block each other: if not, the
    /// NDBG needs the contacts only.
    fn reaches_apart(&self) -> bool;

    /// How much nearer than they lie pieces may come (model units): pieces within
    /// the tolerance and this of each other are near, and every cull of pieces apart
    /// allows for it. 0 for the loaded geometry.
    fn reach(&self) -> f64 {
        0.0
    }

    /// Blocking of part pairs that no single pair of their pieces gives (the exact
    /// weak NDBG of a planar toleranced product: pieces blocking in different
    /// instances), included with the pieces' regions. None by default.
    fn part_regions(&self, _assembly: &Assembly, _tol: &Tolerance) -> Vec<Region> {
        Vec::new()
    }

    /// Whether translates of a piece pair block alike (so that one cone serves
    /// them all): not where each piece varies in its own way.
    fn shares_translates(&self) -> bool {
        true
    }
}

/// A translation to infinity along a direction: the piece is blocked along the cone
/// over the pair's Minkowski difference.
pub struct Translation;

impl Motion for Translation {
    fn relation(
        &self,
        _: (u32, u32),
        moving: &ConvexPiece,
        staying: &ConvexPiece,
        tol: &Tolerance,
        separation: Separation,
    ) -> Option<PairRelation> {
        blocking_cone_apart(moving, staying, tol, separation)
    }

    fn bound(
        &self,
        moving: &[Vec3],
        staying: &[Vec3],
        tol: &Tolerance,
        towards: Vec3,
    ) -> Option<Cone> {
        enclosing_cone(moving, staying, tol, towards)
    }

    fn reaches_apart(&self) -> bool {
        true
    }
}

/// An infinitesimal translation (the local freedom of §4): a contact blocks the
/// tangent cone of the Minkowski difference at the origin, pieces apart nothing. Its
/// NDBG is built from the contacts alone; whatever a translation to infinity frees,
/// it frees too.
pub struct Local;

impl Motion for Local {
    fn relation(
        &self,
        _: (u32, u32),
        moving: &ConvexPiece,
        staying: &ConvexPiece,
        tol: &Tolerance,
        separation: Separation,
    ) -> Option<PairRelation> {
        match separation {
            Separation::Apart(_) => Some(PairRelation::Free),
            Separation::Near => blocking_cone_apart(moving, staying, tol, separation),
        }
    }

    /// Pieces apart block nothing: their hulls bound no cone worth a test.
    fn bound(&self, _: &[Vec3], _: &[Vec3], _: &Tolerance, _: Vec3) -> Option<Cone> {
        None
    }

    fn reaches_apart(&self) -> bool {
        false
    }
}
