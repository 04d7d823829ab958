//! Exact convex decomposition of a closed polyhedral mesh by a binary space partition
//! on the planes of its own faces (an autopartition). Every cell of the partition is a
//! convex polytope, clipped from the part's bounding box, so the pieces are convex by
//! construction: there is never a non-convex outline to cap, which is what makes cuts
//! through finely tessellated CAD features fail. A cell holding no more faces is wholly
//! inside or wholly outside, as the mesh's winding number at its centre says; a cell
//! whose faces are all supporting planes of their own vertices is the convex piece
//! bounded by them (cut by their planes). Sibling
//! pieces whose union is convex are merged back. The pieces' volumes must add up to
//! the part's within a shell of the tolerance over its surface, or the decomposition
//! is refused.

use super::{ConvexPiece, FastSet, TriMesh, Vec3};
use crate::model::Tolerance;

/// Cells beyond this mean the mesh is too finely curved for exact decomposition.
pub const MAX_PIECES: usize = 20_000;

/// Splitting planes tried per cell, spread over the faces that are not yet convex.
const CANDIDATES: usize = 16;

mod cell;

use cell::{cell_box, clip, clip_polygon, leaf_piece, Cell, Face, Plane};
use std::sync::atomic::{AtomicUsize, Ordering};

/// A cell of the partition with the faces inside it, and what is known of each
/// face's plane there.
struct Region {
    cell: Cell,
    faces: Vec<Face>,
    standing: Vec<Standing>,
}

/// What is known of a face's plane in a cell: nothing yet; that it supports the
/// cell's faces, and so those of every sub-cell, which lie within their hull; or a
/// point of the cell's faces beyond it, which stays one in a sub-cell that keeps the
/// point strictly.
#[derive(Clone, Copy)]
enum Standing {
    Unknown,
    Supports,
    Beyond(Vec3),
}

/// A leaf cell's volume and centre, with its winding number where known: what the
/// pieces must add up to when the mesh crosses itself.
type Leaf = (f64, Vec3, Option<f64>);

/// What a cell of the partition is: a leaf, with its piece when it holds one, or two
/// sides of a plane (`None` where the plane leaves nothing of the cell).
enum Step {
    Leaf(Option<ConvexPiece>, Option<Leaf>),
    Split(Option<Region>, Option<Region>),
}

/// One solid's partition, its pieces and leaves.
type Parts = (Vec<ConvexPiece>, Vec<Leaf>);

/// Levels of the partition whose two sides are partitioned in parallel; below them,
/// each side is partitioned on one thread, from a stack of its own (a deep tree needs
/// no deep call stack).
const PARALLEL_LEVELS: usize = 10;

/// The partition of one solid: its mesh, tolerances, and the cells made so far.
struct Partition<'a> {
    mesh: &'a TriMesh,
    eps: f64,
    length_tol: f64,
    cells: AtomicUsize,
}

impl Partition<'_> {
    /// The pieces under `region`, sibling pieces merged where their union is convex.
    fn parallel(&self, region: Region, level: usize) -> Result<Parts, String> {
        if level == PARALLEL_LEVELS {
            return self.sequential(region);
        }
        match self.step(region)? {
            Step::Leaf(piece, leaf) => {
                Ok((piece.into_iter().collect(), leaf.into_iter().collect()))
            }
            Step::Split(back, front) => {
                let side = |r: Option<Region>| {
                    r.map_or(Ok(Default::default()), |r| self.parallel(r, level + 1))
                };
                let (back, front) = rayon::join(|| side(back), || side(front));
                let ((b, mut leaves), (f, more)) = (back?, front?);
                leaves.extend(more);
                Ok((self.merge(b, f), leaves))
            }
        }
    }

    /// [`Partition::parallel`] on one thread: the tree depth first, then merged from
    /// the leaves up (children come after their parents).
    fn sequential(&self, region: Region) -> Result<Parts, String> {
        // Per node, its pieces (leaves) or its sides' node indices.
        let mut nodes: Vec<Result<Vec<ConvexPiece>, [Option<usize>; 2]>> = vec![Ok(Vec::new())];
        let mut leaves = Vec::new();
        let mut todo = vec![(0usize, region)];
        while let Some((at, region)) = todo.pop() {
            match self.step(region)? {
                Step::Leaf(piece, leaf) => {
                    nodes[at] = Ok(piece.into_iter().collect());
                    leaves.extend(leaf);
                }
                Step::Split(back, front) => {
                    let mut sides = [None; 2];
                    for (slot, side) in [back, front].into_iter().enumerate() {
                        if let Some(r) = side {
                            sides[slot] = Some(nodes.len());
                            todo.push((nodes.len(), r));
                            nodes.push(Ok(Vec::new()));
                        }
                    }
                    nodes[at] = Err(sides);
                }
            }
        }
        let mut pieces: Vec<Vec<ConvexPiece>> = Vec::with_capacity(nodes.len());
        pieces.resize_with(nodes.len(), Vec::new);
        for (at, node) in nodes.into_iter().enumerate().rev() {
            pieces[at] = match node {
                Ok(p) => p,
                Err(sides) => {
                    let [b, f] =
                        sides.map(|s| s.map_or(Vec::new(), |k| std::mem::take(&mut pieces[k])));
                    self.merge(b, f)
                }
            };
        }
        Ok((std::mem::take(&mut pieces[0]), leaves))
    }

    /// One cell: a leaf when no face crosses it (all inside or all outside, as the
    /// winding number says) or when every face supports the others (its inside is
    /// convex), else split on the best plane of a concave face.
    fn step(&self, region: Region) -> Result<Step, String> {
        if self.cells.fetch_add(1, Ordering::Relaxed) > 2 * MAX_PIECES {
            return Err(format!("more than {MAX_PIECES} convex cells needed"));
        }
        let (eps, length_tol) = (self.eps, self.length_tol);
        let Region {
            cell,
            faces,
            mut standing,
        } = region;
        if faces.is_empty() {
            let Some(p) = leaf_piece(&cell, eps, length_tol) else {
                return Ok(Step::Leaf(None, None));
            };
            let w = self.mesh.winding_number(p.centroid());
            let leaf = (p.volume(), p.centroid(), Some(w));
            return Ok(Step::Leaf((w > 0.5).then_some(p), Some(leaf)));
        }
        let concave = not_supporting(&faces, &mut standing, length_tol);
        if concave.is_empty() {
            let piece = faces
                .iter()
                .try_fold(cell, |c, f| {
                    if c.behind(f.plane, eps) {
                        Some(c)
                    } else {
                        clip(&c, f.plane, eps, false)
                    }
                })
                .and_then(|c| leaf_piece(&c, eps, length_tol));
            let leaf = piece.as_ref().map(|p| (p.volume(), p.centroid(), None));
            return Ok(Step::Leaf(piece, leaf));
        }
        let plane = best_splitter(&faces, &concave, eps);
        let mut sides: [(Vec<Face>, Vec<Standing>); 2] = Default::default();
        for (f, known) in faces.into_iter().zip(standing) {
            let (b, a) = split_face(f, plane, eps);
            for ((side, part), sign) in sides.iter_mut().zip([b, a]).zip([1.0, -1.0]) {
                if let Some(part) = part {
                    side.0.push(part);
                    side.1.push(match known {
                        Standing::Beyond(w) if sign * plane.height(w) < -eps => known,
                        Standing::Supports => known,
                        _ => Standing::Unknown,
                    });
                }
            }
        }
        let [back, front] = sides;
        let region = |front: bool, (faces, standing): (Vec<Face>, Vec<Standing>)| {
            clip(&cell, plane, eps, front).map(|cell| Region {
                cell,
                faces,
                standing,
            })
        };
        Ok(Step::Split(region(false, back), region(true, front)))
    }

    /// Two siblings' pieces, one piece where each is one and their union is convex.
    fn merge(&self, b: Vec<ConvexPiece>, f: Vec<ConvexPiece>) -> Vec<ConvexPiece> {
        if let ([x], [y]) = (b.as_slice(), f.as_slice()) {
            if let Some(u) = union_if_convex(x, y, self.eps) {
                return vec![u];
            }
        }
        [b, f].concat()
    }
}

/// Decomposes `mesh` (closed, outward triangles) into convex pieces, each of its
/// solids ([`TriMesh::solids`]) on its own. Fails with a reason when the pieces of a
/// solid do not add up.
pub fn exact_convex_decomposition(
    mesh: &TriMesh,
    tolerance: &Tolerance,
) -> Result<Decomposed, String> {
    let solids = mesh.solids();
    if solids.len() == 1 {
        return decompose_solid(mesh, tolerance);
    }
    let mut all = Decomposed {
        pieces: Vec::new(),
        self_crossing: false,
    };
    for (k, solid) in solids.iter().enumerate() {
        let found = decompose_solid(solid, tolerance)
            .map_err(|why| format!("solid {} of {}: {why}", k + 1, solids.len()))?;
        all.pieces.extend(found.pieces);
        all.self_crossing |= found.self_crossing;
        if all.pieces.len() > MAX_PIECES {
            return Err(format!("more than {MAX_PIECES} convex cells needed"));
        }
    }
    Ok(all)
}

/// The exact decomposition of one solid: a shell and the cavities in it.
fn decompose_solid(mesh: &TriMesh, tolerance: &Tolerance) -> Result<Decomposed, String> {
    let length_tol = tolerance.length();
    let eps = tolerance.clipping();
    let faces = faces_of(mesh);
    let (lo, hi) = super::convex::bounds(&mesh.vertices);
    let margin = Vec3::splat((hi - lo).length() * 0.01 + length_tol);
    let whole = Region {
        cell: cell_box(lo - margin, hi + margin),
        standing: vec![Standing::Unknown; faces.len()],
        faces,
    };
    let partition = Partition {
        mesh,
        eps,
        length_tol,
        cells: AtomicUsize::new(0),
    };
    let (pieces, leaves) = partition.parallel(whole, 0)?;
    let total: f64 = pieces.iter().map(|p| p.volume()).sum();
    let volume = mesh.volume();
    // Exact within the tolerance: no more volume than a shell of that thickness.
    let shell = length_tol * mesh.area();
    if (total - volume).abs() <= shell {
        return Ok(Decomposed {
            pieces,
            self_crossing: false,
        });
    }
    // A mesh that crosses itself (shells of joined objects welded into one) counts
    // the volume where it winds twice twice: its solid is where it winds once or
    // more, and the cells, each of one winding number, must add up to its volume
    // weighted by their windings.
    let weighted: f64 = leaves
        .iter()
        .map(|&(v, centre, w)| v * w.unwrap_or_else(|| mesh.winding_number(centre)).round())
        .sum();
    if (weighted - volume).abs() <= shell && total <= volume + shell {
        return Ok(Decomposed {
            pieces,
            self_crossing: true,
        });
    }
    Err(format!(
        "pieces hold volume {} but the mesh {} (shell of the tolerance: {}): the mesh is not a consistent solid",
        tolerance.show_volume(total),
        tolerance.show_volume(volume),
        tolerance.show_volume(shell)
    ))
}

/// An exact decomposition, and whether the mesh crosses itself (its solid is where
/// it winds once or more, the union of what its shells enclose).
pub struct Decomposed {
    pub pieces: Vec<ConvexPiece>,
    pub self_crossing: bool,
}

/// The mesh's triangles with their planes (degenerate ones dropped).
fn faces_of(mesh: &TriMesh) -> Vec<Face> {
    mesh.triangles
        .iter()
        .filter_map(|t| {
            let points = t.map(|i| mesh.vertices[i as usize]).to_vec();
            let n = (points[1] - points[0])
                .cross(points[2] - points[0])
                .try_normalize()?;
            Some(Face {
                plane: Plane {
                    n,
                    d: n.dot(points[0]),
                },
                points,
            })
        })
        .collect()
}

/// Up to how many faces are tested against every point of a cell rather than
/// against the vertices of the points' hull (which costs about as much to build).
const TESTED_WITHOUT_HULL: usize = 200;

/// The faces whose plane has some point of the cell's faces in front of it by more
/// than the tolerance, the ones that keep the cell's inside from being convex, with
/// the [`Standing`] of each face found out (tested where it is `Unknown`).
fn not_supporting(faces: &[Face], standing: &mut [Standing], length_tol: f64) -> Vec<usize> {
    let tested: Vec<usize> = (0..faces.len())
        .filter(|&k| matches!(standing[k], Standing::Unknown))
        .collect();
    if !tested.is_empty() {
        // Faces share corners: each once.
        let mut seen = FastSet::default();
        let points: Vec<Vec3> = faces
            .iter()
            .flat_map(|f| f.points.iter().copied())
            .filter(|p| seen.insert(p.to_array().map(f64::to_bits)))
            .collect();
        let hull = (tested.len() > TESTED_WITHOUT_HULL)
            .then(|| super::convex::convex_hull(&points).map(|(v, _)| v))
            .flatten();
        let support = hull.as_deref().unwrap_or(&points);
        for k in tested {
            let p = faces[k].plane;
            standing[k] = support
                .iter()
                .find(|&&v| p.height(v) > length_tol)
                .map_or(Standing::Supports, |&w| Standing::Beyond(w));
        }
    }
    (0..faces.len())
        .filter(|&k| matches!(standing[k], Standing::Beyond(_)))
        .collect()
}

/// Among a spread of the concave faces' planes, the one that cuts the fewest faces,
/// then balances the two sides best.
fn best_splitter(faces: &[Face], concave: &[usize], eps: f64) -> Plane {
    let step = concave.len().div_ceil(CANDIDATES);
    let candidates: Vec<Plane> = concave
        .iter()
        .step_by(step)
        .map(|&k| faces[k].plane)
        .collect();
    // Faces cut, behind and in front, per candidate: each face's points read once.
    let mut counts = vec![(0usize, 0i64, 0i64); candidates.len()];
    for f in faces {
        for (plane, (cut, back, front)) in candidates.iter().zip(&mut counts) {
            let (lo, hi) = plane.span(&f.points);
            if lo < -eps && hi > eps {
                *cut += 1;
            } else if lo < -eps {
                *back += 1;
            } else if hi > eps {
                *front += 1;
            }
        }
    }
    candidates
        .into_iter()
        .zip(counts)
        .min_by_key(|&(_, (cut, back, front))| cut * 8 + (back - front).unsigned_abs() as usize)
        .map(|(p, _)| p)
        .expect("a cell with concave faces has a candidate")
}

/// The parts of a face behind and in front of `plane`; a face on the plane is used up.
fn split_face(f: Face, plane: Plane, eps: f64) -> (Option<Face>, Option<Face>) {
    let (lo, hi) = plane.span(&f.points);
    if hi < -eps {
        return (Some(f), None);
    }
    if lo > eps {
        return (None, Some(f));
    }
    let part = |front: bool| {
        clip_polygon(&f.points, plane, eps, front).map(|(points, _, _)| Face {
            plane: f.plane,
            points,
        })
    };
    if lo >= -eps && hi <= eps {
        return (None, None);
    }
    (part(false), part(true))
}

/// The hull of two pieces when their union is convex within `slack`: every triangle
/// of the hull that bridges the two (has corners of both) lies on one of them, tested
/// at its centroid and edge midpoints, the deepest points of a bridging notch. Depth
/// outside a piece is the largest excess over its facet planes.
fn union_if_convex(a: &ConvexPiece, b: &ConvexPiece, slack: f64) -> Option<ConvexPiece> {
    let points = [a.vertices(), b.vertices()].concat();
    let hull = ConvexPiece::hull(&points)?;
    let planes = |p: &ConvexPiece| -> Vec<(Vec3, f64)> {
        p.normals()
            .iter()
            .map(|&n| (n, n.dot(p.vertices()[p.support(n, 0) as usize])))
            .collect()
    };
    let (pa, pb) = (planes(a), planes(b));
    let excess = |planes: &[(Vec3, f64)], x: Vec3| {
        planes
            .iter()
            .map(|(n, h)| n.dot(x) - h)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let of_a = |v: Vec3| excess(&pa, v) <= slack;
    let convex = hull.triangles().iter().all(|t| {
        let [p, q, r] = t.map(|i| hull.vertices()[i as usize]);
        if [p, q, r].iter().all(|&v| of_a(v)) || [p, q, r].iter().all(|&v| !of_a(v)) {
            return true;
        }
        [
            (p + q + r) / 3.0,
            (p + q) / 2.0,
            (q + r) / 2.0,
            (r + p) / 2.0,
        ]
        .iter()
        .all(|&x| excess(&pa, x).min(excess(&pb, x)) <= slack)
    });
    convex.then_some(hull)
}

/// An approximate convex decomposition (parry's V-HACD: voxel clusters, each
/// replaced by the hull of the mesh's own vertices in it), for parts the exact one
/// refuses. The hulls bridge concavities smaller than the voxels and may overlap each
/// other, so answers built on them are approximate.
pub fn approximate_convex_decomposition(mesh: &TriMesh) -> Result<Vec<ConvexPiece>, String> {
    use parry3d_f64::transformation::vhacd::{VHACDParameters, VHACD};
    let params = VHACDParameters::default();
    let vhacd = VHACD::decompose(&params, &mesh.vertices, &mesh.triangles, true);
    let pieces: Vec<ConvexPiece> = vhacd
        .compute_exact_convex_hulls(&mesh.vertices, &mesh.triangles)
        .iter()
        .filter_map(|(points, _)| ConvexPiece::hull(points))
        .collect();
    if pieces.is_empty() {
        return Err("the approximate decomposition found no solid hull".into());
    }
    Ok(pieces)
}

#[cfg(test)]
mod tests {
    use super::cell::Cell;
    use super::*;

    /// The volume of a cell from its faces (fans), which is only right if it is closed.
    fn volume(c: &Cell) -> f64 {
        c.faces
            .iter()
            .flat_map(|f| (1..f.points.len() - 1).map(move |k| (f, k)))
            .map(|(f, k)| f.points[0].dot(f.points[k].cross(f.points[k + 1])) / 6.0)
            .sum()
    }

    #[test]
    fn clipped_cells_stay_closed_convex_polytopes() {
        let mut next = crate::geom::uniform(99);
        let mut rnd = || next() - 0.5;
        for _ in 0..500 {
            let mut c = cell_box(Vec3::splat(-1.0), Vec3::splat(1.0));
            let mut plane = Plane { n: Vec3::X, d: 0.0 };
            for step in 0..30 {
                // Every third cut nearly repeats the last one, as coplanar faces do.
                plane = if step % 3 == 2 {
                    Plane {
                        n: (plane.n + Vec3::new(rnd(), rnd(), rnd()) * 1e-9).normalize(),
                        d: plane.d + rnd() * 1e-9,
                    }
                } else {
                    Plane {
                        n: Vec3::new(rnd(), rnd(), rnd()).normalize(),
                        d: rnd(),
                    }
                };
                let Some(out) = clip(&c, plane, 1e-8, rnd() > 0.0) else {
                    break;
                };
                let points: Vec<Vec3> = out.faces.iter().flat_map(|f| f.points.clone()).collect();
                let hull = ConvexPiece::hull(&points).map_or(0.0, |p| p.volume());
                assert!(
                    (volume(&out) - hull).abs() < 1e-7,
                    "{} vs {hull}",
                    volume(&out)
                );
                c = out;
            }
        }
    }
}
