//! The one tolerance rule, the model size it is relative to, and the model frame.
//!
//! **The rule.** Two pieces whose Minkowski difference comes within [`Tolerance::length`]
//! of the origin touch; deeper interference is an overlap. For directions the same rule
//! reads: a direction within [`Tolerance::angle`] radians of a contact plane slides, it
//! is not blocked (a sweep that close to a plane penetrates at most about `length` over
//! the size of the model).
//!
//! **The size.** `length = relative × size`, where the size is pose-invariant: twice the
//! largest distance of a vertex from the area-weighted centroid of all surfaces (the
//! diameter of that bounding sphere). It is computed once, from the meshes as loaded,
//! and never from axis-aligned boxes, so the tolerance is the same in every pose.
//!
//! **The frame.** Geometry is computed in model units: coordinates translated by a
//! centre and multiplied by a power of two that brings the size near 1. Scaling by a
//! power of two is exact, so a model and its copy scaled by 2^k compute the same
//! numbers, and the absolute epsilons inside parry's queries see the same magnitudes
//! whatever the user's units. Lengths shown to users go back through [`Frame`].
//!
//! Every slack derived from the rule is a named method here, with its reason; the
//! constants for rounding of unit vectors are the only other thresholds.

use crate::geom::{TriMesh, Vec3};

/// The default length tolerance, relative to the model size.
pub const DEFAULT_RELATIVE_TOLERANCE: f64 = 1e-6;

/// Rounding of unit-length quantities (normals, edge directions, their products):
/// two unit vectors closer than this are the same direction. Independent of the
/// model, since unit vectors are.
pub const UNIT_ROUNDING: f64 = 1e-12;

/// Rounding of coordinates computed twice (the same corner from two faces), relative
/// to the extent of the points: such points are one.
pub const COORDINATE_ROUNDING: f64 = 1e-10;

/// Rounding of a coordinate placed once more (a copy of a part translated, then
/// brought into the model frame), relative to the model size: a few units in the last
/// place of a coordinate, which the frame keeps near the size. Pieces whose vertices
/// agree this closely are translates of one shape: far below the tolerance, as is
/// the rounding any change of pose brings.
pub const PLACEMENT_ROUNDING: f64 = 16.0 * f64::EPSILON;

/// A cross product of unit vectors shorter than this has no reliable direction: the
/// two are parallel for every test built on the product (separating axes).
pub const PARALLEL: f64 = 1e-9;

/// The length unit of the user's coordinates (after `--scale`), when known: from
/// `--units`, a manifest's `units`, or a URDF (metres). Only what lengths are
/// shown in: geometry never depends on it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Units {
    Mm,
    Cm,
    M,
    In,
}

impl Units {
    pub const NAMES: &'static str = "mm, cm, m, in";

    pub fn name(self) -> &'static str {
        match self {
            Units::Mm => "mm",
            Units::Cm => "cm",
            Units::M => "m",
            Units::In => "in",
        }
    }
}

impl std::str::FromStr for Units {
    type Err = String;

    fn from_str(s: &str) -> Result<Units, String> {
        match s {
            "mm" => Ok(Units::Mm),
            "cm" => Ok(Units::Cm),
            "m" => Ok(Units::M),
            "in" => Ok(Units::In),
            _ => Err(format!("unknown units '{s}' (known: {})", Units::NAMES)),
        }
    }
}

/// A length in the user's units, with the unit when known: `3.050e-5 mm`.
pub fn show_length(length: f64, units: Option<Units>) -> String {
    match units {
        Some(u) => format!("{length:.3e} {}", u.name()),
        None => format!("{length:.3e}"),
    }
}

/// The contact tolerance of one model, in model units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    relative: f64,
    size: f64,
    /// Model units per user unit (the frame's scale).
    unit: f64,
    /// Interference the user accepts as contact (model units; 0 when none).
    interference: f64,
    /// What the user's unit is called, when known.
    units: Option<Units>,
}

impl Tolerance {
    /// The tolerance `relative × size`, for a model of `size` (model units), whose
    /// frame has `unit` model units per user unit.
    pub fn new(relative: f64, size: f64, unit: f64) -> Tolerance {
        Tolerance {
            relative,
            size,
            unit,
            interference: 0.0,
            units: None,
        }
    }

    /// The same tolerance, showing lengths in `units`.
    pub fn in_units(self, units: Option<Units>) -> Tolerance {
        Tolerance { units, ..self }
    }

    pub fn units(&self) -> Option<Units> {
        self.units
    }

    /// A model length as the user reads it: in the user's units, with the unit.
    pub fn show(&self, length: f64) -> String {
        show_length(self.to_user(length), self.units)
    }

    /// A model volume as the user reads it.
    pub fn show_volume(&self, volume: f64) -> String {
        let v = self.to_user_volume(volume);
        match self.units {
            Some(u) => format!("{v:.6e} {}³", u.name()),
            None => format!("{v:.6e}"),
        }
    }

    /// The same tolerance, with interference up to `relative × size` accepted as
    /// contact (`--interference`): modelled overlaps (a dowel in a hole the panel's
    /// mesh lacks) then touch instead of refusing the pose. Directions keep the angle.
    pub fn with_interference(self, relative: f64) -> Tolerance {
        Tolerance {
            interference: relative * self.size,
            ..self
        }
    }

    /// The accepted interference relative to the size, when one is accepted beyond
    /// the contact tolerance: every answer says so.
    pub fn accepted_interference(&self) -> Option<f64> {
        (self.interference > self.length()).then(|| self.interference / self.size)
    }

    /// Pieces interfering by at most this much touch, apart by more they do not: the
    /// contact tolerance, or the accepted interference where that is larger.
    pub fn contact(&self) -> f64 {
        self.length().max(self.interference)
    }

    /// The relative tolerance as the user gave it.
    pub fn relative(&self) -> f64 {
        self.relative
    }

    /// The pose-invariant model size (model units).
    pub fn size(&self) -> f64 {
        self.size
    }

    /// Interference of at most this much is contact, a gap of more is apart.
    pub fn length(&self) -> f64 {
        self.relative * self.size
    }

    /// A direction within this many radians of a contact plane slides along it.
    pub fn angle(&self) -> f64 {
        self.relative
    }

    /// Vertices of one mesh closer than this are one point (the contact rule within a
    /// part: an export's rounding is no gap).
    pub fn weld(&self) -> f64 {
        self.length()
    }

    /// How near another piece an edge must come to take part in a contact cone: both
    /// pieces may be off by the tolerance, so twice it.
    pub fn contact_reach(&self) -> f64 {
        2.0 * self.contact()
    }

    /// How far a concave mesh face may be from its part's hull (or a merged piece
    /// from the union of its parts) and still count as on it: the contact tolerance
    /// itself, never more, so that replacing a part by its hull changes no contact.
    pub fn convexity_slack(&self) -> f64 {
        self.length()
    }

    /// Rounding allowance for points clipped by planes in the exact decomposition:
    /// far below the contact tolerance, so that no clip changes a contact.
    pub fn clipping(&self) -> f64 {
        self.length() * 1e-3
    }

    /// How far a replayed motion goes: three model sizes take every piece past every
    /// other.
    pub fn sweep_length(&self) -> f64 {
        3.0 * self.size
    }

    /// A boundary passes through a point when a facet comes this near it: vertices
    /// are merged crossings up to a few angles apart, each decided within one.
    pub fn near_boundary(&self) -> f64 {
        4.0 * self.angle()
    }

    /// Face witnesses step from an edge into the face by no less than this: nearer, a
    /// direction is as good as on the edge.
    pub fn face_step(&self) -> f64 {
        16.0 * self.angle()
    }

    /// A face's witness must be free with this margin against every cone that could
    /// block it: twice the angle, so that neither side's tolerance decides it.
    pub fn free_margin(&self) -> f64 {
        2.0 * self.angle()
    }

    /// Boxes around arcs and cones on the sphere grow by this, so that a point decided
    /// within the angle of either side is found in both.
    pub fn box_margin(&self) -> f64 {
        2.0 * self.angle()
    }

    /// A piece of an arc shorter than this at the end of a partial boundary is a
    /// sliver of the tolerance (vertices are merged a few angles apart).
    pub fn sliver(&self) -> f64 {
        8.0 * self.angle()
    }

    /// An overlap this shallow against the model may be CAD interference, and a
    /// tolerance is worth suggesting; a deeper one means the parts overlap.
    pub fn suggestable_overlap(&self) -> f64 {
        1e-3 * self.size
    }

    /// A point a user types to name a face or vertex (rounded to a few digits)
    /// names the feature within this much of it.
    pub fn selection(&self) -> f64 {
        1e-3 * self.size
    }

    /// Two axes of revolution this near (apart, or over the model size in angle) are
    /// one line: two parts' tessellations of one cylinder agree far better, and a
    /// product's distinct axes are farther apart.
    pub fn coaxial(&self) -> f64 {
        1e-3 * self.size
    }

    /// A normal a user types names a face within this many radians of it.
    pub fn selection_angle(&self) -> f64 {
        1e-3
    }

    /// A model length from the user's units.
    pub fn to_model(&self, length: f64) -> f64 {
        length * self.unit
    }

    /// Above 1e-3 of the model size, interference that deep counts as contact and
    /// parts pass through features that small: worth a warning.
    pub fn is_coarse(&self) -> bool {
        self.relative > 1e-3
    }

    /// A model length in the user's units.
    pub fn to_user(&self, length: f64) -> f64 {
        length / self.unit
    }

    /// A model volume in the user's units.
    pub fn to_user_volume(&self, volume: f64) -> f64 {
        volume / self.unit.powi(3)
    }

    /// The relative tolerance (rounded up to one significant digit, with a quarter
    /// more for rounding of the pieces) that accepts an interference of `depth`.
    pub fn accepting(&self, depth: f64) -> f64 {
        let x = 1.25 * depth / self.size;
        let unit = 10f64.powf(x.log10().floor());
        (x / unit).ceil() * unit
    }
}

/// Where model coordinates come from: `model = (user − origin) × unit`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    pub origin: Vec3,
    /// A power of two.
    pub unit: f64,
}

impl Frame {
    /// The frame of points whose model size is `size` about `centre` (user units):
    /// the centre rounded to a grid of 1/256 of the size (so that most subtractions
    /// are exact), and the power of two nearest to 1/size.
    pub fn of(centre: Vec3, size: f64) -> Frame {
        let unit = (-size.log2().round()).exp2();
        let grid = 256.0 * unit;
        Frame {
            origin: (centre * grid).round() / grid,
            unit,
        }
    }

    pub fn to_model(&self, p: Vec3) -> Vec3 {
        (p - self.origin) * self.unit
    }

    pub fn to_user(&self, p: Vec3) -> Vec3 {
        p / self.unit + self.origin
    }
}

/// The pose-invariant size of a set of triangle meshes and its centre: the
/// area-weighted centroid of the triangles, and twice the largest distance of a vertex
/// from it. `None` when there is no vertex.
pub fn model_size<'a>(meshes: impl Iterator<Item = &'a TriMesh> + Clone) -> Option<(Vec3, f64)> {
    let (mut weighted, mut area, mut sum, mut count) = (Vec3::ZERO, 0.0, Vec3::ZERO, 0usize);
    for m in meshes.clone() {
        for t in &m.triangles {
            let [a, b, c] = t.map(|i| m.vertices[i as usize]);
            let w = (b - a).cross(c - a).length();
            weighted += (a + b + c) * (w / 3.0);
            area += w;
        }
        sum += m.vertices.iter().copied().sum::<Vec3>();
        count += m.vertices.len();
    }
    if count == 0 {
        return None;
    }
    let centre = if area > 0.0 {
        weighted / area
    } else {
        sum / count as f64
    };
    let radius = meshes
        .flat_map(|m| m.vertices.iter())
        .map(|v| (*v - centre).length())
        .fold(0.0, f64::max);
    Some((centre, 2.0 * radius))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tetra(shift: Vec3, s: f64) -> TriMesh {
        TriMesh {
            vertices: [Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z]
                .map(|v| v * s + shift)
                .to_vec(),
            triangles: vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
        }
    }

    #[test]
    fn the_size_does_not_depend_on_the_pose() {
        let a = tetra(Vec3::new(3.0, -1.0, 2.0), 1.0);
        let (_, s0) = model_size([&a].into_iter()).unwrap();
        let q = parry3d_f64::glamx::DQuat::from_euler(
            parry3d_f64::glamx::EulerRot::XYZ,
            0.3,
            1.1,
            -0.7,
        );
        let mut b = a.clone();
        b.map_vertices(|v| q * v + Vec3::new(10.0, 0.0, -5.0));
        let (_, s1) = model_size([&b].into_iter()).unwrap();
        assert!((s0 - s1).abs() <= 1e-12 * s0, "{s0} vs {s1}");
    }

    #[test]
    fn frames_of_scaled_models_by_powers_of_two_agree_exactly() {
        let a = tetra(Vec3::new(0.1, 0.7, -0.3), 1.0);
        let b = tetra(Vec3::new(0.1, 0.7, -0.3) * 1024.0, 1024.0);
        let (ca, sa) = model_size([&a].into_iter()).unwrap();
        let (cb, sb) = model_size([&b].into_iter()).unwrap();
        let (fa, fb) = (Frame::of(ca, sa), Frame::of(cb, sb));
        for (p, q) in a.vertices.iter().zip(&b.vertices) {
            assert_eq!(fa.to_model(*p), fb.to_model(*q));
        }
        assert!((0.5..=2.0).contains(&(sa * fa.unit)));
    }

    #[test]
    fn accepting_tolerances_accept() {
        let t = Tolerance::new(1e-6, 2.0, 1.0);
        for depth in [3.05e-5, 2.6e-5, 1e-7, 4.4e-4] {
            let r = t.accepting(depth);
            assert!(Tolerance::new(r, 2.0, 1.0).length() >= depth, "{depth} {r}");
        }
    }
}
