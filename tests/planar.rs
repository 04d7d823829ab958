//! The 2D mode: polygon parts, directions on the circle S¹.

mod common;

use common::*;
use ndbg::blocking::CellKind;
use ndbg::geom::Vec3;
use ndbg::plan::{partitions, plan, Strategy};
use parry3d_f64::glamx::DQuat;

fn solve(a: &ndbg::Assembly) -> (Vec<ndbg::plan::Partition>, ndbg::plan::Plan) {
    let s = Solved::of(a);
    let ctx = s.ctx();
    assert_eq!(
        s.ndbg.counts().faces,
        0,
        "a 2D arrangement has vertices and arcs only"
    );
    (partitions(&ctx), plan(&ctx, Strategy::Single))
}

#[test]
fn puzzle2d_cap_slides_then_the_peg_leaves_along_its_slot_only() {
    let a = load_path(&repo("meshes/puzzle2d.json"));
    assert!(a.planar);
    for k in 0..10 {
        let turn = if k == 0 {
            0.0
        } else {
            direction(k + 60).x * std::f64::consts::PI
        };
        let q = DQuat::from_rotation_z(turn);
        let (parts, p) = solve(&rotated(&a, q));
        assert!(p.feasible);
        let steps: Vec<(&[String], CellKind, Vec3)> = p
            .steps
            .iter()
            .map(|s| {
                (
                    s.moving.as_slice(),
                    s.cell,
                    q.inverse() * Vec3::from(s.direction),
                )
            })
            .collect();
        assert_eq!(steps[0].0, ["cap".to_string()]);
        assert_eq!(steps[0].1, CellKind::Edge, "the cap is free on an arc");
        assert!(
            steps[0].2.y > 1e-3 && steps[0].2.z.abs() < 1e-12,
            "{:?}",
            steps[0].2
        );
        assert_eq!(steps[1].0, ["peg".to_string()]);
        assert_eq!(
            steps[1].1,
            CellKind::Vertex,
            "the peg fits its slot exactly"
        );
        assert!((steps[1].2 - Vec3::Y).length() < 1e-9, "{:?}", steps[1].2);
        assert_eq!(parts.len(), 2, "{parts:?}");
    }
}

#[test]
fn an_enclosed_block_is_stuck() {
    let (parts, p) = solve(&load_path(&repo("meshes/enclosed2d.json")));
    assert!(parts.is_empty());
    assert_eq!(
        p.stuck,
        vec![vec!["frame".to_string(), "block".to_string()]]
    );
}

#[test]
fn bad_polygons_are_refused() {
    let d = std::env::temp_dir().join(format!("ndbg-planar-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let f = d.join("bad.json");
    std::fs::write(&f, r#"{"dimension": 2, "parts": [{"name": "z", "polygons": [[[0,0],[2,0],[1,1],[2,2],[0,2]]]}]}"#).unwrap();
    let e = ndbg::io::load(&f, &Default::default())
        .expect_err("non-convex")
        .to_string();
    assert!(
        e.contains("part 'z'") && e.contains("not strictly convex"),
        "{e}"
    );
}
