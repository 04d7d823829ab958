//! The direction a planned step takes: of the cells where the moving side is free,
//! the widest kind (faces, then edges, then vertices), and there the witness with the
//! widest angular margin, chosen the same way in every pose and scale.

use super::Context;
use crate::blocking::{CellKind, Site};
use crate::geom::Vec3;
use crate::model::tolerance::PARALLEL;
use crate::model::PartSet;

/// Faces are robust witnesses, then edges; vertices (exact fits) only when nothing
/// wider is free.
fn rank(k: CellKind) -> u8 {
    match k {
        CellKind::Face => 0,
        CellKind::Edge => 1,
        CellKind::Vertex => 2,
    }
}

/// A direction's coordinates to [`PARALLEL`]: a key that rounding cannot reorder.
pub(super) fn key(d: &Vec3) -> [i64; 3] {
    d.to_array().map(|x| (x / PARALLEL).round() as i64)
}

impl Context<'_> {
    /// The direction with the widest angular margin along which `moving` leaves `set`.
    pub fn free_direction(&self, set: &PartSet, moving: &PartSet) -> Option<(Vec3, CellKind)> {
        let stay = set.minus(moving);
        let scored = self.ranked_witnesses(moving, &stay);
        let passes = |w: &&(f64, Vec3, CellKind)| self.confirmed(w, moving, &stay);
        let first = scored.iter().position(|w| passes(&w))?;
        // Margins within the tolerance of the best tie, and ties go to the least
        // direction (coordinates to [`PARALLEL`]), so that rounding (of a scale, say)
        // does not pick another of two symmetric directions.
        let tol = self.ndbg.tolerance().angle();
        let (best, kind) = (scored[first].0, scored[first].2);
        let ties = scored[first + 1..]
            .iter()
            .take_while(|(m, _, k)| *k == kind && *m >= best - tol)
            .filter(passes);
        std::iter::once(&scored[first])
            .chain(ties)
            .min_by_key(|(_, d, _)| key(d))
            // Adding +0 turns negative zeros positive: one spelling per direction.
            .map(|(_, d, k)| (*d + Vec3::ZERO, *k))
    }

    /// Up to `limit` distinct directions along which `moving` leaves `set`, in the
    /// order [`Context::free_direction`] weighs them (widest kind, then margin).
    pub fn free_directions(&self, set: &PartSet, moving: &PartSet, limit: usize) -> Vec<Vec3> {
        let stay = set.minus(moving);
        let mut seen = std::collections::BTreeSet::new();
        self.ranked_witnesses(moving, &stay)
            .iter()
            .filter(|w| self.confirmed(w, moving, &stay))
            .map(|(_, d, _)| *d + Vec3::ZERO)
            .filter(|d| seen.insert(key(d)))
            .take(limit)
            .collect()
    }

    /// The witnesses of the cells where `moving` leaves `stay`, each with its margin
    /// and its cell's kind, at least within the angle tolerance of free: the first
    /// kind (faces, then edges, then vertices) first, where a face, however thin, is
    /// a region of freedom, a vertex only an exact fit; within a kind the widest
    /// margin first. Margins count the arrangement's regions only, so a direction is
    /// confirmed against every piece pair ([`Context::confirmed`]).
    fn ranked_witnesses(&self, moving: &PartSet, stay: &PartSet) -> Vec<(f64, Vec3, CellKind)> {
        let tolerance = self.ndbg.tolerance();
        let tol = tolerance.angle();
        let mut scored: Vec<(f64, Vec3, CellKind)> = self
            .free_sites(moving, stay)
            .into_iter()
            .flat_map(|(k, s)| s.witnesses(tolerance).into_iter().map(move |d| (d, k)))
            .map(|(d, k)| (self.ndbg.clearance(d, moving, stay), d, k))
            .filter(|(m, _, _)| *m >= -tol)
            .collect();
        scored.sort_by(|a, b| rank(a.2).cmp(&rank(b.2)).then(b.0.total_cmp(&a.0)));
        scored
    }

    /// Whether a ranked witness frees `moving` from `stay` against every piece pair. A
    /// face's witness must be free with a margin (off the boundary of every cone that
    /// could block it): a point that only a vertex or an edge frees would be an exact
    /// fit reported as loose.
    fn confirmed(
        &self,
        (m, d, k): &(f64, Vec3, CellKind),
        moving: &PartSet,
        stay: &PartSet,
    ) -> bool {
        (*k != CellKind::Face || *m > self.ndbg.tolerance().free_margin())
            && !self.ndbg.blocks(*d, moving, stay)
    }

    /// A sample of at most about 256 of the sites of the cells whose DBG lets
    /// `moving` leave `stay`, widest kind and longest reach first, in a fixed order
    /// whatever the rounding (reach to the tolerance, then the point to
    /// [`PARALLEL`]), so that the sample is the same in every pose and scale.
    fn free_sites(&self, moving: &PartSet, stay: &PartSet) -> Vec<(CellKind, &Site)> {
        let ndbg = self.ndbg;
        // A DBG frees `moving` when no arc leaves it for `stay`: the arcs out of a
        // few moving parts, or all arcs for many.
        let few = moving.len() * 16 < stay.len();
        let free: Vec<bool> = ndbg
            .dbgs()
            .iter()
            .map(|g| {
                let blocked = |&(a, b): &(u32, u32)| moving.contains(a) && stay.contains(b);
                !if few {
                    moving.iter().any(|a| g.blockers_of(a).iter().any(blocked))
                } else {
                    g.arcs().iter().any(blocked)
                }
            })
            .collect();
        let mut candidates: Vec<(CellKind, &Site)> = ndbg
            .cells()
            .iter()
            .filter(|c| free[c.dbg() as usize])
            .flat_map(|c| c.sites().iter().map(|s| (c.kind(), s)))
            .collect();
        let tol = ndbg.tolerance().angle();
        candidates.sort_by_cached_key(|(kind, s)| {
            let reach = (s.reach / tol).round() as i64;
            (
                rank(*kind),
                std::cmp::Reverse(reach),
                key(&s.point),
                key(&s.side),
            )
        });
        let stride = (candidates.len() / 256).max(1);
        candidates.into_iter().step_by(stride).collect()
    }
}
