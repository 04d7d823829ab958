//! The cone index: which cones may meet a direction, by a cube-map grid.

use crate::geom::{Cone, Vec3};
use crate::model::tolerance::PARALLEL;
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::OnceLock;

/// A cube-map grid over the sphere listing, per grid cell, the cones that may meet it:
/// point queries then test a few cones instead of all of them. A cell's list is made
/// on its first query (queries often touch few cells: a plan on a grid of cubes asks
/// about a thousand of 13,824), from the cones' facet normals kept in one flat list.
/// Of those, the cones whose boundary may pass near the cell are listed apart: a
/// large cone (a curved part's, of hundreds of facets) holds most cells it meets
/// deep inside, and a query there need not test its facets one by one. Where many
/// cones cross a cell (small cones crowding about a few directions: the face pairs
/// of surfaces interfering along a dowel's axis), a query goes on to the cell's
/// quarters, made when first reached, down to the cones' own size.
pub struct ConeIndex {
    resolution: usize,
    /// How far (a sine) outside a cone a cell may be and still be listed as meeting it.
    margin: f64,
    /// How deep inside every facet a cone must hold a cell not to be listed as
    /// crossing it.
    depth: f64,
    /// The cones' facet normals, cone `k`'s at `normals[offsets[k]..offsets[k + 1]]`.
    normals: Vec<Vec3>,
    offsets: Vec<u32>,
    /// Per cone, a cap about its facets' mean: the axis, and the sine and cosine of
    /// the least angle α from the axis to a facet plane (negative where the axis is
    /// outside a facet).
    inner: Vec<(Vec3, f64, f64)>,
    cells: Vec<Cell>,
}

/// A square `[u, u + width] × [v, v + width]` of a cube face's coordinates, with the
/// cones that may meet it and those that may cross it, each listed on first use, and
/// its quarters.
struct Cell {
    face: u8,
    corner: (f64, f64),
    width: f64,
    /// The centre and the sine of the angular radius of a cap holding the cell.
    cap: (Vec3, f64),
    near: OnceLock<Vec<u32>>,
    crossing: OnceLock<Vec<u32>>,
    /// Queries that stopped here while it was crowded and not yet quartered.
    queries: AtomicU32,
    quarters: OnceLock<Box<[Cell; 4]>>,
}

/// How many cones may cross a cell before a query goes on to its quarters.
const CROWDED: usize = 64;

/// How many queries a crowded cell answers from its own lists before it is
/// quartered: a query costs about what listing a quarter's cones does, so a cell
/// few queries reach is not worth quartering.
const QUARTERED_AT: u32 = 4;

/// The angle above a plane that a direction is tested to lie beyond, `asin` of a
/// level of `m·d` with [`PARALLEL`] added for rounding: its sine and cosine (a sine
/// no cap reaches where the angle passes a right angle).
struct Level {
    sin: f64,
    cos: f64,
}

impl Level {
    fn of(level: f64) -> Level {
        let angle = level.clamp(-1.0, 1.0).asin() + PARALLEL;
        Level {
            sin: if angle < std::f64::consts::FRAC_PI_2 {
                angle.sin()
            } else {
                f64::INFINITY
            },
            cos: angle.cos(),
        }
    }
}

/// How many times finer than the grid a cell may be.
const FINEST: f64 = 1.0 / 1024.0;

const CUBE_FACES: [(Vec3, Vec3, Vec3); 6] = [
    (Vec3::X, Vec3::Y, Vec3::Z),
    (Vec3::NEG_X, Vec3::Y, Vec3::Z),
    (Vec3::Y, Vec3::Z, Vec3::X),
    (Vec3::NEG_Y, Vec3::Z, Vec3::X),
    (Vec3::Z, Vec3::X, Vec3::Y),
    (Vec3::NEG_Z, Vec3::X, Vec3::Y),
];

/// The cube face (of [`CUBE_FACES`]) that `d` points through, and where on it
/// (each coordinate in [-1, 1]).
fn cube_coordinates(d: Vec3) -> (usize, f64, f64) {
    let a = d.abs();
    if a.x >= a.y && a.x >= a.z {
        (if d.x >= 0.0 { 0 } else { 1 }, d.y / a.x, d.z / a.x)
    } else if a.y >= a.z {
        (if d.y >= 0.0 { 2 } else { 3 }, d.z / a.y, d.x / a.y)
    } else {
        (if d.z >= 0.0 { 4 } else { 5 }, d.x / a.z, d.y / a.z)
    }
}

/// A key by which nearby directions mostly sort together: the cube face, then the
/// Morton order of a 65,536 × 65,536 grid on it.
pub fn cube_order(d: Vec3) -> u64 {
    let (face, u, v) = cube_coordinates(d);
    let grid = |t: f64| (((t + 1.0) / 2.0 * 65536.0) as u64).min(65535);
    let spread = |t: u64| (0..16).fold(0, |s, i| s | (t >> i & 1) << (2 * i));
    (face as u64) << 32 | spread(grid(u)) << 1 | spread(grid(v))
}

impl Cell {
    fn new(face: u8, corner: (f64, f64), width: f64) -> Cell {
        let at = |u: f64, v: f64| {
            let (axis, a, b) = CUBE_FACES[face as usize];
            (axis + a * u + b * v).normalize()
        };
        let (u, v) = corner;
        let centre = at(u + width / 2.0, v + width / 2.0);
        let radius = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)]
            .iter()
            .map(|(du, dv)| {
                centre
                    .dot(at(u + du * width, v + dv * width))
                    .clamp(-1.0, 1.0)
                    .acos()
            })
            .fold(0.0, f64::max);
        Cell {
            face,
            corner,
            width,
            cap: (centre, (radius + PARALLEL).sin()),
            near: OnceLock::new(),
            crossing: OnceLock::new(),
            queries: AtomicU32::new(0),
            quarters: OnceLock::new(),
        }
    }
}

impl ConeIndex {
    /// The index of `cones` for directions that touch a cone within `margin` (a sine)
    /// or lie inside it, and for those within `depth` (a sine) of its boundary.
    pub fn build(cones: &[&Cone], margin: f64, depth: f64) -> ConeIndex {
        let resolution = ((cones.len() as f64 / 8.0).sqrt() as usize).clamp(2, 48);
        let width = 2.0 / resolution as f64;
        let cells = (0..6 * resolution * resolution)
            .map(|i| {
                let (f, r, c) = (
                    i / (resolution * resolution),
                    (i / resolution) % resolution,
                    i % resolution,
                );
                let corner = |t: usize| t as f64 * width - 1.0;
                Cell::new(f as u8, (corner(r), corner(c)), width)
            })
            .collect();
        let mut offsets = vec![0u32];
        let mut normals = Vec::new();
        for cone in cones {
            normals.extend_from_slice(cone.normals());
            offsets.push(normals.len() as u32);
        }
        // About the facets' mean, the least sine to a facet plane is the radius.
        let inner = cones
            .iter()
            .map(|cone| {
                let axis = cone.normals().iter().sum::<Vec3>().normalize_or_zero();
                let sine = cone
                    .normals()
                    .iter()
                    .map(|m| m.dot(axis))
                    .fold(1.0, f64::min)
                    .max(-1.0);
                (axis, sine, (1.0 - sine * sine).sqrt())
            })
            .collect();
        ConeIndex {
            resolution,
            margin,
            depth,
            normals,
            offsets,
            inner,
            cells,
        }
    }

    /// The cones that may contain or touch `d` (a superset), ascending.
    pub fn near(&self, d: Vec3) -> &[u32] {
        let (cell, within) = self.cell_of(d);
        self.near_cell(cell, within)
    }

    /// Of [`ConeIndex::near`], the cones that may have `d` within `depth` of their
    /// boundary, or outside (a superset), ascending; the others hold `d` deeper than
    /// `depth` inside every facet. A cell's cap of angular radius θ about `c` lies
    /// that deep inside a facet with normal `m` where `m·c > sin θ + depth`, which
    /// is at least `sin(θ + asin depth)`.
    pub fn crossing(&self, d: Vec3) -> &[u32] {
        self.lists(d).1
    }

    /// [`ConeIndex::near`] and [`ConeIndex::crossing`] of one cell holding `d`:
    /// the second a sublist of the first (two calls may answer from two cells, as
    /// cells are quartered).
    pub fn lists(&self, d: Vec3) -> (&[u32], &[u32]) {
        let (cell, within) = self.cell_of(d);
        (
            self.near_cell(cell, within),
            self.crossing_cell(cell, within),
        )
    }

    /// A cell's cones meeting it, of `within` (those meeting the cell it quarters;
    /// `None` for a cell of the grid: of all cones).
    fn near_cell<'a>(&'a self, cell: &'a Cell, within: Option<&[u32]>) -> &'a [u32] {
        cell.near.get_or_init(|| {
            let (c, sine) = cell.cap;
            let s = sine + self.margin;
            let above = Level::of(-s);
            let meets = |k: &u32| {
                self.inner_above(*k, c, &above) || self.facets(*k).iter().all(|m| m.dot(c) > -s)
            };
            match within {
                Some(outer) => outer.iter().copied().filter(meets).collect(),
                None => (0..self.offsets.len() as u32 - 1).filter(meets).collect(),
            }
        })
    }

    /// Of a cell's cones meeting it ([`ConeIndex::near_cell`]), those that may
    /// cross it.
    fn crossing_cell<'a>(&'a self, cell: &'a Cell, within: Option<&[u32]>) -> &'a [u32] {
        cell.crossing.get_or_init(|| {
            let (c, sine) = cell.cap;
            let bound = sine + self.depth;
            let above = Level::of(bound);
            self.near_cell(cell, within)
                .iter()
                .copied()
                .filter(|&k| {
                    !self.inner_above(k, c, &above)
                        && self.facets(k).iter().any(|m| m.dot(c) <= bound)
                })
                .collect()
        })
    }

    /// Whether cone `k`'s cap shows every facet's normal `m` to have `m·c` above
    /// `level`, without a look at the facets: at an angle φ from the axis, `c` is at
    /// least α − φ above every facet plane, so `φ < α − asin level` is enough (with
    /// the level's margin, and rounding of the cosines: where this says so, so do the
    /// facets; where not, they decide).
    fn inner_above(&self, k: u32, c: Vec3, level: &Level) -> bool {
        let (axis, sin_a, cos_a) = self.inner[k as usize];
        sin_a > level.sin
            && c.dot(axis) > cos_a * level.cos + sin_a * level.sin + 8.0 * f64::EPSILON
    }

    fn facets(&self, k: u32) -> &[Vec3] {
        &self.normals[self.offsets[k as usize] as usize..self.offsets[k as usize + 1] as usize]
    }

    /// The cell holding direction `d`, with the cones meeting the cell it quarters
    /// (`None` for one of the grid's): the grid's, then while many cones cross it,
    /// its quarter holding `d` (once [`QUARTERED_AT`] queries have reached it).
    fn cell_of(&self, d: Vec3) -> (&Cell, Option<&[u32]>) {
        let (face, u, v) = cube_coordinates(d);
        let g = self.resolution;
        let cell = |t: f64| (((t + 1.0) / 2.0 * g as f64) as usize).min(g - 1);
        let finest = FINEST * 2.0 / g as f64;
        let mut at = &self.cells[face * g * g + cell(u) * g + cell(v)];
        let mut within = None;
        loop {
            // No finer than the finest, nor than the margin cones are listed within.
            if at.width <= finest
                || at.cap.1 <= self.margin
                || self.crossing_cell(at, within).len() <= CROWDED
            {
                return (at, within);
            }
            if at.quarters.get().is_none()
                && at.queries.fetch_add(1, Ordering::Relaxed) + 1 < QUARTERED_AT
            {
                return (at, within);
            }
            let quarters = at.quarters.get_or_init(|| {
                let (half, (cu, cv)) = (at.width / 2.0, at.corner);
                Box::new(
                    [(0.0, 0.0), (0.0, 1.0), (1.0, 0.0), (1.0, 1.0)]
                        .map(|(i, j)| Cell::new(at.face, (cu + i * half, cv + j * half), half)),
                )
            });
            let half = at.width / 2.0;
            let q = 2 * usize::from(u >= at.corner.0 + half) + usize::from(v >= at.corner.1 + half);
            within = Some(self.near_cell(at, within));
            at = &quarters[q];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::{ring_cones, ring_of_normals, uniform, unit_vector};

    /// Checks both lists of `index` (over `cones`) at `d`: every cone whose closure
    /// holds `d` within `margin` is near it, and every near cone not listed as
    /// crossing it holds `d` deeper than `depth` inside every facet. Counts the
    /// near cones left off the crossing list and those on it.
    fn check_lists(
        index: &ConeIndex,
        cones: &[Cone],
        d: Vec3,
        (margin, depth): (f64, f64),
        (deep, crossing): &mut (usize, usize),
    ) {
        let (near, listed) = index.lists(d);
        assert!(listed.iter().all(|k| near.contains(k)));
        for (k, cone) in cones.iter().enumerate() {
            let k = k as u32;
            if cone.touches(d, margin) {
                assert!(near.contains(&k), "cone {k} holds {d:?} but is not near it");
            }
            if near.contains(&k) && !listed.contains(&k) {
                assert!(cone.normals().iter().all(|m| m.dot(d) > depth));
                *deep += 1;
            } else if listed.contains(&k) {
                *crossing += 1;
            }
        }
    }

    /// Round cones of many sizes and facets: both lists hold, and both are
    /// exercised.
    #[test]
    fn cones_left_off_the_crossing_list_hold_the_direction_deep_inside() {
        let mut rnd = uniform(0x2545_f491_4f6c_dd1d);
        let cones = ring_cones(&mut rnd, 300, (0.05, 1.45), (3, 200));
        let refs: Vec<&Cone> = cones.iter().collect();
        let tolerances = (0.02, 0.05);
        let index = ConeIndex::build(&refs, tolerances.0, tolerances.1);
        let mut counts = (0, 0);
        for _ in 0..4000 {
            let d = unit_vector(&mut rnd);
            check_lists(&index, &cones, d, tolerances, &mut counts);
        }
        assert!(counts.0 > 0 && counts.1 > 0, "{counts:?}");
    }

    /// 2,000 small cones (0.06° to 0.6° across) crowding within 2.3° of one
    /// direction, inside one or two cells of the grid: queries there go on to
    /// quarters, whose lists hold a few of them, and both lists still hold.
    #[test]
    fn crowded_cells_are_quartered_down_to_short_lists() {
        let mut rnd = uniform(0x9e37_79b9_7f4a_7c15);
        let centre = unit_vector(&mut rnd);
        let (u, w) = crate::geom::basis(centre);
        let mut about = |spread: f64| {
            let (a, r) = (2.0 * std::f64::consts::PI * rnd(), spread * rnd());
            (centre + (u * a.cos() + w * a.sin()) * r.tan()).normalize()
        };
        let axes: Vec<Vec3> = (0..2000).map(|_| about(0.04)).collect();
        let cones: Vec<Cone> = axes
            .iter()
            .enumerate()
            .map(|(k, &axis)| {
                let radius = 5e-4 + 5e-3 * (k % 10) as f64 / 10.0;
                let tilt = std::f64::consts::FRAC_PI_2 - radius;
                Cone::from_normals(ring_of_normals(
                    &mut uniform(k as u64 + 1),
                    axis,
                    tilt,
                    6,
                    0.5,
                ))
            })
            .collect();
        let refs: Vec<&Cone> = cones.iter().collect();
        let tolerances = (1e-6, 4e-6);
        let index = ConeIndex::build(&refs, tolerances.0, tolerances.1);
        let (mut counts, mut listed) = ((0, 0), 0);
        for _ in 0..1000 {
            let d = about(0.05);
            check_lists(&index, &cones, d, tolerances, &mut counts);
            listed += index.near(d).len();
        }
        assert!(counts.1 > 0, "{counts:?}");
        // The grid's cell holding the crowd lists most of the 2,000.
        assert!(listed < 1000 * 100, "{} near cones a query", listed / 1000);
    }
}
