//! `ndbg view`: one self-contained HTML page showing an assembly and a disassembly
//! plan as an animated exploded view (a step slider, play, the moving subassembly
//! highlighted, part names on hover), drawn by three.js. three.js is vendored from
//! the npm registry (`tools/vendor_three.sh`, MIT licence in `vendor/`) and embedded
//! in the page, so it opens with no network.

use crate::model::Assembly;
use crate::plan::{First, Plan};
use crate::validate::Failure;
use base64::Engine;
use serde::Serialize;

const PAGE: &str = include_str!("page.html");
const VIEWER: &str = include_str!("viewer.js");
const THREE: &str = include_str!("vendor/three.module.min.js");
const ORBIT: &str = include_str!("vendor/OrbitControls.js");
const THREE_LICENSE: &str = include_str!("vendor/LICENSE-three.txt");

/// One part as the page draws it: its mesh in model coordinates (centred, about
/// unit size, so that the browser's single precision holds at any scale).
#[derive(Serialize)]
struct PartMesh<'a> {
    name: &'a str,
    vertices: Vec<f32>,
    triangles: Vec<u32>,
}

/// A step's first leg as the page reads it: `{"shift": [x, y, z]}` or
/// `{"turn": {"point", "axis", "angle", "lead"}}` (model units; the lead is the
/// advance along the axis per radian, 0 for a plain turn).
#[derive(Serialize)]
#[serde(rename_all = "lowercase")]
enum FirstMotion {
    Shift([f64; 3]),
    Turn {
        point: [f64; 3],
        axis: [f64; 3],
        angle: f64,
        lead: f64,
    },
}

impl FirstMotion {
    fn of(first: First) -> FirstMotion {
        match first {
            First::Translate {
                direction,
                distance,
            } => FirstMotion::Shift((direction * distance).to_array()),
            First::Turn { screw, angle } => FirstMotion::Turn {
                point: screw.axis.point.to_array(),
                axis: screw.axis.direction.to_array(),
                angle,
                lead: screw.lead,
            },
        }
    }
}

/// What the page reads: the parts, the plan's steps with how far each slides, its
/// stuck sets, and the replay's failures (a plan that does not replay clean is
/// shown, and says so).
#[derive(Serialize)]
struct Model<'a> {
    parts: Vec<PartMesh<'a>>,
    steps: &'a [crate::plan::Step],
    reach: Vec<f64>,
    /// Per step, its motion before the last translation, if any (model units).
    first: Vec<Option<FirstMotion>>,
    /// Per step (the first [`super::MAX_SPHERES`]), its sphere of directions (SVG).
    spheres: &'a [String],
    stuck: &'a [Vec<String>],
    failures: Vec<String>,
}

/// The page for `plan` over `assembly`, whose replay gave `failures`, with the
/// spheres of directions of its steps ([`super::step_spheres`]).
pub fn page(assembly: &Assembly, plan: &Plan, failures: &[Failure], spheres: &[String]) -> String {
    let parts = assembly
        .parts
        .iter()
        .map(|p| PartMesh {
            name: &p.name,
            vertices: p
                .mesh
                .vertices
                .iter()
                .flat_map(|v| v.to_array().map(|x| x as f32))
                .collect(),
            triangles: p.mesh.triangles.iter().flatten().copied().collect(),
        })
        .collect();
    let model = Model {
        parts,
        steps: &plan.steps,
        reach: super::reach(assembly, plan),
        first: super::first_motions(assembly, plan)
            .into_iter()
            .map(|f| f.map(FirstMotion::of))
            .collect(),
        spheres,
        stuck: &plan.stuck,
        failures: failures.iter().map(|f| f.to_string()).collect(),
    };
    let module = |source: &str| {
        let encoded = base64::engine::general_purpose::STANDARD.encode(source);
        format!("data:text/javascript;base64,{encoded}")
    };
    let import_map = serde_json::json!({
        "imports": {"three": module(THREE), "three/orbit": module(ORBIT)}
    });
    let licence = format!("/* three.js, embedded in the import map above:\n{THREE_LICENSE}*/\n");
    PAGE.replace("{{TITLE}}", &super::escape_html(&assembly.name))
        .replace("{{IMPORTMAP}}", &in_script(&import_map.to_string()))
        .replace("{{VIEWER}}", &format!("{licence}{VIEWER}"))
        .replace(
            "{{MODEL}}",
            &in_script(&serde_json::to_string(&model).expect("the model serializes")),
        )
}

/// JSON text safe inside a `<script>` element (which only `</` could end).
fn in_script(json: &str) -> String {
    json.replace("</", "<\\/")
}
