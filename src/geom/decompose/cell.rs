//! Convex cells of the partition: boundary polygons on oriented planes, clipped by a
//! plane with the tolerance kept on both sides.

use crate::geom::{ConvexPiece, Vec3};

/// An oriented plane `n·x = d`, `n` the outward unit normal of the face on it.
#[derive(Clone, Copy)]
pub(super) struct Plane {
    pub(super) n: Vec3,
    pub(super) d: f64,
}

impl Plane {
    pub(super) fn height(&self, p: Vec3) -> f64 {
        self.n.dot(p) - self.d
    }

    /// The least and greatest heights of `points` over the plane: a polygon wholly
    /// on one side by more than the tolerance needs no clipping.
    pub(super) fn span(&self, points: &[Vec3]) -> (f64, f64) {
        points
            .iter()
            .map(|&p| self.height(p))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| {
                (l.min(x), h.max(x))
            })
    }
}

/// A convex polygon of the mesh surface, counter-clockwise about its plane's normal.
#[derive(Clone)]
pub(super) struct Face {
    pub(super) plane: Plane,
    pub(super) points: Vec<Vec3>,
}

/// A convex cell as its boundary polygons, each on a plane with outward normal.
#[derive(Clone)]
pub(super) struct Cell {
    pub(super) faces: Vec<Face>,
}

impl Cell {
    /// Whether every point of the cell is behind `plane` by more than `eps`: what
    /// [`clip`] behind it would keep unchanged.
    pub(super) fn behind(&self, plane: Plane, eps: f64) -> bool {
        self.faces
            .iter()
            .all(|f| f.points.iter().all(|&p| plane.height(p) < -eps))
    }
}

/// The part of a convex polygon behind `plane` (in front, if `front`), with points
/// within `eps` of it kept on both sides; `None` when less than a triangle is left.
/// Also whether some point is strictly on the kept side, and which points are on
/// the plane.
pub(super) fn clip_polygon(
    points: &[Vec3],
    plane: Plane,
    eps: f64,
    front: bool,
) -> Option<(Vec<Vec3>, bool, Vec<bool>)> {
    let sign = if front { -1.0 } else { 1.0 };
    let h: Vec<f64> = points.iter().map(|&p| sign * plane.height(p)).collect();
    let (mut out, mut on) = (Vec::with_capacity(points.len() + 1), Vec::new());
    for i in 0..points.len() {
        let j = (i + 1) % points.len();
        if h[i] <= eps {
            out.push(points[i]);
            on.push(h[i] >= -eps);
        }
        // A strict crossing between a point kept and one dropped.
        if (h[i] < -eps && h[j] > eps) || (h[i] > eps && h[j] < -eps) {
            let t = h[i] / (h[i] - h[j]);
            out.push(points[i] + (points[j] - points[i]) * t);
            on.push(true);
        }
    }
    let strict = h.iter().any(|&x| x < -eps);
    (out.len() >= 3).then_some((out, strict, on))
}

/// The part of a convex cell behind `plane` (in front, if `front`), closed by a cap
/// on the plane; `None` when nothing of the cell is on that side by more than `eps`.
/// The cap's outline is chained from the kept faces' edges on the plane, so that it
/// closes the cell even where a kept face is within `eps` of the plane.
pub(super) fn clip(cell: &Cell, plane: Plane, eps: f64, front: bool) -> Option<Cell> {
    let sign = if front { -1.0 } else { 1.0 };
    let mut faces = Vec::with_capacity(cell.faces.len() + 1);
    let mut outline: Vec<(Vec3, Vec3)> = Vec::new();
    for f in &cell.faces {
        let (lo, hi) = plane.span(&f.points);
        let (lo, hi) = if front { (-hi, -lo) } else { (lo, hi) };
        if hi < -eps {
            faces.push(f.clone());
            continue;
        }
        if lo > eps {
            continue;
        }
        let Some((points, strict, on)) = clip_polygon(&f.points, plane, eps, front) else {
            continue;
        };
        // A face lying on the plane is replaced by the cap.
        if !strict {
            continue;
        }
        for i in 0..points.len() {
            let j = (i + 1) % points.len();
            if on[i] && on[j] && (points[i] - points[j]).length() > eps {
                outline.push((points[j], points[i]));
            }
        }
        faces.push(Face {
            plane: f.plane,
            points,
        });
    }
    if faces.is_empty() {
        return None;
    }
    if let Some(points) = chain(outline, eps) {
        faces.push(Face {
            plane: Plane {
                n: plane.n * sign,
                d: plane.d * sign,
            },
            points,
        });
    }
    Some(Cell { faces })
}

/// The closed loop through directed segments that meet end to start (within `eps`),
/// or `None` when they close no polygon.
pub(super) fn chain(segments: Vec<(Vec3, Vec3)>, eps: f64) -> Option<Vec<Vec3>> {
    // A segment and its reverse (an edge of two kept faces that meet on the plane)
    // are inside the cap, not on its outline.
    let same = |p: Vec3, q: Vec3| (p - q).length() <= eps;
    let mut segments: Vec<(Vec3, Vec3)> = segments
        .iter()
        .filter(|s| !segments.iter().any(|t| same(s.0, t.1) && same(s.1, t.0)))
        .copied()
        .collect();
    let (start, mut at) = segments.pop()?;
    let mut points = vec![start];
    while (at - start).length() > eps {
        let k = segments.iter().position(|s| (s.0 - at).length() <= eps)?;
        points.push(at);
        at = segments.swap_remove(k).1;
    }
    (points.len() >= 3).then_some(points)
}

pub(super) fn cell_box(lo: Vec3, hi: Vec3) -> Cell {
    let corner = |i: usize| {
        Vec3::new(
            if i & 1 == 0 { lo.x } else { hi.x },
            if i & 2 == 0 { lo.y } else { hi.y },
            if i & 4 == 0 { lo.z } else { hi.z },
        )
    };
    let quads = [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ];
    let faces = quads.iter().map(|q| {
        let points = q.map(corner).to_vec();
        let n = (points[1] - points[0])
            .cross(points[2] - points[0])
            .normalize();
        Face {
            plane: Plane {
                n,
                d: n.dot(points[0]),
            },
            points,
        }
    });
    Cell {
        faces: faces.collect(),
    }
}

/// The convex piece a cell is, or `None` when it is a sliver thinner than the
/// tolerance (mean thickness 2·volume/area): dropping it moves no surface further.
pub(super) fn leaf_piece(cell: &Cell, eps: f64, length_tol: f64) -> Option<ConvexPiece> {
    let faces = cell.faces.iter().map(|f| (f.plane.n, f.points.as_slice()));
    ConvexPiece::from_faces(faces, eps)
        .filter(|p| 2.0 * p.volume() > length_tol * p.as_mesh().area())
}
