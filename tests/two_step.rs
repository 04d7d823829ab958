//! Two translations (`plan --two-step`, the 2-prismatic instructions of Wilson &
//! Latombe §6): products no translation to infinity splits are split by a bounded
//! translation and then one to infinity, in every pose and at scales 1e-6 to 1e6,
//! and the replay checks each leg, so that leaving one out, or going too far, fails.

mod common;

use common::*;
use ndbg::geom::Vec3;
use ndbg::io::{load, LoadOptions};
use ndbg::plan::{MotionKind, Plan};
use ndbg::validate::{replay, Failure};
use ndbg::Assembly;
use parry3d_f64::glamx::DQuat;

fn collides(a: &Assembly, plan: &Plan) -> bool {
    let failures = replay(a, plan).unwrap();
    failures
        .iter()
        .any(|f| matches!(f, Failure::Collision { step: 1 | 2, .. }))
}

/// The drawer (3D) and the box on the shelf (2D, after its lid leaves) go up by the
/// room under the top, 2 units, the one direction their contacts leave, and then
/// out; no translation alone frees them.
#[test]
fn drawer_and_shelf_leave_by_two_translations_in_every_pose_and_scale() {
    for (path, mover) in [
        ("meshes/drawer/assembly.json", "drawer"),
        ("meshes/shelf2d.json", "box"),
    ] {
        for scale in [1e-6, 1.0, 1e6] {
            let options = LoadOptions {
                scale,
                ..LoadOptions::default()
            };
            let loaded = load(&repo(path), &options).unwrap();
            for seed in 0..3u64 {
                let q = match (seed, loaded.planar) {
                    (0, _) => DQuat::IDENTITY,
                    (_, true) => DQuat::from_rotation_z(seed as f64 * 1.3),
                    (_, false) => rotation(seed),
                };
                let a = rotated(&loaded, q);
                let label = format!("{path} at scale {scale}, rotation {seed}");
                let one = planned(&a, ONE);
                assert!(!one.feasible, "{label}: one translation frees it");
                let two = planned(&a, TWO_STEP);
                assert!(two.feasible, "{label}: {two:?}");
                let k = two
                    .steps
                    .iter()
                    .position(|s| s.motion == MotionKind::TranslateTranslate)
                    .unwrap_or_else(|| panic!("{label}: no two-step motion"));
                assert_eq!(
                    two.steps.iter().filter(|s| s.first.is_some()).count(),
                    1,
                    "{label}"
                );
                let step = &two.steps[k];
                assert_eq!(step.moving, [mover], "{label}");
                let first = step.first.unwrap();
                let up = if a.planar { Vec3::Y } else { Vec3::Z };
                let along = Vec3::from(first.direction);
                assert!((along - q * up).length() < 1e-9, "{label}: {along}");
                // The room under the top, in the user's units, up to the tolerance.
                let room = 2.0 * scale;
                assert!(
                    (first.distance - room).abs() < 1e-3 * room,
                    "{label}: {}",
                    first.distance
                );
                assert!(replay(&a, &two).unwrap().is_empty(), "{label}");
                // Leaving out the first leg, or going 30 % too far, collides.
                let mut skipped = two.clone();
                skipped.steps[k].motion = MotionKind::Translate;
                skipped.steps[k].first = None;
                assert!(collides(&a, &skipped), "{label}: skipped first leg");
                let mut far = two.clone();
                far.steps[k].first.as_mut().unwrap().distance *= 1.3;
                assert!(collides(&a, &far), "{label}: first leg too long");
            }
        }
    }
}

/// Interlocked rings and a block shut in a frame stay stuck: no two translations
/// free them. Where one translation does, the plans are the same with and without
/// two-step motions.
#[test]
fn two_step_search_leaves_interlocked_products_stuck_and_others_as_they_were() {
    let shut = [
        load_path(&repo("meshes/rings/assembly.json")),
        load_path(&repo("meshes/enclosed2d.json")),
    ];
    for a in &shut {
        let plan = planned(a, TWO_STEP);
        assert!(!plan.feasible && plan.steps.is_empty(), "{}", a.name);
        assert_eq!(plan.stuck.len(), 1, "{}", a.name);
    }
    for (name, a) in bundled() {
        let one = serde_json::to_value(planned(&a, ONE)).unwrap();
        let two = serde_json::to_value(planned(&a, TWO_STEP)).unwrap();
        assert_eq!(one, two, "{name}");
    }
}

/// Through the command line: the plan, its replay, and the errors of a plan whose
/// motion is not what it says.
#[test]
fn cli_plans_and_replays_two_steps_and_refuses_inconsistent_motions() {
    let input = repo("urdf/drawer.urdf");
    let input = input.to_str().unwrap();
    let (code, _, _) = ndbg(&["plan", input, "--quiet"]);
    assert_eq!(code, 2, "one translation frees nothing");
    let (code, out, err) = ndbg(&["plan", input, "--two-step", "--json", "--quiet"]);
    assert_eq!(code, 0, "{err}");
    let plan: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(plan["steps"][0]["motion"], "translate-translate");
    let dir = std::env::temp_dir().join(format!("ndbg-two-step-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let write = |name: &str, v: &serde_json::Value| {
        let path = dir.join(name);
        std::fs::write(&path, v.to_string()).unwrap();
        path.to_str().unwrap().to_string()
    };
    let good = write("good.json", &plan);
    let (code, out, err) = ndbg(&["validate", input, &good]);
    assert_eq!(code, 0, "{out}{err}");
    let mut no_leg = plan.clone();
    no_leg["steps"][0]
        .as_object_mut()
        .unwrap()
        .remove("first")
        .unwrap();
    let (code, out, _) = ndbg(&["validate", input, &write("no_leg.json", &no_leg)]);
    assert_eq!(code, 2);
    assert!(
        out.contains("step 1: motion 'translate-translate' needs a 'first' leg"),
        "{out}"
    );
    let mut zero = plan.clone();
    zero["steps"][0]["first"]["distance"] = 0.0.into();
    let (code, out, _) = ndbg(&["validate", input, &write("zero.json", &zero)]);
    assert_eq!(code, 2);
    assert!(out.contains("step 1: the first leg's distance 0"), "{out}");
    let toleranced = repo("meshes/slot2d.json");
    let (code, _, err) = ndbg(&["plan", toleranced.to_str().unwrap(), "--two-step"]);
    assert_ne!(code, 0);
    assert!(err.contains("--two-step"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The free travel between two unit cubes: up to the other's face and half the
/// allowed depth into it, never for a slide along a face or a motion away, and for
/// a pair that starts interfering, halfway from its depth to the allowed one.
#[test]
fn free_travel_stops_halfway_into_the_allowed_depth() {
    use ndbg::geom::sat::free_travel;
    use ndbg::geom::ConvexPiece;
    let cube = |x: f64, y: f64| {
        let corners: Vec<Vec3> = (0..8)
            .map(|k| Vec3::new(x + (k & 1) as f64, y + (k >> 1 & 1) as f64, (k >> 2) as f64))
            .collect();
        ConvexPiece::hull(&corners).unwrap()
    };
    let allowed = 1e-3;
    let travel = |a: &ConvexPiece, b: &ConvexPiece, d: Vec3| {
        free_travel(a.polytope(), b.polytope(), d, allowed)
    };
    let (a, apart, touching) = (cube(0.0, 0.0), cube(2.0, 0.0), cube(1.0, 0.0));
    assert!((travel(&a, &apart, Vec3::X) - (1.0 + allowed / 2.0)).abs() < 1e-12);
    assert!((travel(&a, &touching, Vec3::X) - allowed / 2.0).abs() < 1e-12);
    assert_eq!(travel(&a, &touching, Vec3::Y), f64::INFINITY);
    assert_eq!(travel(&a, &touching, -Vec3::X), f64::INFINITY);
    assert_eq!(travel(&a, &apart, Vec3::Z), f64::INFINITY);
    let interfering = cube(1.0 - 0.6 * allowed, 0.0);
    let deeper = travel(&a, &interfering, Vec3::X);
    assert!((deeper - 0.2 * allowed).abs() < 1e-12, "{deeper}");
    assert_eq!(travel(&a, &interfering, -Vec3::X), f64::INFINITY);
}

/// On SGAL's cage with every part on (stuck after its first part leaves), two
/// translations take one more part out, and the plan replays clean.
#[test]
fn sgal_cage_gives_up_one_more_part_to_two_translations() {
    let Some(data) = shared_data() else { return };
    let a = load_path(&data.join("sgal/cage_all_on/assembly.json"));
    let (one, two) = (planned(&a, ONE), planned(&a, TWO_STEP));
    assert!(!two.feasible);
    assert_eq!(two.steps.len(), one.steps.len() + 1);
    assert_eq!(
        two.steps
            .iter()
            .filter(|s| s.motion == MotionKind::TranslateTranslate)
            .count(),
        1
    );
    assert!(replay(&a, &two).unwrap().is_empty());
}

/// `info --prismatic` says how prismatic a product is (§6): 1 where single
/// translations take it apart, 2 where only two per step do (the drawer, the shelf),
/// none where neither does (the interlocked rings, the block shut in its frame);
/// without `--prismatic`, a product that single translations leave stuck says
/// nothing of it.
#[test]
fn info_reports_the_least_prismatic_order_found() {
    for (input, prismatic) in [
        ("urdf/flashlight.urdf", serde_json::json!(1)),
        ("urdf/drawer.urdf", serde_json::json!(2)),
        ("meshes/shelf2d.json", serde_json::json!(2)),
        ("urdf/rings.urdf", serde_json::Value::Null),
        ("meshes/enclosed2d.json", serde_json::Value::Null),
    ] {
        let path = repo(input);
        let info = |more: &[&str]| -> serde_json::Value {
            let args = [&["info", path.to_str().unwrap(), "--json", "--quiet"], more].concat();
            let (code, out, err) = ndbg(&args);
            assert_eq!(code, 0, "{input}: {err}");
            serde_json::from_str(&out).unwrap()
        };
        let searched = info(&["--prismatic"]);
        assert_eq!(searched["prismatic"], prismatic, "{input}");
        assert_eq!(searched["feasible"], prismatic == 1, "{input}");
        let plain = info(&[]);
        let said = plain.get("prismatic").cloned();
        assert_eq!(said, (prismatic == 1).then_some(prismatic), "{input}");
    }
}
