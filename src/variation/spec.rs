//! The `"tolerances"` key of a manifest or a 2D assembly, as written.
//!
//! ```json
//! "tolerances": {
//!   "zone": [-0.01, 0.01],
//!   "parts": {"peg": {"zone": [-0.02, 0.0],
//!                     "faces": [{"face": {"normal": [1, 0]}, "zone": [-0.05, 0.0]}]}},
//!   "relations": [{"parts": ["base", "peg"],
//!                  "constraints": [[{"normal": [0, 1]}, {"normal": [0, -1]}],
//!                                  [{"at": [2, 1]}, {"normal": [1, 0]}]]}]}
//! ```
//! A zone `[lo, hi]` is how far a face plane may lie from its nominal place along its
//! outer normal (user units, `lo <= 0 <= hi`: the loaded geometry is an instance).
//! `zone` sets it for every face of every part, a part's `zone` for its faces, and
//! `faces` for single faces, each measured from the face's nominal place or `from` a
//! parallel datum face of the part (then it moves with the datum, and by its zone
//! beyond). A constraint names two features, the first of the
//! relation's first part, the second of its second: two parallel faces keep their
//! distance, or a vertex keeps its distance from a face; written
//! `{"between": [a, b], "zone": [lo, hi]}`, the distance may vary that much. A face is named by its outer
//! `normal` (and, where several faces share it, a point it goes `through`) or, in 2D,
//! by `polygon` and `edge` (1-based, the edge from that vertex to the next); a vertex
//! by the point it is `at` or, in 2D, by `polygon` and `vertex`. `piece` (1-based)
//! narrows either to one convex piece of the part.

use serde::Deserialize;
use std::collections::BTreeMap;

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    pub zone: Option<[f64; 2]>,
    #[serde(default)]
    pub parts: BTreeMap<String, PartSpec>,
    #[serde(default)]
    pub relations: Vec<RelationSpec>,
}

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PartSpec {
    pub zone: Option<[f64; 2]>,
    #[serde(default)]
    pub faces: Vec<FaceZone>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaceZone {
    pub face: Feature,
    pub zone: [f64; 2],
    /// A parallel face of the same part the zone is measured from (a datum, §8:
    /// several coordinate systems per part): the face moves with it, and by its
    /// own zone beyond.
    pub from: Option<Feature>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RelationSpec {
    pub parts: [String; 2],
    pub constraints: Vec<Constraint>,
}

/// Two features keeping their distance: exactly (`[a, b]`), or within a zone
/// (`{"between": [a, b], "zone": [lo, hi]}`, a "floating" assembly).
#[derive(Clone, Debug, Deserialize)]
#[serde(untagged)]
pub enum Constraint {
    Fixed([Feature; 2]),
    Spaced(Spaced),
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spaced {
    pub between: [Feature; 2],
    pub zone: [f64; 2],
}

impl Constraint {
    pub fn features(&self) -> &[Feature; 2] {
        match self {
            Constraint::Fixed(f) | Constraint::Spaced(Spaced { between: f, .. }) => f,
        }
    }

    pub fn features_mut(&mut self) -> &mut [Feature; 2] {
        match self {
            Constraint::Fixed(f) | Constraint::Spaced(Spaced { between: f, .. }) => f,
        }
    }

    /// How far the distance may differ from nominal: for a vertex and a face, the
    /// vertex's distance out along the face's normal; for two faces, the second's
    /// from the first along the first's normal.
    pub fn zone(&self) -> Option<[f64; 2]> {
        match self {
            Constraint::Fixed(_) => None,
            Constraint::Spaced(s) => Some(s.zone),
        }
    }
}

/// A face or a vertex of a part, as a user names it.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Feature {
    /// The part's piece (1-based, in the order the input gives them) the feature is
    /// on, where naming it narrows the choice.
    pub piece: Option<usize>,
    pub normal: Option<Vec<f64>>,
    pub through: Option<Vec<f64>>,
    pub at: Option<Vec<f64>>,
    pub polygon: Option<usize>,
    pub edge: Option<usize>,
    pub vertex: Option<usize>,
}

impl Feature {
    pub fn is_vertex(&self) -> bool {
        self.at.is_some() || self.vertex.is_some()
    }

    /// The 2D names (`polygon` with `edge` or `vertex`) as points and normals, from
    /// the polygons of the part as the file gives them.
    pub fn resolve_polygon(&mut self, polygons: &[Vec<[f64; 2]>]) -> Result<(), String> {
        let Some(k) = self.polygon else {
            return if self.edge.is_some() || self.vertex.is_some() {
                Err("an edge or vertex index needs its \"polygon\"".into())
            } else {
                Ok(())
            };
        };
        let ring = k
            .checked_sub(1)
            .and_then(|k| polygons.get(k))
            .ok_or(format!("no polygon {k} (the part has {})", polygons.len()))?;
        let n = ring.len();
        let index = |i: usize, what: &str| {
            i.checked_sub(1)
                .filter(|&i| i < n)
                .ok_or(format!("polygon {k} has no {what} {i} (it has {n})"))
        };
        match (self.edge, self.vertex) {
            (Some(e), None) => {
                let e = index(e, "edge")?;
                let (p, q) = (ring[e], ring[(e + 1) % n]);
                // The polygon's turning sense decides which side is out.
                let area: f64 = (0..n)
                    .map(|i| {
                        let (a, b) = (ring[i], ring[(i + 1) % n]);
                        a[0] * b[1] - a[1] * b[0]
                    })
                    .sum();
                let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
                let out = if area > 0.0 { [dy, -dx] } else { [-dy, dx] };
                self.normal = Some(out.to_vec());
                self.through = Some(vec![(p[0] + q[0]) / 2.0, (p[1] + q[1]) / 2.0]);
            }
            (None, Some(v)) => self.at = Some(ring[index(v, "vertex")?].to_vec()),
            _ => return Err("a polygon names either an \"edge\" or a \"vertex\"".into()),
        }
        self.piece = Some(k);
        self.polygon = None;
        self.edge = None;
        self.vertex = None;
        Ok(())
    }
}
