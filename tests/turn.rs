//! A turn, then a translation (`plan --turn`, Wilson & Latombe §5.2's suggested
//! rotations): the bayonet cap, which no translation (nor two) frees, turns a
//! quarter about the axis it shares with the post and lifts off, in every pose and
//! at scales 1e-6 to 1e6; the replay checks the turn step by step, so that a turn
//! too short, or none, fails; and a cap whose lip has no gaps turns but stays.

mod common;

use common::*;
use ndbg::geom::axis::{cylinder_axes, Axis};
use ndbg::geom::Vec3;
use ndbg::io::{load, LoadOptions};
use ndbg::plan::{MotionKind, Plan};
use ndbg::validate::{replay, Failure};
use ndbg::Assembly;

fn collides(a: &Assembly, plan: &Plan) -> bool {
    replay(a, plan)
        .unwrap()
        .iter()
        .any(|f| matches!(f, Failure::Collision { step: 1, .. }))
}

/// The cap turns a quarter (the middle of the turns that free it, 84° to 96°,
/// sampled every 3°) about the post's axis, either way, then leaves upwards.
#[test]
fn the_bayonet_cap_turns_a_quarter_then_lifts_in_every_pose_and_scale() {
    for (label, q, scale, a) in posed("meshes/bayonet/assembly.json", &[1, 2]) {
        assert!(
            !planned(&a, ONE).feasible,
            "{label}: a translation frees it"
        );
        assert!(!planned(&a, TWO_STEP).feasible, "{label}: two free it");
        let plan = planned(&a, TURN);
        assert!(plan.feasible && plan.steps.len() == 1, "{label}: {plan:?}");
        let step = &plan.steps[0];
        assert_eq!(step.motion, MotionKind::RotateTranslate, "{label}");
        assert_eq!(step.moving, ["cap"], "{label}");
        let turn = step.rotation.unwrap();
        let axis = q * Vec3::Z;
        assert!(
            Vec3::from(turn.axis).cross(axis).length() < 1e-9,
            "{label}: {:?}",
            turn.axis
        );
        // The post's axis passes through the user's origin, turned as the model
        // is (about its frame's origin).
        let frame = a.frame;
        let line = Axis {
            point: frame.to_user(q * frame.to_model(Vec3::ZERO)),
            direction: axis,
        };
        assert!(
            line.distance(Vec3::from(turn.point)) < 1e-9 * scale,
            "{label}: {:?}",
            turn.point
        );
        assert!(
            (turn.angle.abs().to_degrees() - 90.0).abs() < 1e-6,
            "{label}: {}",
            turn.angle.to_degrees()
        );
        // It leaves upwards, within the clearance of the lugs in the gaps.
        assert!(
            Vec3::from(step.direction).dot(axis) > 0.9,
            "{label}: {:?}",
            step.direction
        );
        assert!(replay(&a, &plan).unwrap().is_empty(), "{label}");
        // Half the turn leaves the lip under the lugs; no turn at all too.
        let mut short = plan.clone();
        short.steps[0].rotation.as_mut().unwrap().angle /= 2.0;
        assert!(collides(&a, &short), "{label}: half the turn");
        let mut none = plan.clone();
        none.steps[0].motion = MotionKind::Translate;
        none.steps[0].rotation = None;
        assert!(collides(&a, &none), "{label}: no turn");
    }
}

/// The key turns towards the keyhole's slot (anticlockwise about +z, the slot 60°
/// to 120° from its bit), into the turns where its bit, 0.5 wide, passes the slot
/// at the hole's radius 1.05 (90° ± 16.2°), then comes out upwards, in every pose
/// and scale; short of those turns, past them, or the other way, it collides.
#[test]
fn the_key_turns_towards_the_slot_then_comes_out_in_every_pose_and_scale() {
    let reach = 90f64 - 30.0 + (0.25f64 / 1.05).asin().to_degrees();
    for (label, q, _, a) in posed("meshes/lock/assembly.json", &[3]) {
        assert!(!planned(&a, TWO_STEP).feasible, "{label}: two free it");
        let plan = planned(&a, TURN);
        assert!(plan.feasible && plan.steps.len() == 1, "{label}: {plan:?}");
        let step = &plan.steps[0];
        assert_eq!(step.motion, MotionKind::RotateTranslate, "{label}");
        assert_eq!(step.moving, ["key"], "{label}");
        let turn = step.rotation.unwrap();
        let axis = q * Vec3::Z;
        let along = Vec3::from(turn.axis).dot(axis);
        assert!(along.abs() > 1.0 - 1e-9, "{label}: {:?}", turn.axis);
        let degrees = (turn.angle * along.signum()).to_degrees();
        assert!((degrees - 90.0).abs() < 90.0 - reach, "{label}: {degrees}");
        assert!(Vec3::from(step.direction).dot(axis) > 0.9, "{label}");
        assert!(replay(&a, &plan).unwrap().is_empty(), "{label}");
        for (what, to) in [
            ("short", reach - 3.0),
            ("past", 180.0 - reach + 3.0),
            ("the other way", -degrees),
        ] {
            let mut bad = plan.clone();
            bad.steps[0].rotation.as_mut().unwrap().angle = (to * along.signum()).to_radians();
            assert!(collides(&a, &bad), "{label}: {what} ({to}°)");
        }
    }
}

/// The replay checks the turn itself: the drawer turned in its cabinet before it
/// leaves by the one plan's way collides while turning, and a motion's fields must
/// match it.
#[test]
fn a_turn_through_a_part_or_without_its_fields_fails_the_replay() {
    let a = load_path(&repo("meshes/drawer/assembly.json"));
    let mut plan = planned(&a, TWO_STEP);
    let step = &mut plan.steps[0];
    step.motion = MotionKind::RotateTranslate;
    step.first = None;
    step.rotation = Some(ndbg::plan::Rotation {
        point: [5.0, 3.0, 2.5],
        axis: [0.0, 0.0, 1.0],
        angle: 0.3,
        pitch: 0.0,
    });
    // Straight up (+z) would be free, were the turn not blocked by the walls.
    step.direction = [0.0, 0.0, 1.0];
    assert!(collides(&a, &plan));
    for (angle, axis, wrong) in [
        (0.0, [0.0, 0.0, 1.0], "angle"),
        (f64::NAN, [0.0, 0.0, 1.0], "angle"),
        (7.0, [0.0, 0.0, 1.0], "angle"),
        (0.3, [0.0, 0.0, 0.0], "axis"),
    ] {
        let mut bad = plan.clone();
        let r = bad.steps[0].rotation.as_mut().unwrap();
        (r.angle, r.axis) = (angle, axis);
        let failures = replay(&a, &bad).unwrap();
        assert!(
            failures.iter().any(|f| f.to_string().contains(wrong)),
            "{angle} {axis:?}: {failures:?}"
        );
    }
    let mut missing = plan.clone();
    missing.steps[0].rotation = None;
    let failures = replay(&a, &missing).unwrap();
    assert!(
        failures
            .iter()
            .any(|f| f.to_string().contains("needs a 'rotation'")),
        "{failures:?}"
    );
}

/// The post and the cap's wall, lip and top are tessellated about one axis, which
/// both parts' detected axes are; the base's plate and lugs, and the drawer's boxes,
/// are no cylinders.
#[test]
fn both_bayonet_parts_have_the_posts_axis_and_boxes_have_none() {
    for seed in 0..3u64 {
        let q = rotation(seed + 10);
        let loaded = load_path(&repo("meshes/bayonet/assembly.json"));
        let a = rotated(&loaded, q);
        let line = Axis {
            point: q * loaded.frame.to_model(Vec3::ZERO),
            direction: q * Vec3::Z,
        };
        for part in &a.parts {
            let axes = cylinder_axes(&part.mesh, &a.tolerance, Vec3::ZERO);
            assert_eq!(axes.len(), 1, "{}: {axes:?}", part.name);
            assert!(axes[0].coincides(&line, &a.tolerance), "{}", part.name);
        }
    }
    let drawer = load_path(&repo("meshes/drawer/assembly.json"));
    for part in &drawer.parts {
        let axes = cylinder_axes(&part.mesh, &drawer.tolerance, Vec3::ZERO);
        assert!(axes.is_empty(), "{}: {axes:?}", part.name);
    }
}

/// With the lip's gaps filled (its segments turned a quarter, added to it), the cap
/// turns freely but never leaves: the search turns half a revolution each way and
/// stops, and the product is stuck. Where one translation suffices (the cap turned
/// a quarter in the model, its gaps over the lugs), the plan is the same with turns.
#[test]
fn a_cap_without_gaps_stays_stuck_and_a_free_one_needs_no_turn() {
    let mut shut = load_path(&repo("meshes/bayonet/assembly.json"));
    let up = shut.frame.to_model(Vec3::new(0.0, 0.0, 3.4));
    let cap = shut.parts.iter_mut().find(|p| p.name == "cap").unwrap();
    let quarter = Axis {
        point: up,
        direction: Vec3::Z,
    }
    .turn(std::f64::consts::FRAC_PI_2);
    let lip: Vec<_> = cap
        .pieces
        .iter()
        .filter(|q| q.vertices().iter().all(|v| (v.z - up.z).abs() < 0.05))
        .map(|q| q.moved(|v| quarter.transform_point3(v)))
        .collect();
    assert_eq!(lip.len(), 20, "the lip's segments");
    cap.pieces.extend(lip);
    let plan = planned(&shut, TURN);
    assert!(!plan.feasible && plan.steps.is_empty(), "{plan:?}");

    let mut open = load_path(&repo("meshes/bayonet/assembly.json"));
    let cap = open.parts.iter_mut().find(|p| p.name == "cap").unwrap();
    for q in cap.pieces.iter_mut() {
        *q = q.moved(|v| quarter.transform_point3(v));
    }
    cap.mesh.map_vertices(|v| quarter.transform_point3(v));
    let one = planned(&open, ONE);
    assert!(one.feasible, "{one:?}");
    assert_eq!(
        serde_json::to_value(&one).unwrap(),
        serde_json::to_value(planned(&open, TURN)).unwrap()
    );
}

/// `export --turn` animates the turn: the cap's node turns a quarter about the
/// post's axis (glTF's rotation channel) before it slides.
#[test]
fn export_animates_the_turn_as_rotation_keyframes() {
    let input = repo("urdf/bayonet.urdf");
    let glb = std::env::temp_dir().join(format!("ndbg-turn-{}.glb", std::process::id()));
    let (code, _, err) = ndbg(&[
        "export",
        input.to_str().unwrap(),
        "--turn",
        "--gltf",
        glb.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    let g = gltf::Gltf::from_slice(&std::fs::read(&glb).unwrap()).unwrap();
    std::fs::remove_file(&glb).unwrap();
    let step = g.animations().nth(1).unwrap();
    let mut turned = None;
    for c in step.channels() {
        assert_eq!(c.target().node().name(), Some("cap"));
        if let Some(gltf::animation::util::ReadOutputs::Rotations(r)) =
            c.reader(|_| g.blob.as_deref()).read_outputs()
        {
            turned = Some(r.into_f32().collect::<Vec<_>>());
        }
    }
    let turned = turned.expect("a rotation channel");
    // From none to a quarter turn about z in the middle, held while it slides.
    let angle = |q: [f32; 4]| 2.0 * (q[3].abs().min(1.0) as f64).acos();
    assert!(angle(turned[0]) < 1e-6);
    let last = turned[turned.len() - 1];
    assert!(
        (angle(last) - std::f64::consts::FRAC_PI_2).abs() < 1e-4,
        "{last:?}"
    );
    assert!(last[0].abs() < 1e-6 && last[1].abs() < 1e-6, "{last:?}");
    assert!(turned.len() >= 10, "{} keyframes", turned.len());
}

/// The base's post made a hexagonal prism (no cylinder to find) turns nothing; with
/// the post's axis listed for it, the cap turns about it as before.
#[test]
fn a_listed_axis_turns_what_no_tessellated_cylinder_shows() {
    let mut a = load_path(&repo("meshes/bayonet/assembly.json"));
    let frame = a.frame;
    let base = a.parts.iter_mut().find(|p| p.name == "base").unwrap();
    let post = base
        .pieces
        .iter()
        .position(|q| q.vertices().len() == 48)
        .expect("the 24-gon post");
    let hexagon: Vec<Vec3> = (0..12)
        .map(|k| {
            let t = std::f64::consts::TAU * (k % 6) as f64 / 6.0;
            let z = if k < 6 { 0.0 } else { 6.0 };
            frame.to_model(Vec3::new(3.0 * t.cos(), 3.0 * t.sin(), z))
        })
        .collect();
    base.pieces[post] = ndbg::geom::ConvexPiece::hull(&hexagon).unwrap();
    base.mesh = Default::default();
    for q in &base.pieces {
        base.mesh.append(&q.as_mesh());
    }
    assert!(!planned(&a, TURN).feasible, "a hexagonal post has no axis");
    let base = a.parts.iter_mut().find(|p| p.name == "base").unwrap();
    base.axes.push(
        Axis {
            point: frame.to_model(Vec3::ZERO),
            direction: Vec3::Z,
        }
        .plain(),
    );
    let plan = planned(&a, TURN);
    assert!(plan.feasible, "{plan:?}");
    let turn = plan.steps[0].rotation.unwrap();
    assert!(
        (turn.angle.abs().to_degrees() - 90.0).abs() < 1e-6,
        "{turn:?}"
    );
    assert!(replay(&a, &plan).unwrap().is_empty());
}

/// A manifest's `axes` are in the mesh's coordinates and move with the part's pose;
/// a bad one is an error naming the file, the part and the axis.
#[test]
fn manifest_axes_move_with_the_pose_and_bad_ones_are_errors() {
    let dir = std::env::temp_dir().join(format!("ndbg-axes-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mesh = |name: &str| {
        repo(&format!("meshes/bayonet/{name}.obj"))
            .display()
            .to_string()
    };
    let manifest = |axis: &str| {
        format!(
            r#"{{"parts": [
  {{"name": "base", "mesh": "{}", "pose": {{"translation": [1, 2, 3], "quaternion": [0.7071067811865476, 0, 0, 0.7071067811865476]}}, "axes": [{axis}]}},
  {{"name": "cap", "mesh": "{}", "pose": {{"translation": [1, 2, 3], "quaternion": [0.7071067811865476, 0, 0, 0.7071067811865476]}}}}]}}"#,
            mesh("base"),
            mesh("cap")
        )
    };
    let path = dir.join("assembly.json");
    std::fs::write(
        &path,
        manifest(r#"{"point": [0, 0, 5], "direction": [0, 0, 2]}"#),
    )
    .unwrap();
    let a = load_path(&path);
    let axis = a.parts[0].axes[0].axis;
    // A quarter turn about x takes z to −y; the point (0, 0, 5) to (1, −3, 3).
    assert!(
        (axis.direction - Vec3::new(0.0, -1.0, 0.0)).length() < 1e-12,
        "{axis:?}"
    );
    let point = a.frame.to_user(axis.point);
    let line = Axis {
        point: Vec3::new(1.0, 2.0, 3.0),
        direction: Vec3::new(0.0, -1.0, 0.0),
    };
    assert!(line.distance(point) < 1e-9, "{point:?}");
    assert!(planned(&a, TURN).feasible);
    for (axis, says) in [
        (r#"{"point": [0, 0, 5], "direction": [0, 0, 0]}"#, "axis 1"),
        (
            r#"{"point": [0, 0, NaN], "direction": [0, 0, 1]}"#,
            "malformed",
        ),
        (
            r#"{"point": [0, 0, 5], "direction": [0, 0, 1], "lead": 1}"#,
            "lead",
        ),
    ] {
        std::fs::write(&path, manifest(axis)).unwrap();
        let Err(err) = load(&path, &LoadOptions::default()) else {
            panic!("{axis}: loaded")
        };
        let err = err.to_string();
        assert!(
            err.contains(says) && err.contains("assembly.json"),
            "{axis}: {err}"
        );
        if says == "axis 1" {
            assert!(err.contains("'base'"), "{err}");
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The screw in its tapped hole leaves by screwing out more than a turn, then up,
/// in every pose and scale, whether the manifest lists its thread (pitch 1.5 mm on
/// the block's axis) or the URDF leaves it to be found in the meshes; the replay
/// follows the helix, so that a wrong pitch, the other way, or half as far fails.
#[test]
fn the_screw_unscrews_along_its_thread_listed_or_found_then_lifts() {
    // The URDF's meshes are the manifest's: its form is planned and replayed only.
    let inputs = [
        ("meshes/screw/assembly.json", true),
        ("urdf/screw.urdf", false),
    ];
    let cases = inputs.iter().flat_map(|&(i, all)| {
        posed(i, &[21])
            .into_iter()
            .map(move |(l, q, s, a)| (format!("{i}, {l}"), all, q, s, a))
    });
    for (label, all, q, scale, a) in cases {
        assert!(
            !all || !planned(&a, TWO_STEP).feasible,
            "{label}: two free it"
        );
        let plan = planned(&a, TURN);
        assert!(plan.feasible && plan.steps.len() == 1, "{label}: {plan:?}");
        let step = &plan.steps[0];
        assert_eq!(step.motion, MotionKind::ScrewTranslate, "{label}");
        assert_eq!(step.moving, ["screw"], "{label}");
        let turn = step.rotation.unwrap();
        let axis = q * Vec3::Z;
        assert!(Vec3::from(turn.axis).cross(axis).length() < 1e-9, "{label}");
        // Out along the axis: the thread is right-handed.
        let advance = Vec3::from(turn.axis) * (turn.pitch * turn.angle);
        assert!(advance.dot(axis) > 0.0, "{label}: {turn:?}");
        assert!(
            (turn.pitch - 1.5 * scale).abs() < 1e-9 * scale,
            "{label}: {}",
            turn.pitch
        );
        assert!(
            turn.angle.abs() > std::f64::consts::TAU,
            "{label}: {turn:?}"
        );
        assert!(replay(&a, &plan).unwrap().is_empty(), "{label}");
        if !all {
            continue;
        }
        for (what, change) in [
            ("a wrong pitch", (0.8, 1.0)),
            ("the other way", (1.0, -1.0)),
            ("half as far", (1.0, 0.5)),
        ] {
            let mut bad = plan.clone();
            let r = bad.steps[0].rotation.as_mut().unwrap();
            (r.pitch, r.angle) = (r.pitch * change.0, r.angle * change.1);
            assert!(collides(&a, &bad), "{label}: {what}");
        }
    }
}

/// `info --axes` says what `plan --turn` may turn about: the screw's thread, found in
/// both parts' meshes from the URDF (pitch 1.5 either way), listed on the block by
/// the manifest; the lock's one axis in both parts; none without the flag.
#[test]
fn info_lists_the_axes_and_threads_listed_and_found() {
    let axes = |input: &str| {
        let (code, out, err) = ndbg(&["info", &repo(input).to_string_lossy(), "--axes", "--json"]);
        assert_eq!(code, 0, "{err}");
        let info: serde_json::Value = serde_json::from_str(&out).unwrap();
        info["axes"].as_array().unwrap().clone()
    };
    let threads = |axes: &[serde_json::Value]| -> Vec<(String, bool)> {
        axes.iter()
            .filter(|a| a["pitch"].as_f64().is_some_and(|p| (p - 1.5).abs() < 1e-9))
            .map(|a| {
                (
                    a["part"].as_str().unwrap().to_string(),
                    a["listed"].as_bool().unwrap(),
                )
            })
            .collect()
    };
    let found = axes("urdf/screw.urdf");
    assert_eq!(
        threads(&found),
        [("block".into(), false), ("screw".into(), false)]
    );
    let listed = axes("meshes/screw/assembly.json");
    assert_eq!(
        threads(&listed),
        [("block".into(), true), ("screw".into(), false)]
    );
    let lock = axes("urdf/lock.urdf");
    let parts: Vec<&str> = lock.iter().map(|a| a["part"].as_str().unwrap()).collect();
    assert_eq!(parts, ["lock", "key"]);
    assert!(lock.iter().all(
        |a| a.get("pitch").is_none() && a["direction"][2].as_f64().unwrap().abs() > 1.0 - 1e-9
    ));
    let (_, out, _) = ndbg(&["info", &repo("urdf/lock.urdf").to_string_lossy(), "--json"]);
    assert!(!out.contains("\"axes\""));
}
