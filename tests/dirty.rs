//! Real exports are dirty: the same product written with float32 round-off, vertex
//! noise, flipped or repeated triangles gives the clean product's partitions once the
//! intake repairs it; with a face missing it is planned as a surface, and its plan
//! replays clean.

mod common;

use common::*;
use ndbg::blocking::CellKind;
use ndbg::geom::{TriMesh, Vec3};
use std::path::Path;

/// A peg standing in the hole of a ring on a base plate, turned off the axes.
fn product() -> Vec<(&'static str, TriMesh)> {
    let base: Vec<[i32; 3]> = (0..9).map(|k| [k % 3, k / 3, -1]).collect();
    let q = rotation(77);
    [
        ("base", voxel_mesh(&base)),
        ("ring", voxel_mesh(&RING)),
        ("peg", voxel_mesh(&[[1, 1, 0], [1, 1, 1]])),
    ]
    .map(|(n, mut m)| {
        m.map_vertices(|v| q * v);
        (n, m)
    })
    .to_vec()
}

/// Writes each part as an OBJ with one vertex per triangle corner (a soup, as many
/// exporters write), coordinates through `coordinate`, triangles through `triangles`.
fn write(
    dir: &Path,
    parts: &[(&str, TriMesh)],
    coordinate: impl Fn(usize, Vec3) -> Vec3,
    triangles: impl Fn(&[[u32; 3]]) -> Vec<[u32; 3]>,
) {
    let _ = std::fs::remove_dir_all(dir);
    std::fs::create_dir_all(dir).unwrap();
    for (name, m) in parts {
        let mut s = String::new();
        let mut corner = 0;
        for t in triangles(&m.triangles) {
            for i in t {
                let v = coordinate(corner, m.vertices[i as usize]);
                s += &format!("v {} {} {}\n", v.x, v.y, v.z);
                corner += 1;
            }
            s += &format!("f {} {} {}\n", corner - 2, corner - 1, corner);
        }
        std::fs::write(dir.join(format!("{name}.obj")), s).unwrap();
    }
}

fn partitions_of(
    dir: &Path,
    relative_tolerance: f64,
) -> (Vec<(Vec<String>, CellKind)>, Vec<String>) {
    let options = ndbg::io::LoadOptions {
        relative_tolerance,
        ..Default::default()
    };
    let a = ndbg::io::load(dir, &options).unwrap();
    let s = Solved::of(&a);
    let mut p: Vec<_> = ndbg::plan::partitions(&s.ctx())
        .into_iter()
        .map(|p| (p.moving, p.cell))
        .collect();
    p.sort_by(|x, y| x.0.cmp(&y.0));
    (p, a.notes)
}

/// A noise in [−1, 1) from a corner index (deterministic).
fn noise(k: usize, axis: u64) -> f64 {
    let mut x =
        (k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ axis.wrapping_mul(0xD1B5_4A32_D192_ED03);
    x ^= x >> 29;
    x = x.wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x ^= x >> 32;
    (x >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

#[test]
fn repaired_exports_give_the_clean_partitions() {
    let root = std::env::temp_dir().join(format!("ndbg-dirty-{}", std::process::id()));
    let parts = product();
    let clean = root.join("clean");
    write(&clean, &parts, |_, v| v, |t| t.to_vec());
    let (reference, notes) = partitions_of(&clean, 1e-6);
    assert!(notes.is_empty(), "{notes:?}");
    assert!(
        reference
            .iter()
            .any(|(m, k)| m == &["peg"] && *k == CellKind::Vertex),
        "{reference:?}"
    );
    type Variant = (
        &'static str,
        Box<dyn Fn(usize, Vec3) -> Vec3>,
        Box<dyn Fn(&[[u32; 3]]) -> Vec<[u32; 3]>>,
        &'static str,
    );
    let variants: Vec<Variant> = vec![
        (
            "float32",
            Box::new(|_, v: Vec3| v.as_vec3().as_dvec3()),
            Box::new(|t: &[[u32; 3]]| t.to_vec()),
            "",
        ),
        (
            "noise",
            // 1e-7, each corner on its own (2e-8 of the model size; the normals of unit
            // faces move by less than the angle tolerance): welded back.
            Box::new(|k, v: Vec3| v + Vec3::new(noise(k, 1), noise(k, 2), noise(k, 3)) * 1e-7),
            Box::new(|t: &[[u32; 3]]| t.to_vec()),
            "welded",
        ),
        (
            "flipped",
            Box::new(|_, v| v),
            Box::new(|t: &[[u32; 3]]| {
                t.iter()
                    .enumerate()
                    .map(|(k, t)| if k % 7 == 3 { [t[0], t[2], t[1]] } else { *t })
                    .collect()
            }),
            "agree with their neighbours",
        ),
        (
            "inverted",
            Box::new(|_, v| v),
            Box::new(|t: &[[u32; 3]]| t.iter().map(|t| [t[0], t[2], t[1]]).collect()),
            "turned outward",
        ),
        (
            "repeated",
            Box::new(|_, v| v),
            Box::new(|t: &[[u32; 3]]| {
                let mut out = t.to_vec();
                out.extend(t.iter().step_by(5).map(|t| [t[1], t[2], t[0]]));
                out
            }),
            "repeated triangles",
        ),
        (
            "missing",
            // A triangle missing from every part: a flat convex gap, filled.
            Box::new(|_, v| v),
            Box::new(|t: &[[u32; 3]]| t[1..].to_vec()),
            "closed 1 small holes",
        ),
    ];
    for (name, coordinate, triangles, note) in variants {
        let dir = root.join(name);
        write(&dir, &parts, coordinate, triangles);
        let (answer, notes) = partitions_of(&dir, 1e-6);
        assert_eq!(answer, reference, "{name}: {notes:?}");
        assert!(
            notes.iter().all(|n| !n.contains("surface")),
            "{name} must repair to a solid: {notes:?}"
        );
        assert!(
            note.is_empty() || notes.iter().any(|n| n.contains(note)),
            "{name}: no note saying '{note}': {notes:?}"
        );
    }
}

/// Each third triangle split at a point of its first edge moved `gap` towards its
/// third corner: its neighbour across that edge is left whole, a T-junction (`gap`
/// 0) or a crack between differently tessellated patches.
fn t_junctions(m: &TriMesh, gap: f64) -> TriMesh {
    let mut out = TriMesh {
        vertices: m.vertices.clone(),
        triangles: Vec::new(),
    };
    for (k, &[a, b, c]) in m.triangles.iter().enumerate() {
        if k % 3 != 0 {
            out.triangles.push([a, b, c]);
            continue;
        }
        let [p, q, r] = [a, b, c].map(|i| m.vertices[i as usize]);
        let middle = (p + q) / 2.0;
        out.vertices.push(middle + (r - middle).normalize() * gap);
        let x = (out.vertices.len() - 1) as u32;
        out.triangles.extend([[a, x, c], [x, b, c]]);
    }
    out
}

/// Patches tessellated apart: T-junctions, and cracks of a quarter of the weld,
/// are split edge to edge, and the product keeps its clean partitions.
#[test]
fn t_junctions_and_cracks_are_joined() {
    let root = std::env::temp_dir().join(format!("ndbg-dirty-t-{}", std::process::id()));
    let parts = product();
    write(&root.join("clean"), &parts, |_, v| v, |t| t.to_vec());
    let (reference, _) = partitions_of(&root.join("clean"), 1e-6);
    let size = 4.3;
    for (name, gap) in [("t-junctions", 0.0), ("cracks", 0.25e-6 * size)] {
        let dir = root.join(name);
        let split: Vec<_> = parts
            .iter()
            .map(|(n, m)| (*n, t_junctions(m, gap)))
            .collect();
        write(&dir, &split, |_, v| v, |t| t.to_vec());
        let (answer, notes) = partitions_of(&dir, 1e-6);
        assert_eq!(answer, reference, "{name}: {notes:?}");
        assert!(
            notes.iter().any(|n| n.contains("at T-junctions"))
                && !notes.iter().any(|n| n.contains("surface")),
            "{name}: {notes:?}"
        );
    }
}

/// The peg made wider by 1e-4 of the model size, so that it interferes with the
/// ring as a real assembled pose does: refused with the depth and the interference
/// that accepts it, and under that the clean partitions.
#[test]
fn slight_interference_is_reported_and_accepted() {
    let root = std::env::temp_dir().join(format!("ndbg-dirty-fit-{}", std::process::id()));
    let mut parts = product();
    let clean = root.join("clean");
    write(&clean, &parts, |_, v| v, |t| t.to_vec());
    let (reference, _) = partitions_of(&clean, 1e-6);
    let size = 4.3;
    let grow = 1e-4 * size;
    let q = rotation(77);
    parts[2].1.map_vertices(|v| {
        let u = q.inverse() * v;
        let axis = Vec3::new(1.5, 1.5, u.z);
        q * (axis + (u - axis) * (1.0 + grow))
    });
    let dir = root.join("interfering");
    write(&dir, &parts, |_, v| v, |t| t.to_vec());
    let d = dir.to_str().unwrap();
    let (code, out, err) = ndbg(&["partitions", d, "--json", "--quiet"]);
    assert_eq!(code, 1, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("a JSON error");
    let e = &v["error"];
    assert_eq!(e["kind"], "overlap", "{e}");
    let overlaps = e["overlaps"].as_array().unwrap();
    assert_eq!(overlaps.len(), 1, "{e}");
    assert_eq!(
        overlaps[0]["parts"],
        serde_json::json!(["peg", "ring"]),
        "{e}"
    );
    // Each side of the peg moved out by half the growth of its unit width.
    let depth = overlaps[0]["depth"].as_f64().unwrap();
    assert!(
        (depth - grow / 2.0).abs() < 1e-3 * grow,
        "{depth} vs {}",
        grow / 2.0
    );
    let accept = e["accepted_by"]["interference"].as_f64().unwrap();
    assert!(accept * size >= depth && accept * size < 4.0 * depth, "{e}");
    let (code, out, err) = ndbg(&[
        "partitions",
        d,
        "--json",
        "--quiet",
        "--interference",
        &accept.to_string(),
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let mut answer: Vec<(Vec<String>, String)> = v["partitions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            let moving = p["moving"].as_array().unwrap();
            let names = moving.iter().map(|n| n.as_str().unwrap().to_string());
            (names.collect(), p["cell"].as_str().unwrap().to_string())
        })
        .collect();
    answer.sort();
    let expected: Vec<(Vec<String>, String)> = reference
        .iter()
        .map(|(m, k)| (m.clone(), format!("{k:?}").to_lowercase()))
        .collect();
    assert_eq!(answer, expected, "{out}");
}

/// Noise of 1e-6 of the model size is absorbed by a tolerance that covers what it
/// does to directions: the normals of the unit faces (a quarter of the model) move by
/// up to ~1.5e-5, so at --tolerance 1e-4 they are the same planes.
#[test]
fn noise_below_the_tolerance_is_absorbed() {
    let root = std::env::temp_dir().join(format!("ndbg-dirty-noise-{}", std::process::id()));
    let parts = product();
    let size = 4.3;
    write(&root.join("clean"), &parts, |_, v| v, |t| t.to_vec());
    write(
        &root.join("noisy"),
        &parts,
        |k, v| v + Vec3::new(noise(k, 1), noise(k, 2), noise(k, 3)) * 1e-6 * size,
        |t| t.to_vec(),
    );
    let (reference, _) = partitions_of(&root.join("clean"), 1e-4);
    let (answer, notes) = partitions_of(&root.join("noisy"), 1e-4);
    assert_eq!(answer, reference, "{notes:?}");
}

/// The product with an eighth of the ring's triangles missing and a needle on one of
/// its edges, written to a fresh directory named by `tag`.
fn open_ring(tag: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("ndbg-dirty-{tag}-{}", std::process::id()));
    let mut parts = product();
    let ring = &mut parts[1].1;
    let cut = ring.triangles.len() / 8;
    ring.triangles.drain(..cut);
    let [a, b, _] = ring.triangles[0];
    ring.vertices
        .push((ring.vertices[a as usize] * 3.0 + ring.vertices[b as usize]) / 4.0);
    ring.triangles.push([b, a, ring.vertices.len() as u32 - 1]);
    write(&dir, &parts, |_, v| v, |t| t.to_vec());
    dir
}

/// With an eighth of the ring's triangles missing, too much to be a gap, the ring is
/// an open surface: planned so, and the plan replays with no part crossing another.
/// A needle on one of its edges (three corners on a line) is left out, with a note.
#[test]
fn a_large_hole_plans_as_a_surface_that_replays_clean() {
    let dir = open_ring("open");
    let d = dir.to_str().unwrap();
    let (code, out, err) = ndbg(&["plan", d, "--json"]);
    assert!(
        err.contains("part 'ring'") && err.contains("planned as a surface"),
        "{err}"
    );
    assert!(
        err.contains("part 'ring': left out 1 triangles of no area"),
        "{err}"
    );
    assert_eq!(code, 0, "{err}");
    let file = dir.join("plan.json");
    std::fs::write(&file, &out).unwrap();
    let (code, out, err) = ndbg(&["validate", d, file.to_str().unwrap()]);
    assert_eq!(code, 0, "{out}{err}");
    // A surface turns like a solid: the same partitions in another pose.
    let (reference, _) = partitions_of(&dir, 1e-6);
    let a = load_path(&dir);
    let s = Solved::of(&rotated(&a, rotation(5)));
    let mut turned: Vec<_> = ndbg::plan::partitions(&s.ctx())
        .into_iter()
        .map(|p| (p.moving, p.cell))
        .collect();
    turned.sort_by(|x, y| x.0.cmp(&y.0));
    assert_eq!(turned, reference);
}

/// The peg exported as two boxes that cross (objects joined without a union): one
/// mesh of two closed shells. Each is a solid of its own, and the product keeps its
/// clean partitions; the ring as four crossing bars (no corner shared, which would
/// make the mesh non-manifold) does too.
#[test]
fn crossing_shells_of_one_part_give_the_clean_partitions() {
    let root = std::env::temp_dir().join(format!("ndbg-dirty-shells-{}", std::process::id()));
    let parts = product();
    let clean = root.join("clean");
    write(&clean, &parts, |_, v| v, |t| t.to_vec());
    let (reference, _) = partitions_of(&clean, 1e-6);
    let q = rotation(77);
    let bars = |boxes: &[([f64; 3], [f64; 3])]| {
        let mut m = TriMesh::default();
        for &(lo, hi) in boxes {
            let (lo, hi) = (Vec3::from(lo), Vec3::from(hi));
            let mut b = ndbg::io::primitives::cuboid((hi - lo).to_array());
            b.map_vertices(|v| q * (v + (lo + hi) / 2.0));
            m.append(&b);
        }
        m
    };
    let mut crossed = parts.clone();
    crossed[2].1 = bars(&[
        ([1.0, 1.0, 0.0], [2.0, 2.0, 1.5]),
        ([1.0, 1.0, 0.5], [2.0, 2.0, 2.0]),
    ]);
    crossed[1].1 = bars(&[
        ([0.0, 0.0, 0.0], [3.0, 1.0, 1.0]),
        ([0.0, 2.0, 0.0], [3.0, 3.0, 1.0]),
        ([0.0, 0.5, 0.0], [1.0, 2.5, 1.0]),
        ([2.0, 0.5, 0.0], [3.0, 2.5, 1.0]),
    ]);
    let dir = root.join("crossed");
    write(&dir, &crossed, |_, v| v, |t| t.to_vec());
    let (found, notes) = partitions_of(&dir, 1e-6);
    assert!(
        !notes.iter().any(|n| n.contains("surface")),
        "every shell is a solid: {notes:?}"
    );
    // The same splits (which side is named moving follows the part volumes, and the
    // crossing bars' pieces overlap, so the ring weighs more than it holds).
    let splits = |p: &[(Vec<String>, CellKind)]| {
        let all = ["base", "peg", "ring"];
        let mut s: Vec<_> = p
            .iter()
            .map(|(m, k)| {
                let rest: Vec<String> = all
                    .iter()
                    .filter(|n| !m.iter().any(|x| x == *n))
                    .map(|n| n.to_string())
                    .collect();
                (m.clone().min(rest.clone()), m.clone().max(rest), *k)
            })
            .collect();
        s.sort_by(|a, b| (&a.0, &a.1).cmp(&(&b.0, &b.1)));
        s
    };
    assert_eq!(splits(&found), splits(&reference));
    let a = load_path(&dir);
    assert!(a.parts.iter().all(|p| p.intake != ndbg::Intake::Surface));
}

/// `m` with each triangle cut into four at its edges' midpoints.
fn subdivided(m: &TriMesh) -> TriMesh {
    let mut out = TriMesh {
        vertices: m.vertices.clone(),
        triangles: Vec::new(),
    };
    for t in &m.triangles {
        let [a, b, c] = t.map(|i| m.vertices[i as usize]);
        let k = out.vertices.len() as u32;
        out.vertices
            .extend([(a + b) / 2.0, (b + c) / 2.0, (c + a) / 2.0]);
        let (ab, bc, ca) = (k, k + 1, k + 2);
        out.triangles
            .extend([[t[0], ab, ca], [ab, t[1], bc], [ca, bc, t[2]], [ab, bc, ca]]);
    }
    out
}

/// The DBG of every cell at its site, and at directions anywhere, is the one every
/// pair of pieces gives: the surface's faces are culled by groups (touching groups
/// split once, apart ones bounded by their hulls' cone) and never lose a pair.
#[test]
fn a_surfaces_culled_pairs_give_the_blocking_of_every_piece_pair() {
    use ndbg::geom::{blocking_cone_apart, separation, separation_by_axes, PairRelation};
    // Every part open and finely cut, its corners moved by up to 1e-6 along each axis
    // (within the tolerance; its faces then tilt by more than the angle, so they are
    // not merged into polygons): hundreds of faces near each other, nearly coplanar
    // ones among them.
    let dir = std::env::temp_dir().join(format!("ndbg-dirty-culled-{}", std::process::id()));
    let parts: Vec<(&str, TriMesh)> = product()
        .into_iter()
        .map(|(name, m)| {
            let mut fine = subdivided(&subdivided(&m));
            let cut = fine.triangles.len() / 8;
            fine.triangles.drain(..cut);
            for (k, v) in fine.vertices.iter_mut().enumerate() {
                *v += Vec3::new(noise(k, 1), noise(k, 2), noise(k, 3)) * 1e-6;
            }
            (name, fine)
        })
        .collect();
    write(&dir, &parts, |_, v| v, |t| t.to_vec());
    let a = load_path(&dir);
    assert!(
        a.notes
            .iter()
            .filter(|n| n.contains("planned as a surface"))
            .count()
            == 3
    );
    let tol = a.tolerance;
    let n = ndbg::blocking::Ndbg::build(&a, tol).unwrap();
    let mut cones = Vec::new();
    for (i, p) in a.parts.iter().enumerate() {
        for (j, q) in a.parts.iter().enumerate() {
            for x in p.pieces.iter().filter(|_| i != j) {
                for y in &q.pieces {
                    let apart = match (x.parry(), y.parry()) {
                        (Some(sx), Some(sy)) => separation(&sx, &sy, Vec3::ZERO, &tol),
                        _ => separation_by_axes(x, y, &tol),
                    };
                    if let Some(PairRelation::Blocks(c)) = blocking_cone_apart(x, y, &tol, apart) {
                        cones.push((i as u32, j as u32, c));
                    }
                }
            }
        }
    }
    let every_pair = |d: Vec3, side: Vec3| {
        let mut arcs: Vec<(u32, u32)> = cones
            .iter()
            .filter(|(_, _, c)| c.contains_beside(d, side, tol.angle()))
            .map(|&(i, j, _)| (i, j))
            .collect();
        arcs.dedup();
        arcs
    };
    for c in n.cells() {
        let site = c.site();
        let dbg = &n.dbgs()[c.dbg() as usize];
        assert_eq!(
            dbg.arcs(),
            every_pair(site.point, site.side),
            "{:?} cell",
            c.kind()
        );
    }
    for seed in 0..200 {
        let d = direction(seed);
        assert_eq!(n.dbg_at(d).arcs(), every_pair(d, Vec3::ZERO), "along {d:?}");
    }
    let pieces: usize = a.parts.iter().map(|p| p.pieces.len()).sum();
    assert!(pieces > 500, "hundreds of faces to cull: {pieces}");
}
