//! Geometry of record: triangle meshes, convex pieces (given, decomposed, or a
//! surface's faces), and the blocking cone of a pair of pieces.
//!
//! [`pair::blocking_cone`] is the one geometric query the blocking graphs are built
//! from; the tolerance it decides with is [`crate::model::Tolerance`].

pub mod axis;
pub mod cone;
pub mod contact;
pub mod convex;
pub mod decompose;
pub mod grid;
pub mod mesh;
pub mod pair;
pub mod sat;
pub mod surface;

pub use cone::Cone;
pub use convex::ConvexPiece;
pub use mesh::TriMesh;
pub use pair::{
    blocking_cone, blocking_cone_apart, difference_relation, enclosing_cone, separation,
    separation_by_axes, PairRelation, Separation,
};

/// Vectors and points (f64), the type parry uses.
pub type Vec3 = parry3d_f64::math::Vector;

/// Two unit vectors completing `n` to a right-handed orthonormal frame.
pub fn basis(n: Vec3) -> (Vec3, Vec3) {
    let u = n.any_orthonormal_vector();
    (u, n.cross(u))
}

/// Hash maps and sets with a fast, fixed hash: geometry keys (vertex bits, index
/// pairs) need no protection against adversarial collisions.
pub type FastMap<K, V> = std::collections::HashMap<K, V, foldhash::fast::FixedState>;
pub type FastSet<K> = std::collections::HashSet<K, foldhash::fast::FixedState>;

/// The axis-aligned box from `lo` to `hi`, for tests.
#[cfg(test)]
pub(crate) fn block(lo: Vec3, hi: Vec3) -> ConvexPiece {
    let corners: Vec<Vec3> = (0..8)
        .map(|i| {
            Vec3::new(
                if i & 1 == 0 { lo.x } else { hi.x },
                if i & 2 == 0 { lo.y } else { hi.y },
                if i & 4 == 0 { lo.z } else { hi.z },
            )
        })
        .collect();
    ConvexPiece::hull(&corners).unwrap()
}

/// A xorshift generator of numbers in [0, 1), for tests that need reproducible
/// random geometry.
#[cfg(test)]
pub(crate) fn uniform(mut s: u64) -> impl FnMut() -> f64 {
    move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s % 1_000_000) as f64 / 1e6
    }
}

/// A unit vector spread evenly over the sphere, from two of `rnd`'s numbers.
#[cfg(test)]
pub(crate) fn unit_vector(rnd: &mut impl FnMut() -> f64) -> Vec3 {
    let (z, a) = (2.0 * rnd() - 1.0, 2.0 * std::f64::consts::PI * rnd());
    let r = (1.0 - z * z).sqrt();
    Vec3::new(r * a.cos(), r * a.sin(), z)
}

/// The inward normals of a cone about `axis`, `sides` of them at `tilt` from
/// it, each turned about the axis by up to `jitter` of a side.
#[cfg(test)]
pub(crate) fn ring_of_normals(
    rnd: &mut impl FnMut() -> f64,
    axis: Vec3,
    tilt: f64,
    sides: usize,
    jitter: f64,
) -> Vec<Vec3> {
    let (u, w) = basis(axis);
    (0..sides)
        .map(|k| {
            let phi = 2.0 * std::f64::consts::PI * (k as f64 + jitter * rnd()) / sides as f64;
            axis * tilt.cos() + (u * phi.cos() + w * phi.sin()) * tilt.sin()
        })
        .collect()
}

/// `count` cones of [`ring_of_normals`] about random axes, each at a tilt of
/// `tilt.0` plus up to `tilt.1`, with `sides.0` sides plus up to `sides.1`.
#[cfg(test)]
pub(crate) fn ring_cones(
    rnd: &mut impl FnMut() -> f64,
    count: usize,
    tilt: (f64, f64),
    sides: (usize, usize),
) -> Vec<Cone> {
    (0..count)
        .map(|_| {
            let axis = unit_vector(rnd);
            let tilt = tilt.0 + tilt.1 * rnd();
            let sides = sides.0 + (rnd() * sides.1 as f64) as usize;
            Cone::from_normals(ring_of_normals(rnd, axis, tilt, sides, 0.5))
        })
        .collect()
}
