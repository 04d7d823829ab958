//! One answer per product: the same partitions, cell kinds, cell counts and plan
//! whatever the scale of the coordinates (1e-6 to 1e6) or the pose.

mod common;

use common::*;
use ndbg::blocking::CellKind;
use ndbg::geom::Vec3;
use ndbg::io::{load, LoadOptions};
use ndbg::plan::{partitions, plan, Strategy};
use ndbg::Assembly;
use parry3d_f64::glamx::DQuat;
use std::path::PathBuf;

/// Every bundled model and SGAL puzzle, by path.
fn models() -> Vec<(String, PathBuf)> {
    let mut out: Vec<(String, PathBuf)> = [
        "flashlight",
        "pen",
        "peg_in_hole",
        "t_peg",
        "rings",
        "stack",
        "gearbox",
    ]
    .iter()
    .map(|m| (m.to_string(), repo(&format!("urdf/{m}.urdf"))))
    .collect();
    out.push(("puzzle2d".into(), repo("meshes/puzzle2d.json")));
    out.push(("enclosed2d".into(), repo("meshes/enclosed2d.json")));
    if let Some(data) = shared_data() {
        for (dir, _) in sgal_puzzles(&data) {
            out.push((dir.clone(), data.join(format!("sgal/{dir}/assembly.json"))));
        }
    }
    out
}

/// What must not change: partitions (moving sets and kinds, sorted), the cell counts,
/// and the plan's steps (from, moving, kind) with their directions.
#[derive(Debug, PartialEq)]
struct Answer {
    partitions: Vec<(Vec<String>, CellKind)>,
    cells: [usize; 3],
    steps: Vec<(Vec<String>, Vec<String>, CellKind)>,
    directions: Vec<[f64; 3]>,
    feasible: bool,
}

fn answer(a: &Assembly) -> Answer {
    let s = Solved::of(a);
    let ctx = s.ctx();
    let mut parts: Vec<(Vec<String>, CellKind)> = partitions(&ctx)
        .into_iter()
        .map(|p| (p.moving, p.cell))
        .collect();
    parts.sort_by(|x, y| x.0.cmp(&y.0));
    let p = plan(&ctx, Strategy::Single);
    let c = s.ndbg.counts();
    Answer {
        partitions: parts,
        cells: [c.vertices, c.edges, c.faces],
        steps: p
            .steps
            .iter()
            .map(|s| (s.from.clone(), s.moving.clone(), s.cell))
            .collect(),
        directions: p.steps.iter().map(|s| s.direction).collect(),
        feasible: p.feasible,
    }
}

fn same_directions(a: &[[f64; 3]], b: &[[f64; 3]], turn: DQuat) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| (turn * Vec3::from(*x) - Vec3::from(*y)).length() < 1e-6)
}

/// IKEA objects with surface parts (open exports), whose weights are their hulls':
/// the flat pieces' own volumes are rounding, of a sign that changed with the scale.
fn surface_models() -> Vec<(String, PathBuf)> {
    let Some(data) = shared_data() else {
        return Vec::new();
    };
    ["Bench_applaro", "Bench_sjalland", "Table_bjorkudden"]
        .iter()
        .map(|m| (m.to_string(), data.join(format!("ikea/{m}"))))
        .collect()
}

#[test]
fn scales_from_1e_minus_6_to_1e6_give_the_same_answer() {
    for (name, path) in models().into_iter().chain(surface_models()) {
        let at = |scale: f64| {
            let options = LoadOptions {
                scale,
                ..LoadOptions::default()
            };
            let a = load(&path, &options).unwrap_or_else(|e| panic!("{name} at {scale}: {e}"));
            answer(&a)
        };
        let reference = at(1.0);
        for scale in [1e-6, 1e-3, 1e3, 1e6] {
            let other = at(scale);
            let Answer {
                directions: ours, ..
            } = &reference;
            assert!(
                same_directions(ours, &other.directions, DQuat::IDENTITY),
                "{name} at scale {scale}: directions {:?} vs {:?}",
                ours,
                other.directions
            );
            assert_eq!(
                Answer {
                    directions: Vec::new(),
                    ..other
                },
                Answer {
                    directions: Vec::new(),
                    partitions: reference.partitions.clone(),
                    steps: reference.steps.clone(),
                    ..reference
                },
                "{name} at scale {scale}"
            );
        }
    }
}

/// Partitions keep their moving sets and cell kinds (an exact fit stays a vertex,
/// however the pose lines it up with the axes), and the cell counts stay, under
/// quarter turns about each axis and random rotations.
#[test]
fn rotations_keep_partitions_cell_kinds_and_counts() {
    let quarter = |axis: Vec3| DQuat::from_axis_angle(axis, std::f64::consts::FRAC_PI_2);
    for (name, path) in models() {
        let a = load_path(&path);
        if a.planar {
            continue;
        }
        let reference = answer(&a);
        let random = if name == "gearbox" { 2 } else { 20 };
        let turns = [quarter(Vec3::X), quarter(Vec3::Y), quarter(Vec3::Z)]
            .into_iter()
            .chain((0..random).map(|k| rotation(k + 500)));
        for (k, q) in turns.enumerate() {
            let other = answer(&rotated(&a, q));
            assert_eq!(
                other.partitions, reference.partitions,
                "{name} rotation {k}: partitions"
            );
            assert_eq!(other.cells, reference.cells, "{name} rotation {k}: cells");
            assert_eq!(other.feasible, reference.feasible, "{name} rotation {k}");
        }
    }
}

/// An exact fit along an axis is a vertex, not a face: the face's witness is never a
/// vertex of the arrangement.
#[test]
fn exact_fits_along_an_axis_are_vertices() {
    for m in ["peg_in_hole", "t_peg"] {
        let a = load_path(&repo(&format!("urdf/{m}.urdf")));
        let s = Solved::of(&a);
        let p = partitions(&s.ctx());
        assert_eq!(p.len(), 1, "{m}");
        assert_eq!(p[0].cell, CellKind::Vertex, "{m}: {:?}", p[0]);
        // The AND/OR measures read the same cells: the peg is free along one
        // direction only (freedom 1), so taking it out needs aim (complexity 2).
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_ndbg"))
            .args(["andor", repo(&format!("urdf/{m}.urdf")).to_str().unwrap()])
            .args(["--json", "--quiet"])
            .output()
            .unwrap();
        let g: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let root = (0..g["nodes"].as_array().unwrap().len())
            .max_by_key(|&k| g["nodes"][k].as_array().unwrap().len())
            .unwrap();
        assert_eq!(g["freedom"][root], 1, "{m}: {g}");
        assert_eq!(g["hyperarcs"][0]["complexity"], 2, "{m}: {g}");
    }
}
