//! A blocking region on the sphere of directions: an open convex cone, as the
//! arrangement and the blocking graphs see it (facets on great circles, membership
//! within the angle tolerance). Every kind of region so far is one (a pair's cone over
//! its Minkowski difference, a contact's half-space) or a union of them, which the
//! arrangement takes as such ([`crate::sphere::DirectionSpace::arrange`]).

use super::Vec3;
use crate::model::tolerance::{PARALLEL, UNIT_ROUNDING};

/// An open convex cone `{d : m·d > 0 for every normal m}` of blocked directions.
#[derive(Clone, Debug, PartialEq)]
pub struct Cone {
    /// The facets' inward unit normals, then per facet a box (min, max corners)
    /// holding the facet's arc on the unit sphere: the arc between two extreme rays
    /// for a pointed cone, the whole circle otherwise. One allocation: the distant
    /// pairs keep their cones by the million.
    facets: Box<[Vec3]>,
}

impl Cone {
    /// The facets' inward unit normals.
    pub fn normals(&self) -> &[Vec3] {
        &self.facets[..self.facets.len() / 3]
    }

    /// Per facet, the box (min, max corners) holding its arc on the unit sphere.
    fn arc_bounds(&self) -> impl Iterator<Item = [Vec3; 2]> + '_ {
        self.facets[self.facets.len() / 3..]
            .chunks_exact(2)
            .map(|b| [b[0], b[1]])
    }

    /// Each facet's normal with a box (min, max corners) holding its arc on the unit
    /// sphere.
    pub fn facets(&self) -> impl Iterator<Item = (Vec3, [Vec3; 2])> + '_ {
        self.normals().iter().copied().zip(self.arc_bounds())
    }

    /// Whether `d` is blocked, deeper than `angle_tol` inside every facet.
    pub fn contains(&self, d: Vec3, angle_tol: f64) -> bool {
        self.normals().iter().all(|m| m.dot(d) > angle_tol)
    }

    /// Whether `d + δ·s` is blocked for every small enough δ > 0: facets on which `d`
    /// lies (within `angle_tol`) are decided by the side `s`. This is the crossing rule
    /// that gives the cell beside an edge or vertex.
    pub fn contains_beside(&self, d: Vec3, s: Vec3, angle_tol: f64) -> bool {
        self.normals().iter().all(|m| {
            let v = m.dot(d);
            v > angle_tol || (v >= -angle_tol && m.dot(s) > 0.0)
        })
    }

    /// Whether `d` is in the closure of the cone (within `angle_tol`).
    pub fn touches(&self, d: Vec3, angle_tol: f64) -> bool {
        self.normals().iter().all(|m| m.dot(d) >= -angle_tol)
    }

    /// Whether `d` is in the closure of the cone and within `near` of a facet's
    /// plane, in one pass that stops at the first facet `d` is outside of.
    pub fn on_boundary(&self, d: Vec3, near: f64) -> bool {
        let mut on = false;
        for m in self.normals() {
            let v = m.dot(d);
            if v < -near {
                return false;
            }
            on |= v <= near;
        }
        on
    }

    /// How far `d` is from the nearest of the cone's facet planes: a lower bound on
    /// the angle from `d` to the cone's boundary.
    pub fn boundary_distance(&self, d: Vec3) -> f64 {
        self.normals()
            .iter()
            .map(|m| m.dot(d).abs())
            .fold(f64::INFINITY, f64::min)
    }

    /// How far `d` is outside the cone: the largest `-m·d` (negative when inside).
    pub fn clearance(&self, d: Vec3) -> f64 {
        self.normals()
            .iter()
            .map(|m| -m.dot(d))
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// The cone with only the facets that bound it, or `None` where it holds no
    /// direction, so that it blocks nowhere on either side of any boundary: the
    /// contact cone of pieces interfering deeply (accepted interference) has a facet
    /// for every plane of their Minkowski difference within reach of the origin,
    /// thousands for curved pieces, of which a few bound it, or planes that surround
    /// the origin, or a facet and its opposite (flat pieces in one plane, whose
    /// cone no direction is inside of, within the tolerance or beside).
    ///
    /// Otherwise from the hull K of the facet normals, by parry's GJK and EPA over
    /// its support function: where K holds the origin deeper than `angle_tol` (EPA's
    /// inner hull does, so K does), every direction is more than that outside some facet
    /// ([`Cone::contains_beside`] asks `m·d ≥ −angle_tol` of every one), and there is
    /// no direction. Where the origin is outside K, the direction `c` to its nearest
    /// point has `c·m > 0` for every normal `m` (checked, with a margin), so the
    /// facets that bound the cone are the corners of the normals centrally projected
    /// on `c·x = 1`; a normal inside is a positive combination of the others with
    /// weights adding to at least one (they are unit vectors), so its facet holds
    /// wherever theirs do, within the tolerance too. Otherwise (fewer than four facets,
    /// the origin near K's boundary) the cone is kept as it is.
    pub fn essential(self, angle_tol: f64) -> Option<Cone> {
        use parry3d_f64::query::{gjk::VoronoiSimplex, point};
        let bits = |m: Vec3| m.to_array().map(f64::to_bits);
        let known: super::FastSet<[u64; 3]> = self.normals().iter().map(|m| bits(*m)).collect();
        if self.normals().iter().any(|m| known.contains(&bits(-*m))) {
            return None;
        }
        if self.normals().len() < 4 {
            return Some(self);
        }
        let hull = super::convex::PointHull(self.normals());
        let nearest = point::local_point_projection_on_support_map(
            &hull,
            &mut VoronoiSimplex::new(),
            Vec3::ZERO,
            false,
        );
        if nearest.is_inside {
            return (nearest.point.length() <= angle_tol + PARALLEL).then_some(self);
        }
        let c = nearest.point.normalize_or_zero();
        let seen = self
            .normals()
            .iter()
            .map(|m| m.dot(c))
            .fold(f64::INFINITY, f64::min);
        if seen <= PARALLEL.sqrt() {
            return Some(self);
        }
        let (u, w) = super::basis(c);
        let projected: Vec<[f64; 2]> = self
            .normals()
            .iter()
            .map(|m| [m.dot(u) / m.dot(c), m.dot(w) / m.dot(c)])
            .collect();
        let mut kept = vec![false; self.normals().len()];
        for k in super::convex::hull_2d(&projected) {
            kept[k] = true;
        }
        let (normals, arc_bounds) = self
            .facets()
            .zip(kept)
            .filter_map(|(facet, kept)| kept.then_some(facet))
            .unzip();
        Some(Cone::with_arcs(normals, arc_bounds))
    }

    /// Whether two cones have the same facets (to [`UNIT_ROUNDING`]), in any order.
    pub fn same_as(&self, other: &Cone) -> bool {
        let covers = |a: &Cone, b: &Cone| {
            a.normals().iter().all(|m| {
                b.normals()
                    .iter()
                    .any(|n| (*m - *n).length() < UNIT_ROUNDING)
            })
        };
        covers(self, other) && covers(other, self)
    }

    /// A box holding the cone's directions on the unit sphere: its facets' arcs, and
    /// the axis directions it contains (where a region's extent is not on its boundary).
    pub fn region_bounds(&self, angle_tol: f64) -> [Vec3; 2] {
        let mut lo = Vec3::splat(f64::INFINITY);
        let mut hi = Vec3::splat(f64::NEG_INFINITY);
        for [a, b] in self.arc_bounds() {
            lo = lo.min(a);
            hi = hi.max(b);
        }
        for axis in [
            Vec3::X,
            Vec3::Y,
            Vec3::Z,
            Vec3::NEG_X,
            Vec3::NEG_Y,
            Vec3::NEG_Z,
        ] {
            if self.touches(axis, angle_tol) {
                lo = lo.min(axis);
                hi = hi.max(axis);
            }
        }
        [lo, hi]
    }

    /// The cone of the reversed pair (`b` moving, `a` staying): `-C`.
    pub fn reversed(&self) -> Cone {
        let (normals, bounds) = self.facets.split_at(self.normals().len());
        let facets = normals
            .iter()
            .map(|m| -*m)
            .chain(bounds.chunks_exact(2).flat_map(|b| [-b[1], -b[0]]))
            .collect();
        Cone { facets }
    }

    /// A cone whose facets' arcs are not known: each may span its whole circle.
    pub(crate) fn with_arcs(mut normals: Vec<Vec3>, arc_bounds: Vec<[Vec3; 2]>) -> Cone {
        debug_assert_eq!(normals.len(), arc_bounds.len());
        normals.reserve_exact(2 * arc_bounds.len());
        normals.extend(arc_bounds.into_iter().flatten());
        Cone {
            facets: normals.into_boxed_slice(),
        }
    }

    /// A cone whose facets' arcs are not known: each may span its whole circle.
    pub fn from_normals(normals: Vec<Vec3>) -> Cone {
        let arc_bounds = normals.iter().map(|m| circle_bounds(*m)).collect();
        Cone::with_arcs(normals, arc_bounds)
    }
}

/// The box holding the great circle with unit normal `n`.
fn circle_bounds(n: Vec3) -> [Vec3; 2] {
    let e = (Vec3::ONE - n * n).max(Vec3::ZERO).powf(0.5) + Vec3::splat(PARALLEL);
    [-e, e]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::{uniform, unit_vector};
    use std::f64::consts::PI;

    /// Pointed cones of a few facets with hundreds of implied ones mixed in (unit
    /// positive combinations of the facets, as a curved contact's planes are): the
    /// essential cone keeps exactly the facets, in their order, and blocks the same
    /// directions, also within the tolerance of its boundary.
    #[test]
    fn the_essential_cone_drops_implied_facets_only() {
        let mut rnd = uniform(0x9e37_79b9_7f4a_7c15);
        let angle = 1e-6;
        for _ in 0..200 {
            let axis = unit_vector(&mut rnd);
            let (u, w) = crate::geom::basis(axis);
            let sides = 3 + (rnd() * 6.0) as usize;
            let tilt = 0.2 + 1.2 * rnd();
            let facets: Vec<Vec3> = (0..sides)
                .map(|k| {
                    let phi = 2.0 * PI * (k as f64 + 0.6 * rnd()) / sides as f64;
                    axis * tilt.cos() + (u * phi.cos() + w * phi.sin()) * tilt.sin()
                })
                .collect();
            let mut normals = facets.clone();
            for _ in 0..300 {
                let implied: Vec3 = facets.iter().map(|f| *f * rnd()).sum();
                normals.insert((rnd() * normals.len() as f64) as usize, implied.normalize());
            }
            let cone = Cone::from_normals(normals);
            let essential = cone.clone().essential(angle).expect("a pointed cone");
            let order: Vec<Vec3> = cone
                .normals()
                .iter()
                .copied()
                .filter(|m| facets.contains(m))
                .collect();
            assert_eq!(essential.normals(), &order[..]);
            for _ in 0..500 {
                // Directions spread over the sphere, and near the cone's boundary.
                let d = if rnd() < 0.5 {
                    unit_vector(&mut rnd)
                } else {
                    let f = facets[(rnd() * sides as f64) as usize];
                    (unit_vector(&mut rnd) + f * (4.0 * rnd() - 2.0)).normalize()
                };
                let s = unit_vector(&mut rnd);
                assert_eq!(cone.contains(d, angle), essential.contains(d, angle));
                assert_eq!(
                    cone.contains_beside(d, s, angle),
                    essential.contains_beside(d, s, angle)
                );
            }
        }
    }

    /// Contact planes all around the origin (normals spread over the sphere) leave no
    /// direction: no sampled direction is within the tolerance of every facet, so the
    /// cone blocks nowhere and is dropped; so is one with a facet and its opposite; a
    /// cone of fewer than four other facets is kept.
    #[test]
    fn surrounding_contact_planes_leave_no_direction() {
        let mut rnd = uniform(0x2545_f491_4f6c_dd1d);
        let angle = 1e-6;
        let mut dropped = 0;
        for _ in 0..100 {
            let count = 6 + (rnd() * 60.0) as usize;
            let normals: Vec<Vec3> = (0..count).map(|_| unit_vector(&mut rnd)).collect();
            let cone = Cone::from_normals(normals);
            match cone.clone().essential(angle) {
                None => {
                    dropped += 1;
                    for _ in 0..2000 {
                        assert!(!cone.touches(unit_vector(&mut rnd), angle));
                    }
                }
                // Spread normals may leave a cone; it then blocks what it did.
                Some(kept) => {
                    for _ in 0..2000 {
                        let d = unit_vector(&mut rnd);
                        assert_eq!(cone.contains(d, angle), kept.contains(d, angle));
                    }
                }
            }
        }
        assert!(dropped > 80, "only {dropped} of 100 dropped");
        let three = Cone::from_normals(vec![Vec3::X, Vec3::Y, -Vec3::X - Vec3::Y]);
        assert_eq!(three.clone().essential(angle), Some(three));
        // A facet and its opposite: blocked nowhere, beside no direction either.
        let n = unit_vector(&mut rnd);
        let slab = Cone::from_normals(vec![n, unit_vector(&mut rnd), -n]);
        for _ in 0..2000 {
            let (d, s) = (unit_vector(&mut rnd), unit_vector(&mut rnd));
            let d = (d - n * n.dot(d) * rnd()).normalize();
            assert!(!slab.contains(d, angle) && !slab.contains_beside(d, s, angle));
        }
        assert_eq!(slab.essential(angle), None);
        // Six normals along ± the axes: nothing is within the tolerance of all of them.
        let around = Cone::from_normals(vec![
            Vec3::X,
            -Vec3::X,
            Vec3::Y,
            -Vec3::Y,
            Vec3::Z,
            -Vec3::Z,
        ]);
        assert_eq!(around.essential(angle), None);
    }
}
