//! The directional blocking graph of one cell, and the cells and regions it comes
//! from.

use crate::geom::{Cone, Vec3};
use crate::model::{PartId, Tolerance};

/// Part `blocked` is blocked by part `blocker` along every direction in `cone`.
#[derive(Clone, Debug)]
pub struct Region {
    pub blocked: PartId,
    pub blocker: PartId,
    pub cone: Cone,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CellKind {
    Vertex,
    Edge,
    Face,
}

/// Where a cell is sampled: a vertex's or an edge's point, or a point of an edge
/// bounding a face with the side of the edge the face lies on.
#[derive(Clone, Copy, Debug)]
pub struct Site {
    pub point: Vec3,
    /// For a face: the unit normal of the edge's circle pointing into the face (zero
    /// otherwise, and for the one face of an arrangement without edges).
    pub side: Vec3,
    /// For a face: the length of the edge (bounds how far to step into the face).
    pub reach: f64,
}

impl Site {
    /// Directions inside the cell to try, best-placed first: beside a face's edge,
    /// points at decreasing distances from it, but never closer than the tolerance's
    /// face step (nearer, a direction is as good as on the edge); elsewhere the point.
    pub fn witnesses(&self, tol: &Tolerance) -> Vec<Vec3> {
        if self.side == Vec3::ZERO || self.reach <= 0.0 {
            return vec![self.point];
        }
        let closest = tol.face_step();
        let mut step = (self.reach / 2.0).min(0.5);
        let mut out = Vec::new();
        while step >= closest {
            out.push((self.point + self.side * step.tan()).normalize());
            step /= 4.0;
        }
        out
    }
}

/// A site's point and side, by their bits: what rounds remember sites by.
pub(super) type SiteKey = ([u64; 3], [u64; 3]);

pub(super) fn site_key(point: Vec3, side: Vec3) -> SiteKey {
    (
        point.to_array().map(f64::to_bits),
        side.to_array().map(f64::to_bits),
    )
}

/// A cell of the arrangement: a vertex, an edge, or a face (one boundary cycle of
/// it, sampled beside each of its edges).
#[derive(Clone, Debug)]
pub struct Cell {
    kind: CellKind,
    /// Where the cell is sampled, never empty; its DBG is evaluated at the first.
    sites: Vec<Site>,
    dbg: u32,
    /// The arcs of the DBG that distant pairs outside the arrangement give at the
    /// first site: they need not hold across the cell.
    distant: Vec<(u32, u32)>,
}

impl Cell {
    pub(crate) fn new(kind: CellKind, site: Site, dbg: u32, distant: Vec<(u32, u32)>) -> Cell {
        Cell {
            kind,
            sites: vec![site],
            dbg,
            distant,
        }
    }

    /// Another site of the cell, where its DBG and distant arcs are the same.
    pub(crate) fn add_site(&mut self, site: Site) {
        self.sites.push(site);
    }

    pub fn kind(&self) -> CellKind {
        self.kind
    }

    /// Where the cell is sampled: one site for a vertex or an edge, one beside each
    /// edge of its boundary for a face.
    pub fn sites(&self) -> &[Site] {
        &self.sites
    }

    /// The index of the cell's DBG in [`super::Ndbg::dbgs`].
    pub fn dbg(&self) -> u32 {
        self.dbg
    }

    /// The arcs of the DBG that distant pairs give at the first site.
    pub fn distant(&self) -> &[(u32, u32)] {
        &self.distant
    }

    /// The site the DBG was evaluated at.
    pub fn site(&self) -> &Site {
        &self.sites[0]
    }
}

/// A directional blocking graph: sorted, distinct arcs `(blocked, blocker)`.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Dbg {
    arcs: Vec<(PartId, PartId)>,
}

impl Dbg {
    /// The DBG of the given arcs (any order, repeats allowed).
    pub(crate) fn of(arcs: impl Iterator<Item = (u32, u32)>) -> Dbg {
        let mut arcs: Vec<(u32, u32)> = arcs.collect();
        arcs.sort_unstable();
        arcs.dedup();
        Dbg { arcs }
    }

    /// The arcs, sorted and distinct: a graph for [`crate::graph`].
    pub fn arcs(&self) -> &[(PartId, PartId)] {
        &self.arcs
    }

    /// This DBG with `more` arcs (any order, repeats allowed): merged into the sorted
    /// arcs, not sorted again with them.
    pub(crate) fn with(self, more: impl Iterator<Item = (u32, u32)>) -> Dbg {
        let more = Dbg::of(more).arcs;
        if more.is_empty() {
            return self;
        }
        let mut arcs = Vec::with_capacity(self.arcs.len() + more.len());
        let (mut a, mut b) = (self.arcs.iter().peekable(), more.iter().peekable());
        while let (Some(&&x), Some(&&y)) = (a.peek(), b.peek()) {
            arcs.push(x.min(y));
            if x <= y {
                a.next();
            }
            if y <= x {
                b.next();
            }
        }
        arcs.extend(a.chain(b));
        Dbg { arcs }
    }

    /// Whether part `a` is blocked by part `b`.
    pub fn has(&self, a: u32, b: u32) -> bool {
        self.arcs.binary_search(&(a, b)).is_ok()
    }

    /// The arcs out of part `p` (the parts blocking it), a contiguous run.
    pub fn blockers_of(&self, p: PartId) -> &[(PartId, PartId)] {
        crate::graph::out_of(&self.arcs, p)
    }

    /// This DBG with each of `arcs` (sorted, distinct) present exactly where `holds`
    /// says it is.
    pub(crate) fn redecided(
        &self,
        arcs: &[(PartId, PartId)],
        holds: impl Fn(&(PartId, PartId)) -> bool,
    ) -> Dbg {
        // One merge of the sorted arcs with the sorted re-decided ones.
        debug_assert!(arcs.windows(2).all(|w| w[0] < w[1]), "sorted, distinct");
        let mut out = Vec::with_capacity(self.arcs.len() + arcs.len());
        let mut rest = self.arcs.iter().peekable();
        for arc in arcs {
            while let Some(&&x) = rest.peek() {
                if x >= *arc {
                    break;
                }
                out.push(x);
                rest.next();
            }
            if rest.peek() == Some(&arc) {
                rest.next();
            }
            if holds(arc) {
                out.push(*arc);
            }
        }
        out.extend(rest);
        Dbg { arcs: out }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Pseudo-random arcs among 12 parts, repeats and all.
    fn arcs(seed: u64, count: usize) -> Vec<(u32, u32)> {
        let mut x = seed | 1;
        (0..count)
            .map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                ((x % 12) as u32, (x / 12 % 12) as u32)
            })
            .collect()
    }

    #[test]
    fn merged_arcs_are_those_sorted_afresh() {
        for seed in 1..50 {
            let (a, b) = (arcs(seed, 40), arcs(seed + 100, (seed % 7) as usize * 5));
            let joined = Dbg::of(a.iter().copied()).with(b.iter().copied());
            assert_eq!(joined, Dbg::of(a.iter().chain(&b).copied()));
            // Re-deciding keeps the other arcs and sets each re-decided one as told.
            let decided = Dbg::of(b.iter().copied()).arcs;
            let holds = |arc: &(u32, u32)| (arc.0 + arc.1).is_multiple_of(2);
            let redone = joined.redecided(&decided, holds);
            let expected = Dbg::of(
                joined
                    .arcs()
                    .iter()
                    .filter(|x| !decided.contains(x))
                    .chain(decided.iter().filter(|x| holds(x)))
                    .copied(),
            );
            assert_eq!(redone, expected);
        }
    }
}
