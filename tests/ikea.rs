//! Real exports nobody here made (`../shared/data/ikea`): every object gets through
//! intake, its open and non-manifold parts as surfaces; small ones plan, and their
//! plans replay clean.

mod common;

use common::*;

#[test]
fn every_ikea_object_gets_through_intake() {
    let Some(data) = shared_data() else { return };
    let mut objects: Vec<_> = std::fs::read_dir(data.join("ikea"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_dir())
        .collect();
    objects.sort();
    assert_eq!(objects.len(), 44);
    let mut surfaces = 0;
    for dir in &objects {
        let a = load_path(dir);
        let files = std::fs::read_dir(dir)
            .unwrap()
            .filter(|e| {
                e.as_ref()
                    .unwrap()
                    .path()
                    .extension()
                    .is_some_and(|x| x == "obj")
            })
            .count();
        assert_eq!(a.parts.len(), files, "{}", dir.display());
        for p in &a.parts {
            assert!(
                !p.pieces.is_empty(),
                "{}: part {} has no pieces",
                dir.display(),
                p.name
            );
            if p.pieces.iter().all(|q| q.is_flat()) {
                surfaces += 1;
                // A surface is said to be one.
                assert!(
                    a.notes.iter().any(|n| n.contains(&format!("part '{}'", p.name)) && n.contains("surface")),
                    "{}: {}",
                    dir.display(),
                    p.name
                );
            }
        }
    }
    // Most real part files are no closed solid.
    assert!(surfaces > 100, "{surfaces}");
}

#[test]
fn small_ikea_objects_plan_and_replay_clean() {
    let Some(data) = shared_data() else { return };
    for name in ["Desk_fredrik", "Chair_skogsta", "Desk_alex"] {
        let a = load_path(&data.join(format!("ikea/{name}")));
        let s = Solved::of(&a);
        let plan = ndbg::plan::plan(&s.ctx(), ndbg::Strategy::Single);
        assert!(plan.feasible, "{name}: {:?}", plan.stuck);
        let failures = ndbg::validate::replay(&a, &plan).unwrap();
        assert!(failures.is_empty(), "{name}: {failures:?}");
    }
}
