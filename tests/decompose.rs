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

/// Decomposes each shape, its height multiplied by `thickness`, under the given
/// rotations and at `scale`, and checks exactness.
fn check_exact(rotations: impl Iterator<Item = u64> + Clone, thickness: f64, scale: f64) {
    for (name, cells) in shapes() {
        let mut mesh = voxel_mesh(&cells);
        mesh.map_vertices(|v: Vec3| Vec3::new(v.x, v.y, v.z * thickness) * scale);
        let volume = cells.len() as f64 * thickness * scale.powi(3);
        let tolerance = ndbg::Tolerance::new(1e-9, scale, 1.0);
        for seed in rotations.clone() {
            let q = if seed == 0 {
                parry3d_f64::glamx::DQuat::IDENTITY
            } else {
                rotation(seed + 300)
            };
            let mut m = mesh.clone();
            m.map_vertices(|v: Vec3| q * v);
            let pieces = exact_convex_decomposition(&m, &tolerance)
                .unwrap_or_else(|e| panic!("{name} rotation {seed}: {e}"))
                .pieces;
            assert!(
                pieces.len() >= 2,
                "{name}: a non-convex part needs two pieces at least"
            );
            let total: f64 = pieces.iter().map(|p| p.volume()).sum();
            assert!(
                ((total - volume) / volume).abs() < 1e-9,
                "{name} {seed}: {total} of {volume}"
            );
            // Disjoint interiors: no piece pair penetrates deeper than the tolerance.
            for (i, a) in pieces.iter().enumerate() {
                for b in &pieces[i + 1..] {
                    match ndbg::geom::blocking_cone(a, b, &tolerance) {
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
    check_exact(0..1, 1.0, 1.0);
}

#[test]
fn non_convex_parts_decompose_exactly_under_rotations() {
    check_exact(1..21, 1.0, 1.0);
}

/// Panels 300 times wider than thick, as furniture is: parry's quickhull turns the
/// hull of such a slab inside out in some poses, and a piece lost that way made the
/// pieces add up to less than the mesh.
#[test]
fn thin_non_convex_panels_decompose_exactly_in_every_pose_and_scale() {
    for scale in [1e-6, 1.0, 1e6] {
        check_exact(0..21, 1.0 / 300.0, scale);
    }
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

/// Wedges as the partition of a furniture panel leaves them: a needle triangle (its
/// short side 1/2000 of its long one) drawn out 8 times as far. Parry's quickhull
/// turned such hulls inside out in some poses, and the piece was lost; its hull must
/// hold the wedge's volume in every pose and scale.
#[test]
fn needle_wedges_keep_their_hulls_in_every_pose_and_scale() {
    let section = [[0.0, 0.0], [1.0, 0.0], [1.0, 5e-4]];
    let exact = 0.5 * 5e-4 * 8.0;
    for scale in [1e-6, 1.0, 1e6] {
        for seed in 0..200 {
            let q = rotation(seed + 900);
            let points: Vec<Vec3> = [0.0, 8.0]
                .iter()
                .flat_map(|&x| section.map(|[y, z]| q * Vec3::new(x, y, z) * scale))
                .collect();
            let volume = ndbg::geom::ConvexPiece::hull(&points)
                .unwrap_or_else(|| panic!("pose {seed}, scale {scale}: no hull"))
                .volume();
            let relative = volume / (exact * scale.powi(3));
            assert!(
                (relative - 1.0).abs() < 1e-6,
                "pose {seed}, scale {scale}: volume {relative} of the wedge's"
            );
        }
    }
}
