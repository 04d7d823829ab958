//! Loading assemblies: a URDF, a folder of STL/OBJ parts, or an `assembly.json`
//! manifest, all through [`load`], which picks the reader by path.
//!
//! Every reader produces [`RawPart`]s (a mesh plus optional convex-piece candidates);
//! [`build_assembly`] turns them into checked [`Part`]s with convex pieces.

mod manifest;
mod mesh_file;
mod planar;
pub mod primitives;
mod urdf;
mod write;

pub use mesh_file::{read_mesh_file, MeshGroup};
pub use write::write_assembly;

use crate::error::{Error, Result};
use crate::geom::axis::Screw;
use crate::geom::decompose::{approximate_convex_decomposition, exact_convex_decomposition};
use crate::geom::surface::surface_pieces;
use crate::geom::{convex::convexity_defect, ConvexPiece, TriMesh};
use crate::model::{Assembly, Frame, Intake, Part, Tolerance, Units, DEFAULT_RELATIVE_TOLERANCE};
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// Choices a user makes about how input is read.
#[derive(Clone, Debug)]
pub struct LoadOptions {
    /// Multiplies every coordinate (unit conversion, e.g. 0.001 for mm → m).
    pub scale: f64,
    /// Sides of tessellated URDF cylinders and spheres.
    pub segments: usize,
    /// `package://NAME/...` roots given by the user.
    pub packages: Vec<(String, PathBuf)>,
    /// The contact tolerance relative to the model size.
    pub relative_tolerance: f64,
    /// Decompose non-convex parts without given pieces approximately (V-HACD) instead
    /// of exactly.
    pub approximate: bool,
    /// Every part without given pieces as a surface: its faces are its pieces.
    pub faces: bool,
    /// Interference accepted as contact, relative to the model size (0: none beyond
    /// the tolerance).
    pub interference: f64,
    /// The unit of the coordinates (after `scale`), overriding what the input
    /// declares.
    pub units: Option<Units>,
}

impl Default for LoadOptions {
    fn default() -> Self {
        LoadOptions {
            scale: 1.0,
            segments: 16,
            packages: Vec::new(),
            relative_tolerance: DEFAULT_RELATIVE_TOLERANCE,
            approximate: false,
            faces: false,
            interference: 0.0,
            units: None,
        }
    }
}

impl LoadOptions {
    /// Options in range: what every front end checks before loading.
    pub fn check(&self) -> Result<()> {
        let problem = if !(self.relative_tolerance > 0.0 && self.relative_tolerance < 1.0) {
            format!(
                "tolerance must be in (0, 1), got {}",
                self.relative_tolerance
            )
        } else if !(self.scale > 0.0 && self.scale.is_finite()) {
            format!("scale must be positive and finite, got {}", self.scale)
        } else if !(0.0..1.0).contains(&self.interference) {
            format!("interference must be in [0, 1), got {}", self.interference)
        } else if self.segments < 3 {
            format!("segments must be at least 3, got {}", self.segments)
        } else {
            return Ok(());
        };
        Err(Error::Usage(problem))
    }
}

/// A part as a reader found it, before its pieces are checked.
pub struct RawPart {
    pub name: String,
    /// Where it came from, for error messages.
    pub source: PathBuf,
    pub mesh: TriMesh,
    /// Convex-piece candidates; empty means the part must be convex itself.
    pub pieces: Vec<TriMesh>,
    /// The candidates are a mesh file's OBJ groups, which may be an exporter's
    /// objects rather than convex pieces: if one is not convex, the part is its mesh.
    pub pieces_from_groups: bool,
    /// Axes of revolution the input lists for it, with their threads' leads.
    pub axes: Vec<Screw>,
}

impl RawPart {
    /// Every coordinate multiplied by `s` (`--scale`).
    fn scale(&mut self, s: f64) {
        if s != 1.0 {
            self.mesh.map_vertices(|v| v * s);
            for p in &mut self.pieces {
                p.map_vertices(|v| v * s);
            }
            for a in &mut self.axes {
                *a = a.moved(|v| v * s);
            }
        }
    }

    /// A part read from one mesh file: its OBJ groups, if several, are its pieces.
    fn from_groups(name: String, source: PathBuf, groups: Vec<MeshGroup>) -> RawPart {
        let mut mesh = TriMesh::default();
        for g in &groups {
            mesh.append(&g.mesh);
        }
        let pieces = if groups.len() > 1 {
            groups.into_iter().map(|g| g.mesh).collect()
        } else {
            Vec::new()
        };
        RawPart {
            pieces_from_groups: !pieces.is_empty(),
            name,
            source,
            mesh,
            pieces,
            axes: Vec::new(),
        }
    }
}

/// What a reader found: the assembly's name and parts, notes on what it chose, and
/// the unit the input declares its coordinates in.
struct Source {
    name: String,
    parts: Vec<RawPart>,
    notes: Vec<String>,
    units: Option<Units>,
    /// The parts' tolerances, where the input gives them.
    tolerances: Option<crate::variation::Spec>,
}

/// Loads an assembly from a URDF file, a folder of mesh files, or a manifest. A
/// folder that holds an `assembly.json` is that manifest (its parts, poses, units
/// and tolerances), with a note saying so.
pub fn load(path: &Path, options: &LoadOptions) -> Result<Assembly> {
    let manifest = path.join("assembly.json");
    if path.is_dir() && manifest.is_file() {
        let mut assembly = load(&manifest, options)?;
        assembly.notes.insert(
            0,
            format!(
                "{}: read as its manifest, assembly.json (the parts it lists, with their poses and tolerances)",
                path.display()
            ),
        );
        return Ok(assembly);
    }
    let source = if path.is_dir() {
        let (parts, notes) = read_folder(path)?;
        Source {
            name: mesh_file::stem(path),
            parts,
            notes,
            units: None,
            tolerances: None,
        }
    } else if !path.exists() {
        return Err(Error::input(path, "no such file or folder"));
    } else {
        match extension(path).as_deref() {
            Some("urdf") => urdf::read_urdf(path, options)?,
            Some("json") => {
                let text = std::fs::read_to_string(path).map_err(|e| Error::input(path, e.to_string()))?;
                if planar::is_planar(&text) {
                    let (name, parts, tolerances) = planar::read_planar(path, &text)?;
                    let mut a = build_assembly(name, parts, Vec::new(), options)?;
                    a.planar = true;
                    return with_tolerances(a, tolerances, options, path);
                }
                manifest::read_manifest(path)?
            }
            _ => {
                return Err(Error::input(
                    path,
                    "not an assembly: expected a .urdf file, an assembly.json manifest, or a folder of .stl/.obj parts",
                ))
            }
        }
    };
    // What the input declares, unless the user names the unit or scales the
    // coordinates out of it.
    let options = LoadOptions {
        units: options
            .units
            .or(source.units.filter(|_| options.scale == 1.0)),
        ..options.clone()
    };
    let assembly = build_assembly(source.name, source.parts, source.notes, &options)?;
    with_tolerances(assembly, source.tolerances, &options, path)
}

/// The assembly with its parts' tolerances resolved and checked.
fn with_tolerances(
    mut assembly: Assembly,
    spec: Option<crate::variation::Spec>,
    options: &LoadOptions,
    path: &Path,
) -> Result<Assembly> {
    if let Some(spec) = spec {
        let v = crate::variation::Variation::of(&assembly, &spec, options.scale, path)?;
        assembly.variation = Some(v);
    }
    Ok(assembly)
}

/// A path's extension, lower-case.
pub fn extension(p: &Path) -> Option<String> {
    p.extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
}

/// A file a folder input reads as a part: `.stl` or `.obj`.
pub fn is_mesh_file(p: &Path) -> bool {
    p.is_file() && matches!(extension(p).as_deref(), Some("stl" | "obj"))
}

/// What a folder holds, in name order.
pub fn folder_entries(dir: &Path) -> Result<Vec<PathBuf>> {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| Error::input(dir, e.to_string()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    entries.sort();
    Ok(entries)
}

/// The parts of a folder, one per `.stl`/`.obj` file, and a note naming what else
/// is there (subfolders, other formats), which is not read.
fn read_folder(dir: &Path) -> Result<(Vec<RawPart>, Vec<String>)> {
    let (files, others): (Vec<PathBuf>, Vec<PathBuf>) = folder_entries(dir)?
        .into_iter()
        .partition(|p| is_mesh_file(p));
    let mut notes = Vec::new();
    // Companions of the meshes (materials, a manifest, licences) are no parts.
    let skipped: Vec<String> = others
        .iter()
        .filter(|p| {
            p.is_dir()
                || !matches!(
                    extension(p).as_deref(),
                    Some("mtl" | "json" | "txt" | "md" | "urdf")
                )
        })
        .map(|p| {
            let name = p.file_name().unwrap_or_default().to_string_lossy();
            if p.is_dir() {
                format!("{name}/ (a subfolder)")
            } else {
                name.into_owned()
            }
        })
        .collect();
    if files.is_empty() {
        let found = if skipped.is_empty() {
            String::new()
        } else {
            format!(" (found {})", skipped.join(", "))
        };
        return Err(Error::input(
            dir,
            format!("folder holds no .stl or .obj files{found}; only those are read"),
        ));
    }
    if !skipped.is_empty() {
        notes.push(format!(
            "{}: not read (parts are the .stl and .obj files directly in the folder): {}",
            dir.display(),
            skipped.join(", ")
        ));
    }
    let parts = files
        .into_iter()
        .map(|f| {
            Ok(RawPart::from_groups(
                mesh_file::stem(&f),
                f.clone(),
                read_mesh_file(&f)?,
            ))
        })
        .collect::<Result<Vec<_>>>()?;
    Ok((parts, notes))
}

/// Checks raw parts and gives each its convex pieces.
pub fn build_assembly(
    name: String,
    mut raw: Vec<RawPart>,
    notes: Vec<String>,
    options: &LoadOptions,
) -> Result<Assembly> {
    if raw.is_empty() {
        return Err(Error::Usage(format!("assembly '{name}' has no parts")));
    }
    for part in &mut raw {
        part.scale(options.scale);
    }
    check_parts(&raw)?;
    // Model units: the size and centre from the meshes as given, once.
    let (centre, size) = crate::model::tolerance::model_size(raw.iter().map(|p| &p.mesh))
        .expect("every part has triangles");
    if !(size > 0.0 && size.is_finite()) {
        return Err(Error::Usage(format!(
            "assembly '{name}' has no extent (every vertex at one point) or overflows"
        )));
    }
    let frame = Frame::of(centre, size);
    for part in &mut raw {
        part.mesh.map_vertices(|v| frame.to_model(v));
        for p in &mut part.pieces {
            p.map_vertices(|v| frame.to_model(v));
        }
        for a in &mut part.axes {
            *a = a.moved(|v| frame.to_model(v));
        }
    }
    let tolerance = Tolerance::new(options.relative_tolerance, size * frame.unit, frame.unit)
        .with_interference(options.interference)
        .in_units(options.units);
    let built = raw
        .into_par_iter()
        .map(|p| build_part(p, &tolerance, &frame, options))
        .collect::<Result<Vec<_>>>()?;
    let mut notes = notes;
    let mut parts = Vec::new();
    for (part, part_notes) in built {
        notes.extend(part_notes);
        if part.intake == Intake::Approximate {
            notes.push(format!(
                "part '{}' is not convex and was decomposed approximately (V-HACD, {} hulls): answers are approximate",
                part.name,
                part.pieces.len()
            ));
        }
        parts.push(part);
    }
    Ok(Assembly {
        name,
        parts,
        notes,
        planar: false,
        tolerance,
        frame,
        variation: None,
    })
}

/// Distinct names, triangles, finite coordinates: what every part needs before its
/// geometry is looked at.
fn check_parts(raw: &[RawPart]) -> Result<()> {
    let mut names = std::collections::HashSet::new();
    for part in raw {
        let problem = if !names.insert(part.name.clone()) {
            format!("duplicate part name (from {})", part.source.display())
        } else if part.mesh.triangles.is_empty() {
            format!("empty part (no triangles in {})", part.source.display())
        } else if let Some(i) = part.mesh.non_finite_vertex() {
            format!("vertex {i} is not finite in {}", part.source.display())
        } else {
            continue;
        };
        return Err(Error::part(&part.name, problem));
    }
    Ok(())
}

/// The part with its convex pieces, and notes on what was repaired or chosen.
fn build_part(
    mut raw: RawPart,
    tolerance: &Tolerance,
    frame: &Frame,
    options: &LoadOptions,
) -> Result<(Part, Vec<String>)> {
    let mut notes = Vec::new();
    if let Some(given) = given_pieces(&raw, tolerance, &mut notes)? {
        let part = Part {
            name: raw.name,
            mesh: raw.mesh,
            pieces: given,
            intake: Intake::Given,
            repairs: 0,
            axes: raw.axes,
        };
        return Ok((part, notes));
    }
    let (mesh, repairs) = raw.mesh.repaired(tolerance);
    notes.extend(repairs.iter().map(|r| about(&raw, r)));
    raw.mesh = mesh;
    let solid = if options.faces {
        Err("its faces are asked for as pieces (--pieces faces)".to_string())
    } else {
        raw.mesh
            .check_closed_manifold(|v| {
                // Nine significant digits: the file's value, not the frame's rounding.
                let [x, y, z] = frame
                    .to_user(v)
                    .to_array()
                    .map(|c| format!("{c:.8e}").parse::<f64>().expect("a number"));
                format!("({x}, {y}, {z})")
            })
            .map_err(|m| format!("no closed solid ({m})"))
    };
    let pieces = match solid {
        Err(why) => Err(why),
        Ok(()) => match convex_piece(&raw.name, 0, &raw.mesh, tolerance)? {
            Ok(piece) => Ok((vec![piece], Intake::Convex)),
            Err(_) if options.approximate => {
                let hulls = approximate_convex_decomposition(&raw.mesh).map_err(|why| {
                    Error::part(&raw.name, format!("{why} ({})", raw.source.display()))
                })?;
                Ok((hulls, Intake::Approximate))
            }
            Err(_) => exact_convex_decomposition(&raw.mesh, tolerance)
                .map(|d| {
                    if d.self_crossing {
                        notes.push(about(
                            &raw,
                            "the mesh crosses itself (objects joined without a union): its solid is taken as where it winds once or more, the union of what its shells enclose",
                        ));
                    }
                    (d.pieces, Intake::Decomposed)
                })
                .map_err(|why| format!("not convex, and exact decomposition failed: {why}")),
        },
    };
    let (pieces, intake) = match pieces {
        Ok(found) => found,
        Err(why) => {
            notes.push(about(
                &raw,
                &format!(
                    "{why}: planned as a surface, each face a piece (other parts may not cross it)"
                ),
            ));
            let (pieces, flat) = surface_pieces(&raw.mesh, tolerance);
            if flat > 0 {
                notes.push(about(
                    &raw,
                    &format!(
                        "left out {flat} triangles of no area (on a line: they bound nothing)"
                    ),
                ));
            }
            (pieces, Intake::Surface)
        }
    };
    let part = Part {
        name: raw.name,
        mesh: raw.mesh,
        pieces,
        intake,
        repairs: repairs.len(),
        axes: raw.axes,
    };
    Ok((part, notes))
}

/// The part's given convex pieces, if it has them and each is convex. Pieces from OBJ
/// groups are a guess (an exporter's objects): when one is not convex, the part is
/// its mesh instead, with a note; given pieces that are not convex are an error.
fn given_pieces(
    raw: &RawPart,
    tolerance: &Tolerance,
    notes: &mut Vec<String>,
) -> Result<Option<Vec<ConvexPiece>>> {
    let mut given = Vec::new();
    for (k, m) in raw.pieces.iter().enumerate() {
        let defect = match convex_piece(&raw.name, k, m, tolerance)? {
            Ok(piece) => {
                given.push(piece);
                continue;
            }
            Err(defect) => defect,
        };
        let why = format!(
            "convex piece {} is not convex: a face lies {} inside its hull, more than the tolerance {}",
            k + 1,
            tolerance.show(defect),
            tolerance.show(tolerance.convexity_slack())
        );
        if !raw.pieces_from_groups {
            return Err(Error::part(
                &raw.name,
                format!("{why} ({})", raw.source.display()),
            ));
        }
        notes.push(about(
            raw,
            &format!("{why}, so its OBJ groups are taken as one mesh, not as convex pieces"),
        ));
        return Ok(None);
    }
    Ok((!given.is_empty()).then_some(given))
}

/// A note on a part, naming it and its file.
fn about(raw: &RawPart, what: &str) -> String {
    format!("part '{}': {what} ({})", raw.name, raw.source.display())
}

/// The hull of a mesh that should be convex, or the convexity defect when it is not.
fn convex_piece(
    part: &str,
    k: usize,
    mesh: &TriMesh,
    tolerance: &Tolerance,
) -> Result<std::result::Result<ConvexPiece, f64>> {
    let hull = ConvexPiece::hull(&mesh.vertices).ok_or_else(|| {
        Error::part(
            part,
            format!("piece {} is flat or degenerate (no volume)", k + 1),
        )
    })?;
    let defect = convexity_defect(mesh, &hull);
    Ok(if defect <= tolerance.convexity_slack() {
        Ok(hull)
    } else {
        Err(defect)
    })
}
