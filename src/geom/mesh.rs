//! Triangle meshes as loaded: vertices, triangles, and the checks a solid must pass.

use super::{FastMap, FastSet, Vec3};
use crate::model::Tolerance;

/// A hole is small (filled) when its area is at most this fraction of the surface's:
/// a missing triangle of a small part is filled, the open top of a box (a sixth of
/// its surface) is not.
pub const SMALL_HOLE: usize = 10;

/// For each closed shell, the other shells it lies inside: all of a spread of its
/// vertices inside (a shell that crosses another is in it only in part, and is not
/// counted as inside it).
fn containers(shells: &[TriMesh]) -> Vec<Vec<usize>> {
    const SAMPLES: usize = 16;
    shells
        .iter()
        .enumerate()
        .map(|(i, shell)| {
            let mut used: Vec<u32> = shell.triangles.iter().flatten().copied().collect();
            used.sort_unstable();
            used.dedup();
            let step = used.len().div_ceil(SAMPLES).max(1);
            let samples: Vec<Vec3> = used
                .iter()
                .step_by(step)
                .map(|&v| shell.vertices[v as usize])
                .collect();
            (0..shells.len())
                .filter(|&j| {
                    j != i
                        && samples
                            .iter()
                            .all(|&p| shells[j].winding_number(p).abs() > 0.5)
                })
                .collect()
        })
        .collect()
}

/// A triangle mesh; triangles are counter-clockwise seen from outside.
#[derive(Clone, Debug, Default)]
pub struct TriMesh {
    pub vertices: Vec<Vec3>,
    pub triangles: Vec<[u32; 3]>,
}

impl TriMesh {
    /// Signed volume (positive for outward-facing triangles of a closed mesh).
    pub fn volume(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| self.vertices[i as usize]);
                a.dot(b.cross(c)) / 6.0
            })
            .sum()
    }

    /// Surface area.
    pub fn area(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| self.vertices[i as usize]);
                (b - a).cross(c - a).length() / 2.0
            })
            .sum()
    }

    /// The generalized winding number of the surface about `q`: 1 inside a closed
    /// outward mesh, 0 outside (van Oosterom–Strackee solid angles).
    pub fn winding_number(&self, q: Vec3) -> f64 {
        let solid_angle: f64 = self
            .triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| self.vertices[i as usize] - q);
                let (la, lb, lc) = (a.length(), b.length(), c.length());
                let den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
                2.0 * a.dot(b.cross(c)).atan2(den)
            })
            .sum();
        solid_angle / (4.0 * std::f64::consts::PI)
    }

    /// The first non-finite vertex, if any.
    pub fn non_finite_vertex(&self) -> Option<usize> {
        self.vertices.iter().position(|v| !v.is_finite())
    }

    /// Checks that the mesh bounds a solid: every directed edge once, its reverse once.
    /// A failure names the edge by where its ends are, as `at` shows a vertex (the
    /// indices of a repaired mesh are no file's).
    pub fn check_closed_manifold(&self, at: impl Fn(Vec3) -> String) -> Result<(), String> {
        let mut edges: FastMap<(u32, u32), u32> =
            FastMap::with_capacity_and_hasher(self.triangles.len() * 3, Default::default());
        for t in &self.triangles {
            for k in 0..3 {
                *edges.entry((t[k], t[(k + 1) % 3])).or_insert(0) += 1;
            }
        }
        let edge = |a: u32, b: u32| {
            let [a, b] = [a, b].map(|v| at(self.vertices[v as usize]));
            format!("edge {a}–{b}")
        };
        for (&(a, b), &n) in &edges {
            if n > 1 {
                return Err(format!(
                    "non-manifold: {} is used {n} times in the same direction",
                    edge(a, b)
                ));
            }
            if !edges.contains_key(&(b, a)) {
                return Err(format!("open: {} has no opposite edge", edge(a, b)));
            }
        }
        Ok(())
    }

    /// Welds vertices that are exactly equal, so that meshes written as triangle soups
    /// (STL) can be checked for closedness.
    pub fn welded(&self) -> TriMesh {
        let mut index: FastMap<[u64; 3], u32> = FastMap::default();
        let mut vertices = Vec::new();
        let remap: Vec<u32> = self
            .vertices
            .iter()
            .map(|v| {
                let key = [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()];
                *index.entry(key).or_insert_with(|| {
                    vertices.push(*v);
                    (vertices.len() - 1) as u32
                })
            })
            .collect();
        let triangles = self
            .triangles
            .iter()
            .map(|t| t.map(|i| remap[i as usize]))
            .filter(|t| t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
            .collect();
        TriMesh {
            vertices,
            triangles,
        }
    }

    /// The mesh with vertices closer than `weld` made one, triangles that collapse or
    /// repeat another dropped, and each connected sheet oriented consistently (closed
    /// shells outward), with a note for each kind of change. What a real export needs
    /// before it can be checked for closedness.
    pub fn repaired(&self, tolerance: &Tolerance) -> (TriMesh, Vec<String>) {
        let weld = tolerance.weld();
        let mut notes = Vec::new();
        // Weld on a grid of `weld` cells: the first vertex within reach wins.
        let exact = self.welded();
        let cell = weld.max(f64::MIN_POSITIVE);
        let key = |v: Vec3| (v / cell).floor().as_i64vec3().to_array();
        let mut grid: FastMap<[i64; 3], Vec<u32>> = FastMap::default();
        let mut vertices: Vec<Vec3> = Vec::new();
        let mut merged = 0;
        let remap: Vec<u32> = exact
            .vertices
            .iter()
            .map(|&v| {
                let k = key(v);
                let near = (0..27).find_map(|n| {
                    let g = [k[0] + n % 3 - 1, k[1] + n / 3 % 3 - 1, k[2] + n / 9 - 1];
                    grid.get(&g)?
                        .iter()
                        .copied()
                        .find(|&j| (vertices[j as usize] - v).length() <= weld)
                });
                near.inspect(|_| merged += 1).unwrap_or_else(|| {
                    vertices.push(v);
                    let j = (vertices.len() - 1) as u32;
                    grid.entry(k).or_default().push(j);
                    j
                })
            })
            .collect();
        if merged > 0 {
            notes.push(format!(
                "welded {merged} vertices within {} of another",
                tolerance.show(weld)
            ));
        }
        let mut seen: FastSet<[u32; 3]> = FastSet::default();
        let (mut degenerate, mut repeated) = (0, 0);
        let mut triangles = Vec::with_capacity(exact.triangles.len());
        for t in &exact.triangles {
            let t = t.map(|i| remap[i as usize]);
            if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
                degenerate += 1;
                continue;
            }
            let mut sorted = t;
            sorted.sort_unstable();
            if !seen.insert(sorted) {
                repeated += 1;
                continue;
            }
            triangles.push(t);
        }
        if degenerate > 0 {
            notes.push(format!("dropped {degenerate} degenerate triangles"));
        }
        if repeated > 0 {
            notes.push(format!("dropped {repeated} repeated triangles"));
        }
        let mut mesh = TriMesh {
            vertices,
            triangles,
        };
        let (split, added) = mesh.split_t_junctions(weld);
        if split > 0 {
            notes.push(format!(
                "split {split} triangles at T-junctions (a vertex within {} of their edge) into {added}",
                tolerance.show(weld)
            ));
        }
        let (mut flipped, mut outward) = mesh.orient();
        let (holes, added) = mesh.close_small_holes(weld);
        if holes > 0 {
            notes.push(format!(
                "closed {holes} small holes (each a flat convex gap of at most 1/{SMALL_HOLE} of the area) with {added} triangles"
            ));
            // Shells the holes left open are closed now: turn them as shells.
            let (f, o) = mesh.orient();
            flipped += f;
            outward += o;
        }
        if flipped > 0 {
            notes.push(format!(
                "turned {flipped} triangles to agree with their neighbours"
            ));
        }
        if outward > 0 {
            notes.push(format!(
                "closed shells turned outward: {outward} (their triangles faced the wrong way for their nesting)"
            ));
        }
        (mesh, notes)
    }

    /// Splits each edge used by one triangle at the open vertices within `weld` of it
    /// (between its ends), moved onto it, so that a patch tessellated finer than its
    /// neighbour, or a crack narrower than the weld, is joined edge to edge. Returns the triangles
    /// split and the triangles they became.
    fn split_t_junctions(&mut self, weld: f64) -> (usize, usize) {
        let mut users: FastMap<(u32, u32), u32> = FastMap::default();
        for t in &self.triangles {
            for e in 0..3 {
                let (a, b) = (t[e], t[(e + 1) % 3]);
                *users.entry((a.min(b), a.max(b))).or_insert(0) += 1;
            }
        }
        let open: Vec<(u32, u32)> = users
            .iter()
            .filter(|&(_, &n)| n == 1)
            .map(|(&e, _)| e)
            .collect();
        if open.is_empty() {
            return (0, 0);
        }
        // Open vertices on a grid of cells no smaller than twice the weld, so that a
        // vertex within the weld of an edge lies in the cells around some point
        // sampled along it at the cell's spacing.
        let length =
            |&(a, b): &(u32, u32)| (self.vertices[a as usize] - self.vertices[b as usize]).length();
        let mut lengths: Vec<f64> = open.iter().map(length).collect();
        lengths.sort_unstable_by(f64::total_cmp);
        let cell = lengths[lengths.len() / 2]
            .max(2.0 * weld)
            .max(f64::MIN_POSITIVE);
        let key = |v: Vec3| (v / cell).floor().as_i64vec3().to_array();
        let mut grid: FastMap<[i64; 3], Vec<u32>> = FastMap::default();
        let mut corners: Vec<u32> = open.iter().flat_map(|&(a, b)| [a, b]).collect();
        corners.sort_unstable();
        corners.dedup();
        for &v in &corners {
            grid.entry(key(self.vertices[v as usize]))
                .or_default()
                .push(v);
        }
        // The vertices inside each open edge, in order from its lower end.
        let mut inside: FastMap<(u32, u32), Vec<u32>> = FastMap::default();
        let mut onto: FastMap<u32, Vec3> = FastMap::default();
        for &(a, b) in &open {
            let (p, q) = (self.vertices[a as usize], self.vertices[b as usize]);
            let length = (q - p).length();
            let samples = (length / cell).ceil() as usize;
            let mut found: Vec<(f64, u32)> = Vec::new();
            for k in 0..=samples {
                let c = key(p.lerp(q, k as f64 / samples.max(1) as f64));
                for n in 0..27 {
                    let g = [c[0] + n % 3 - 1, c[1] + n / 3 % 3 - 1, c[2] + n / 9 - 1];
                    for &v in grid.get(&g).into_iter().flatten() {
                        let x = self.vertices[v as usize] - p;
                        let along = x.dot(q - p) / length;
                        if v != a
                            && v != b
                            && along > weld
                            && along < length - weld
                            && (x - (q - p) * (along / length)).length() <= weld
                        {
                            found.push((along, v));
                        }
                    }
                }
            }
            if !found.is_empty() {
                found.sort_unstable_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
                found.dedup_by_key(|f| f.1);
                for &(along, v) in &found {
                    onto.entry(v).or_insert(p + (q - p) * (along / length));
                }
                inside.insert((a, b), found.into_iter().map(|f| f.1).collect());
            }
        }
        if inside.is_empty() {
            return (0, 0);
        }
        // A vertex within the weld of an edge is on it (as two vertices within the
        // weld are one point): put it there, so that the faces either side stay flat.
        for (v, at) in onto {
            self.vertices[v as usize] = at;
        }
        // Split each triangle at the vertices inside one of its edges (an open edge
        // has one triangle, so each is split once); the pieces go round again for the
        // other edges.
        let (mut split, mut added) = (0, 0);
        for t in std::mem::take(&mut self.triangles) {
            let mut pending = vec![t];
            while let Some(t) = pending.pop() {
                let edge = (0..3).find_map(|e| {
                    let (a, b) = (t[e], t[(e + 1) % 3]);
                    inside.remove(&(a.min(b), a.max(b))).map(|v| (e, v))
                });
                let Some((e, within)) = edge else {
                    self.triangles.push(t);
                    continue;
                };
                let (a, b, c) = (t[e], t[(e + 1) % 3], t[(e + 2) % 3]);
                let mut chain = vec![a];
                if a < b {
                    chain.extend(within);
                } else {
                    chain.extend(within.into_iter().rev());
                }
                chain.push(b);
                split += 1;
                added += chain.len() - 1;
                pending.extend(chain.windows(2).rev().map(|w| [w[0], w[1], c]));
            }
        }
        (split, added)
    }

    /// Fills each hole (a loop of edges used by one triangle) that is a missing flat
    /// convex face: its corners within `flat` of one plane, turning one way, and its
    /// area under 1/[`SMALL_HOLE`] of the surface, so that an open tray is never
    /// lidded. Returns the holes closed and the triangles added.
    fn close_small_holes(&mut self, flat: f64) -> (usize, usize) {
        let mut used: FastSet<(u32, u32)> = FastSet::default();
        for t in &self.triangles {
            for e in 0..3 {
                used.insert((t[e], t[(e + 1) % 3]));
            }
        }
        // A hole runs the boundary edges backwards: b → a for an edge a → b.
        let mut next: FastMap<u32, Vec<u32>> = FastMap::default();
        for &(a, b) in &used {
            if !used.contains(&(b, a)) {
                next.entry(b).or_default().push(a);
            }
        }
        let limit = self.area() / SMALL_HOLE as f64;
        let mut starts: Vec<u32> = next.keys().copied().collect();
        starts.sort_unstable();
        let mut seen: FastSet<u32> = FastSet::default();
        let (mut holes, mut added) = (0, 0);
        for start in starts {
            if seen.contains(&start) {
                continue;
            }
            // Follow the loop while every corner has one way on.
            let mut ring = vec![start];
            let closed = loop {
                let Some([to]) = next.get(ring.last().expect("a corner")).map(|v| &v[..]) else {
                    break false;
                };
                if *to == start {
                    break true;
                }
                if ring.contains(to) || ring.len() > next.len() {
                    break false;
                }
                ring.push(*to);
            };
            seen.extend(ring.iter().copied());
            if !closed || ring.len() < 3 {
                continue;
            }
            let p: Vec<Vec3> = ring.iter().map(|&i| self.vertices[i as usize]).collect();
            // Newell's normal: its length is twice the area of a flat loop.
            let newell = (0..p.len()).fold(Vec3::ZERO, |n, k| n + p[k].cross(p[(k + 1) % p.len()]));
            let Some(normal) = newell.try_normalize() else {
                continue;
            };
            let centre = p.iter().copied().sum::<Vec3>() / p.len() as f64;
            let flat_loop = p.iter().all(|&v| (v - centre).dot(normal).abs() <= flat);
            let convex = (0..p.len()).all(|k| {
                let (a, b, c) = (p[k], p[(k + 1) % p.len()], p[(k + 2) % p.len()]);
                (b - a).cross(c - b).dot(normal) >= -flat * (c - a).length()
            });
            if !(flat_loop && convex && newell.length() / 2.0 <= limit) {
                continue;
            }
            for k in 1..ring.len() - 1 {
                self.triangles.push([ring[0], ring[k], ring[k + 1]]);
            }
            holes += 1;
            added += ring.len() - 2;
        }
        (holes, added)
    }

    /// Orients each sheet (triangles joined by edges two of them share) like its first
    /// triangle, then turns each closed sheet to face out of the solid (a cavity's
    /// into the cavity); returns how
    /// many triangles were turned against the others of their sheet, and how many
    /// closed sheets were turned outward.
    fn orient(&mut self) -> (usize, usize) {
        let mut by_edge: FastMap<(u32, u32), Vec<u32>> = FastMap::default();
        for (k, t) in self.triangles.iter().enumerate() {
            for e in 0..3 {
                let (a, b) = (t[e], t[(e + 1) % 3]);
                by_edge
                    .entry((a.min(b), a.max(b)))
                    .or_default()
                    .push(k as u32);
            }
        }
        let n = self.triangles.len();
        let mut sheet = vec![u32::MAX; n];
        let mut flipped = 0;
        let mut sheets = 0u32;
        let mut shells: Vec<Vec<usize>> = Vec::new();
        for start in 0..n {
            if sheet[start] != u32::MAX {
                continue;
            }
            sheet[start] = sheets;
            let (mut stack, mut members, mut closed) = (vec![start], Vec::new(), true);
            while let Some(k) = stack.pop() {
                members.push(k);
                let t = self.triangles[k];
                for e in 0..3 {
                    let (a, b) = (t[e], t[(e + 1) % 3]);
                    let users = &by_edge[&(a.min(b), a.max(b))];
                    if users.len() != 2 {
                        closed = false;
                        continue;
                    }
                    let o = users[if users[0] as usize == k { 1 } else { 0 }] as usize;
                    if sheet[o] != u32::MAX {
                        continue;
                    }
                    sheet[o] = sheets;
                    // A consistent neighbour runs the shared edge the other way.
                    let u = self.triangles[o];
                    let same = (0..3).any(|f| u[f] == a && u[(f + 1) % 3] == b);
                    if same {
                        self.triangles[o].swap(1, 2);
                        flipped += 1;
                    }
                    stack.push(o);
                }
            }
            if closed {
                shells.push(members);
            }
            sheets += 1;
        }
        // A closed shell inside an odd number of others bounds a cavity and faces into
        // it (negative volume); any other faces outward.
        let meshes: Vec<TriMesh> = shells.iter().map(|m| self.subset(m)).collect();
        let mut outward = 0;
        for ((members, mesh), within) in shells.iter().zip(&meshes).zip(containers(&meshes)) {
            if (mesh.volume() < 0.0) == within.len().is_multiple_of(2) {
                outward += 1;
                for &k in members {
                    self.triangles[k].swap(1, 2);
                }
            }
        }
        (flipped, outward)
    }

    /// The mesh of some of the triangles (all vertices kept).
    fn subset(&self, triangles: &[usize]) -> TriMesh {
        TriMesh {
            vertices: self.vertices.clone(),
            triangles: triangles.iter().map(|&k| self.triangles[k]).collect(),
        }
    }

    /// The solids of a closed mesh: each shell that bounds material from outside (inside
    /// an even number of others) with the cavities directly inside it. Shells that
    /// cross one another (objects joined by a modeller without a boolean union) are
    /// solids of their own, whose union is the part: each one decomposes exactly,
    /// where the whole, whose signed volume counts their overlap twice, does not.
    pub fn solids(&self) -> Vec<TriMesh> {
        let shells: Vec<TriMesh> = self.sheets().iter().map(|m| self.subset(m)).collect();
        let within = containers(&shells);
        let outer: Vec<usize> = (0..shells.len())
            .filter(|&i| within[i].len().is_multiple_of(2))
            .collect();
        outer
            .iter()
            .map(|&o| {
                let mut solid = shells[o].clone();
                for (c, w) in within.iter().enumerate() {
                    // A cavity directly inside: one level deeper, and in this shell.
                    if w.len() == within[o].len() + 1 && w.contains(&o) {
                        solid.triangles.extend_from_slice(&shells[c].triangles);
                    }
                }
                solid
            })
            .collect()
    }

    /// The triangles of each sheet: triangles joined by edges they share.
    fn sheets(&self) -> Vec<Vec<usize>> {
        let mut by_edge: FastMap<(u32, u32), Vec<usize>> = FastMap::default();
        for (k, t) in self.triangles.iter().enumerate() {
            for e in 0..3 {
                let (a, b) = (t[e], t[(e + 1) % 3]);
                by_edge.entry((a.min(b), a.max(b))).or_default().push(k);
            }
        }
        let mut seen = vec![false; self.triangles.len()];
        let mut sheets = Vec::new();
        for start in 0..self.triangles.len() {
            if seen[start] {
                continue;
            }
            seen[start] = true;
            let (mut stack, mut members) = (vec![start], Vec::new());
            while let Some(k) = stack.pop() {
                members.push(k);
                let t = self.triangles[k];
                for e in 0..3 {
                    let (a, b) = (t[e], t[(e + 1) % 3]);
                    for &o in &by_edge[&(a.min(b), a.max(b))] {
                        if !seen[o] {
                            seen[o] = true;
                            stack.push(o);
                        }
                    }
                }
            }
            sheets.push(members);
        }
        sheets
    }

    /// Appends another mesh (indices shifted).
    pub fn append(&mut self, other: &TriMesh) {
        let base = self.vertices.len() as u32;
        self.vertices.extend_from_slice(&other.vertices);
        self.triangles
            .extend(other.triangles.iter().map(|t| t.map(|i| i + base)));
    }

    /// Applies `f` to every vertex.
    pub fn map_vertices(&mut self, f: impl Fn(Vec3) -> Vec3) {
        for v in &mut self.vertices {
            *v = f(*v);
        }
    }
}
