//! End to end through the `ndbg` binary: plans replay clean, exit codes, JSON shape.

mod common;

use common::*;
use std::path::Path;

/// Plans `input`, replays the plan, and returns the plan's JSON.
fn plan_and_validate(input: &Path, strategy: &str) -> serde_json::Value {
    let i = input.to_str().unwrap();
    let (code, out, err) = ndbg(&["plan", i, "--json", "--quiet", "--strategy", strategy]);
    assert!(code == 0 || code == 2, "{i}: exit {code}: {err}");
    let plan: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(plan["feasible"].as_bool().unwrap(), code == 0, "{i}");
    static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let k = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let file = std::env::temp_dir().join(format!("ndbg-plan-{}-{k}.json", std::process::id()));
    std::fs::write(&file, &out).unwrap();
    let (code, out, err) = ndbg(&["validate", i, file.to_str().unwrap()]);
    assert_eq!(code, 0, "{i}: replay failed: {out}{err}");
    plan
}

#[test]
fn bundled_plans_replay_clean_in_every_form_and_strategy() {
    for m in ["flashlight", "pen", "peg_in_hole", "t_peg", "rings"] {
        for input in [
            format!("urdf/{m}.urdf"),
            format!("meshes/{m}/assembly.json"),
            format!("meshes/{m}"),
        ] {
            for strategy in ["single", "min-moving", "balanced"] {
                let plan = plan_and_validate(&repo(&input), strategy);
                let feasible = plan["feasible"].as_bool().unwrap();
                assert_eq!(feasible, m != "rings", "{input}");
                if feasible {
                    assert_eq!(
                        plan["steps"].as_array().unwrap().len(),
                        plan["parts"].as_array().unwrap().len() - 1
                    );
                }
            }
        }
    }
    plan_and_validate(&repo("urdf/stack.urdf"), "single");
    for (m, feasible) in [("puzzle2d", true), ("enclosed2d", false)] {
        let plan = plan_and_validate(&repo(&format!("meshes/{m}.json")), "single");
        assert_eq!(plan["feasible"].as_bool().unwrap(), feasible, "{m}");
    }
}

#[test]
fn interlocked_rings_are_stuck_together() {
    let (code, out, _) = ndbg(&["plan", repo("urdf/rings.urdf").to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(out.contains("stuck: {ring_a, ring_b}"), "{out}");
    let (_, out, _) = ndbg(&["plan", repo("urdf/rings.urdf").to_str().unwrap(), "--json"]);
    let plan: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(plan["stuck"], serde_json::json!([["ring_a", "ring_b"]]));
}

#[test]
fn partitions_json_has_the_documented_shape() {
    let (code, out, _) = ndbg(&[
        "partitions",
        repo("urdf/flashlight.urdf").to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["partitions"].as_array().unwrap().len(), 4);
    for p in v["partitions"].as_array().unwrap() {
        assert_eq!(p["direction"].as_array().unwrap().len(), 3);
        assert!(["face", "edge", "vertex"].contains(&p["cell"].as_str().unwrap()));
    }
    assert!(v["cells"]["faces"].as_u64().unwrap() >= 1);
}

#[test]
fn errors_exit_1_with_a_message() {
    let (code, _, err) = ndbg(&["plan", "no/such/file.urdf"]);
    assert_eq!(code, 1);
    assert!(
        err.contains("no/such/file.urdf") && err.contains("no such file"),
        "{err}"
    );
    let (code, _, err) = ndbg(&[
        "plan",
        repo("urdf/stack.urdf").to_str().unwrap(),
        "--package",
        "bad",
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("NAME=DIR"), "{err}");
}

#[test]
fn a_tampered_plan_fails_validation() {
    let input = repo("urdf/peg_in_hole.urdf");
    let (_, out, _) = ndbg(&["plan", input.to_str().unwrap(), "--json"]);
    let mut plan: serde_json::Value = serde_json::from_str(&out).unwrap();
    plan["steps"][0]["direction"] = serde_json::json!([1.0, 0.0, 0.0]);
    let file = std::env::temp_dir().join(format!("ndbg-tampered-{}.json", std::process::id()));
    std::fs::write(&file, plan.to_string()).unwrap();
    let (code, out, _) = ndbg(&["validate", input.to_str().unwrap(), file.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(out.contains("'peg' penetrates 'block'"), "{out}");
}

#[test]
fn every_sgal_puzzle_plans_and_replays_clean() {
    let Some(data) = shared_data() else { return };
    for (dir, entry) in sgal_puzzles(&data) {
        let plan = plan_and_validate(&data.join(format!("sgal/{dir}/assembly.json")), "single");
        let steps = plan["steps"].as_array().unwrap();
        if dir.starts_with("stick_maze") {
            if dir.ends_with("_interlocked") {
                assert!(steps.is_empty(), "{dir}: interlocked, yet {steps:?}");
            } else {
                assert_eq!(steps[0]["moving"], serde_json::json!(["p15"]), "{dir}");
            }
        }
        // A part free alone along an axis (per the converter) means a first step exists.
        let any_free = entry["converter_single_part_free_axis_translations"]
            .as_object()
            .is_some_and(|o| o.values().any(|v| !v.as_array().unwrap().is_empty()));
        assert!(!any_free || !steps.is_empty(), "{dir}");
    }
}

/// `--decompose approx`: an L-shaped part with no pieces given is split by V-HACD,
/// the hulls cover it, and every output says the answer is approximate; by default
/// the same part is decomposed exactly and nothing says so.
#[test]
fn approximate_decomposition_is_explicit_and_announced() {
    let dir = std::env::temp_dir().join(format!("ndbg-approx-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let el = voxel_mesh(&[[0, 0, 0], [1, 0, 0], [0, 1, 0]]);
    std::fs::write(dir.join("el.obj"), obj(&el)).unwrap();
    std::fs::write(dir.join("block.obj"), obj(&voxel_mesh(&[[4, 0, 0]]))).unwrap();
    let options = ndbg::io::LoadOptions {
        approximate: true,
        ..Default::default()
    };
    let a = ndbg::io::load(&dir, &options).unwrap();
    assert!(a.approximate() && a.notes.iter().any(|n| n.contains("'el'")));
    let part = a.parts.iter().find(|p| p.name == "el").unwrap();
    let pieces = &part.pieces;
    let covered: f64 = pieces.iter().map(|p| p.volume()).sum();
    // Model units, as the part's own mesh is.
    assert!((a.tolerance.to_user_volume(part.mesh.volume()) - el.volume()).abs() < 1e-9);
    assert!(
        pieces.len() >= 2 && covered >= 0.99 * part.mesh.volume(),
        "{} pieces, {covered}",
        pieces.len()
    );
    let d = dir.to_str().unwrap();
    let (code, out, _) = ndbg(&["plan", d, "--decompose", "approx", "--json", "--quiet"]);
    assert_eq!(code, 0);
    let plan: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(plan["approximate"], true);
    let (_, out, _) = ndbg(&["plan", d, "--decompose", "approx", "--quiet"]);
    assert!(out.starts_with("APPROXIMATE"), "{out}");
    let (code, out, _) = ndbg(&["plan", d, "--json", "--quiet"]);
    assert_eq!(code, 0);
    let plan: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(plan["approximate"], false);
}

/// `partitions --motion local` marks what only local motion frees: on the pen some
/// part leaves locally that no translation to infinity frees, and others both.
#[test]
fn local_partitions_mark_what_translation_does_not_free() {
    let (code, out, err) = ndbg(&[
        "partitions",
        "urdf/pen.urdf",
        "--motion",
        "local",
        "--json",
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let parts = v["partitions"].as_array().unwrap();
    assert!(parts.iter().all(|p| p["globally_free"].is_boolean()));
    let free = |b: bool| parts.iter().filter(|p| p["globally_free"] == b).count();
    assert!(free(true) > 0 && free(false) > 0, "{parts:?}");
    // Translation partitions carry no such mark.
    let (_, out, _) = ndbg(&["partitions", "urdf/pen.urdf", "--json", "--quiet"]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let parts = v["partitions"].as_array().unwrap();
    assert!(!parts.is_empty() && parts.iter().all(|p| p.get("globally_free").is_none()));
}

#[test]
fn bench_takes_a_dataset_one_assembly_per_subfolder() {
    let d = std::env::temp_dir().join(format!("ndbg-bench-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    // A good assembly (its manifest), a broken one, and one the time limit stops.
    let peg = d.join("peg");
    std::fs::create_dir_all(&peg).unwrap();
    for f in std::fs::read_dir(repo("meshes/peg_in_hole")).unwrap() {
        let f = f.unwrap().path();
        std::fs::copy(&f, peg.join(f.file_name().unwrap())).unwrap();
    }
    let broken = d.join("broken");
    std::fs::create_dir_all(&broken).unwrap();
    std::fs::write(broken.join("a.obj"), "v 0 0 0\nv 1 0 0\nf 1 2 3\n").unwrap();
    let dir = d.to_str().unwrap();
    let (code, out, err) = ndbg(&["bench", dir, "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let s = &v["summary"];
    assert_eq!(s["assemblies"], 2);
    assert_eq!(s["intake_passed"], 1);
    assert_eq!(s["outcomes"], serde_json::json!({"planned": 1, "error": 1}));
    assert_eq!(s["replayed"], 1);
    let runs = v["assemblies"].as_array().unwrap();
    assert_eq!(runs[0]["name"], "broken");
    assert!(
        runs[0]["message"].as_str().unwrap().contains("a.obj"),
        "{}",
        runs[0]
    );
    assert!(runs[1]["input"]
        .as_str()
        .unwrap()
        .ends_with("assembly.json"));
    let intake = runs[1]["info"]["intake"].as_array().unwrap();
    assert_eq!(intake.len(), 2);
    assert!(intake.iter().all(|p| p["intake"].is_string()));
    // Human output: a line per assembly and the summary.
    let (_, out, _) = ndbg(&["bench", dir]);
    assert!(
        out.contains("2 assemblies: 1 through intake (50 %)"),
        "{out}"
    );
    // Options after `--` reach every run.
    let peg = peg.join("assembly.json");
    let (code, out, _) = ndbg(&[
        "bench",
        peg.to_str().unwrap(),
        "--json",
        "--",
        "--tolerance",
        "2",
    ]);
    assert_eq!(code, 1, "every run failed");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let message = v["assemblies"][0]["message"].as_str().unwrap();
    assert!(
        message.contains("tolerance must be in (0, 1), got 2"),
        "{message}"
    );
    // A run past the time limit is a timeout.
    let gearbox = repo("urdf/gearbox.urdf");
    let g = gearbox.to_str().unwrap();
    let (_, out, err) = ndbg(&["bench", g, "--json", "--time-limit", "0.001"]);
    let v: serde_json::Value = serde_json::from_str(&out).expect(&err);
    assert_eq!(v["assemblies"][0]["outcome"], "timeout", "{out}");
    let _ = std::fs::remove_dir_all(&d);
}

/// `ndbg plan INPUT --json`'s plan.
fn plan_of(input: &str) -> serde_json::Value {
    let (code, out, err) = ndbg(&["plan", input, "--json", "--quiet"]);
    assert!(code == 0 || code == 2, "{input}: {err}");
    serde_json::from_str(&out).unwrap()
}

/// A fresh temporary folder named for the test and this process.
fn scratch(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("ndbg-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The model a page of `ndbg view` carries.
fn page_model(page: &Path) -> serde_json::Value {
    let html = std::fs::read_to_string(page).unwrap();
    let start = r#"<script type="application/json" id="model">"#;
    let body = &html[html.find(start).unwrap() + start.len()..];
    serde_json::from_str(&body[..body.find("</script>").unwrap()]).unwrap()
}

/// `view` writes one self-contained page: three.js inlined (no address to fetch),
/// every part's mesh and the plan's steps; a given plan is shown as given, and one
/// that does not replay clean is shown with its failures and exit 2.
#[test]
fn view_writes_a_self_contained_page_of_the_plan() {
    let input = repo("urdf/peg_in_hole.urdf");
    let i = input.to_str().unwrap();
    let d = scratch("view");
    let page = d.join("plan.html");
    let (code, _, err) = ndbg(&["view", i, "--out", page.to_str().unwrap(), "--quiet"]);
    assert_eq!(code, 0, "{err}");
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.contains(r#""three":"data:text/javascript;base64,"#));
    assert!(!html.contains("src=\"http") && !html.contains("from \"http"));
    let model = page_model(&page);
    let plan = plan_of(i);
    assert_eq!(model["steps"], plan["steps"]);
    let names: Vec<&str> = model["parts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["block", "peg"]);
    for p in model["parts"].as_array().unwrap() {
        let (v, t) = (
            p["vertices"].as_array().unwrap(),
            p["triangles"].as_array().unwrap(),
        );
        assert!(v.len() >= 24 && v.len() % 3 == 0 && t.len() % 3 == 0);
        assert!(t
            .iter()
            .all(|k| (k.as_u64().unwrap() as usize) < v.len() / 3));
    }
    assert_eq!(model["failures"], serde_json::json!([]));
    // A plan through the block: drawn, with its failure.
    let mut bad = plan.clone();
    bad["steps"][0]["direction"] = serde_json::json!([1.0, 0.0, 0.0]);
    let file = d.join("bad.json");
    std::fs::write(&file, bad.to_string()).unwrap();
    let args = [
        "view",
        i,
        "--plan",
        file.to_str().unwrap(),
        "--out",
        page.to_str().unwrap(),
    ];
    let (code, _, err) = ndbg(&args);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("'peg' penetrates 'block'"), "{err}");
    let failures = page_model(&page)["failures"].clone();
    assert!(
        failures[0].as_str().unwrap().contains("penetrates"),
        "{failures}"
    );
    // Not a plan, or nowhere to write: errors naming the file.
    std::fs::write(&file, "{\"steps\": 3}").unwrap();
    let (code, _, err) = ndbg(&args);
    assert!(code == 1 && err.contains("not a plan"), "{err}");
    let nowhere = d.join("no-such-dir/plan.html");
    let (code, _, err) = ndbg(&["view", i, "--out", nowhere.to_str().unwrap()]);
    assert!(code == 1 && err.contains("no-such-dir"), "{err}");
    std::fs::remove_dir_all(&d).unwrap();
}

/// `export --gltf` writes valid binary glTF (read back by the gltf crate, which
/// validates it): a node per part with its mesh, the plan's animation and one per
/// step, each moving that step's parts along its direction and no other.
#[test]
fn export_writes_the_exploded_view_as_gltf() {
    let input = repo("urdf/flashlight.urdf");
    let i = input.to_str().unwrap();
    let d = scratch("gltf");
    let glb = d.join("plan.glb");
    let (code, _, err) = ndbg(&["export", i, "--gltf", glb.to_str().unwrap(), "--quiet"]);
    assert_eq!(code, 0, "{err}");
    let plan = plan_of(i);
    let steps = plan["steps"].as_array().unwrap();
    let g = gltf::Gltf::from_slice(&std::fs::read(&glb).unwrap()).unwrap();
    let names: Vec<&str> = g
        .nodes()
        .filter(|n| n.mesh().is_some())
        .map(|n| n.name().unwrap())
        .collect();
    assert_eq!(names, ["receptacle", "stick", "cap", "handle"]);
    for n in g.nodes().filter(|n| n.mesh().is_some()) {
        let p = n.mesh().unwrap().primitives().next().unwrap();
        assert!(p.get(&gltf::Semantic::Positions).unwrap().count() >= 8);
        assert_eq!(p.indices().unwrap().count() % 3, 0);
    }
    let animations: Vec<_> = g.animations().collect();
    assert_eq!(animations.len(), steps.len() + 1);
    assert_eq!(animations[0].name(), Some("disassembly"));
    for (a, step) in animations[1..].iter().zip(steps) {
        let mut moved: Vec<&str> = a
            .channels()
            .map(|c| c.target().node().name().unwrap())
            .collect();
        moved.sort();
        let mut moving: Vec<&str> = step["moving"]
            .as_array()
            .unwrap()
            .iter()
            .map(|m| m.as_str().unwrap())
            .collect();
        moving.sort();
        assert_eq!(moved, moving, "{:?}", a.name());
        assert!(a.name().unwrap().starts_with("step "));
        // Each moving part slides along the step's direction (the parts' own frame).
        let d: Vec<f64> = step["direction"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        for c in a.channels() {
            let Some(gltf::animation::util::ReadOutputs::Translations(t)) =
                c.reader(|_| g.blob.as_deref()).read_outputs()
            else {
                panic!("{:?}: not a translation", a.name())
            };
            let t: Vec<[f32; 3]> = t.collect();
            let slide: Vec<f64> = (0..3).map(|i| (t[1][i] - t[0][i]) as f64).collect();
            let length = slide.iter().map(|x| x * x).sum::<f64>().sqrt();
            let along: f64 = slide.iter().zip(&d).map(|(s, d)| s * d).sum::<f64>() / length;
            assert!(
                length > 0.0 && along > 1.0 - 1e-6,
                "{:?}: {slide:?} along {d:?}",
                a.name()
            );
        }
    }
    std::fs::remove_dir_all(&d).unwrap();
}

/// `batch --out` appends a JSON line per assembly and resumes: what is recorded is
/// not run again (an unfinished last line is cut off and its assembly run again),
/// and parallel jobs give the same records as one at a time.
#[test]
fn batch_records_json_lines_and_resumes() {
    let d = scratch("batch");
    let models =
        ["flashlight", "pen", "peg_in_hole", "t_peg"].map(|m| repo(&format!("urdf/{m}.urdf")));
    let inputs: Vec<&str> = models.iter().map(|p| p.to_str().unwrap()).collect();
    let out = d.join("runs.jsonl");
    let o = out.to_str().unwrap();
    let lines = || -> Vec<serde_json::Value> {
        let text = std::fs::read_to_string(&out).unwrap();
        text.lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect()
    };
    let (code, _, err) = ndbg(&[&["batch", "--out", o, "--json"], &inputs[..2]].concat());
    assert_eq!(code, 0, "{err}");
    assert_eq!(lines().len(), 2);
    // Resumed over all four, two at a time: only the two new ones run.
    let (code, stdout, err) =
        ndbg(&[&["batch", "--out", o, "--json", "--jobs", "2"], &inputs[..]].concat());
    assert_eq!(code, 0, "{err}");
    let runs = lines();
    assert_eq!(runs.len(), 4);
    let mut recorded: Vec<&str> = runs.iter().map(|r| r["input"].as_str().unwrap()).collect();
    recorded.sort();
    let mut all = inputs.clone();
    all.sort();
    assert_eq!(recorded, all);
    // The report covers every assembly, in the order given.
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let reported: Vec<&str> = v["assemblies"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["input"].as_str().unwrap())
        .collect();
    assert_eq!(reported, inputs);
    assert_eq!(v["summary"]["outcomes"], serde_json::json!({"planned": 4}));
    // A run stopped while writing its last line: that assembly runs again.
    let text = std::fs::read_to_string(&out).unwrap();
    let cut = text.trim_end().rfind('\n').unwrap() + 1;
    let last = &text[cut..];
    std::fs::write(&out, format!("{}{}", &text[..cut], &last[..last.len() / 2])).unwrap();
    let (code, _, err) = ndbg(&[&["batch", "--out", o, "--json"], &inputs[..]].concat());
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("cut off an unfinished last line"), "{err}");
    assert_eq!(lines().len(), 4);
    // A line that is no record is an error naming the file and line.
    std::fs::write(&out, "{\"not\": 1}\n").unwrap();
    let (code, _, err) = ndbg(&[&["batch", "--out", o], &inputs[..1]].concat());
    assert!(
        code == 1 && err.contains("runs.jsonl") && err.contains("line 1"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// `view --svg` draws where a subassembly can leave: a box resting on a plate leaves
/// over the open upper hemisphere (free samples in the upper disc only, none below),
/// and the flashlight's cap at one exact-fit vertex only (a free point, no free
/// sample); an unknown part is an error naming it.
#[test]
fn sphere_pictures_show_where_a_subassembly_leaves() {
    let d = scratch("sphere");
    std::fs::create_dir(d.join("model")).unwrap();
    let plate: Vec<[i32; 3]> = (0..3)
        .flat_map(|x| (0..3).map(move |y| [x, y, 0]))
        .collect();
    std::fs::write(d.join("model/plate.obj"), obj(&voxel_mesh(&plate))).unwrap();
    std::fs::write(d.join("model/box.obj"), obj(&voxel_mesh(&[[1, 1, 1]]))).unwrap();
    let svg = d.join("sphere.svg");
    let s = svg.to_str().unwrap();
    // The area of free samples (rectangles in the free colour, 3 high) by disc, as a
    // share of the disc (radius 90): the left disc is z >= 0.
    let free_by_disc = |text: &str| {
        let mut discs = [0.0, 0.0];
        for r in text
            .split("<rect ")
            .skip(1)
            .filter(|r| r.contains(r##"fill="#9be39b""##))
        {
            let field: Vec<f64> = r
                .split('"')
                .skip(1)
                .step_by(2)
                .take(3)
                .map(|x| x.parse().unwrap())
                .collect();
            discs[usize::from(field[0] > 200.0)] +=
                3.0 * field[2] / (std::f64::consts::PI * 90.0 * 90.0);
        }
        discs
    };
    let model = d.join("model");
    let (code, _, err) = ndbg(&[
        "view",
        model.to_str().unwrap(),
        "--svg",
        s,
        "--moving",
        "box",
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&svg).unwrap();
    let [up, down] = free_by_disc(&text);
    assert!(up > 0.95 && down == 0.0, "{up} {down}");
    let flashlight = repo("urdf/flashlight.urdf");
    let f = flashlight.to_str().unwrap();
    let (code, _, err) = ndbg(&["view", f, "--svg", s, "--moving", "cap"]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&svg).unwrap();
    assert_eq!(free_by_disc(&text), [0.0, 0.0]);
    assert!(text.contains(r##"r="3" fill="#0a8f2a""##), "no free vertex");
    let (code, _, err) = ndbg(&["view", f, "--svg", s, "--moving", "lid"]);
    assert!(code == 1 && err.contains("no part 'lid'"), "{err}");
    let _ = std::fs::remove_dir_all(&d);
}
