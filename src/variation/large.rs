//! The weak NDBG's large cones in the plane, exactly (Latombe & Wilson §6): part `i`
//! moved along `d` collides with part `j` in every instance unless one parameter
//! value frees every pair of their pieces at once. Per piece pair that asks nothing
//! of the others, so pieces blocking in different instances (and none in all) block
//! here, which the per-piece-pair common regions of [`super::Toleranced`] miss.
//!
//! With the pieces' shapes kept, a piece pair's Minkowski difference `M(δ)` keeps its
//! edge normals and every vertex moves affinely in δ. The ray along `d` misses the
//! inside of `M` iff a line separates them: an edge's line with `M` behind it and
//! `m·d ≥ 0` (the ray leaves it), or the ray's own line with every vertex on one side.
//! Over an interval of directions each of these is linear in the parameters: an edge's
//! at both ends, a vertex's side at both ends too (each side of a vertex is a half
//! circle of directions). So one LP per choice of separator per piece pair finds an
//! instance freeing the whole interval. Relaxed (the line through the interval's
//! middle, every vertex allowed as far as the interval turns it), no feasible choice
//! proves the interval blocked in every instance. An interval neither proves is
//! halved, down to the angle tolerance, where it counts as free: the weak NDBG may
//! block less than it should there, never more. This finds each side of a large cone
//! wherever it lies: at a vertex ray's extreme over the zones (the paper's H₁, where
//! the first intervals end) or where two vertex rays of differently moving pieces
//! align at inner parameter values (H₂), without enumerating the H₂ systems.

use super::{Linear, Variation};
use crate::blocking::Region;
use crate::geom::convex::hull_2d;
use crate::geom::{Cone, Vec3};
use crate::model::tolerance::UNIT_ROUNDING;
use crate::model::{Assembly, PartId, Tolerance};
use microlp::{ComparisonOp, OptimizationDirection, Problem};
use rayon::prelude::*;
use std::f64::consts::{FRAC_PI_4, PI, TAU};

/// A point or vector of the plane.
type P2 = [f64; 2];

fn dot(a: P2, b: P2) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// The unit direction at angle `theta`.
fn unit(theta: f64) -> P2 {
    [theta.cos(), theta.sin()]
}

/// The normal `n` with `n·v = d × v`: a vertex `v` lies right of the line along `d`
/// where that is negative.
fn left_of(d: P2) -> P2 {
    [-d[1], d[0]]
}

/// Intervals of directions are at most this wide, so that each side of a vertex, a
/// half circle, holds every direction between two ends it holds.
const WIDEST: f64 = FRAC_PI_4;

/// LP solves one interval's search may take before it counts as undecided.
const SOLVES: usize = 4096;

/// Intervals one part pair may examine before the rest count as undecided (free).
const INTERVALS: usize = 20_000;

/// Coefficients below this (in model sizes per zone) are dropped, their most
/// effect moved to the bound, so that the LP sees no spread of magnitudes.
const NEGLIGIBLE: f64 = 1e-12;

/// A point moving with the pair's parameters: `at + Σ t_p columns[p]` over the unit
/// box `t ∈ [0, 1]^m` (each zone mapped onto [0, 1]), in model sizes.
struct Moving {
    at: P2,
    columns: Vec<P2>,
    /// The farthest it comes from the origin.
    radius: f64,
}

/// `Σ a_p t_p ≤ r` on the unit box.
struct Row {
    a: Vec<f64>,
    r: f64,
}

impl Row {
    /// `n·v(t) ≤ bound`, negligible coefficients dropped (`relaxed`: their most
    /// effect added to the bound; else taken from it).
    fn of(v: &Moving, n: P2, bound: f64, relaxed: bool) -> Row {
        let mut dropped = 0.0;
        let a = v
            .columns
            .iter()
            .map(|c| {
                let x = dot(n, *c);
                if x.abs() > NEGLIGIBLE {
                    x
                } else {
                    dropped += x.abs();
                    0.0
                }
            })
            .collect();
        let r = bound - dot(n, v.at);
        Row {
            a,
            r: if relaxed { r + dropped } else { r - dropped },
        }
    }

    fn least(&self) -> f64 {
        self.a.iter().map(|x| x.min(0.0)).sum()
    }

    fn most(&self) -> f64 {
        self.a.iter().map(|x| x.max(0.0)).sum()
    }
}

/// A piece pair's Minkowski difference: the differences of the pieces' vertices, and
/// the outer unit normals of its edges (the same in every instance).
struct Difference {
    vertices: Vec<Moving>,
    /// How many of the vertices (the first) are the nominal hull's corners.
    corners: usize,
    normals: Vec<P2>,
}

/// What an interval of directions is to a part pair.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Verdict {
    /// One instance frees every direction of it.
    Free,
    /// Every instance blocks every direction of it.
    Blocked,
    Undecided,
}

/// A part pair's parameters and piece pairs' differences, the first part moving.
struct PairGeometry {
    differences: Vec<Difference>,
    /// The parameters the pair depends on, in order (the unit box's axes).
    used: Vec<u32>,
    /// The contact tolerance in model sizes.
    tau: f64,
    /// The angle tolerance (radians).
    alpha: f64,
}

impl PairGeometry {
    fn of(
        variation: &Variation,
        assembly: &Assembly,
        (i, j): (usize, usize),
        tol: &Tolerance,
    ) -> PairGeometry {
        let size = tol.size();
        let relative = variation
            .position(j)
            .plus(&variation.position(i).scaled(-1.0));
        let mut used: Vec<u32> = relative.columns().iter().map(|c| c.0).collect();
        for part in [i, j] {
            for (k, piece) in assembly.parts[part].pieces.iter().enumerate() {
                for v in 0..piece.vertices().len() {
                    used.extend(variation.vertex(part, k, v).columns().iter().map(|c| c.0));
                }
            }
        }
        used.sort_unstable();
        used.dedup();
        let zone = |p: u32| variation.parameters[p as usize].zone;
        // δ_p = lo + t_p (hi − lo), lengths over the model size.
        let moving = |at: Vec3, form: &Linear| -> Moving {
            let mut base = at;
            let mut columns = vec![[0.0; 2]; used.len()];
            for &(p, c) in form.columns() {
                let z = zone(p);
                base += c * z.lo;
                let k = used.binary_search(&p).expect("a used parameter");
                let w = c * (z.hi - z.lo) / size;
                columns[k] = [columns[k][0] + w.x, columns[k][1] + w.y];
            }
            let at = [base.x / size, base.y / size];
            let radius =
                dot(at, at).sqrt() + columns.iter().map(|c| dot(*c, *c).sqrt()).sum::<f64>();
            Moving {
                at,
                columns,
                radius,
            }
        };
        // Per piece of each part, its vertices with how they move.
        let corners = |part: usize| -> Vec<Vec<(Vec3, &Linear)>> {
            assembly.parts[part]
                .pieces
                .iter()
                .enumerate()
                .map(|(piece, c)| {
                    c.vertices()
                        .iter()
                        .enumerate()
                        .map(|(v, x)| (*x, variation.vertex(part, piece, v)))
                        .collect()
                })
                .collect()
        };
        let (moving_corners, staying_corners) = (corners(i), corners(j));
        let mut differences = Vec::new();
        for xs in &moving_corners {
            for ys in &staying_corners {
                let points: Vec<(Vec3, Linear)> = ys
                    .iter()
                    .flat_map(|(y, fy)| {
                        xs.iter()
                            .map(|(x, fx)| (*y - *x, fy.plus(&relative).plus(&fx.scaled(-1.0))))
                    })
                    .collect();
                let plane: Vec<[f64; 2]> = points.iter().map(|(p, _)| [p.x, p.y]).collect();
                let hull = hull_2d(&plane);
                let n = hull.len();
                if n < 3 {
                    continue;
                }
                let normals = (0..n)
                    .map(|e| {
                        let (p, q) = (points[hull[e]].0, points[hull[(e + 1) % n]].0);
                        let (dx, dy) = (q.x - p.x, q.y - p.y);
                        let length = dx.hypot(dy);
                        [dy / length, -dx / length]
                    })
                    .collect();
                // Every point, not only the nominal hull's corners (first): each
                // separator is tested against all of them, so no instance's support
                // is assumed.
                let mut seen: Vec<[u64; 2]> = Vec::new();
                let vertices = hull
                    .iter()
                    .copied()
                    .chain(0..points.len())
                    .filter(|&k| {
                        let p = points[k].0;
                        let key = [p.x.to_bits(), p.y.to_bits()];
                        let new = !seen.contains(&key);
                        seen.push(key);
                        new
                    })
                    .map(|k| moving(points[k].0, &points[k].1))
                    .collect();
                differences.push(Difference {
                    vertices,
                    corners: n,
                    normals,
                });
            }
        }
        PairGeometry {
            differences,
            used,
            tau: tol.contact() / size,
            alpha: tol.angle(),
        }
    }

    /// The directions at which something may change: where an edge's line passes the
    /// origin, and the extreme rays of each hull corner's locus over the zones (H₁),
    /// each way.
    fn events(&self) -> Vec<f64> {
        let mut out: Vec<f64> = (0..8).map(|k| k as f64 * FRAC_PI_4).collect();
        for d in &self.differences {
            for m in &d.normals {
                out.push(m[1].atan2(m[0]) + PI / 2.0);
            }
            for v in &d.vertices[..d.corners] {
                out.extend(extreme_rays(v));
            }
        }
        let mut events: Vec<f64> = out
            .into_iter()
            .flat_map(|a| [a, a + PI])
            .map(|a| a.rem_euclid(TAU))
            .collect();
        events.sort_by(f64::total_cmp);
        let mut kept: Vec<f64> = Vec::new();
        for e in events {
            if kept.last().is_none_or(|&k| e - k > self.alpha) {
                kept.push(e);
            }
        }
        kept
    }

    /// The ways piece pair `d` may leave the directions `[from, to]` free: per way,
    /// the rows on the parameters (`relaxed`: for some direction of it, else for every
    /// one). `None` where some way holds in every instance.
    fn ways(&self, d: &Difference, from: f64, to: f64, relaxed: bool) -> Option<Vec<Vec<Row>>> {
        let (from, to) = if relaxed {
            (from - self.alpha, to + self.alpha)
        } else {
            (from, to)
        };
        let (a, b) = (unit(from), unit(to));
        let (middle, half) = (unit(0.5 * (from + to)), 0.5 * (to - from));
        let mut ways: Vec<Vec<Row>> = Vec::new();
        for &m in &d.normals {
            let leaves = if relaxed {
                // Some direction of the interval has m·d ≥ 0.
                let toward = (m[1].atan2(m[0]) - from).rem_euclid(TAU);
                toward <= to - from || dot(m, a) >= -UNIT_ROUNDING || dot(m, b) >= -UNIT_ROUNDING
            } else {
                dot(m, a) >= -UNIT_ROUNDING && dot(m, b) >= -UNIT_ROUNDING
            };
            if leaves {
                ways.push(
                    d.vertices
                        .iter()
                        .map(|v| Row::of(v, m, self.tau, relaxed))
                        .collect(),
                );
            }
        }
        for side in [1.0, -1.0] {
            let rows = if relaxed {
                let n = left_of(middle).map(|x| side * x);
                d.vertices
                    .iter()
                    .map(|v| Row::of(v, n, self.tau + v.radius * half, true))
                    .collect()
            } else {
                d.vertices
                    .iter()
                    .flat_map(|v| {
                        [a, b]
                            .map(|end| Row::of(v, left_of(end).map(|x| side * x), self.tau, false))
                    })
                    .collect()
            };
            ways.push(rows);
        }
        if ways.iter().any(|w| w.iter().all(|r| r.most() <= r.r)) {
            return None;
        }
        ways.retain(|w| w.iter().all(|r| r.least() <= r.r));
        Some(ways)
    }

    /// An instance (on the unit box) freeing every piece pair over `[from, to]`
    /// (`relaxed`: each at some direction of it).
    fn search(&self, from: f64, to: f64, relaxed: bool) -> Search {
        let mut pairs: Vec<Vec<Vec<Row>>> = Vec::new();
        for d in &self.differences {
            if let Some(ways) = self.ways(d, from, to, relaxed) {
                if ways.is_empty() {
                    return Search::None;
                }
                pairs.push(ways);
            }
        }
        pairs.sort_by_key(Vec::len);
        let mut solves = 0;
        choose(&pairs, &mut Vec::new(), self.used.len(), &mut solves)
    }

    fn verdict(&self, from: f64, to: f64) -> Verdict {
        match self.search(from, to, false) {
            Search::Found(_) => Verdict::Free,
            _ => match self.search(from, to, true) {
                Search::None => Verdict::Blocked,
                _ => Verdict::Undecided,
            },
        }
    }

    /// The circle cut into intervals of directions, in increasing angle from the
    /// first event, each with its verdict (undecided ones no wider than the angle
    /// tolerance, unless the budget ran out).
    fn intervals(&self) -> Vec<(f64, f64, Verdict)> {
        let events = self.events();
        let mut pending: Vec<(f64, f64)> = Vec::new();
        for (k, &e) in events.iter().enumerate() {
            let next = events.get(k + 1).copied().unwrap_or(events[0] + TAU);
            let pieces = ((next - e) / WIDEST).ceil().max(1.0) as usize;
            // Each piece ends where the next begins, to the bit, so that blocked
            // neighbours join into one arc (no free direction between them).
            let at = |p: usize| {
                if p == pieces {
                    next
                } else {
                    e + p as f64 * (next - e) / pieces as f64
                }
            };
            pending.extend((0..pieces).map(|p| (at(p), at(p + 1))));
        }
        pending.reverse();
        let mut out = Vec::new();
        while let Some((from, to)) = pending.pop() {
            if out.len() + pending.len() >= INTERVALS {
                out.push((from, to, Verdict::Undecided));
                continue;
            }
            match self.verdict(from, to) {
                Verdict::Undecided if to - from > self.alpha => {
                    let middle = 0.5 * (from + to);
                    pending.push((middle, to));
                    pending.push((from, middle));
                }
                verdict => out.push((from, to, verdict)),
            }
        }
        out
    }

    /// The directions along which the first part is blocked in every instance: open
    /// arcs `(from, to)` of angles about z, in increasing order. Undecided intervals
    /// count as free.
    fn blocked_arcs(&self) -> Vec<(f64, f64)> {
        let intervals = self.intervals();
        let mut blocked: Vec<(f64, f64)> = Vec::new();
        for (from, to, verdict) in &intervals {
            if *verdict == Verdict::Blocked {
                match blocked.last_mut() {
                    Some(last) if last.1 == *from => last.1 = *to,
                    _ => blocked.push((*from, *to)),
                }
            }
        }
        // An arc through the first interval's start joins the last.
        let (start, end) = (intervals[0].0, intervals[intervals.len() - 1].1);
        if blocked.len() > 1 && blocked[0].0 == start && blocked[blocked.len() - 1].1 == end {
            let first = blocked.remove(0);
            let last = blocked.len() - 1;
            blocked[last].1 = first.1 + TAU;
        }
        blocked
    }
}

/// What a search for an instance gave.
#[derive(Clone, Debug, PartialEq)]
enum Search {
    /// The parameters (on the unit box) of one.
    Found(Vec<f64>),
    None,
    /// Past the budget, or the solver gave no answer.
    Unknown,
}

/// A point of the unit box where the rows of some way per pair hold together, the
/// ways of `pairs` chosen in turn (LP feasibility at each choice).
fn choose<'a>(
    pairs: &'a [Vec<Vec<Row>>],
    chosen: &mut Vec<&'a Row>,
    parameters: usize,
    solves: &mut usize,
) -> Search {
    let Some((ways, rest)) = pairs.split_first() else {
        return solvable(chosen, parameters);
    };
    let mut unknown = false;
    for way in ways {
        let depth = chosen.len();
        chosen.extend(way);
        *solves += 1;
        let found = if *solves > SOLVES {
            Search::Unknown
        } else {
            match solvable(chosen, parameters) {
                Search::Found(_) if !rest.is_empty() => choose(rest, chosen, parameters, solves),
                other => other,
            }
        };
        chosen.truncate(depth);
        match found {
            Search::Found(t) => return Search::Found(t),
            Search::None => {}
            Search::Unknown => unknown = true,
        }
    }
    if unknown {
        Search::Unknown
    } else {
        Search::None
    }
}

/// A point of the unit box where `rows` hold together (microlp).
fn solvable(rows: &[&Row], parameters: usize) -> Search {
    let mut problem = Problem::new(OptimizationDirection::Minimize);
    let t: Vec<_> = (0..parameters)
        .map(|_| problem.add_var(0.0, (0.0, 1.0)))
        .collect();
    for row in rows {
        let terms: Vec<_> = t
            .iter()
            .zip(&row.a)
            .filter(|(_, a)| **a != 0.0)
            .map(|(v, a)| (*v, *a))
            .collect();
        if terms.is_empty() {
            if row.r < 0.0 {
                return Search::None;
            }
            continue;
        }
        problem.add_constraint(terms, ComparisonOp::Le, row.r);
    }
    if parameters == 0 {
        return Search::Found(Vec::new());
    }
    match problem.solve().map(|outcome| outcome.into_solution()) {
        Ok(Ok(solution)) => Search::Found(t.iter().map(|&v| solution.var_value(v)).collect()),
        Err(microlp::Error::Infeasible) => Search::None,
        _ => Search::Unknown,
    }
}

/// The corners of the locus of `v` over the unit box: a zonotope, walked by its
/// generators in order of angle.
fn zonotope(v: &Moving) -> Vec<P2> {
    let mut low = v.at;
    let mut generators: Vec<P2> = Vec::new();
    for &g in &v.columns {
        if g == [0.0, 0.0] {
            continue;
        }
        // Every generator pointing up, the lowest corner holding the others.
        if g[1] < 0.0 || (g[1] == 0.0 && g[0] < 0.0) {
            low = [low[0] + g[0], low[1] + g[1]];
            generators.push([-g[0], -g[1]]);
        } else {
            generators.push(g);
        }
    }
    generators.sort_by(|a, b| a[1].atan2(a[0]).total_cmp(&b[1].atan2(b[0])));
    let mut corners = vec![low];
    let mut at = low;
    for sign in [1.0, -1.0] {
        for g in &generators {
            at = [at[0] + sign * g[0], at[1] + sign * g[1]];
            corners.push(at);
        }
    }
    corners
}

/// The angles of the extreme rays from the origin through the locus of `v` over the
/// unit box (a zonotope, its corners holding them): the two tangents, or every
/// corner's ray where the locus comes round the origin.
fn extreme_rays(v: &Moving) -> Vec<f64> {
    let corners = zonotope(v);
    let c = corners
        .iter()
        .fold([0.0, 0.0], |s, z| [s[0] + z[0], s[1] + z[1]]);
    let towards = c[1].atan2(c[0]);
    let relative: Vec<f64> = corners
        .iter()
        .map(|z| (c[0] * z[1] - c[1] * z[0]).atan2(dot(*z, c)))
        .collect();
    let (lo, hi) = relative
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    if hi - lo >= PI - 1e-9 || dot(c, c) == 0.0 {
        return corners.iter().map(|z| z[1].atan2(z[0])).collect();
    }
    vec![towards + lo, towards + hi]
}

/// The cones of an open arc of angles about z, in pieces of at most a quarter turn
/// overlapping by a few angles, so that every direction deep inside the arc is deep
/// inside one of them.
fn arc_cones(from: f64, to: f64, alpha: f64) -> Vec<Cone> {
    let overlap = 4.0 * alpha;
    // The whole circle: the last piece runs past the first's start.
    let to = if to - from >= TAU {
        from + TAU + overlap
    } else {
        to
    };
    let pieces = ((to - from) / (PI / 2.0)).ceil().max(1.0) as usize;
    let step = (to - from) / pieces as f64;
    (0..pieces)
        .map(|k| {
            let a = from + k as f64 * step - if k > 0 { overlap } else { 0.0 };
            let b = from + (k + 1) as f64 * step + if k + 1 < pieces { overlap } else { 0.0 };
            Cone::from_normals(vec![
                Vec3::new(-a.sin(), a.cos(), 0.0),
                Vec3::new(b.sin(), -b.cos(), 0.0),
            ])
        })
        .collect()
}

/// The weak NDBG's blocking of planar `assembly` per part pair, both ways: what every
/// instance blocks, whichever pieces block it.
pub fn large_cone_regions(
    variation: &Variation,
    assembly: &Assembly,
    tol: &Tolerance,
) -> Vec<Region> {
    let n = assembly.parts.len();
    let pairs: Vec<(usize, usize)> = (0..n)
        .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
        .collect();
    pairs
        .par_iter()
        .flat_map_iter(|&(i, j)| {
            let geometry = PairGeometry::of(variation, assembly, (i, j), tol);
            let alpha = tol.angle();
            geometry
                .blocked_arcs()
                .into_iter()
                .flat_map(move |(from, to)| arc_cones(from, to, alpha))
                .flat_map(move |cone| {
                    let (i, j) = (i as PartId, j as PartId);
                    [
                        Region {
                            blocked: j,
                            blocker: i,
                            cone: cone.reversed(),
                        },
                        Region {
                            blocked: i,
                            blocker: j,
                            cone,
                        },
                    ]
                })
                .collect::<Vec<_>>()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::{blocking_cone, PairRelation};
    use crate::io::{load, LoadOptions};
    use crate::variation::instance::{instance, Draws};

    /// Directions about z.
    fn along(theta: f64) -> Vec3 {
        Vec3::new(theta.cos(), theta.sin(), 0.0)
    }

    #[test]
    fn free_intervals_have_an_instance_freeing_them_blocked_ones_none_and_the_rest_are_boundaries()
    {
        let models = [
            "fig7_2d",
            "slot2d",
            "slot2d_floating",
            "slot2d_tight",
            "shut2d",
            "staggered2d",
            "lip2d",
        ];
        for name in models {
            let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("meshes")
                .join(format!("{name}.json"));
            let a = load(&path, &LoadOptions::default()).unwrap();
            let v = a.variation.as_ref().unwrap();
            let alpha = a.tolerance.angle();
            let mut draws = Draws::new(3);
            let n = a.parts.len();
            for (i, j) in (0..n).flat_map(|i| (i + 1..n).map(move |j| (i, j))) {
                let g = PairGeometry::of(v, &a, (i, j), &a.tolerance);
                let intervals = g.intervals();
                // The intervals cover the circle once, each beginning where the last
                // ends, to the bit (a gap would be a free direction).
                let (first, last) = (intervals[0].0, intervals[intervals.len() - 1].1);
                assert_eq!(last, first + TAU, "{name}: {i}→{j}");
                for w in intervals.windows(2) {
                    assert_eq!(w[0].1, w[1].0, "{name}: {i}→{j}");
                }
                let (mut undecided, mut changes) = (0.0, 0);
                for (k, (from, to, verdict)) in intervals.iter().enumerate() {
                    let middle = along(0.5 * (from + to));
                    // Part i along the middle meets part j (or they interpenetrate).
                    let blocks = |values: &[f64]| {
                        let one = instance(&a, v, values).unwrap();
                        let t = &one.tolerance;
                        one.parts[i].pieces.iter().any(|x| {
                            one.parts[j].pieces.iter().any(|y| {
                                match blocking_cone(x, y, t).unwrap() {
                                    PairRelation::Blocks(cone) => cone.contains(middle, t.angle()),
                                    PairRelation::Overlap { .. } => true,
                                    PairRelation::Free => false,
                                }
                            })
                        })
                    };
                    match verdict {
                        Verdict::Free => {
                            let Search::Found(t) = g.search(*from, *to, false) else {
                                panic!("{name}: {i}→{j}: a free interval without its instance");
                            };
                            let mut values = vec![0.0; v.parameter_count()];
                            for (&p, t) in g.used.iter().zip(&t) {
                                let z = v.parameters[p as usize].zone;
                                values[p as usize] = z.lo + t * (z.hi - z.lo);
                            }
                            if to - from > 1e-4 {
                                assert!(
                                    !blocks(&values),
                                    "{name}: {i}→{j} blocked at {middle} in its witness"
                                );
                            }
                        }
                        Verdict::Blocked => {
                            for _ in 0..3 {
                                let values = draws.values(v);
                                assert!(
                                    blocks(&values),
                                    "{name}: {i}→{j} free at {middle} in {values:?}"
                                );
                            }
                        }
                        Verdict::Undecided => {
                            assert!(
                                to - from <= alpha,
                                "{name}: {i}→{j}: undecided ({from}, {to})"
                            );
                            undecided += to - from;
                        }
                    }
                    if k > 0 && *verdict != intervals[k - 1].2 {
                        changes += 1;
                    }
                }
                // Undecided only at the boundaries of the free set: a few angles each.
                assert!(
                    undecided <= 4.0 * alpha * (changes + 1) as f64,
                    "{name}: {i}→{j}: {undecided} undecided over {changes} changes"
                );
            }
        }
    }
}
