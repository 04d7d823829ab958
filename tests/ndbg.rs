//! The NDBG against independent geometry: parry sweeps, rotations, known answers.

mod common;

use common::*;
use ndbg::blocking::{CellKind, Ndbg, Pairs};
use ndbg::geom::Vec3;
use ndbg::plan::{partitions, Context, Partition};
use ndbg::Assembly;
use std::collections::BTreeSet;

fn build(a: &Assembly) -> Ndbg {
    Ndbg::build(a, a.tolerance).unwrap()
}

fn parts_of(a: &Assembly, n: &Ndbg) -> Vec<Partition> {
    let (names, weights) = (a.part_names(), a.part_volumes());
    partitions(&Context::new(n, &names, &weights))
}

fn moving_sets(p: &[Partition]) -> BTreeSet<Vec<String>> {
    p.iter()
        .map(|p| {
            let mut m = p.moving.clone();
            m.sort();
            m
        })
        .collect()
}

/// Small SGAL puzzles (fast enough to rotate 20 times).
fn small_sgal() -> Vec<(String, Assembly)> {
    let Some(data) = shared_data() else {
        return Vec::new();
    };
    [
        "cage",
        "cage_all_on",
        "split_star_decomposed",
        "peg_in_the_hole_decomposed",
        "knot",
    ]
    .iter()
    .map(|m| {
        (
            m.to_string(),
            load_path(&data.join(format!("sgal/{m}/assembly.json"))),
        )
    })
    .collect()
}

#[test]
fn dbg_agrees_with_swept_hull_penetration_away_from_boundaries() {
    let mut compared = 0;
    for (name, a) in bundled().into_iter().chain(small_sgal()) {
        let n = build(&a);
        let reach = a.tolerance.sweep_length();
        let tol = a.tolerance;
        for seed in 0..40 {
            let d = direction(seed + 1000);
            // Only directions clearly inside or outside every cone.
            if n.boundary_distance(d) < 1e-3 {
                continue;
            }
            let dbg = n.dbg_at(d);
            for i in 0..a.parts.len() {
                for j in 0..a.parts.len() {
                    if i == j {
                        continue;
                    }
                    let within = 2.0 * tol.length();
                    let swept = ndbg::validate::part_sweep_depth(
                        &a,
                        i,
                        j,
                        ndbg::validate::Leg::Slide {
                            start: Default::default(),
                            by: d * reach,
                        },
                        within,
                    ) > within;
                    let arc = dbg.arcs().binary_search(&(i as u32, j as u32)).is_ok();
                    assert_eq!(
                        arc, swept,
                        "{name}: {} blocked by {} along {d:?}",
                        a.parts[i].name, a.parts[j].name
                    );
                    compared += 1;
                }
            }
        }
    }
    assert!(compared > 500, "too few directions compared: {compared}");
}

#[test]
fn rotations_preserve_cells_and_partitions() {
    for (name, a) in bundled().into_iter().chain(small_sgal()) {
        let n = build(&a);
        let (counts, sets) = (n.counts(), moving_sets(&parts_of(&a, &n)));
        for seed in 0..20 {
            let r = rotated(&a, rotation(seed));
            let nr = build(&r);
            let c = nr.counts();
            assert_eq!(
                (c.vertices, c.edges, c.faces),
                (counts.vertices, counts.edges, counts.faces),
                "{name}: cell counts change under rotation {seed}"
            );
            assert_eq!(
                moving_sets(&parts_of(&r, &nr)),
                sets,
                "{name}: partitions change under rotation {seed}"
            );
        }
    }
}

#[test]
fn exact_fits_are_free_only_along_their_axis() {
    for (model, part) in [("peg_in_hole", "peg"), ("t_peg", "t_peg")] {
        let a = load_path(&repo(&format!("meshes/{model}/assembly.json")));
        for seed in 0..5 {
            let q = rotation(seed + 77);
            let r = rotated(&a, q);
            let n = build(&r);
            let p = parts_of(&r, &n);
            assert_eq!(p.len(), 1, "{model}: {p:?}");
            assert_eq!(p[0].moving, vec![part.to_string()]);
            assert_eq!(p[0].cell, CellKind::Vertex);
            let axis = q * Vec3::Z;
            assert!(
                (Vec3::from(p[0].direction) - axis).length() < 1e-9,
                "{model}: {:?}",
                p[0].direction
            );
            // A thousandth of a radian off the axis, the peg is blocked.
            let off = (axis + q * Vec3::X * 1e-3).normalize();
            let peg = r.parts.iter().position(|x| x.name == part).unwrap() as u32;
            assert!(n.dbg_at(off).arcs().iter().any(|&(i, _)| i == peg));
        }
    }
}

#[test]
fn a_block_in_a_slot_slides_along_an_arc() {
    use ndbg::io::{build_assembly, primitives::cuboid, LoadOptions, RawPart};
    let boxed = |lo: [f64; 3], hi: [f64; 3]| {
        let mut m = cuboid([hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]]);
        let c = (Vec3::from(lo) + Vec3::from(hi)) / 2.0;
        m.map_vertices(|v| v + c);
        m
    };
    let slot = vec![
        boxed([0.0, -2.0, -1.0], [10.0, 2.0, 0.0]),
        boxed([0.0, -2.0, 0.0], [10.0, -1.0, 1.0]),
        boxed([0.0, 1.0, 0.0], [10.0, 2.0, 1.0]),
    ];
    let block = boxed([2.0, -1.0, 0.0], [4.0, 1.0, 1.0]);
    let mut mesh = ndbg::geom::TriMesh::default();
    slot.iter().for_each(|p| mesh.append(p));
    let raw = vec![
        RawPart {
            name: "slot".into(),
            source: "test".into(),
            mesh,
            pieces: slot,
            pieces_from_groups: false,
            axes: Vec::new(),
        },
        RawPart {
            name: "block".into(),
            source: "test".into(),
            mesh: block,
            pieces: Vec::new(),
            pieces_from_groups: false,
            axes: Vec::new(),
        },
    ];
    let a = build_assembly("slot".into(), raw, Vec::new(), &LoadOptions::default()).unwrap();
    for seed in 0..5 {
        let q = rotation(seed + 5);
        let r = rotated(&a, q);
        let n = build(&r);
        let p = parts_of(&r, &n);
        assert_eq!(p.len(), 1);
        assert_eq!(p[0].moving, vec!["block".to_string()]);
        assert_eq!(p[0].cell, CellKind::Edge, "the free set is an arc");
        let d = q.inverse() * Vec3::from(p[0].direction);
        assert!(d.y.abs() < 1e-9 && d.z >= -1e-9, "{d:?}");
    }
}

#[test]
fn flashlight_partitions_are_the_papers_four() {
    let a = load_path(&repo("meshes/flashlight/assembly.json"));
    let got = moving_sets(&parts_of(&a, &build(&a)));
    let want: BTreeSet<Vec<String>> = [
        vec!["cap"],
        vec!["handle"],
        vec!["cap", "stick"],
        vec!["handle", "stick"],
    ]
    .iter()
    .map(|v| v.iter().map(|s| s.to_string()).collect())
    .collect();
    assert_eq!(got, want);
}

#[test]
fn sgal_single_part_axis_freedom_matches_the_converter() {
    let Some(data) = shared_data() else { return };
    let axes = [
        ("+x", Vec3::X),
        ("-x", Vec3::NEG_X),
        ("+y", Vec3::Y),
        ("-y", Vec3::NEG_Y),
        ("+z", Vec3::Z),
        ("-z", Vec3::NEG_Z),
    ];
    for (dir, entry) in sgal_puzzles(&data) {
        if dir.starts_with("stick_maze_16") || dir.starts_with("stick_maze_32") {
            continue; // the same answers as N = 4, 8 (checked through the CLI test)
        }
        let a = load_path(&data.join(format!("sgal/{dir}/assembly.json")));
        let n = build(&a);
        let stated = &entry["converter_single_part_free_axis_translations"];
        for (i, part) in a.parts.iter().enumerate() {
            for (label, axis) in axes {
                let free = !n.dbg_at(axis).arcs().iter().any(|&(b, _)| b == i as u32);
                let listed = stated[&part.name]
                    .as_array()
                    .map(|l| l.iter().any(|x| x == label))
                    .unwrap_or(false);
                assert_eq!(free, listed, "{dir}: part {} along {label}", part.name);
            }
        }
    }
}

#[test]
fn sgal_stick_maze_separates_only_p15_along_y() {
    let Some(data) = shared_data() else { return };
    for n in [4, 8] {
        let a = load_path(&data.join(format!("sgal/stick_maze_{n}_separable/assembly.json")));
        let p = parts_of(&a, &build(&a));
        assert_eq!(
            moving_sets(&p),
            BTreeSet::from([vec!["p15".to_string()]]),
            "N = {n}"
        );
        assert!(
            (Vec3::from(p[0].direction) - Vec3::Y).length() < 1e-9,
            "{:?}",
            p[0].direction
        );
        let a = load_path(&data.join(format!("sgal/stick_maze_{n}_interlocked/assembly.json")));
        assert!(parts_of(&a, &build(&a)).is_empty(), "N = {n} interlocked");
    }
}

#[test]
fn split_star_partitions_do_not_depend_on_the_decomposition() {
    let Some(data) = shared_data() else { return };
    let sets: Vec<_> = [
        "split_star_decomposed",
        "split_star_decomposed-5",
        "split_star_decomposed-8",
    ]
    .iter()
    .map(|m| {
        let a = load_path(&data.join(format!("sgal/{m}/assembly.json")));
        let n = build(&a);
        (
            moving_sets(&parts_of(&a, &n)),
            n.counts().faces,
            n.dbgs().len(),
        )
    })
    .collect();
    assert!(!sets[0].0.is_empty());
    assert!(sets.windows(2).all(|w| w[0] == w[1]), "{sets:?}");
}

/// The lazy arrangement (contacts first, distant pairs where they change a cell)
/// finds exactly the partitions of the full one, and every cell DBG it reports (found
/// by the crossing rule along the arrangement) is the exact DBG evaluated from scratch
/// at the cell's point (beside it, for a face), on every bundled and SGAL model.
#[test]
fn lazy_arrangement_gives_the_full_answers() {
    let mut models = bundled();
    if let Some(data) = shared_data() {
        for (dir, _) in sgal_puzzles(&data) {
            models.push((
                dir.clone(),
                load_path(&data.join(format!("sgal/{dir}/assembly.json"))),
            ));
        }
    }
    for (name, a) in models {
        assert_lazy_is_full(&name, &a);
    }
}

/// [`lazy_arrangement_gives_the_full_answers`] for one model.
fn assert_lazy_is_full(name: &str, a: &Assembly) {
    let tol = a.tolerance;
    let build = |pairs| {
        Ndbg::build_with(
            a,
            tol,
            pairs,
            std::sync::Arc::new(ndbg::blocking::Translation),
        )
        .unwrap()
    };
    let (lazy, full) = (build(Pairs::Lazy), build(Pairs::All));
    assert_eq!(
        moving_sets(&parts_of(a, &lazy)),
        moving_sets(&parts_of(a, &full)),
        "{name}: partitions differ"
    );
    assert!(lazy.regions().len() <= full.regions().len(), "{name}");
    for c in lazy.cells() {
        assert_eq!(
            lazy.dbgs()[c.dbg() as usize],
            full.dbg_beside(c.site().point, c.site().side),
            "{name}: the DBG at a {:?} point",
            c.kind()
        );
    }
}

/// Translates of one cube, some touching and some apart, at several scales: the
/// lazy arrangement, whose distant cones translates share (one stand-in pair per
/// shape pair and offset), gives the full arrangement's answers, where every pair's
/// cone is its own; and so does the same grid turned off the axes, where rounding
/// leaves no two cubes translates to the bit and nothing is shared.
#[test]
fn translates_sharing_distant_cones_give_the_full_answers() {
    let cube = voxel_mesh(&[[0, 0, 0]]);
    let at = [0.0, 1.0, 2.5, 4.0];
    for (seed, scale) in [(0u64, 1e-6), (0, 1.0), (0, 1e6), (5, 1.0)] {
        let q = if seed == 0 {
            parry3d_f64::glamx::DQuat::IDENTITY
        } else {
            rotation(seed)
        };
        let dir = std::env::temp_dir().join(format!(
            "ndbg-translates-{seed}-{scale}-{}",
            std::process::id()
        ));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        for (k, [x, y, z]) in (0..27).map(|k| (k, [at[k % 3], at[k / 3 % 3 + 1], at[k / 9]])) {
            let mut obj = String::new();
            for v in &cube.vertices {
                let p = q * (*v + Vec3::new(x, y, z)) * scale;
                obj += &format!("v {} {} {}\n", p.x, p.y, p.z);
            }
            for t in &cube.triangles {
                obj += &format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
            }
            std::fs::write(dir.join(format!("c{k:02}.obj")), obj).unwrap();
        }
        let a = load_path(&dir);
        assert_eq!(a.parts.len(), 27);
        assert_lazy_is_full(&format!("translates turned by {seed} at scale {scale}"), &a);
        let _ = std::fs::remove_dir_all(&dir);
    }
}

/// Faces are records: their boundary cycles number F + C − 1 over the C components
/// with edges (Euler's formula V − E + F = 1 + C on the sphere), every half-edge is
/// on exactly one cycle, and a face is one cell where its boundary agrees (fewer face
/// cells than edge sides wherever a face has more than one edge).
#[test]
fn face_records_satisfy_eulers_formula() {
    let mut merged = 0;
    for (name, a) in bundled().into_iter().chain(small_sgal()) {
        if a.planar {
            continue;
        }
        let n = build(&a);
        let arr = n.arrangement();
        let mut on_edge = vec![false; arr.vertices().len()];
        for e in arr.edges() {
            for v in e.ends {
                on_edge[v as usize] = true;
            }
        }
        let isolated = on_edge.iter().filter(|x| !**x).count();
        let with_edges = arr.components() - isolated;
        if !arr.edges().is_empty() {
            assert_eq!(
                arr.faces().len() + 1,
                arr.face_count() + with_edges,
                "{name}: cycles against Euler's formula"
            );
        }
        let mut half_edges: Vec<(u32, bool)> = arr.faces().iter().flatten().copied().collect();
        half_edges.sort_unstable();
        let expected: Vec<(u32, bool)> = (0..arr.edges().len() as u32)
            .flat_map(|e| [(e, false), (e, true)])
            .collect();
        assert_eq!(half_edges, expected, "{name}: every half-edge on one cycle");
        let face_cells = n
            .cells()
            .iter()
            .filter(|c| c.kind() == CellKind::Face)
            .count();
        assert!(face_cells >= arr.faces().len().min(1), "{name}");
        merged += 2 * arr.edges().len() - face_cells.min(2 * arr.edges().len());
        // Every site of a face cell has the cell's DBG.
        for c in n.cells().iter().filter(|c| c.kind() == CellKind::Face) {
            for s in c.sites() {
                assert_eq!(
                    n.dbg_beside(s.point, s.side),
                    n.dbgs()[c.dbg() as usize],
                    "{name}"
                );
            }
        }
    }
    assert!(merged > 0);
}

/// The infinitesimal NDBG (contacts alone, [`ndbg::blocking::Local`]) frees whatever a
/// translation to infinity frees: every partition's subassembly leaves along its
/// direction there too, and local motion gives at least as many partitions.
#[test]
fn local_motion_frees_every_partition_of_translation() {
    let mut checked = 0;
    for (name, a) in bundled().into_iter().chain(small_sgal()) {
        let global = build(&a);
        let local = Ndbg::build_with(
            &a,
            a.tolerance,
            Pairs::Lazy,
            std::sync::Arc::new(ndbg::blocking::Local),
        )
        .unwrap();
        assert!(local.regions().len() <= global.regions().len(), "{name}");
        let names = a.part_names();
        let index = |n: &String| names.iter().position(|x| x == n).unwrap() as u32;
        for p in parts_of(&a, &global) {
            let moving: Vec<u32> = p.moving.iter().map(index).collect();
            let dbg = local.dbg_at(Vec3::from(p.direction));
            assert!(
                !dbg.arcs()
                    .iter()
                    .any(|(x, y)| moving.contains(x) && !moving.contains(y)),
                "{name}: {:?} is blocked locally along {:?}",
                p.moving,
                p.direction
            );
            checked += 1;
        }
    }
    assert!(checked > 10, "{checked}");
}

/// Open sheets in one plane, two overlapping and a third touching one along an edge:
/// surfaces that touch but never cross, so they are in contact and block each other
/// in no direction. Their contact cones (a face and its opposite) are dropped before
/// the arrangement, the contacts kept: at scales 1e-6, 1 and 1e6 and rotated.
#[test]
fn sheets_in_one_plane_touch_and_block_nothing() {
    let square = |corners: [[f64; 3]; 4]| ndbg::geom::TriMesh {
        vertices: corners.iter().map(|c| Vec3::from_array(*c)).collect(),
        triangles: vec![[0, 1, 2], [0, 2, 3]],
    };
    let dir = std::env::temp_dir().join(format!("ndbg-sheets-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let sheets = [
        square([
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
        ]),
        square([
            [0.5, 0.0, 0.0],
            [1.5, 0.0, 0.0],
            [1.5, 1.0, 0.0],
            [0.5, 1.0, 0.0],
        ]),
        square([
            [1.5, 0.0, 0.0],
            [2.5, 0.0, 0.0],
            [2.5, 1.0, 0.0],
            [1.5, 1.0, 0.0],
        ]),
    ];
    for (k, s) in sheets.iter().enumerate() {
        std::fs::write(dir.join(format!("s{k}.obj")), obj(s)).unwrap();
    }
    for scale in [1e-6, 1.0, 1e6] {
        let options = ndbg::io::LoadOptions {
            scale,
            ..Default::default()
        };
        let loaded = ndbg::io::load(&dir, &options).unwrap();
        for a in [loaded.clone(), rotated(&loaded, rotation(scale.to_bits()))] {
            let n = build(&a);
            assert_eq!(n.contacts(), &[(0, 1), (1, 2)], "scale {scale}");
            assert!(n.regions().is_empty(), "{} regions", n.regions().len());
            for k in 0..200 {
                let d = direction(k);
                assert!(
                    n.dbg_at(d).arcs().is_empty(),
                    "blocked along {d:?}, scale {scale}"
                );
            }
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A walk that takes the sites of a walk over the first regions as known (their DBGs
/// then, with the arcs of the regions since) gives every site the DBG a walk from
/// scratch gives; and most of its sites are known, so the known path is what ran.
#[test]
fn known_sites_keep_their_dbgs_as_regions_join() {
    use ndbg::blocking::{walk, Known, Region};
    use ndbg::sphere::{Arrangement, ConeIndex, DirectionSpace, Sphere};
    let mut models = bundled();
    models.push(("gearbox".into(), load_path(&repo("urdf/gearbox.urdf"))));
    let (mut sites, mut known_sites) = (0, 0);
    for (name, a) in models {
        let n = build(&a);
        let tol = n.tolerance();
        let parts = a.parts.len() as u32;
        let arranged = |regions: &[Region], earlier: Option<&Arrangement>| {
            let cones: Vec<_> = regions.iter().map(|r| &r.cone).collect();
            let unions: Vec<u32> = regions
                .iter()
                .map(|r| r.blocked * parts + r.blocker)
                .collect();
            let index = ConeIndex::build(&cones, tol.box_margin(), tol.near_boundary());
            (Sphere.arrange(&cones, &unions, tol, earlier), index)
        };
        for first in [n.regions().len() * 9 / 10, n.regions().len() * 49 / 50] {
            let (before, index) = arranged(&n.regions()[..first], None);
            let then = walk(
                &before,
                &n.regions()[..first],
                &index,
                tol,
                &Known::default(),
            );
            let known = Known::of(then.iter(), first);
            let (after, index) = arranged(n.regions(), Some(&before));
            let fresh = walk(&after, n.regions(), &index, tol, &Known::default());
            let walked = walk(&after, n.regions(), &index, tol, &known);
            let key = |s: &ndbg::blocking::Sampled| {
                let bits = |v: Vec3| v.to_array().map(f64::to_bits);
                (bits(s.site.point), bits(s.site.side))
            };
            let then: std::collections::HashSet<_> = then.iter().map(key).collect();
            assert_eq!(fresh.len(), walked.len(), "{name}");
            for (f, w) in fresh.iter().zip(&walked) {
                assert_eq!(
                    f.dbg, w.dbg,
                    "{name}: {first} regions first, a {:?} site",
                    f.kind
                );
            }
            sites += fresh.len();
            known_sites += fresh.iter().filter(|s| then.contains(&key(s))).count();
        }
    }
    assert!(
        4 * known_sites > sites,
        "{known_sites} of {sites} sites known"
    );
}
