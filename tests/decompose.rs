//! Exact convex decomposition of non-convex parts given without pieces.

mod common;

use common::*;
use ndbg::geom::decompose::exact_convex_decomposition;
use ndbg::geom::Vec3;

fn shapes() -> [(&'static str, Vec<[i32; 3]>); 4] {
    [
        ("ring", RING.to_vec()),
        (
            "U",
            vec![[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0], [2, 1, 0]],
        ),
        (
            "L",
            vec![[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0], [0, 2, 0]],
        ),
        (
            "step",
            vec![
                [0, 0, 0],
                [1, 0, 0],
                [0, 1, 0],
                [1, 1, 0],
                [0, 0, 1],
                [1, 0, 1],
            ],
        ),
    ]
}

/// Decomposes each shape under the given rotations and checks exactness.
fn check_exact(rotations: impl Iterator<Item = u64> + Clone) {
    for (name, cells) in shapes() {
        let mesh = voxel_mesh(&cells);
        for seed in rotations.clone() {
            let q = if seed == 0 {
                parry3d_f64::glamx::DQuat::IDENTITY
            } else {
                rotation(seed + 300)
            };
            let mut m = mesh.clone();
            m.map_vertices(|v: Vec3| q * v);
            let pieces = exact_convex_decomposition(&m, &ndbg::Tolerance::new(1e-9, 1.0, 1.0))
                .unwrap_or_else(|e| panic!("{name} rotation {seed}: {e}"));
            assert!(
                pieces.len() >= 2,
                "{name}: a non-convex part needs two pieces at least"
            );
            let total: f64 = pieces.iter().map(|p| p.volume()).sum();
            assert!(
                ((total - cells.len() as f64) / cells.len() as f64).abs() < 1e-9,
                "{name} {seed}: {total}"
            );
            // Disjoint interiors: no piece pair penetrates deeper than the tolerance.
            for (i, a) in pieces.iter().enumerate() {
                for b in &pieces[i + 1..] {
                    match ndbg::geom::blocking_cone(a, b, &ndbg::Tolerance::new(1e-9, 1.0, 1.0)) {
                        Some(ndbg::geom::PairRelation::Blocks(_)) => {}
                        other => panic!("{name} {seed}: pieces overlap: {other:?}"),
                    }
                }
            }
        }
    }
}

#[test]
fn axis_aligned_non_convex_parts_decompose_exactly() {
    check_exact(0..1);
}

#[test]
fn non_convex_parts_decompose_exactly_under_rotations() {
    check_exact(1..21);
}

#[test]
fn a_ring_without_pieces_loads_as_exact_convex_pieces() {
    let dir = std::env::temp_dir().join(format!("ndbg-decompose-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let ring = voxel_mesh(&RING);
    let mut obj = String::new();
    for v in &ring.vertices {
        obj += &format!("v {} {} {}\n", v.x, v.y, v.z);
    }
    for t in &ring.triangles {
        obj += &format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    std::fs::write(dir.join("ring.obj"), obj).unwrap();
    let a = load_path(&dir);
    let pieces = &a.parts[0].pieces;
    assert!(
        pieces.len() >= 4,
        "a ring needs four convex pieces at least"
    );
    let total: f64 = pieces.iter().map(|p| p.volume()).sum();
    let total = a.tolerance.to_user_volume(total);
    assert!((total - 8.0).abs() < 8e-9, "{total}");
}
