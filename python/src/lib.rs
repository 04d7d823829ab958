//! The Python module `ndbg._ndbg`: loading (every input form, or meshes as numpy
//! arrays) and the questions of [`ndbg::Session`], each answered as the same record
//! the command line prints as JSON, turned into Python dicts and lists. The GIL is
//! released while ndbg works.

use ndbg::blocking::{Local, Motion, Pairs, Translation};
use ndbg::geom::{TriMesh, Vec3};
use ndbg::io::{build_assembly, load as load_path, LoadOptions, RawPart};
use ndbg::model::{Units, DEFAULT_RELATIVE_TOLERANCE};
use ndbg::report::{Pieces, Validation};
use ndbg::sequences::Weights;
use ndbg::variation::answer::{plan as toleranced_plan, Draw};
use ndbg::variation::Toleranced;
use ndbg::{Plan, Session, Strategy};
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray2};
use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::Arc;

create_exception!(
    _ndbg,
    Error,
    PyException,
    "An error ndbg reports: bad input (naming the file, the part and the problem), an overlap of parts, or a usage error. `kind` names which, as the command line's JSON does."
);

/// `e` as a Python [`Error`] with the same message as the command line's, and its
/// kind as the attribute `kind`.
fn raised(py: Python<'_>, e: ndbg::Error) -> PyErr {
    let err = Error::new_err(e.to_string());
    // Setting an attribute on a fresh exception cannot fail but for memory.
    let _ = err.value(py).setattr("kind", e.kind());
    err
}

fn usage(message: String) -> ndbg::Error {
    ndbg::Error::Usage(message)
}

/// The planner's strategy as Python spells it.
fn strategy_of(name: &str) -> ndbg::Result<Strategy> {
    Ok(match name {
        "single" => Strategy::Single,
        "min-moving" => Strategy::MinMoving,
        "balanced" => Strategy::Balanced,
        "min-floats" => Strategy::MinFloats,
        other => {
            return Err(usage(format!(
                "strategy must be 'single', 'min-moving', 'balanced' or 'min-floats', got '{other}'"
            )))
        }
    })
}

/// A report as the Python value of its JSON.
fn to_python<T: Serialize>(py: Python<'_>, report: &T) -> PyResult<Py<PyAny>> {
    let text = serde_json::to_string(report).expect("reports serialize");
    Ok(py.import("json")?.call_method1("loads", (text,))?.unbind())
}

/// The options `load` and `from_meshes` share, checked as the command line checks
/// them.
#[allow(clippy::too_many_arguments)]
fn options(
    tolerance: f64,
    scale: f64,
    segments: usize,
    packages: BTreeMap<String, PathBuf>,
    decompose: &str,
    pieces: &str,
    interference: f64,
    units: Option<&str>,
) -> ndbg::Result<LoadOptions> {
    let approximate = match decompose {
        "exact" => false,
        "approx" => true,
        other => {
            return Err(usage(format!(
                "decompose must be 'exact' or 'approx', got '{other}'"
            )))
        }
    };
    let faces = match pieces {
        "auto" => false,
        "faces" => true,
        other => {
            return Err(usage(format!(
                "pieces must be 'auto' or 'faces', got '{other}'"
            )))
        }
    };
    let units = units
        .map(|u| u.parse::<Units>().map_err(usage))
        .transpose()?;
    let options = LoadOptions {
        scale,
        segments,
        packages: packages.into_iter().collect(),
        relative_tolerance: tolerance,
        approximate,
        faces,
        interference,
        units,
    };
    options.check()?;
    Ok(options)
}

/// Where an [`Assembly`] stands: loaded, with its NDBG built at the first question,
/// or lost to an error inside a question that consumed it.
enum State {
    Loaded(Box<ndbg::Assembly>),
    Built(Box<Session>),
    Lost(String),
}

/// An assembly loaded by ndbg (parts with their convex pieces, the tolerance), with
/// its NDBG built at the first question that needs it.
#[pyclass(module = "ndbg._ndbg")]
struct Assembly {
    state: State,
    pairs: Pairs,
}

impl Assembly {
    fn new(
        mut assembly: ndbg::Assembly,
        rotate: Option<[f64; 3]>,
        all_pairs: bool,
    ) -> ndbg::Result<Assembly> {
        if let Some(degrees) = rotate {
            assembly.rotate(degrees)?;
        }
        let pairs = if all_pairs { Pairs::All } else { Pairs::Lazy };
        Ok(Assembly {
            state: State::Loaded(Box::new(assembly)),
            pairs,
        })
    }

    fn assembly(&self) -> ndbg::Result<&ndbg::Assembly> {
        match &self.state {
            State::Loaded(a) => Ok(a),
            State::Built(s) => Ok(&s.assembly),
            State::Lost(why) => Err(lost(why)),
        }
    }

    /// The session, its NDBG built now if not yet (the assembly kept if that fails).
    fn session(&mut self) -> ndbg::Result<&Session> {
        if let State::Loaded(a) = &self.state {
            let session = Session::build_with(*a.clone(), self.pairs, Arc::new(Translation))?;
            self.state = State::Built(Box::new(session));
        }
        match &self.state {
            State::Built(s) => Ok(s),
            State::Lost(why) => Err(lost(why)),
            State::Loaded(_) => unreachable!("built above"),
        }
    }

    /// `question`'s answer over the session it consumes and gives back refined.
    fn settle<T>(
        &mut self,
        question: impl FnOnce(Session) -> ndbg::Result<(T, Session)>,
    ) -> ndbg::Result<T> {
        self.session()?;
        let State::Built(session) = std::mem::replace(&mut self.state, State::Lost(String::new()))
        else {
            unreachable!("built above")
        };
        match question(*session) {
            Ok((answer, session)) => {
                self.state = State::Built(Box::new(session));
                Ok(answer)
            }
            Err(e) => {
                self.state = State::Lost(e.to_string());
                Err(e)
            }
        }
    }
}

impl Assembly {
    /// `draw(session, plan, failures)` written to `out`, for `plan` (or the plan
    /// made now); the replay of the plan as `validate` gives it.
    fn picture(
        &mut self,
        py: Python<'_>,
        out: PathBuf,
        plan: Option<&Bound<'_, PyAny>>,
        draw: impl FnOnce(&Session, &Plan, &[ndbg::validate::Failure]) -> ndbg::Result<Vec<u8>> + Send,
    ) -> PyResult<Py<PyAny>> {
        let given = plan.map(|p| parsed_plan(py, p)).transpose()?;
        let report = py
            .detach(|| -> ndbg::Result<Validation> {
                let plan = match given {
                    Some(p) => p,
                    None => self.settle(|s| s.plan(Strategy::Single, Default::default()))?,
                };
                let session = self.session()?;
                let report = Validation::of(&session.assembly, &plan)?;
                let bytes = draw(session, &plan, &report.failures)?;
                std::fs::write(&out, bytes).map_err(|e| ndbg::Error::input(&out, e.to_string()))?;
                Ok(report)
            })
            .map_err(|e| raised(py, e))?;
        to_python(py, &report)
    }
}

/// A plan from a dict as `plan` gives, or from its JSON text.
fn parsed_plan(py: Python<'_>, plan: &Bound<'_, PyAny>) -> PyResult<Plan> {
    let text: String = match plan.extract::<String>() {
        Ok(text) => text,
        Err(_) => py
            .import("json")?
            .call_method1("dumps", (plan,))?
            .extract()?,
    };
    serde_json::from_str(&text).map_err(|e| raised(py, usage(format!("not a plan: {e}"))))
}

fn lost(why: &str) -> ndbg::Error {
    usage(format!(
        "this assembly's NDBG was lost to an earlier error ({why}); load it again"
    ))
}

/// The motion a Python caller names.
fn motion_of(motion: &str) -> ndbg::Result<Arc<dyn Motion>> {
    match motion {
        "translation" => Ok(Arc::new(Translation)),
        "local" => Ok(Arc::new(Local)),
        other => Err(usage(format!(
            "motion must be 'translation' or 'local', got '{other}'"
        ))),
    }
}

#[pymethods]
impl Assembly {
    /// The part names, in the order of the input.
    #[getter]
    fn names(&self, py: Python<'_>) -> PyResult<Vec<String>> {
        Ok(self.assembly().map_err(|e| raised(py, e))?.part_names())
    }

    /// What the intake repaired or chose (the notes the command line prints).
    #[getter]
    fn notes(&self, py: Python<'_>) -> PyResult<Vec<String>> {
        Ok(self.assembly().map_err(|e| raised(py, e))?.notes.clone())
    }

    /// Whether this is a 2D assembly (directions on the circle).
    #[getter]
    fn planar(&self, py: Python<'_>) -> PyResult<bool> {
        Ok(self.assembly().map_err(|e| raised(py, e))?.planar)
    }

    /// A complete disassembly plan (read backwards: an assembly sequence), as
    /// `ndbg plan --json` prints it. `strategy`: "single", "min-moving", "balanced" or
    /// "min-floats"; `two_step`: split what no translation to infinity splits by two
    /// translations where possible (`ndbg plan --two-step`); `turn`: or by a turn
    /// about a shared axis of revolution, then a translation (`ndbg plan --turn`).
    #[pyo3(signature = (strategy = "single", two_step = false, turn = false))]
    fn plan(
        &mut self,
        py: Python<'_>,
        strategy: &str,
        two_step: bool,
        turn: bool,
    ) -> PyResult<Py<PyAny>> {
        let strategy = strategy_of(strategy).map_err(|e| raised(py, e))?;
        let motions = ndbg::plan::Motions { two_step, turn };
        let plan = py
            .detach(|| self.settle(|s| s.plan(strategy, motions)))
            .map_err(|e| raised(py, e))?;
        to_python(py, &plan)
    }

    /// A toleranced product's plan and what it is worth, as `ndbg plan --json` prints
    /// it for a toleranced input: `guarantee` ("guaranteed", "possible", "never" or
    /// "unknown"), `reason`, the plan, `parameters`, `sampled` (the plan replayed on
    /// `samples` instances drawn with `seed`) and `hands`.
    #[pyo3(signature = (strategy = "single", samples = 200, seed = 1))]
    fn guarantee(
        &mut self,
        py: Python<'_>,
        strategy: &str,
        samples: usize,
        seed: u64,
    ) -> PyResult<Py<PyAny>> {
        let strategy = strategy_of(strategy).map_err(|e| raised(py, e))?;
        let assembly = self.assembly().map_err(|e| raised(py, e))?.clone();
        let pairs = self.pairs;
        let answer = py
            .detach(|| {
                let strong = Toleranced::strong(&assembly).ok_or_else(|| {
                    usage("the assembly has no tolerances (a \"tolerances\" key)".into())
                })?;
                let session = Session::build_with(assembly.clone(), pairs, Arc::new(strong));
                toleranced_plan(&assembly, session, strategy, Draw { samples, seed })
            })
            .map_err(|e| raised(py, e))?;
        to_python(py, &answer)
    }

    /// Every minimal subassembly that can leave, as `ndbg partitions --json` prints
    /// it. `motion`: "translation" (to infinity) or "local" (infinitesimal, from the
    /// contacts alone; each partition then says whether a translation to infinity
    /// frees it too).
    #[pyo3(signature = (motion = "translation"))]
    fn partitions(&mut self, py: Python<'_>, motion: &str) -> PyResult<Py<PyAny>> {
        let motion = motion_of(motion).map_err(|e| raised(py, e))?;
        let pairs = self.pairs;
        let report = py
            .detach(|| -> ndbg::Result<_> {
                if motion.reaches_apart() {
                    return Ok(self.session()?.partitions(None));
                }
                let translation = self.session()?;
                let local = Session::build_with(translation.assembly.clone(), pairs, motion)?;
                Ok(local.partitions(Some(&translation.ndbg)))
            })
            .map_err(|e| raised(py, e))?;
        to_python(py, &report)
    }

    /// The AND/OR graph of every assembly sequence with its counts and measures, as
    /// `ndbg andor --json` prints it. `weights`: (k_D, k_C) of the weighted
    /// evaluation; `motion`: "translation" (to infinity) or "local" (the candidate
    /// sequences of infinitesimal translations).
    #[pyo3(signature = (allow_disconnected = false, max_nodes = 100_000, weights = (1.0, 1.0), motion = "translation"))]
    fn andor(
        &mut self,
        py: Python<'_>,
        allow_disconnected: bool,
        max_nodes: usize,
        weights: (f64, f64),
        motion: &str,
    ) -> PyResult<Py<PyAny>> {
        let motion = motion_of(motion).map_err(|e| raised(py, e))?;
        let (freedom, complexity) = weights;
        if !([freedom, complexity]
            .iter()
            .all(|w| w.is_finite() && *w >= 0.0))
        {
            let e = usage(format!(
                "weights must be two non-negative numbers, got {weights:?}"
            ));
            return Err(raised(py, e));
        }
        let weights = Weights {
            freedom,
            complexity,
        };
        let pairs = self.pairs;
        let graph = py
            .detach(|| -> ndbg::Result<_> {
                if motion.reaches_apart() {
                    return self.settle(|s| s.and_or(allow_disconnected, max_nodes, weights));
                }
                let assembly = self.session()?.assembly.clone();
                let local = Session::build_with(assembly, pairs, motion)?;
                Ok(local.and_or(allow_disconnected, max_nodes, weights)?.0)
            })
            .map_err(|e| raised(py, e))?;
        to_python(py, &graph)
    }

    /// The part pairs in contact, as `ndbg connections --json` prints them.
    fn connections(&mut self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let report = py
            .detach(|| self.session().map(Session::connections))
            .map_err(|e| raised(py, e))?;
        to_python(py, &report)
    }

    /// The DBG at each direction of an (n, 3) array, with each direction's angular
    /// distance to the nearest cone boundary, as `ndbg blocking` prints it.
    fn blocking(
        &mut self,
        py: Python<'_>,
        directions: PyReadonlyArray2<'_, f64>,
    ) -> PyResult<Py<PyAny>> {
        let dirs = rows(&directions, "directions").map_err(|e| raised(py, e))?;
        let report = py
            .detach(|| -> ndbg::Result<_> {
                self.session()?.blocking(&dirs).map_err(|k| {
                    let [x, y, z] = dirs[k];
                    usage(format!(
                        "direction {} [{x}, {y}, {z}] is not a finite non-zero vector",
                        k + 1
                    ))
                })
            })
            .map_err(|e| raised(py, e))?;
        to_python(py, &report)
    }

    /// A plan (a dict as `plan` gives, or its JSON text) replayed against the
    /// pieces: `{"steps": n, "failures": [...]}`, empty failures when it is clean.
    fn validate(&self, py: Python<'_>, plan: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
        let parsed = parsed_plan(py, plan)?;
        let assembly = self.assembly().map_err(|e| raised(py, e))?;
        let report = py
            .detach(|| Validation::of(assembly, &parsed))
            .map_err(|e| raised(py, e))?;
        to_python(py, &report)
    }

    /// Writes `out`, one self-contained HTML page showing `plan` (a dict or its JSON
    /// text; default: `plan()`) as an animated exploded view, as `ndbg view` does;
    /// returns the plan's replay, as `validate` does.
    #[pyo3(signature = (out, plan = None))]
    fn view(
        &mut self,
        py: Python<'_>,
        out: PathBuf,
        plan: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Py<PyAny>> {
        self.picture(py, out, plan, |s, p, failures| {
            let spheres = ndbg::view::step_spheres(&s.ndbg, &s.assembly, p)?;
            Ok(ndbg::view::html::page(&s.assembly, p, failures, &spheres).into_bytes())
        })
    }

    /// Writes `out`, the same exploded view as binary glTF 2.0 (a node per part, an
    /// animation per step), as `ndbg export --gltf` does; returns the plan's replay.
    #[pyo3(signature = (out, plan = None))]
    fn export_gltf(
        &mut self,
        py: Python<'_>,
        out: PathBuf,
        plan: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Py<PyAny>> {
        self.picture(py, out, plan, |s, p, _| {
            ndbg::view::gltf::glb(&s.assembly, p)
        })
    }

    /// Each part's mesh as ndbg holds it after the intake (repairs made), in the
    /// input's coordinates: `{name: (vertices, faces)}`, an (n, 3) float64 and an
    /// (m, 3) int64 array (0-based indices).
    fn meshes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let a = self.assembly().map_err(|e| raised(py, e))?;
        let out = PyDict::new(py);
        for p in &a.parts {
            let m = &p.mesh;
            let v: Vec<f64> = m
                .vertices
                .iter()
                .flat_map(|v| a.frame.to_user(*v).to_array())
                .collect();
            let f: Vec<i64> = m
                .triangles
                .iter()
                .flatten()
                .map(|&i| i64::from(i))
                .collect();
            let v = PyArray1::from_vec(py, v).reshape([m.vertices.len(), 3])?;
            let f = PyArray1::from_vec(py, f).reshape([m.triangles.len(), 3])?;
            out.set_item(&p.name, (v, f))?;
        }
        Ok(out)
    }

    /// A prismatic form-closure grasp of order 1, as `ndbg grasp --json` prints it:
    /// `fingers` (part, point, the face's outer normal) and `complete`.
    fn grasp(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let assembly = self.assembly().map_err(|e| raised(py, e))?;
        let report = py
            .detach(|| {
                ndbg::plan::grasp(assembly, &assembly.part_names(), &assembly.part_volumes())
            })
            .map_err(|e| raised(py, e))?;
        to_python(py, &report)
    }

    /// The convex pieces of every part in the input's coordinates, with the model
    /// size and tolerance, as `ndbg pieces` prints them: what an external checker
    /// (coal) replays a plan against.
    fn pieces(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let assembly = self.assembly().map_err(|e| raised(py, e))?;
        to_python(py, &Pieces::of(assembly))
    }

    /// See `ndbg.from_meshes`.
    #[staticmethod]
    #[pyo3(signature = (meshes, **options))]
    fn from_meshes(
        py: Python<'_>,
        meshes: &Bound<'_, PyDict>,
        options: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Py<PyAny>> {
        let module = py.import("ndbg._ndbg")?;
        Ok(module
            .getattr("from_meshes")?
            .call((meshes,), options)?
            .unbind())
    }

    fn __len__(&self) -> PyResult<usize> {
        Ok(self.assembly().map(|a| a.parts.len()).unwrap_or(0))
    }

    fn __repr__(&self) -> String {
        match self.assembly() {
            Ok(a) => format!(
                "<ndbg.Assembly '{}': {} parts, {} pieces>",
                a.name,
                a.parts.len(),
                a.piece_count()
            ),
            Err(_) => "<ndbg.Assembly (lost)>".into(),
        }
    }
}

/// An (n, 3) array's rows.
fn rows(array: &PyReadonlyArray2<'_, f64>, what: &str) -> ndbg::Result<Vec<[f64; 3]>> {
    let a = array.as_array();
    if a.ncols() != 3 {
        return Err(usage(format!(
            "{what} must be an (n, 3) array, got shape {:?}",
            a.shape()
        )));
    }
    Ok(a.rows().into_iter().map(|r| [r[0], r[1], r[2]]).collect())
}

/// Loads an assembly: a .urdf file, an assembly.json manifest (3D or 2D), or a
/// folder of .stl/.obj parts. The options are the command line's.
#[pyfunction]
#[pyo3(signature = (
    path, *, tolerance = DEFAULT_RELATIVE_TOLERANCE, scale = 1.0, segments = 16,
    packages = BTreeMap::new(), decompose = "exact", pieces = "auto",
    interference = 0.0, units = None, rotate = None, all_pairs = false
))]
#[allow(clippy::too_many_arguments)]
fn load(
    py: Python<'_>,
    path: PathBuf,
    tolerance: f64,
    scale: f64,
    segments: usize,
    packages: BTreeMap<String, PathBuf>,
    decompose: &str,
    pieces: &str,
    interference: f64,
    units: Option<&str>,
    rotate: Option<[f64; 3]>,
    all_pairs: bool,
) -> PyResult<Assembly> {
    let options = options(
        tolerance,
        scale,
        segments,
        packages,
        decompose,
        pieces,
        interference,
        units,
    )
    .map_err(|e| raised(py, e))?;
    py.detach(|| Assembly::new(load_path(&path, &options)?, rotate, all_pairs))
        .map_err(|e| raised(py, e))
}

/// An assembly from meshes: `meshes` maps each part name to a trimesh.Trimesh (or
/// anything with `.vertices` and `.faces`) or a pair (vertices, faces) of arrays:
/// (n, 3) coordinates and (m, 3) 0-based vertex indices, faces counter-clockwise
/// seen from outside. Each mesh goes through the same intake as a file's (repair
/// with notes, convex pieces found exactly). Options as for `load`.
#[pyfunction]
#[pyo3(signature = (
    meshes, *, name = "assembly".to_string(), tolerance = DEFAULT_RELATIVE_TOLERANCE,
    scale = 1.0, decompose = "exact", pieces = "auto", interference = 0.0,
    units = None, rotate = None, all_pairs = false
))]
#[allow(clippy::too_many_arguments)]
fn from_meshes(
    py: Python<'_>,
    meshes: &Bound<'_, PyDict>,
    name: String,
    tolerance: f64,
    scale: f64,
    decompose: &str,
    pieces: &str,
    interference: f64,
    units: Option<&str>,
    rotate: Option<[f64; 3]>,
    all_pairs: bool,
) -> PyResult<Assembly> {
    let options = options(
        tolerance,
        scale,
        16,
        BTreeMap::new(),
        decompose,
        pieces,
        interference,
        units,
    )
    .map_err(|e| raised(py, e))?;
    let mut raw = Vec::new();
    for (part, mesh) in meshes.iter() {
        let part: String = part.str()?.extract()?;
        let mesh = tri_mesh(&part, &mesh).map_err(|e| raised(py, e))?;
        raw.push(RawPart {
            source: PathBuf::from(format!("meshes['{part}']")),
            name: part,
            mesh,
            pieces: Vec::new(),
            pieces_from_groups: false,
            axes: Vec::new(),
        });
    }
    py.detach(|| {
        Assembly::new(
            build_assembly(name, raw, Vec::new(), &options)?,
            rotate,
            all_pairs,
        )
    })
    .map_err(|e| raised(py, e))
}

/// `mesh`'s (vertices, faces) as contiguous float64 and int64 arrays (converted by
/// numpy, without a loop over vertices here).
fn arrays<'py>(
    mesh: &Bound<'py, PyAny>,
) -> Result<(PyReadonlyArray2<'py, f64>, PyReadonlyArray2<'py, i64>), String> {
    let py = mesh.py();
    let (vertices, faces) = if mesh.hasattr("vertices").unwrap_or(false)
        && mesh.hasattr("faces").unwrap_or(false)
    {
        let get = |a: &str| mesh.getattr(a).map_err(|e| e.to_string());
        (get("vertices")?, get("faces")?)
    } else {
        mesh.extract::<(Bound<'py, PyAny>, Bound<'py, PyAny>)>().map_err(|_| {
            let kind = mesh.get_type().name().map_or("?".into(), |n| n.to_string());
            format!("expected a mesh with .vertices and .faces or a pair (vertices, faces), got {kind}")
        })?
    };
    let np = py.import("numpy").map_err(|e| e.to_string())?;
    let contiguous = |x: Bound<'py, PyAny>, dtype: &str, what: &str| {
        let kw = PyDict::new(py);
        kw.set_item("dtype", dtype).map_err(|e| e.to_string())?;
        np.call_method("ascontiguousarray", (x,), Some(&kw))
            .map_err(|e| format!("{what}: {e}"))
    };
    let vertices = contiguous(vertices, "float64", "vertices")?;
    let faces = contiguous(faces, "int64", "faces")?;
    let shape = |a: &Bound<'py, PyAny>, what: &str| {
        format!(
            "{what} must be an (n, 3) array, got shape {}",
            a.getattr("shape").map_or("?".into(), |s| s.to_string())
        )
    };
    let v = vertices
        .extract()
        .map_err(|_| shape(&vertices, "vertices"))?;
    let f = faces.extract().map_err(|_| shape(&faces, "faces"))?;
    Ok((v, f))
}

/// Part `part`'s mesh, every face naming vertices it has.
fn tri_mesh(part: &str, mesh: &Bound<'_, PyAny>) -> ndbg::Result<TriMesh> {
    let problem = |what: String| ndbg::Error::part(part, what);
    let (vertices, faces) = arrays(mesh).map_err(problem)?;
    let v = rows(&vertices, "vertices").map_err(|e| problem(e.to_string()))?;
    let f = faces.as_array();
    if f.ncols() != 3 {
        return Err(problem(format!(
            "faces must be an (m, 3) array, got shape {:?}",
            f.shape()
        )));
    }
    let mut triangles = Vec::with_capacity(f.nrows());
    for (k, row) in f.rows().into_iter().enumerate() {
        let mut t = [0u32; 3];
        for (slot, &i) in t.iter_mut().zip(row.iter()) {
            if i < 0 || i as usize >= v.len() {
                return Err(problem(format!(
                    "face {} names vertex {i}, but there are {} vertices (indices from 0)",
                    k + 1,
                    v.len()
                )));
            }
            *slot = i as u32;
        }
        triangles.push(t);
    }
    Ok(TriMesh {
        vertices: v.into_iter().map(Vec3::from).collect(),
        triangles,
    })
}

#[pymodule]
fn _ndbg(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("Error", m.py().get_type::<Error>())?;
    m.add("DEFAULT_TOLERANCE", DEFAULT_RELATIVE_TOLERANCE)?;
    m.add_class::<Assembly>()?;
    m.add_function(wrap_pyfunction!(load, m)?)?;
    m.add_function(wrap_pyfunction!(from_meshes, m)?)?;
    Ok(())
}
