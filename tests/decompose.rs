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
                .unwrap_or_else(|e| panic!("{name} rotation {seed}: {e}"))
                .pieces;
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

#[test]
fn crossing_shells_decompose_as_the_union_of_their_solids() {
    // Two L blocks joined by a modeller without a union: one mesh of two closed
    // shells that cross. Their signed volumes add up to more than the solid holds,
    // so one partition of both cannot match it; each shell is a solid of its own.
    let l = [[0, 0, 0], [1, 0, 0], [0, 1, 0]];
    let mut mesh = voxel_mesh(&l);
    let mut other = voxel_mesh(&l);
    other.map_vertices(|v| v + Vec3::new(0.5, 0.5, 0.25));
    mesh.append(&other);
    let tolerance = ndbg::Tolerance::new(1e-9, 1.0, 1.0);
    assert_eq!(mesh.solids().len(), 2);
    let d = exact_convex_decomposition(&mesh, &tolerance).expect("each solid is exact");
    let total: f64 = d.pieces.iter().map(|p| p.volume()).sum();
    assert!((total - 6.0).abs() < 1e-9, "{total}");
    // Every piece lies in one of the two blocks.
    for p in &d.pieces {
        let inside = |m: &ndbg::geom::TriMesh| m.winding_number(p.centroid()) > 0.5;
        assert!(
            inside(&voxel_mesh(&l)) || inside(&other),
            "{:?}",
            p.centroid()
        );
    }
    // A block with a cavity stays one solid: its shells nest.
    let mut hollow = ndbg::io::primitives::cuboid([4.0, 4.0, 4.0]);
    let mut cavity = ndbg::io::primitives::cuboid([2.0, 2.0, 2.0]);
    cavity.triangles.iter_mut().for_each(|t| t.swap(1, 2));
    hollow.append(&cavity);
    assert_eq!(hollow.solids().len(), 1);
    let d = exact_convex_decomposition(&hollow, &tolerance).expect("a hollow block is exact");
    let total: f64 = d.pieces.iter().map(|p| p.volume()).sum();
    assert!((total - 56.0).abs() < 1e-9, "{total}");
}
