//! Bad and odd input: each case, written by the test, gives exit 1 (or a note) and a
//! message naming the file or part and the defect, in bounded time; none panics.

mod common;

use common::*;
use std::path::{Path, PathBuf};

fn dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ndbg-malformed-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn cube_at(x: i32) -> String {
    obj(&voxel_mesh(&[[x, 0, 0]]))
}

/// `plan` on `input` fails with exit 1 and a message holding every one of `words`.
fn refused(input: &Path, extra: &[&str], words: &[&str]) {
    let i = input.to_str().unwrap();
    let mut args = vec!["plan", i, "--quiet"];
    args.extend_from_slice(extra);
    let (code, _, err) = ndbg(&args);
    assert_eq!(code, 1, "{i}: exit {code}: {err}");
    assert!(!err.contains("panicked"), "{err}");
    for w in words {
        assert!(err.contains(w), "{i}: '{w}' missing from: {err}");
    }
}

#[test]
fn broken_mesh_files_are_named_with_line_and_vertex_numbers() {
    let d = dir("obj");
    std::fs::write(d.join("a.obj"), cube_at(0)).unwrap();
    // A NaN coordinate on line 3, vertex 3 (1-based, as in the file).
    let bad = cube_at(2)
        .lines()
        .enumerate()
        .map(|(k, l)| {
            if k == 2 {
                "v nan 1 0".to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(d.join("b.obj"), &bad).unwrap();
    refused(&d, &[], &["b.obj", "line 3", "vertex 3 is not finite"]);
    // A face naming a vertex that does not exist.
    std::fs::write(d.join("b.obj"), cube_at(2) + "f 1 2 99\n").unwrap();
    refused(&d, &[], &["b.obj", "face refers to vertex 99"]);
    // A binary STL cut short.
    std::fs::remove_file(d.join("b.obj")).unwrap();
    let mut bytes = vec![0u8; 80];
    bytes.extend_from_slice(&12u32.to_le_bytes());
    bytes.extend_from_slice(&[0u8; 50 * 5]);
    std::fs::write(d.join("c.stl"), &bytes).unwrap();
    refused(&d, &[], &["c.stl", "truncated binary STL", "12 triangles"]);
    // An ASCII STL vertex with two numbers.
    std::fs::write(
        d.join("c.stl"),
        "solid c\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid c\n",
    )
    .unwrap();
    refused(&d, &[], &["c.stl", "line 5"]);
}

#[test]
fn missing_and_unknown_inputs_are_refused_clearly() {
    let d = dir("missing");
    refused(
        &d.join("nothing.urdf"),
        &[],
        &["nothing.urdf", "no such file"],
    );
    std::fs::write(d.join("x.ply"), "ply\n").unwrap();
    refused(&d, &[], &["no .stl or .obj files", "x.ply"]);
    // A URDF naming a mesh that is not there: the link and the URDF are named.
    std::fs::write(
        d.join("r.urdf"),
        r#"<robot name="r"><link name="arm"><collision><geometry><mesh filename="gone.obj"/></geometry></collision></link></robot>"#,
    )
    .unwrap();
    refused(
        &d.join("r.urdf"),
        &[],
        &["r.urdf", "link 'arm'", "gone.obj", "no such file"],
    );
    // A joint to an unknown link.
    std::fs::write(
        d.join("j.urdf"),
        r#"<robot name="j"><link name="a"><collision><geometry><box size="1 1 1"/></geometry></collision></link>
           <joint name="k" type="fixed"><parent link="a"/><child link="ghost"/></joint></robot>"#,
    )
    .unwrap();
    refused(&d.join("j.urdf"), &[], &["j.urdf", "unknown link 'ghost'"]);
}

#[test]
fn manifest_typos_are_errors_and_provenance_a_note() {
    let d = dir("manifest");
    std::fs::write(d.join("a.obj"), cube_at(0)).unwrap();
    std::fs::write(d.join("b.obj"), cube_at(1)).unwrap();
    let manifest = |extra: &str| {
        format!(
            r#"{{"name": "m", "parts": [{{"name": "a", "mesh": "a.obj"}}, {{"name": "b", "mesh": "b.obj"{extra}}}]}}"#
        )
    };
    std::fs::write(
        d.join("assembly.json"),
        manifest(r#", "pos": {"translation": [5, 0, 0]}"#),
    )
    .unwrap();
    refused(
        &d.join("assembly.json"),
        &[],
        &[
            "assembly.json",
            "part 2 ('b')",
            "unknown key 'pos'",
            "did you mean 'pose'",
        ],
    );
    std::fs::write(
        d.join("assembly.json"),
        manifest(r#", "source": "a CAD export""#),
    )
    .unwrap();
    let (code, _, err) = ndbg(&["plan", d.join("assembly.json").to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("keys not read") && err.contains("source"),
        "{err}"
    );
    // A pose key misspelt inside the pose.
    std::fs::write(
        d.join("assembly.json"),
        manifest(r#", "pose": {"translaton": [5, 0, 0]}"#),
    )
    .unwrap();
    refused(
        &d.join("assembly.json"),
        &[],
        &["assembly.json", "translaton"],
    );
}

#[test]
fn overlapping_parts_get_a_tolerance_hint_only_when_shallow() {
    let d = dir("overlap");
    std::fs::write(d.join("a.obj"), cube_at(0)).unwrap();
    std::fs::write(d.join("b.obj"), cube_at(0)).unwrap();
    refused(
        &d,
        &[],
        &["'a' and 'b' interpenetrate", "the parts overlap"],
    );
    let (_, _, err) = ndbg(&["plan", d.to_str().unwrap(), "--quiet"]);
    assert!(!err.contains("--tolerance"), "{err}");
    // A modelled overlap of 2 % of a part: refused, with the --interference that
    // accepts it; with it, the plan says so and replays at that depth only.
    let d = dir("modelled");
    std::fs::write(d.join("a.obj"), cube_at(0)).unwrap();
    let pin = obj(&{
        let mut m = voxel_mesh(&[[1, 0, 0]]);
        m.map_vertices(|v| v - ndbg::geom::Vec3::X * 0.02);
        m
    });
    std::fs::write(d.join("b.obj"), pin).unwrap();
    let p = d.to_str().unwrap();
    let (code, _, err) = ndbg(&["plan", p, "--quiet"]);
    assert_eq!(code, 1, "{err}");
    let accept = err
        .split("--interference ")
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .unwrap_or_else(|| panic!("no --interference hint: {err}"));
    let (code, out, err) = ndbg(&["plan", p, "--quiet", "--interference", accept]);
    assert_eq!(code, 0, "{err}");
    assert!(out.starts_with("INTERFERENCE ACCEPTED"), "{out}");
    let (code, out, err) = ndbg(&["plan", p, "--quiet", "--json", "--interference", accept]);
    assert_eq!(code, 0, "{err}");
    let plan: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(plan["interference"].as_f64().unwrap() > 0.0, "{out}");
    let file = d.join("plan.json");
    std::fs::write(&file, &out).unwrap();
    let f = file.to_str().unwrap();
    let (code, out, err) = ndbg(&["validate", p, f, "--interference", accept]);
    assert_eq!(code, 0, "{out}{err}");
    let (code, out, _) = ndbg(&["validate", p, f]);
    assert_eq!(
        code, 2,
        "without the option the overlap is a collision: {out}"
    );
    // Interference of 1e-5 of the model: the hint's tolerance plans it.
    let shifted = obj(&{
        let mut m = voxel_mesh(&[[1, 0, 0]]);
        m.map_vertices(|v| v - ndbg::geom::Vec3::X * 2e-5);
        m
    });
    std::fs::write(d.join("b.obj"), shifted).unwrap();
    let (code, _, err) = ndbg(&["plan", d.to_str().unwrap(), "--quiet"]);
    assert_eq!(code, 1, "{err}");
    let hint = err
        .split("--tolerance ")
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .unwrap_or_else(|| panic!("no hint: {err}"));
    let (code, _, err) = ndbg(&["plan", d.to_str().unwrap(), "--quiet", "--tolerance", hint]);
    assert_eq!(code, 0, "{hint}: {err}");
}

#[test]
fn usage_errors_exit_1_and_negative_answers_exit_2() {
    let stack = repo("urdf/stack.urdf");
    let s = stack.to_str().unwrap();
    for args in [
        vec!["plan", s, "--strategy", "fastest"],
        vec!["plan"],
        vec!["plan", s, "--tolerance", "0"],
        vec!["plan", s, "--scale", "-1"],
        vec!["plan", s, "--segments", "2"],
        vec!["bench"],
    ] {
        let (code, _, err) = ndbg(&args);
        assert_eq!(code, 1, "{args:?}: {err}");
        assert!(!err.contains("error: error:"), "{err}");
    }
    let (code, _, _) = ndbg(&["--help"]);
    assert_eq!(code, 0);
    // Every bench input failing is a failure.
    let (code, _, err) = ndbg(&["bench", "/nonexistent/a.urdf"]);
    assert_eq!(code, 1, "{err}");
    // A 2D assembly turns in its plane only.
    let p = repo("meshes/puzzle2d.json");
    let (code, _, err) = ndbg(&["plan", p.to_str().unwrap(), "--rotate", "10,0,0"]);
    assert_eq!(code, 1, "{err}");
    // Rings interlock: no partition, no plan (exit 2).
    let rings = repo("urdf/rings.urdf");
    for command in ["plan", "partitions", "andor"] {
        let (code, _, err) = ndbg(&[command, rings.to_str().unwrap(), "--quiet"]);
        assert_eq!(code, 2, "{command}: {err}");
    }
    // Directions for `blocking` must be finite and non-zero.
    let d = dir("blocking");
    std::fs::write(d.join("dirs.json"), "[[0, 0, 1], [0, 0, 0]]").unwrap();
    let (code, _, err) = ndbg(&["blocking", s, d.join("dirs.json").to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("direction 2 [0, 0, 0]"), "{err}");
}

#[test]
fn inverted_shells_are_turned_outward_with_a_note() {
    let d = dir("inverted");
    std::fs::write(d.join("a.obj"), cube_at(0)).unwrap();
    let mut m = voxel_mesh(&[[1, 0, 0], [2, 0, 0], [1, 1, 0]]);
    m.triangles.iter_mut().for_each(|t| t.swap(1, 2));
    std::fs::write(d.join("el.obj"), obj(&m)).unwrap();
    let (code, _, err) = ndbg(&["plan", d.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("part 'el'") && err.contains("turned outward"),
        "{err}"
    );
}

/// A non-convex part is never replaced by its hull, even at a coarse tolerance: an
/// L-shaped block keeps its notch at 5e-3, a hollow box its cavity at 5e-2.
#[test]
fn coarse_tolerances_do_not_fill_concavities() {
    let el: Vec<[i32; 3]> = vec![[0, 0, 0], [1, 0, 0], [0, 1, 0]];
    let shell: Vec<[i32; 3]> = (0..27)
        .map(|k| [k % 3, k / 3 % 3, k / 9])
        .filter(|c| *c != [1, 1, 1])
        .collect();
    for (cells, tolerance) in [(el, 5e-3), (shell, 5e-2)] {
        let d = dir("concave");
        std::fs::write(d.join("part.obj"), obj(&voxel_mesh(&cells))).unwrap();
        let options = ndbg::io::LoadOptions {
            relative_tolerance: tolerance,
            ..Default::default()
        };
        let a = ndbg::io::load(&d, &options).unwrap();
        let p = &a.parts[0];
        let volume: f64 = p.pieces.iter().map(|q| q.volume()).sum();
        assert!(
            p.pieces.len() >= 2 && (volume - p.mesh.volume()).abs() < 1e-6 * p.mesh.volume(),
            "{} cells at {tolerance}: {} pieces, volume {volume} of {}",
            cells.len(),
            p.pieces.len(),
            p.mesh.volume()
        );
    }
}

/// A reader that stops early (`ndbg plan … | head -1`) ends ndbg quietly, no panic.
#[test]
fn a_closed_pipe_is_no_panic() {
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_ndbg"))
        .args([
            "plan",
            repo("urdf/gearbox.urdf").to_str().unwrap(),
            "--quiet",
        ])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn overlaps_are_listed_per_part_pair_in_the_users_units() {
    // a and b coincide; c overlaps each of them by a quarter of a cube.
    let d = dir("overlaps");
    std::fs::write(d.join("a.obj"), cube_at(0)).unwrap();
    std::fs::write(d.join("b.obj"), cube_at(0)).unwrap();
    let c = obj(&{
        let mut m = voxel_mesh(&[[1, 0, 0]]);
        m.map_vertices(|v| v - ndbg::geom::Vec3::X * 0.25);
        m
    });
    std::fs::write(d.join("c.obj"), c).unwrap();
    let parts = r#"[{"name": "a", "mesh": "a.obj"}, {"name": "b", "mesh": "b.obj"}, {"name": "c", "mesh": "c.obj"}]"#;
    let path = d.join("assembly.json");
    std::fs::write(&path, format!(r#"{{"units": "mm", "parts": {parts}}}"#)).unwrap();
    let p = path.to_str().unwrap();
    let (code, out, err) = ndbg(&["plan", p, "--json", "--quiet"]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("mm") && err.contains("2 more part pairs"),
        "{err}"
    );
    let v: serde_json::Value = serde_json::from_str(&out).expect("a JSON error");
    let e = &v["error"];
    assert_eq!(e["kind"], "overlap");
    let overlaps = e["overlaps"].as_array().unwrap();
    let pairs: Vec<&serde_json::Value> = overlaps.iter().map(|o| &o["parts"]).collect();
    assert_eq!(
        pairs,
        [
            &serde_json::json!(["a", "b"]),
            &serde_json::json!(["a", "c"]),
            &serde_json::json!(["b", "c"])
        ]
    );
    let depth = |k: usize| overlaps[k]["depth"].as_f64().unwrap();
    assert!(
        (depth(0) - 1.0).abs() < 1e-9 && (depth(1) - 0.25).abs() < 1e-9,
        "{e}"
    );
    // What the error says accepts them all does.
    let accept = e["accepted_by"]["interference"]
        .as_f64()
        .unwrap()
        .to_string();
    let (code, _, err) = ndbg(&["plan", p, "--quiet", "--interference", &accept]);
    assert!(code == 0 || code == 2, "--interference {accept}: {err}");
    // --units overrides the manifest's; an unknown unit is an error naming the file.
    let (_, _, err) = ndbg(&["plan", p, "--quiet", "--units", "in"]);
    assert!(err.contains(" in ") && !err.contains("mm"), "{err}");
    std::fs::write(
        &path,
        format!(r#"{{"units": "furlong", "parts": {parts}}}"#),
    )
    .unwrap();
    refused(
        &path,
        &[],
        &["assembly.json", "\"units\"", "furlong", "mm, cm, m, in"],
    );
}

#[test]
fn a_time_limit_stops_with_the_phase_it_stopped_in() {
    let gearbox = repo("urdf/gearbox.urdf");
    let g = gearbox.to_str().unwrap();
    let (code, out, err) = ndbg(&["plan", g, "--json", "--quiet", "--time-limit", "0.001"]);
    assert_eq!(code, 3, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("a JSON error");
    assert_eq!(v["error"]["kind"], "time_limit");
    let phase = v["error"]["phase"].as_str().unwrap();
    assert!(
        ["loading", "blocking", "answering"].contains(&phase),
        "{phase}"
    );
    assert!(
        err.contains("time limit of 0.001 s") && err.contains(phase),
        "{err}"
    );
    for bad in ["0", "-1", "nan"] {
        let (code, _, err) = ndbg(&["plan", g, "--time-limit", bad]);
        assert_eq!(code, 1, "--time-limit {bad}: {err}");
    }
}
