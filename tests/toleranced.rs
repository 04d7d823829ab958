//! Toleranced parts (Latombe & Wilson 1995): the strong NDBG holds every instance's
//! blocking and its plans work for every instance, the weak NDBG's blocking is in
//! every instance, and `plan` says what its plan is worth.

mod common;

use common::{ndbg, repo, rotation};
use ndbg::blocking::{Motion, Ndbg, Pairs};
use ndbg::geom::{PairRelation, Vec3};
use ndbg::io::{load, LoadOptions};
use ndbg::variation::answer::{plan, Draw, Guarantee, TolerancedPlan};
use ndbg::variation::instance::{instance, Draws};
use ndbg::variation::Toleranced;
use ndbg::{Assembly, Session, Strategy};
use std::path::Path;
use std::sync::Arc;

const MODELS: [&str; 11] = [
    "meshes/fig7_2d.json",
    "meshes/slot2d.json",
    "meshes/slot2d_floating.json",
    "meshes/slot2d_tight.json",
    "meshes/shut2d.json",
    "meshes/staggered2d.json",
    "meshes/lip2d.json",
    "meshes/hole_clearance/assembly.json",
    "meshes/hole_tight/assembly.json",
    "meshes/stack_toleranced/assembly.json",
    "meshes/stack_offset/assembly.json",
];

fn loaded(path: &str, scale: f64) -> Assembly {
    let options = LoadOptions {
        scale,
        ..LoadOptions::default()
    };
    // `repo` of an absolute path is that path.
    load(&repo(path), &options).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn answer(a: &Assembly, samples: usize) -> TolerancedPlan {
    let strong = Session::build_with(
        a.clone(),
        Pairs::All,
        Arc::new(Toleranced::strong(a).unwrap()),
    );
    plan(a, strong, Strategy::Single, Draw { samples, seed: 7 }).unwrap()
}

fn ndbg_of(a: &Assembly, motion: Arc<dyn Motion>) -> Option<Ndbg> {
    Ndbg::build_with(a, a.tolerance, Pairs::Lazy, motion).ok()
}

/// Each parameter at one end of its zone or the other, at random.
fn corner(a: &Assembly, draws: &mut Draws) -> Vec<f64> {
    let v = a.variation.as_ref().unwrap();
    v.parameters
        .iter()
        .map(|p| {
            if draws.uniform() < 0.5 {
                p.zone.lo
            } else {
                p.zone.hi
            }
        })
        .collect()
}

/// Random directions (in the plane for a 2D assembly).
fn directions(a: &Assembly, n: usize, draws: &mut Draws) -> Vec<Vec3> {
    (0..n)
        .map(|_| {
            let d = Vec3::new(
                draws.uniform() - 0.5,
                draws.uniform() - 0.5,
                draws.uniform() - 0.5,
            );
            let d = if a.planar {
                Vec3::new(d.x, d.y, 0.0)
            } else {
                d
            };
            d.normalize()
        })
        .collect()
}

/// The arcs of `a`'s DBG along each of `directions`, from every pair of pieces'
/// blocking cone (no arrangement); `None` where pieces interpenetrate.
fn blocking_along(a: &Assembly, directions: &[Vec3]) -> Option<Vec<Vec<(u32, u32)>>> {
    let mut arcs = vec![Vec::new(); directions.len()];
    for (i, p) in a.parts.iter().enumerate() {
        for (j, q) in a.parts.iter().enumerate().skip(i + 1) {
            for x in &p.pieces {
                for y in &q.pieces {
                    match ndbg::geom::blocking_cone(x, y, &a.tolerance)? {
                        PairRelation::Overlap { .. } => return None,
                        PairRelation::Free => {}
                        PairRelation::Blocks(cone) => {
                            for (k, d) in directions.iter().enumerate() {
                                if cone.contains(*d, a.tolerance.angle()) {
                                    arcs[k].push((i as u32, j as u32));
                                }
                                if cone.contains(-*d, a.tolerance.angle()) {
                                    arcs[k].push((j as u32, i as u32));
                                }
                            }
                        }
                    }
                }
            }
        }
    }
    for a in &mut arcs {
        a.sort_unstable();
        a.dedup();
    }
    Some(arcs)
}

#[test]
fn guaranteed_plans_replay_clean_on_200_drawn_instances_and_on_random_corners() {
    for path in [
        "meshes/slot2d.json",
        "meshes/slot2d_floating.json",
        "meshes/lip2d.json",
        "meshes/hole_clearance/assembly.json",
        "meshes/stack_toleranced/assembly.json",
    ] {
        let a = loaded(path, 1.0);
        let t = answer(&a, 200);
        assert_eq!(t.guarantee, Guarantee::Guaranteed, "{path}: {}", t.reason);
        assert!(t.plan.feasible && t.plan.instance.is_none(), "{path}");
        assert_eq!((t.sampled.instances, t.sampled.clean), (200, 200), "{path}");
        assert_eq!(t.sampled.extremes, [true, true], "{path}");
        // Replayed here too, on instances the answer did not draw: corners, where
        // interference is likeliest.
        let v = a.variation.as_ref().unwrap();
        let mut draws = Draws::new(99);
        for k in 0..50 {
            let one = instance(&a, v, &corner(&a, &mut draws)).unwrap();
            let failures = ndbg::validate::replay(&one, &t.plan).unwrap();
            assert!(failures.is_empty(), "{path}, corner {k}: {failures:?}");
        }
    }
}

#[test]
fn every_drawn_instance_blocks_within_the_strong_ndbg_and_beyond_the_weak_one() {
    // Fig. 7 with the slot's width measured from its left wall: the right wall moves
    // inward as the left one moves out, a parameter that does not only grow a part.
    let text = std::fs::read_to_string(repo("meshes/fig7_2d.json")).unwrap();
    let mut file: serde_json::Value = serde_json::from_str(&text).unwrap();
    file["tolerances"]["parts"]["frame"]["faces"]
        .as_array_mut()
        .unwrap()
        .push(serde_json::json!({"face": {"normal": [-1, 0], "through": [4, 2]}, "zone": [-0.02, 0.02],
            "from": {"normal": [1, 0], "through": [2, 2]}}));
    let dir = std::env::temp_dir().join(format!("ndbg-datum-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let datum = dir.join("fig7_datum.json");
    std::fs::write(&datum, file.to_string()).unwrap();
    let datum = datum.to_str().unwrap().to_string();
    for path in MODELS.iter().copied().chain([datum.as_str()]) {
        let a = loaded(path, 1.0);
        let v = a.variation.as_ref().unwrap();
        let strong = ndbg_of(&a, Arc::new(Toleranced::strong(&a).unwrap()));
        let weak = ndbg_of(&a, Arc::new(Toleranced::weak(&a).unwrap()));
        let mut draws = Draws::new(11);
        // The lazy NDBGs answer as the full arrangements do.
        for (lazy, motion) in [
            (
                &strong,
                Arc::new(Toleranced::strong(&a).unwrap()) as Arc<dyn Motion>,
            ),
            (&weak, Arc::new(Toleranced::weak(&a).unwrap())),
        ] {
            let full = Ndbg::build_with(&a, a.tolerance, Pairs::All, motion).ok();
            assert_eq!(lazy.is_some(), full.is_some(), "{path}");
            if let (Some(lazy), Some(full)) = (lazy, full) {
                for d in directions(&a, 200, &mut draws) {
                    assert_eq!(
                        lazy.dbg_at(d).arcs(),
                        full.dbg_at(d).arcs(),
                        "{path} along {d}"
                    );
                }
            }
        }
        // Directions where each instance is compared, with the strong and weak DBGs.
        // Many on the circle (cheap, and boundaries of 2D cones are near few of them).
        let count = if a.planar { 360 } else { 12 };
        let along: Vec<_> = directions(&a, count, &mut draws)
            .into_iter()
            .map(|d| {
                (
                    d,
                    strong.as_ref().map(|s| s.dbg_at(d)),
                    weak.as_ref().map(|w| w.dbg_at(d)),
                )
            })
            .collect();
        let (mut interfering, mut checked) = (0, 0);
        // The nominal instance, then 200 drawn (every fourth a random corner).
        for k in 0..=200 {
            let values = if k == 0 {
                vec![0.0; v.parameter_count()]
            } else if k % 4 == 0 {
                corner(&a, &mut draws)
            } else {
                draws.values(v)
            };
            let one = instance(&a, v, &values).unwrap();
            let Some(blocking) =
                blocking_along(&one, &along.iter().map(|x| x.0).collect::<Vec<_>>())
            else {
                // Parts interpenetrate in this instance: the strong NDBG says so.
                interfering += 1;
                assert!(
                    strong.is_none(),
                    "{path}: instance {k} interferes, the strong NDBG has no overlap"
                );
                continue;
            };
            for ((d, all, every), here) in along.iter().zip(&blocking) {
                if let Some(all) = all {
                    for &(i, j) in here {
                        assert!(all.has(i, j), "{path}: instance {k} blocks {i}→{j} along {d}, the strong NDBG does not");
                    }
                }
                if let Some(every) = every {
                    for &(i, j) in every.arcs() {
                        assert!(
                            here.contains(&(i, j)),
                            "{path}: the weak NDBG blocks {i}→{j} along {d}, instance {k} does not"
                        );
                    }
                }
                checked += 1;
            }
        }
        assert!(checked > 0, "{path}: no instance without interference");
        if strong.is_none() {
            assert!(
                interfering > 0,
                "{path}: the strong NDBG finds interference no drawn instance has"
            );
        }
    }
}

#[test]
fn possible_plans_come_with_an_instance_that_comes_apart_and_an_honest_rate() {
    for path in [
        "meshes/slot2d_tight.json",
        "meshes/hole_tight/assembly.json",
        "meshes/stack_offset/assembly.json",
    ] {
        let a = loaded(path, 1.0);
        let t = answer(&a, 200);
        assert_eq!(t.guarantee, Guarantee::Possible, "{path}: {}", t.reason);
        let v = a.variation.as_ref().unwrap();
        let values =
            ndbg::variation::instance::values_from_user(&a, v, t.plan.instance.as_ref().unwrap())
                .unwrap();
        let witness = instance(&a, v, &values).unwrap();
        assert!(
            ndbg::validate::replay(&witness, &t.plan)
                .unwrap()
                .is_empty(),
            "{path}"
        );
        // Some drawn instances interfere, and the rate counts them.
        assert!(
            t.sampled.clean < t.sampled.instances,
            "{path}: every instance replays clean"
        );
        let [lo, hi] = t.sampled.interval;
        assert!(lo <= t.sampled.rate && t.sampled.rate <= hi, "{path}");
    }
    let t = answer(&loaded("meshes/slot2d_tight.json", 1.0), 200);
    assert!(
        t.sampled.clean > 0,
        "the tight slot fits in some drawn instances"
    );
}

#[test]
fn a_never_product_has_no_drawn_instance_that_comes_apart() {
    for path in ["meshes/shut2d.json", "meshes/staggered2d.json"] {
        let a = loaded(path, 1.0);
        let t = answer(&a, 0);
        assert_eq!(t.guarantee, Guarantee::Never, "{path}: {}", t.reason);
        let v = a.variation.as_ref().unwrap();
        let mut draws = Draws::new(5);
        for k in 0..200 {
            let values = if k % 4 == 0 {
                corner(&a, &mut draws)
            } else {
                draws.values(v)
            };
            let one = instance(&a, v, &values).unwrap();
            let (p, _) = Session::new(one)
                .unwrap()
                .plan(Strategy::Single, Default::default())
                .unwrap();
            assert!(!p.feasible, "{path}: instance {k} comes apart");
        }
    }
}

#[test]
fn latombe_wilson_6_a_part_pairs_large_cone_blocks_where_no_piece_pair_blocks_in_every_instance() {
    // The block slides under two staggered lids: at the left end of its slide only
    // the lower lid is above it, at the right end only the upper one.
    let a = loaded("meshes/staggered2d.json", 1.0);
    let v = a.variation.as_ref().unwrap();
    let part = |name: &str| a.parts.iter().position(|p| p.name == name).unwrap();
    let (frame, block) = (part("frame"), part("block"));
    let slide = v
        .parameters
        .iter()
        .position(|p| p.relation.is_some())
        .unwrap();
    // The lids are the frame's two highest pieces (the walls' middles are lower).
    let mut by_height: Vec<usize> = (0..a.parts[frame].pieces.len()).collect();
    by_height.sort_by(|&x, &y| {
        let h = |k: usize| a.parts[frame].pieces[k].centroid().y;
        h(x).total_cmp(&h(y))
    });
    let (lower, upper) = (
        by_height[by_height.len() - 2],
        by_height[by_height.len() - 1],
    );
    let up = Vec3::Y;
    let lid_blocks_up = |at: f64, piece: usize| {
        let mut values = vec![0.0; v.parameter_count()];
        values[slide] = at;
        let one = instance(&a, v, &values).unwrap();
        let (b, l) = (&one.parts[block].pieces[0], &one.parts[frame].pieces[piece]);
        match ndbg::geom::blocking_cone(b, l, &one.tolerance).unwrap() {
            PairRelation::Blocks(cone) => cone.contains(up, one.tolerance.angle()),
            _ => false,
        }
    };
    // At each end of the slide exactly one lid is above the block, not the same one.
    let z = v.parameters[slide].zone;
    let above = |at: f64| [lid_blocks_up(at, lower), lid_blocks_up(at, upper)];
    let (lo, hi) = (above(z.lo), above(z.hi));
    assert!(
        lo[0] != lo[1] && hi == [lo[1], lo[0]],
        "lids above the block (lower, upper): {lo:?} slid to one end, {hi:?} to the other"
    );
    let weak = ndbg_of(&a, Arc::new(Toleranced::weak(&a).unwrap())).unwrap();
    assert!(
        weak.dbg_at(up).has(block as u32, frame as u32),
        "the weak DBG blocks the block upward: one lid or the other is above it in every instance"
    );
}

#[test]
fn latombe_wilson_fig_8_the_peg_leaves_straight_up_only_for_some_parameter_values() {
    let a = loaded("meshes/lip2d.json", 1.0);
    let v = a.variation.as_ref().unwrap();
    let part = |name: &str| a.parts.iter().position(|p| p.name == name).unwrap() as u32;
    let (frame, spacer, peg) = (part("frame"), part("spacer"), part("peg"));
    // d1: the spacer's right side; d2: the lip's end.
    let d1 = v.parameters.iter().position(|p| p.part == spacer).unwrap();
    let d2 = v.parameters.iter().position(|p| p.part == frame).unwrap();
    let up = Vec3::Y;
    let blocked_up = |x1: bool, x2: bool| {
        let mut values = vec![0.0; v.parameter_count()];
        let z = |k: usize, high: bool| {
            if high {
                v.parameters[k].zone.hi
            } else {
                v.parameters[k].zone.lo
            }
        };
        values[d1] = z(d1, x1);
        values[d2] = z(d2, x2);
        let one = instance(&a, v, &values).unwrap();
        Ndbg::build(&one, one.tolerance)
            .unwrap()
            .dbg_at(up)
            .has(peg, frame)
    };
    assert!(
        blocked_up(false, true),
        "d1 least and d2 greatest: the lip holds the peg"
    );
    assert!(
        !blocked_up(true, false),
        "d1 greatest and d2 least: the peg leaves straight up"
    );
    let strong = ndbg_of(&a, Arc::new(Toleranced::strong(&a).unwrap())).unwrap();
    let weak = ndbg_of(&a, Arc::new(Toleranced::weak(&a).unwrap())).unwrap();
    assert!(
        strong.dbg_at(up).has(peg, frame),
        "the strong DBG blocks it"
    );
    assert!(!weak.dbg_at(up).has(peg, frame), "the weak DBG does not");
}

#[test]
fn answers_do_not_depend_on_pose_or_units() {
    for path in MODELS {
        let base = answer(&loaded(path, 1.0), 10);
        let moving = |t: &TolerancedPlan| -> Vec<Vec<String>> {
            t.plan.steps.iter().map(|s| s.moving.clone()).collect()
        };
        for (k, scale) in [1e-6, 1.0, 1e6].into_iter().enumerate() {
            let mut a = loaded(path, scale);
            let q = rotation(31 + k as u64);
            let q = if a.planar {
                parry3d_f64::glamx::DQuat::from_rotation_z(q.to_axis_angle().1)
            } else {
                q
            };
            a.map_vertices(|v| q * v);
            let t = answer(&a, 10);
            assert_eq!(
                t.guarantee, base.guarantee,
                "{path} at scale {scale}: {}",
                t.reason
            );
            assert_eq!(
                t.plan.feasible, base.plan.feasible,
                "{path} at scale {scale}"
            );
            if base.guarantee == Guarantee::Guaranteed {
                assert_eq!(moving(&t), moving(&base), "{path} at scale {scale}");
                assert_eq!(
                    t.sampled.clean, t.sampled.instances,
                    "{path} at scale {scale}"
                );
            }
        }
    }
}

/// The 2D slot with its `"tolerances"` replaced by `tolerances`, written to a file.
fn slot_with(name: &str, tolerances: serde_json::Value) -> std::path::PathBuf {
    let text = std::fs::read_to_string(repo("meshes/slot2d.json")).unwrap();
    let mut file: serde_json::Value = serde_json::from_str(&text).unwrap();
    file["tolerances"] = tolerances;
    let dir = std::env::temp_dir().join(format!("ndbg-toleranced-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.json"));
    std::fs::write(&path, file.to_string()).unwrap();
    path
}

fn load_error(path: &Path) -> String {
    match load(path, &LoadOptions::default()) {
        Ok(_) => panic!("{} loaded", path.display()),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_tolerances_are_errors_naming_the_file_and_the_problem() {
    let floor = serde_json::json!([{"normal": [0, 1], "through": [3, 1]}, {"normal": [0, -1]}]);
    let wall = serde_json::json!([{"normal": [1, 0], "through": [2, 2]}, {"normal": [-1, 0]}]);
    let relation = |constraints: serde_json::Value| serde_json::json!([{"parts": ["frame", "peg"], "constraints": constraints}]);
    let cases = [
        (
            "zone",
            serde_json::json!({"zone": [0.01, 0.05], "relations": relation(serde_json::json!([floor, wall]))}),
            "lo <= 0 <= hi",
        ),
        (
            "key",
            serde_json::json!({"zones": [-0.1, 0.1]}),
            "unknown field `zones`",
        ),
        (
            "cycle",
            serde_json::json!({"relations": [
            {"parts": ["frame", "peg"], "constraints": [floor, wall]},
            {"parts": ["peg", "frame"], "constraints": [floor, wall]}]}),
            "relation 2: parts 'peg' and 'frame' are already related",
        ),
        (
            "unrelated",
            serde_json::json!({"zone": [-0.01, 0.01]}),
            "parts 'peg' are not related to part 'frame'",
        ),
        (
            "unknown",
            serde_json::json!({"relations": [{"parts": ["frame", "lid"], "constraints": [floor, wall]}]}),
            "relation 1: no part 'lid'",
        ),
        (
            "dependent",
            serde_json::json!({"relations": relation(serde_json::json!([wall, wall]))}),
            "not independent",
        ),
        (
            "parallel",
            serde_json::json!({"relations": relation(serde_json::json!([floor, [{"normal": [1, 0], "through": [2, 2]}, {"normal": [0, -1]}]]))}),
            "constraint 2: the two faces are not parallel",
        ),
        (
            "count",
            serde_json::json!({"relations": relation(serde_json::json!([floor]))}),
            "needs 2 constraints",
        ),
        (
            "face",
            serde_json::json!({"relations": relation(serde_json::json!([floor, [{"normal": [1, 1]}, {"normal": [-1, 0]}]]))}),
            "has no face with outer normal",
        ),
        (
            "ambiguous",
            serde_json::json!({"relations": relation(serde_json::json!([[{"normal": [0, 1]}, {"normal": [0, -1]}], wall]))}),
            "name one by a point it goes \"through\"",
        ),
        (
            "shape",
            serde_json::json!({"parts": {"peg": {"zone": [-1.0, 1.0]}}, "relations": relation(serde_json::json!([floor, wall]))}),
            "keeps the nominal shape",
        ),
        (
            "polygon",
            serde_json::json!({"parts": {"peg": {"faces": [{"face": {"polygon": 2, "edge": 1}, "zone": [-0.1, 0.1]}]}}}),
            "no polygon 2",
        ),
        (
            "piece",
            serde_json::json!({"parts": {"peg": {"faces": [{"face": {"piece": 3, "normal": [1, 0]}, "zone": [-0.1, 0.1]}]}}}),
            "part 'peg' has no piece 3",
        ),
    ];
    for (name, tolerances, expected) in cases {
        let path = slot_with(name, tolerances);
        let message = load_error(&path);
        assert!(
            message.contains(&*path.to_string_lossy()) || message.contains("part '"),
            "{name}: {message} names no file"
        );
        assert!(message.contains(expected), "{name}: {message}");
    }
    // Through the command line: exit 1 and the message.
    let path = slot_with("cli", serde_json::json!({"zone": [0.01, 0.05]}));
    let (code, _, err) = ndbg(&["plan", path.to_str().unwrap(), "--quiet"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("lo <= 0 <= hi"), "{err}");
}

#[test]
fn the_command_line_plans_validates_and_writes_instances() {
    let dir = std::env::temp_dir().join(format!("ndbg-instances-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let tight = repo("meshes/slot2d_tight.json");
    let (code, out, err) = ndbg(&[
        "plan",
        tight.to_str().unwrap(),
        "--json",
        "--quiet",
        "--samples",
        "20",
    ]);
    assert_eq!(code, 2, "not guaranteed: {err}");
    let answer: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(answer["guarantee"], "possible");
    let plan_file = dir.join("plan.json");
    std::fs::write(&plan_file, &out).unwrap();
    // The plan replays on its instance.
    let (code, out, err) = ndbg(&[
        "validate",
        tight.to_str().unwrap(),
        plan_file.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{out}{err}");
    // Taken for every instance, it fails on some: validate names one, and that
    // instance, written out, is one the plan does not replay on.
    let mut every = answer.clone();
    every.as_object_mut().unwrap().remove("instance");
    let every_file = dir.join("every.json");
    std::fs::write(&every_file, every.to_string()).unwrap();
    let (code, out, _) = ndbg(&[
        "validate",
        tight.to_str().unwrap(),
        every_file.to_str().unwrap(),
        "--json",
        "--samples",
        "30",
    ]);
    assert_eq!(code, 2);
    let report: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(
        report["failures"].as_array().unwrap().is_empty(),
        "the nominal instance replays clean"
    );
    let params = dir.join("failed.json");
    std::fs::write(&params, report["sampled"]["failed"].to_string()).unwrap();
    let bad = dir.join("bad");
    let (code, _, err) = ndbg(&[
        "instance",
        tight.to_str().unwrap(),
        "--params",
        params.to_str().unwrap(),
        "--out",
        bad.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, _, _) = ndbg(&[
        "validate",
        bad.join("assembly.json").to_str().unwrap(),
        every_file.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "the failing instance replays clean");
    // An instance written out is an ordinary input; the guaranteed plan replays on it.
    let slot = repo("meshes/slot2d.json");
    let (code, out, _) = ndbg(&[
        "plan",
        slot.to_str().unwrap(),
        "--json",
        "--quiet",
        "--samples",
        "5",
    ]);
    assert_eq!(code, 0);
    std::fs::write(&plan_file, &out).unwrap();
    let one = dir.join("one");
    let (code, _, err) = ndbg(&[
        "instance",
        slot.to_str().unwrap(),
        "--random",
        "4",
        "--out",
        one.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    let written = one.join("assembly.json");
    let (code, out, err) = ndbg(&[
        "validate",
        written.to_str().unwrap(),
        plan_file.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{out}{err}");
    let a = loaded(written.to_str().unwrap(), 1.0);
    assert!(a.variation.is_none() && a.planar);
    // Parameter values of the wrong count or outside their zones are refused.
    let params = dir.join("params.json");
    std::fs::write(&params, "[0.0, 1.0]").unwrap();
    let (code, _, err) = ndbg(&[
        "instance",
        slot.to_str().unwrap(),
        "--params",
        params.to_str().unwrap(),
        "--out",
        one.to_str().unwrap(),
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("expected 11 parameter values"), "{err}");
    // And a product without tolerances has no instances.
    let (code, _, err) = ndbg(&[
        "instance",
        repo("meshes/puzzle2d.json").to_str().unwrap(),
        "--random",
        "1",
        "--out",
        one.to_str().unwrap(),
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("no tolerances"), "{err}");
}

#[test]
fn floats_are_counted_per_step_and_the_minimally_handed_plan_holds_fewest() {
    let a = loaded("meshes/stack_toleranced/assembly.json", 1.0);
    let relations = a.variation.as_ref().unwrap().relations().to_vec();
    let index = |n: &String| a.parts.iter().position(|p| &p.name == n).unwrap() as u32;
    // The floats of a side: its parts less the relations inside it (a forest).
    let floats = |side: &[u32]| {
        side.len()
            - relations
                .iter()
                .filter(|(i, j)| side.contains(i) && side.contains(j))
                .count()
    };
    let hands = |strategy: Strategy| {
        let strong = Session::build_with(
            a.clone(),
            Pairs::Lazy,
            Arc::new(Toleranced::strong(&a).unwrap()),
        );
        let t = plan(
            &a,
            strong,
            strategy,
            Draw {
                samples: 5,
                seed: 3,
            },
        )
        .unwrap();
        assert_eq!(t.guarantee, Guarantee::Guaranteed);
        for s in &t.plan.steps {
            let moving: Vec<u32> = s.moving.iter().map(index).collect();
            let rest: Vec<u32> = s
                .from
                .iter()
                .filter(|p| !s.moving.contains(p))
                .map(index)
                .collect();
            assert_eq!(
                s.floats,
                Some([floats(&moving), floats(&rest)]),
                "{:?}",
                s.moving
            );
        }
        t.hands
    };
    let fewest = hands(Strategy::MinFloats);
    assert_eq!(
        fewest, 2,
        "every operation of the stack can join two placed subassemblies"
    );
    for s in [Strategy::Single, Strategy::MinMoving, Strategy::Balanced] {
        assert!(hands(s) >= fewest, "{s:?}");
    }
    assert!(
        hands(Strategy::Balanced) > fewest,
        "an even split of the stack leaves floats"
    );
}

#[test]
fn a_floating_distance_moves_the_part_it_places_by_its_value() {
    let a = loaded("meshes/slot2d_floating.json", 1.0);
    let v = a.variation.as_ref().unwrap();
    let k = v
        .parameters
        .iter()
        .position(|p| p.relation.is_some())
        .unwrap();
    assert_eq!(
        v.parameters.iter().filter(|p| p.relation.is_some()).count(),
        1
    );
    let peg = a.parts.iter().position(|p| p.name == "peg").unwrap();
    let lowest_x = |a: &Assembly| {
        a.parts[peg].pieces[0]
            .vertices()
            .iter()
            .map(|p| p.x)
            .fold(f64::INFINITY, f64::min)
    };
    let mut values = vec![0.0; v.parameter_count()];
    values[k] = v.parameters[k].zone.hi;
    let moved = instance(&a, v, &values).unwrap();
    // The distance of the peg's left side from the wall, along the wall's normal
    // (+x), grows by the zone's top: 0.04 in the file's units.
    let shift = a.tolerance.to_user(lowest_x(&moved) - lowest_x(&a));
    assert!((shift - 0.04).abs() < 1e-9, "moved by {shift}");
    let t = answer(&a, 50);
    assert_eq!(t.guarantee, Guarantee::Guaranteed, "{}", t.reason);
    assert_eq!(
        t.parameters
            .iter()
            .filter(|p| p.relation == Some(1))
            .count(),
        1
    );
}

#[test]
fn latombe_wilson_fig_7_the_small_and_large_cones_come_from_the_maximal_and_least_material_parts() {
    let a = loaded("meshes/fig7_2d.json", 1.0);
    let v = a.variation.as_ref().unwrap();
    let extreme = |high: bool| {
        let values: Vec<f64> = v
            .parameters
            .iter()
            .map(|p| if high { p.zone.hi } else { p.zone.lo })
            .collect();
        let one = instance(&a, v, &values).unwrap();
        Ndbg::build(&one, one.tolerance).unwrap()
    };
    let (most, least) = (extreme(true), extreme(false));
    let strong = ndbg_of(&a, Arc::new(Toleranced::strong(&a).unwrap())).unwrap();
    let weak = ndbg_of(&a, Arc::new(Toleranced::weak(&a).unwrap())).unwrap();
    let mut draws = Draws::new(17);
    let mut differ = 0;
    for d in directions(&a, 400, &mut draws) {
        assert_eq!(strong.dbg_at(d).arcs(), most.dbg_at(d).arcs(), "along {d}");
        assert_eq!(weak.dbg_at(d).arcs(), least.dbg_at(d).arcs(), "along {d}");
        differ += usize::from(most.dbg_at(d).arcs() != least.dbg_at(d).arcs());
    }
    assert!(
        differ > 0,
        "the two extremes block alike everywhere: no test of either"
    );
}

#[test]
fn a_face_named_by_piece_and_normal_is_the_face_named_by_a_point() {
    let wall = |face: serde_json::Value| {
        let floor = serde_json::json!([{"normal": [0, 1], "through": [3, 1]}, {"normal": [0, -1]}]);
        let side = serde_json::json!([{"normal": [1, 0], "through": [2, 2]}, {"normal": [-1, 0]}]);
        serde_json::json!({"zone": [-0.01, 0.01],
            "parts": {"frame": {"faces": [{"face": face, "zone": [-0.03, 0.02]}]}},
            "relations": [{"parts": ["frame", "peg"], "constraints": [floor, side]}]})
    };
    let zones = |path: &Path| -> Vec<[f64; 2]> {
        let a = load(path, &LoadOptions::default()).unwrap();
        let t = &a.tolerance;
        a.variation
            .unwrap()
            .parameters
            .iter()
            .map(|p| [t.to_user(p.zone.lo), t.to_user(p.zone.hi)])
            .collect()
    };
    let by_point = zones(&slot_with(
        "by-point",
        wall(serde_json::json!({"normal": [1, 0], "through": [2, 3]})),
    ));
    let by_piece = zones(&slot_with(
        "by-piece",
        wall(serde_json::json!({"piece": 2, "normal": [1, 0]})),
    ));
    let by_edge = zones(&slot_with(
        "by-edge",
        wall(serde_json::json!({"polygon": 2, "edge": 2})),
    ));
    assert_eq!(by_point, by_piece);
    assert_eq!(by_point, by_edge);
    assert_eq!(
        by_point
            .iter()
            .filter(|z| (z[0] + 0.03).abs() < 1e-12)
            .count(),
        1
    );
}

#[test]
fn a_face_measured_from_a_datum_moves_with_it() {
    let floor = serde_json::json!([{"normal": [0, 1], "through": [3, 1]}, {"normal": [0, -1]}]);
    let side = serde_json::json!([{"normal": [1, 0], "through": [2, 2]}, {"normal": [-1, 0]}]);
    let with = |peg: serde_json::Value| {
        serde_json::json!({"parts": {"peg": {"faces": peg}},
            "relations": [{"parts": ["frame", "peg"], "constraints": [floor, side]}]})
    };
    let bottom = serde_json::json!({"normal": [0, -1]});
    let top = serde_json::json!({"normal": [0, 1]});
    let path = slot_with(
        "datum",
        with(serde_json::json!([
        {"face": bottom, "zone": [-0.05, 0.05]},
        {"face": top, "zone": [-0.01, 0.01], "from": bottom}])),
    );
    let a = loaded(path.to_str().unwrap(), 1.0);
    let v = a.variation.as_ref().unwrap();
    let peg = a.parts.iter().position(|p| p.name == "peg").unwrap();
    let height = |values: &[f64]| {
        let one = instance(&a, v, values).unwrap();
        let ys: Vec<f64> = one.parts[peg].pieces[0]
            .vertices()
            .iter()
            .map(|p| p.y)
            .collect();
        one.tolerance.to_user(
            ys.iter().fold(f64::NEG_INFINITY, |m, &y| m.max(y))
                - ys.iter().fold(f64::INFINITY, |m, &y| m.min(y)),
        )
    };
    let bottom_param = v.parameters.iter().position(|p| p.normal.y < -0.5).unwrap();
    let top_param = v.parameters.iter().position(|p| p.normal.y > 0.5).unwrap();
    let mut values = vec![0.0; v.parameter_count()];
    values[bottom_param] = v.parameters[bottom_param].zone.hi;
    assert!(
        (height(&values) - 2.0).abs() < 1e-9,
        "the top follows its datum: height {}",
        height(&values)
    );
    values[top_param] = v.parameters[top_param].zone.hi;
    assert!(
        (height(&values) - 2.01).abs() < 1e-9,
        "and moves by its own zone beyond: height {}",
        height(&values)
    );
    // A cycle of datums, and a datum across, are refused.
    let cycle = slot_with(
        "datum-cycle",
        with(serde_json::json!([
        {"face": bottom, "zone": [-0.05, 0.05], "from": top},
        {"face": top, "zone": [-0.01, 0.01], "from": bottom}])),
    );
    assert!(
        load_error(&cycle).contains("in a cycle"),
        "{}",
        load_error(&cycle)
    );
    let across = slot_with(
        "datum-across",
        with(serde_json::json!([
        {"face": top, "zone": [-0.01, 0.01], "from": {"normal": [1, 0]}}])),
    );
    assert!(
        load_error(&across).contains("parallel to it"),
        "{}",
        load_error(&across)
    );
}
