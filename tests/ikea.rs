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

/// Turning an assembly moves its pieces as they are: a thin piece that a new hull
/// would round flat (Chair_stefan in this pose once panicked) keeps its shape.
#[test]
fn turned_ikea_pieces_keep_their_shape() {
    let Some(data) = shared_data() else { return };
    let a = load_path(&data.join("ikea/Chair_stefan"));
    let [x, y, z] = [-178.104f64, 115.642, 106.945].map(f64::to_radians);
    let q = parry3d_f64::glamx::DQuat::from_euler(parry3d_f64::glamx::EulerRot::XYZ, x, y, z);
    let turned = rotated(&a, q);
    for (p, t) in a.parts.iter().zip(&turned.parts) {
        assert_eq!(p.pieces.len(), t.pieces.len());
        for (u, v) in p.pieces.iter().zip(&t.pieces) {
            // Model units (the size near 1): rounding of a sum of triple products.
            assert!((u.volume() - v.volume()).abs() <= 1e-12 + 1e-9 * u.volume().abs());
        }
    }
    let s = Solved::of(&turned);
    assert!(ndbg::plan::plan(&s.ctx(), ndbg::Strategy::Single).feasible);
}
