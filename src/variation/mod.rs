//! Toleranced parts (Latombe & Wilson 1995): every face plane of a part may lie
//! anywhere in its tolerance zone along its fixed outer normal, and parts are placed
//! by relations whose features keep their distances, so that an instance of the
//! product is one value of the variational parameters δ (one per toleranced plane).
//!
//! With all angles fixed, every vertex of a piece moves linearly with δ while the
//! zones keep the piece's shape (its topology, checked here), and the relations
//! give each part's position as a linear function of δ along the relation tree.
//! [`swept`] sweeps a piece pair's Minkowski difference over the zones (the strong
//! NDBG's cones), [`instance`] builds and samples single instances.

pub mod answer;
pub mod instance;
mod large;
mod linear;
pub mod spec;
pub mod swept;

pub use linear::Linear;
pub use spec::Spec;
pub use swept::{Over, Toleranced};

use crate::error::{Error, Result};
use crate::geom::{ConvexPiece, Vec3};
use crate::model::tolerance::PARALLEL;
use crate::model::{Assembly, PartId, Tolerance};
use parry3d_f64::glamx::DMat3;
use std::path::Path;

/// The least |determinant| of three unit normals that fix a position: below it the
/// constraints of a relation leave a direction free (to rounding).
const INDEPENDENT: f64 = 1e-6;

/// The range of a parameter: how far its plane may lie from nominal along its outer
/// normal (model units, `lo <= 0 <= hi`).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Zone {
    pub lo: f64,
    pub hi: f64,
}

/// One variational parameter: a face plane of a part (on one or several pieces), or
/// the distance a relation's constraint keeps (§8: a "floating" assembly).
#[derive(Clone, Debug)]
pub struct Parameter {
    /// The part whose face it is, or for a distance the relation's second part.
    pub part: PartId,
    /// The outer normal and a point of the nominal plane (model frame); for a
    /// distance, the constraint's normal and a point of its first feature.
    pub normal: Vec3,
    pub point: Vec3,
    pub zone: Zone,
    /// For a distance, its relation's index (0-based) in the file.
    pub relation: Option<usize>,
}

/// A product's tolerances, resolved against its pieces: the parameters, which plane of
/// which piece each moves, and how each vertex and each part moves with them.
#[derive(Clone, Debug)]
pub struct Variation {
    pub parameters: Vec<Parameter>,
    /// Per part, per piece, per plane (in the order of the piece's normals): how far
    /// it lies out from nominal, a linear form in the parameters (its own, and its
    /// datum's where it is measured from one).
    planes: Vec<Vec<Vec<Form>>>,
    /// Per part, per piece, per vertex: how it moves within its part.
    vertices: Vec<Vec<Vec<Linear>>>,
    /// Per part, how it moves (the first part stays).
    positions: Vec<Linear>,
    /// The relation tree's edges (pairs of parts).
    relations: Vec<(PartId, PartId)>,
}

/// A plane of a part: the planes of its pieces that coincide, with their face area.
struct PartPlane {
    normal: Vec3,
    offset: f64,
    area: f64,
    members: Vec<(usize, usize)>,
}

impl Variation {
    /// The tolerances `spec` (user units, multiplied by `scale`) over the loaded
    /// `assembly`, checked: zones that keep every piece's shape, relations forming a
    /// tree over all parts with independent constraints.
    pub fn of(assembly: &Assembly, spec: &Spec, scale: f64, path: &Path) -> Result<Variation> {
        let tol = &assembly.tolerance;
        let input = |message: String| Error::input(path, message);
        let zone_of = |z: [f64; 2], at: &str| -> Result<Zone> {
            let [lo, hi] = z.map(|x| tol.to_model(x * scale));
            if !(lo.is_finite() && hi.is_finite() && lo <= 0.0 && 0.0 <= hi) {
                return Err(input(format!(
                    "{at}: a zone [lo, hi] needs lo <= 0 <= hi (the loaded geometry is an instance), got {z:?}"
                )));
            }
            Ok(Zone { lo, hi })
        };
        for name in spec.parts.keys() {
            if !assembly.parts.iter().any(|p| &p.name == name) {
                return Err(input(format!("tolerances: no part '{name}'")));
            }
        }
        let global = spec.zone.map(|z| zone_of(z, "tolerances")).transpose()?;
        let features = Features {
            assembly,
            scale,
            path,
        };
        let all_groups: Vec<Vec<PartPlane>> = assembly
            .parts
            .iter()
            .map(|p| part_planes(&p.pieces, tol))
            .collect();
        let mut parameters = Vec::new();
        let mut planes = Vec::new();
        for (i, part) in assembly.parts.iter().enumerate() {
            let groups = &all_groups[i];
            let own = spec.parts.get(&part.name);
            let default = match own.and_then(|o| o.zone) {
                Some(z) => Some(zone_of(z, &format!("tolerances of part '{}'", part.name))?),
                None => global,
            };
            // Faces where the part's pieces meet, and a 2D part's caps, do not vary.
            let fixed = |g: &PartPlane| {
                internal(g, groups, tol) || (assembly.planar && g.normal.z.abs() > 0.5)
            };
            let mut zones: Vec<Option<Zone>> = groups
                .iter()
                .map(|g| if fixed(g) { None } else { default })
                .collect();
            // Per plane, the datum it is measured from and the sign that turns the
            // datum's outward move into its own.
            let mut datums: Vec<Option<(usize, f64)>> = vec![None; groups.len()];
            for (k, face) in own.map_or(&[][..], |o| &o.faces).iter().enumerate() {
                let at = format!("tolerances of part '{}', face {}", part.name, k + 1);
                let g = features.plane(i, groups, &face.face, &at)?;
                if fixed(&groups[g]) {
                    return Err(input(format!(
                        "{at}: that face is inside the part (where its pieces meet) or a 2D part's cap, and has no tolerance"
                    )));
                }
                zones[g] = Some(zone_of(face.zone, &at)?);
                if let Some(from) = &face.from {
                    let d = features.plane(i, groups, from, &at)?;
                    let s = groups[g].normal.dot(groups[d].normal);
                    if d == g || s.abs() < 1.0 - PARALLEL.sqrt() {
                        return Err(input(format!(
                            "{at}: a face is measured from another face of its part, parallel to it"
                        )));
                    }
                    datums[g] = Some((d, s.signum()));
                }
            }
            let mut own_params: Vec<Option<u32>> = vec![None; groups.len()];
            for (g, zone) in zones.into_iter().enumerate() {
                let Some(zone) = zone.filter(|z| z.hi > z.lo) else {
                    continue;
                };
                own_params[g] = Some(parameters.len() as u32);
                let (piece, plane) = groups[g].members[0];
                parameters.push(Parameter {
                    part: i as PartId,
                    normal: groups[g].normal,
                    point: on_plane(&part.pieces[piece], plane, tol),
                    zone,
                    relation: None,
                });
            }
            // A plane's form: its own parameter, and its datum's form turned by the
            // sign; a chain of datums longer than the planes is a cycle.
            let form_of = |g: usize| -> Result<Form> {
                let (mut form, mut at, mut sign) = (Vec::new(), g, 1.0);
                for _ in 0..=groups.len() {
                    form.extend(own_params[at].map(|p| (p, sign)));
                    match datums[at] {
                        Some((d, s)) => (at, sign) = (d, sign * s),
                        None => return Ok(merged(form)),
                    }
                }
                Err(input(format!(
                    "tolerances of part '{}': faces are measured from each other in a cycle",
                    part.name
                )))
            };
            let forms: Vec<Form> = (0..groups.len()).map(form_of).collect::<Result<_>>()?;
            let mut by_piece: Vec<Vec<Form>> = part
                .pieces
                .iter()
                .map(|p| vec![Vec::new(); p.normals().len()])
                .collect();
            for (g, form) in groups.iter().zip(forms) {
                for &(piece, plane) in &g.members {
                    by_piece[piece][plane] = form.clone();
                }
            }
            planes.push(by_piece);
        }
        let mut variation = Variation {
            parameters,
            vertices: Vec::new(),
            planes,
            positions: Vec::new(),
            relations: Vec::new(),
        };
        variation.vertices = assembly
            .parts
            .iter()
            .enumerate()
            .map(|(i, part)| {
                part.pieces
                    .iter()
                    .enumerate()
                    .map(|(k, piece)| variation.piece_vertices(assembly, i, k, piece, path))
                    .collect::<Result<Vec<_>>>()
            })
            .collect::<Result<Vec<_>>>()?;
        variation.keep_shapes(assembly, path)?;
        variation.positions = variation.place(assembly, spec, &all_groups, &features, &zone_of)?;
        Ok(variation)
    }

    pub fn parameter_count(&self) -> usize {
        self.parameters.len()
    }

    /// How far plane `plane` of piece `piece` of `part` lies out from nominal: a
    /// linear form in the parameters.
    pub fn plane_form(&self, part: usize, piece: usize, plane: usize) -> &[(u32, f64)] {
        &self.planes[part][piece][plane]
    }

    /// How vertex `vertex` of piece `piece` of `part` moves within its part.
    pub fn vertex(&self, part: usize, piece: usize, vertex: usize) -> &Linear {
        &self.vertices[part][piece][vertex]
    }

    /// How `part` moves.
    pub fn position(&self, part: usize) -> &Linear {
        &self.positions[part]
    }

    /// The relation tree's edges (pairs of parts).
    pub fn relations(&self) -> &[(PartId, PartId)] {
        &self.relations
    }

    /// The same variation for the assembly moved by the rigid motion `f`.
    pub fn moved(&self, f: impl Fn(Vec3) -> Vec3 + Copy) -> Variation {
        let o = f(Vec3::ZERO);
        let turn = |d: Vec3| f(d) - o;
        Variation {
            parameters: self
                .parameters
                .iter()
                .map(|p| Parameter {
                    normal: turn(p.normal).normalize(),
                    point: f(p.point),
                    ..p.clone()
                })
                .collect(),
            planes: self.planes.clone(),
            vertices: self
                .vertices
                .iter()
                .map(|part| {
                    part.iter()
                        .map(|piece| piece.iter().map(|l| l.turned(turn)).collect())
                        .collect()
                })
                .collect(),
            positions: self.positions.iter().map(|l| l.turned(turn)).collect(),
            relations: self.relations.clone(),
        }
    }

    /// How each vertex of a piece moves: the solution of its three planes' equations,
    /// each plane moved by its parameter. A vertex on more than three planes would
    /// split as they move, so none of them may be toleranced.
    fn piece_vertices(
        &self,
        assembly: &Assembly,
        part: usize,
        k: usize,
        piece: &ConvexPiece,
        path: &Path,
    ) -> Result<Vec<Linear>> {
        let tol = &assembly.tolerance;
        if piece.is_flat() && self.planes[part][k].iter().any(|f| !f.is_empty()) {
            return Err(Error::input(
                path,
                format!(
                    "part '{}' is a surface (its faces are its pieces), whose faces take no tolerance",
                    assembly.parts[part].name
                ),
            ));
        }
        let offsets = plane_offsets(piece);
        piece
            .vertices()
            .iter()
            .map(|v| {
                let through: Vec<usize> = (0..offsets.len())
                    .filter(|&f| offsets[f] - piece.normals()[f].dot(*v) <= tol.length())
                    .collect();
                let moving: Vec<usize> = through
                    .iter()
                    .copied()
                    .filter(|&f| !self.planes[part][k][f].is_empty())
                    .collect();
                if moving.is_empty() {
                    return Ok(Linear::default());
                }
                let rows = match through[..] {
                    [a, b, c] => [a, b, c].map(|f| piece.normals()[f]),
                    _ => {
                        let user = assembly.frame.to_user(*v);
                        return Err(Error::input(
                            path,
                            format!(
                                "part '{}', piece {}: the vertex at {} lies on {} faces, so toleranced faces there would change the piece's shape; keep their zones at zero",
                                assembly.parts[part].name,
                                k + 1,
                                show_point(user),
                                through.len()
                            ),
                        ));
                    }
                };
                let matrix = DMat3::from_cols(rows[0], rows[1], rows[2]).transpose();
                if matrix.determinant().abs() < INDEPENDENT {
                    return Err(Error::input(
                        path,
                        format!(
                            "part '{}', piece {}: the faces at the vertex at {} are nearly parallel, so how it moves with them is not defined; keep their zones at zero",
                            assembly.parts[part].name,
                            k + 1,
                            show_point(assembly.frame.to_user(*v))
                        ),
                    ));
                }
                let inverse = matrix.inverse();
                Ok(Linear::of(moving.iter().flat_map(|&f| {
                    let row = through.iter().position(|&g| g == f).expect("a plane through");
                    self.planes[part][k][f].iter().map(move |&(p, c)| {
                        let mut e = Vec3::ZERO;
                        e[row] = c;
                        (p, inverse * e)
                    })
                })))
            })
            .collect()
    }

    /// Checks that in every instance each vertex stays strictly inside every plane of
    /// its piece not through it (the paper's condition: no vertex in more than its own
    /// planes' stripes), so every instance has the nominal shape.
    fn keep_shapes(&self, assembly: &Assembly, path: &Path) -> Result<()> {
        let tol = &assembly.tolerance;
        for (i, part) in assembly.parts.iter().enumerate() {
            for (k, piece) in part.pieces.iter().enumerate() {
                let offsets = plane_offsets(piece);
                for (v, moves) in piece.vertices().iter().zip(&self.vertices[i][k]) {
                    for (f, n) in piece.normals().iter().enumerate() {
                        let slack = offsets[f] - n.dot(*v);
                        if slack <= tol.length() {
                            continue;
                        }
                        let coefficients = merged(
                            moves
                                .columns()
                                .iter()
                                .map(|&(p, c)| (p, -n.dot(c)))
                                .chain(self.planes[i][k][f].iter().copied())
                                .collect(),
                        );
                        let least = slack
                            + coefficients
                                .iter()
                                .map(|&(p, c)| {
                                    let z = self.parameters[p as usize].zone;
                                    (c * z.lo).min(c * z.hi)
                                })
                                .sum::<f64>();
                        if least <= tol.length() {
                            return Err(Error::input(
                                path,
                                format!(
                                    "part '{}', piece {}: the zones let the face with normal {} reach the vertex at {}; narrow them so that every instance keeps the nominal shape",
                                    part.name,
                                    k + 1,
                                    show_point(*n),
                                    show_point(assembly.frame.to_user(*v))
                                ),
                            ));
                        }
                    }
                }
            }
        }
        Ok(())
    }

    /// Each part's position from the relation tree (the first part stays).
    /// Each part's position from the relation tree (the first part stays); the
    /// distances with zones become parameters (`zone_of` reads a zone).
    fn place(
        &mut self,
        assembly: &Assembly,
        spec: &Spec,
        groups: &[Vec<PartPlane>],
        features: &Features,
        zone_of: &dyn Fn([f64; 2], &str) -> Result<Zone>,
    ) -> Result<Vec<Linear>> {
        let n = assembly.parts.len();
        let input = |m: String| Error::input(features.path, m);
        let index = |name: &str, at: &str| {
            assembly
                .parts
                .iter()
                .position(|p| p.name == name)
                .ok_or_else(|| input(format!("{at}: no part '{name}'")))
        };
        let mut moves: Vec<Vec<(usize, Linear)>> = vec![Vec::new(); n];
        let mut component: Vec<usize> = (0..n).collect();
        fn root(c: &mut [usize], mut i: usize) -> usize {
            while c[i] != i {
                c[i] = c[c[i]];
                i = c[i];
            }
            i
        }
        for (r, relation) in spec.relations.iter().enumerate() {
            let at = format!("tolerances, relation {}", r + 1);
            let (i, j) = (
                index(&relation.parts[0], &at)?,
                index(&relation.parts[1], &at)?,
            );
            if i == j {
                return Err(input(format!(
                    "{at}: relates part '{}' to itself",
                    relation.parts[0]
                )));
            }
            let (ri, rj) = (root(&mut component, i), root(&mut component, j));
            if ri == rj {
                return Err(input(format!(
                    "{at}: parts '{}' and '{}' are already related through other relations; the relations must form a tree",
                    relation.parts[0], relation.parts[1]
                )));
            }
            component[ri] = rj;
            self.relations.push((i as PartId, j as PartId));
            let (delta, distances) =
                self.relative_move(assembly, (r, i, j), groups, relation, features, zone_of)?;
            self.parameters.extend(distances);
            moves[i].push((j, delta.clone()));
            moves[j].push((i, delta.scaled(-1.0)));
        }
        let unplaced: Vec<&str> = (1..n)
            .filter(|&k| root(&mut component, k) != root(&mut component, 0))
            .map(|k| assembly.parts[k].name.as_str())
            .collect();
        if !unplaced.is_empty() && (!spec.relations.is_empty() || self.parameter_count() > 0) {
            return Err(input(format!(
                "tolerances: parts {} are not related to part '{}'; the relations must form a tree over all parts",
                unplaced.iter().map(|p| format!("'{p}'")).collect::<Vec<_>>().join(", "),
                assembly.parts[0].name
            )));
        }
        let mut positions: Vec<Option<Linear>> = vec![None; n];
        positions[0] = Some(Linear::default());
        let mut stack = vec![0];
        while let Some(i) = stack.pop() {
            let here = positions[i].clone().expect("placed");
            for (j, delta) in &moves[i] {
                if positions[*j].is_none() {
                    positions[*j] = Some(here.plus(delta));
                    stack.push(*j);
                }
            }
        }
        Ok(positions
            .into_iter()
            .map(|p| p.unwrap_or_default())
            .collect())
    }

    /// How part `j` moves relative to part `i` under relation `r`'s constraints,
    /// and the parameters of the distances it lets vary.
    fn relative_move(
        &self,
        assembly: &Assembly,
        (r, i, j): (usize, usize, usize),
        groups: &[Vec<PartPlane>],
        relation: &spec::RelationSpec,
        features: &Features,
        zone_of: &dyn Fn([f64; 2], &str) -> Result<Zone>,
    ) -> Result<(Linear, Vec<Parameter>)> {
        let at = format!("tolerances, relation {}", r + 1);
        let input = |m: String| Error::input(features.path, m);
        let mut distances = Vec::new();
        let dimension = if assembly.planar { 2 } else { 3 };
        if relation.constraints.len() != dimension {
            return Err(input(format!(
                "{at}: a relation needs {dimension} constraints in {dimension}D, got {}",
                relation.constraints.len()
            )));
        }
        // Rows n·(τj − τi) = Σ c δ.
        let mut rows: Vec<(Vec3, Vec<(u32, f64)>)> = Vec::new();
        let plane_form = |part: usize, g: usize, sign: f64| {
            let (piece, plane) = groups[part][g].members[0];
            self.planes[part][piece][plane]
                .iter()
                .map(move |&(p, c)| (p, c * sign))
        };
        for (c, constraint) in relation.constraints.iter().enumerate() {
            let [a, b] = constraint.features();
            let at = format!("{at}, constraint {}", c + 1);
            let mut coefficients = Vec::new();
            // The row's normal, the sign a longer distance moves part j with along
            // it, and a point of the first feature.
            let (normal, sign, point) = match (a.is_vertex(), b.is_vertex()) {
                (false, false) => {
                    let f = features.plane(i, &groups[i], a, &at)?;
                    let g = features.plane(j, &groups[j], b, &at)?;
                    let (n, m) = (groups[i][f].normal, groups[j][g].normal);
                    let s = n.dot(m);
                    if s.abs() < 1.0 - PARALLEL.sqrt() {
                        return Err(input(format!("{at}: the two faces are not parallel")));
                    }
                    coefficients.extend(plane_form(i, f, 1.0));
                    coefficients.extend(plane_form(j, g, -s.signum()));
                    (
                        n,
                        1.0,
                        plane_point(
                            &assembly.parts[i].pieces,
                            &groups[i][f],
                            &assembly.tolerance,
                        ),
                    )
                }
                (true, false) => {
                    let (piece, v) = features.vertex(i, a, &at)?;
                    let g = features.plane(j, &groups[j], b, &at)?;
                    let n = groups[j][g].normal;
                    let moves = &self.vertices[i][piece][v];
                    coefficients.extend(moves.columns().iter().map(|&(p, d)| (p, n.dot(d))));
                    coefficients.extend(plane_form(j, g, -1.0));
                    (n, -1.0, assembly.parts[i].pieces[piece].vertices()[v])
                }
                (false, true) => {
                    let f = features.plane(i, &groups[i], a, &at)?;
                    let (piece, v) = features.vertex(j, b, &at)?;
                    let n = groups[i][f].normal;
                    coefficients.extend(plane_form(i, f, 1.0));
                    let moves = &self.vertices[j][piece][v];
                    coefficients.extend(moves.columns().iter().map(|&(p, d)| (p, -n.dot(d))));
                    (
                        n,
                        1.0,
                        plane_point(
                            &assembly.parts[i].pieces,
                            &groups[i][f],
                            &assembly.tolerance,
                        ),
                    )
                }
                (true, true) => {
                    return Err(input(format!(
                        "{at}: a constraint relates two faces, or a vertex and a face"
                    )))
                }
            };
            if let Some(zone) = constraint.zone() {
                let zone = zone_of(zone, &at)?;
                if zone.hi > zone.lo {
                    let k = (self.parameters.len() + distances.len()) as u32;
                    coefficients.push((k, sign));
                    distances.push(Parameter {
                        part: j as PartId,
                        normal,
                        point,
                        zone,
                        relation: Some(r),
                    });
                }
            }
            rows.push((normal, coefficients));
        }
        if assembly.planar {
            rows.push((Vec3::Z, Vec::new()));
        }
        let matrix = DMat3::from_cols(rows[0].0, rows[1].0, rows[2].0).transpose();
        if matrix.determinant().abs() < INDEPENDENT {
            return Err(input(format!(
                "{at}: the constraints' normals are not independent, so they leave the parts free to slide"
            )));
        }
        let inverse = matrix.inverse();
        let mut columns: Vec<(u32, Vec3)> = Vec::new();
        for (row, (_, coefficients)) in rows.iter().enumerate() {
            for &(p, c) in coefficients {
                let mut e = Vec3::ZERO;
                e[row] = c;
                columns.push((p, inverse * e));
            }
        }
        Ok((Linear::of(columns), distances))
    }
}

/// A point of a part's plane `g`.
fn plane_point(pieces: &[ConvexPiece], g: &PartPlane, tol: &Tolerance) -> Vec3 {
    let (piece, plane) = g.members[0];
    on_plane(&pieces[piece], plane, tol)
}

/// Names features in the user's terms, resolved to a part's planes and vertices.
struct Features<'a> {
    assembly: &'a Assembly,
    scale: f64,
    path: &'a Path,
}

impl Features<'_> {
    fn point(&self, p: &[f64], at: &str) -> Result<Vec3> {
        let dimension = if self.assembly.planar { 2 } else { 3 };
        if p.len() != dimension || p.iter().any(|x| !x.is_finite()) {
            return Err(Error::input(
                self.path,
                format!("{at}: expected {dimension} finite coordinates, got {p:?}"),
            ));
        }
        Ok(Vec3::new(p[0], p[1], p.get(2).copied().unwrap_or(0.0)) * self.scale)
    }

    /// The plane of `part` that `feature` names.
    fn plane(
        &self,
        part: usize,
        groups: &[PartPlane],
        feature: &spec::Feature,
        at: &str,
    ) -> Result<usize> {
        let tol = &self.assembly.tolerance;
        let name = &self.assembly.parts[part].name;
        let Some(normal) = &feature.normal else {
            return Err(Error::input(
                self.path,
                format!("{at}: a face of part '{name}' is named by its \"normal\""),
            ));
        };
        let n = self.point(normal, at)?.normalize_or_zero();
        let through = feature
            .through
            .as_ref()
            .map(|p| self.point(p, at).map(|p| self.assembly.frame.to_model(p)))
            .transpose()?;
        let piece = self.piece(part, feature, at)?;
        let candidates: Vec<usize> = (0..groups.len())
            .filter(|&g| piece.is_none_or(|k| groups[g].members.iter().any(|m| m.0 == k)))
            .filter(|&g| (groups[g].normal - n).length() <= tol.selection_angle())
            .filter(|&g| {
                through.is_none_or(|p| {
                    (groups[g].normal.dot(p) - groups[g].offset).abs() <= tol.selection()
                })
            })
            .collect();
        match candidates[..] {
            [g] => Ok(g),
            [] => Err(Error::input(
                self.path,
                format!("{at}: part '{name}' has no face with outer normal {}{}", show_point(n), through.map_or(String::new(), |p| format!(" through {}", show_point(self.assembly.frame.to_user(p))))),
            )),
            _ => Err(Error::input(
                self.path,
                format!(
                    "{at}: part '{name}' has {} faces with outer normal {}; name one by a point it goes \"through\"",
                    candidates.len(),
                    show_point(n)
                ),
            )),
        }
    }

    /// The piece (0-based) of `part` that `feature` narrows to, if any.
    fn piece(&self, part: usize, feature: &spec::Feature, at: &str) -> Result<Option<usize>> {
        let count = self.assembly.parts[part].pieces.len();
        feature
            .piece
            .map(|k| {
                k.checked_sub(1).filter(|&k| k < count).ok_or_else(|| {
                    Error::input(
                        self.path,
                        format!(
                            "{at}: part '{}' has no piece {k} (it has {count})",
                            self.assembly.parts[part].name
                        ),
                    )
                })
            })
            .transpose()
    }

    /// The piece vertex of `part` that `feature` names (the first piece's, where
    /// pieces share it).
    fn vertex(&self, part: usize, feature: &spec::Feature, at: &str) -> Result<(usize, usize)> {
        let tol = &self.assembly.tolerance;
        let p = &self.assembly.parts[part];
        let Some(point) = &feature.at else {
            return Err(Error::input(
                self.path,
                format!(
                    "{at}: a vertex of part '{}' is named by the point it is \"at\"",
                    p.name
                ),
            ));
        };
        let q = self.assembly.frame.to_model(self.point(point, at)?);
        let only = self.piece(part, feature, at)?;
        p.pieces
            .iter()
            .enumerate()
            .filter(|(k, _)| only.is_none_or(|o| o == *k))
            .find_map(|(k, piece)| {
                piece
                    .vertices()
                    .iter()
                    .position(|v| (*v - q).length() <= tol.selection())
                    .map(|v| (k, v))
            })
            .ok_or_else(|| {
                Error::input(
                    self.path,
                    format!(
                        "{at}: part '{}' has no vertex at {}",
                        p.name,
                        show_point(self.assembly.frame.to_user(q))
                    ),
                )
            })
    }
}

/// A linear form in the parameters: coefficients by parameter.
type Form = Vec<(u32, f64)>;

/// `form` with each parameter once (coefficients summed), in parameter order.
fn merged(mut form: Form) -> Form {
    form.sort_by_key(|x| x.0);
    let mut out: Form = Vec::with_capacity(form.len());
    for (p, c) in form {
        match out.last_mut() {
            Some(last) if last.0 == p => last.1 += c,
            _ => out.push((p, c)),
        }
    }
    out.retain(|x| x.1 != 0.0);
    out
}

/// Per plane of `piece` (the order of its normals), the plane's offset.
fn plane_offsets(piece: &ConvexPiece) -> Vec<f64> {
    piece
        .normals()
        .iter()
        .map(|n| {
            piece
                .vertices()
                .iter()
                .map(|v| n.dot(*v))
                .fold(f64::NEG_INFINITY, f64::max)
        })
        .collect()
}

/// A vertex of `piece` on its plane `plane`.
fn on_plane(piece: &ConvexPiece, plane: usize, tol: &Tolerance) -> Vec3 {
    let n = piece.normals()[plane];
    let h = plane_offsets(piece)[plane];
    let on: Vec<Vec3> = piece
        .vertices()
        .iter()
        .copied()
        .filter(|v| h - n.dot(*v) <= tol.length())
        .collect();
    on.iter().sum::<Vec3>() / on.len().max(1) as f64
}

/// The distinct planes of a part's pieces, with the area of the faces on each.
fn part_planes(pieces: &[ConvexPiece], tol: &Tolerance) -> Vec<PartPlane> {
    let mut groups: Vec<PartPlane> = Vec::new();
    for (k, piece) in pieces.iter().enumerate() {
        let offsets = plane_offsets(piece);
        let mut areas = vec![0.0; offsets.len()];
        for t in piece.triangles() {
            let [a, b, c] = t.map(|i| piece.vertices()[i as usize]);
            let cross = (b - a).cross(c - a);
            let Some(n) = cross.try_normalize() else {
                continue;
            };
            let best = (0..offsets.len()).max_by(|&f, &g| {
                piece.normals()[f]
                    .dot(n)
                    .total_cmp(&piece.normals()[g].dot(n))
            });
            if let Some(f) = best {
                areas[f] += cross.length() / 2.0;
            }
        }
        for (f, (&n, &h)) in piece.normals().iter().zip(&offsets).enumerate() {
            let same = groups.iter().position(|g| {
                (g.normal - n).length() <= tol.angle() && (g.offset - h).abs() <= tol.length()
            });
            match same {
                Some(g) => {
                    groups[g].members.push((k, f));
                    groups[g].area += areas[f];
                }
                None => groups.push(PartPlane {
                    normal: n,
                    offset: h,
                    area: areas[f],
                    members: vec![(k, f)],
                }),
            }
        }
    }
    groups
}

/// Whether the faces on plane `g` lie where the part's pieces meet: the part has the
/// opposite plane with at least as much face area on it.
fn internal(g: &PartPlane, groups: &[PartPlane], tol: &Tolerance) -> bool {
    groups.iter().any(|h| {
        (h.normal + g.normal).length() <= tol.angle()
            && (h.offset + g.offset).abs() <= tol.length()
            && g.area <= h.area * (1.0 + PARALLEL.sqrt())
    })
}

fn show_point(p: Vec3) -> String {
    format!("({:.6}, {:.6}, {:.6})", p.x, p.y, p.z)
}
