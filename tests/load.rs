//! Loaders: every input form, every kind of bad input, and the shared SGAL puzzles.

mod common;

use common::*;
use ndbg::io::{load, LoadOptions};
use std::path::Path;

fn err(path: &Path) -> String {
    match load(path, &LoadOptions::default()) {
        Ok(_) => panic!("{} loaded but should fail", path.display()),
        Err(e) => e.to_string(),
    }
}

const CUBE_OBJ: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n\\
f 1 3 4\nf 1 4 2\nf 5 6 8\nf 5 8 7\nf 1 2 6\nf 1 6 5\nf 3 7 8\nf 3 8 4\nf 1 5 7\nf 1 7 3\nf 2 4 8\nf 2 8 6\n";

fn cube_obj(offset: f64) -> String {
    CUBE_OBJ
        .replace("\\\n", "\n")
        .lines()
        .map(|l| match l.strip_prefix("v ") {
            Some(v) => {
                let c: Vec<f64> = v.split(' ').map(|x| x.parse().unwrap()).collect();
                format!("v {} {} {}\n", c[0] + offset, c[1], c[2])
            }
            None => format!("{l}\n"),
        })
        .collect()
}

/// The unit cube at `offset` as a triangle soup (corner coordinates).
fn cube_triangles(offset: f64) -> Vec<[[f64; 3]; 3]> {
    let obj = cube_obj(offset);
    let parse = |l: &str| -> Vec<f64> { l.split(' ').map(|x| x.parse().unwrap()).collect() };
    let v: Vec<Vec<f64>> = obj
        .lines()
        .filter_map(|l| l.strip_prefix("v "))
        .map(parse)
        .collect();
    obj.lines()
        .filter_map(|l| l.strip_prefix("f "))
        .map(|f| {
            let i: Vec<usize> = parse(f).iter().map(|&k| k as usize - 1).collect();
            [0, 1, 2].map(|k| [v[i[k]][0], v[i[k]][1], v[i[k]][2]])
        })
        .collect()
}

fn ascii_stl(offset: f64) -> String {
    let mut s = String::from("solid cube\n");
    for t in cube_triangles(offset) {
        s.push_str(" facet normal 0 0 0\n  outer loop\n");
        for p in t {
            s.push_str(&format!("   vertex {} {} {}\n", p[0], p[1], p[2]));
        }
        s.push_str("  endloop\n endfacet\n");
    }
    s + "endsolid cube\n"
}

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("ndbg-load-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Each bundled model as a URDF, a manifest, and its meshes alone in a folder; its
/// own folder, holding the manifest, is the manifest.
#[test]
fn bundled_models_load_in_every_form() {
    for m in ["flashlight", "pen", "peg_in_hole", "t_peg", "rings"] {
        let manifest = load_path(&repo(&format!("meshes/{m}/assembly.json")));
        let own = load_path(&repo(&format!("meshes/{m}")));
        assert_eq!(own.part_names(), manifest.part_names(), "{m}");
        assert!(
            own.notes[0].contains("read as its manifest"),
            "{m}: {:?}",
            own.notes
        );
        let meshes = tmp(m);
        for f in std::fs::read_dir(repo(&format!("meshes/{m}"))).unwrap() {
            let f = f.unwrap().path();
            if f.extension().is_some_and(|e| e == "obj") {
                std::fs::copy(&f, meshes.join(f.file_name().unwrap())).unwrap();
            }
        }
        let folder = load_path(&meshes);
        std::fs::remove_dir_all(&meshes).unwrap();
        let urdf = load_path(&repo(&format!("urdf/{m}.urdf")));
        let sorted = |a: &ndbg::Assembly| {
            let mut n = a.part_names();
            n.sort();
            n
        };
        assert_eq!(urdf.part_names(), manifest.part_names(), "{m}");
        for a in [&folder, &urdf] {
            assert_eq!(sorted(a), sorted(&manifest), "{m}");
            assert_eq!(a.piece_count(), manifest.piece_count(), "{m}");
        }
    }
    // A folder's manifest brings its tolerances.
    let toleranced = load_path(&repo("meshes/stack_toleranced"));
    assert!(toleranced.variation.is_some());
    let stack = load_path(&repo("urdf/stack.urdf"));
    assert_eq!(stack.parts.len(), 12);
    let (lo, hi) = stack.bounds();
    // Millimetre meshes scaled to metres: the base plate is 120 mm wide.
    assert!(((hi.x - lo.x) - 0.12).abs() < 1e-9, "{lo:?} {hi:?}");
    assert!(stack.notes.is_empty());
}

#[test]
fn stl_ascii_and_binary_and_obj_folders_load() {
    let d = tmp("stl");
    std::fs::write(d.join("a.stl"), ascii_stl(0.0)).unwrap();
    let mesh = stl_io_cube(2.0);
    let mut f = std::fs::File::create(d.join("b.stl")).unwrap();
    stl_io::write_stl(&mut f, mesh.iter()).unwrap();
    std::fs::write(d.join("c.obj"), cube_obj(4.0)).unwrap();
    let a = load_path(&d);
    assert_eq!(a.part_names(), vec!["a", "b", "c"]);
    for p in &a.parts {
        assert_eq!(p.pieces.len(), 1);
        assert!((a.tolerance.to_user_volume(p.pieces[0].volume()) - 1.0).abs() < 1e-9);
    }
}

fn stl_io_cube(offset: f64) -> Vec<stl_io::Triangle> {
    cube_triangles(offset)
        .into_iter()
        .map(|t| stl_io::Triangle {
            normal: stl_io::Vector::new([0.0, 0.0, 0.0]),
            vertices: t.map(|p| stl_io::Vector::new(p.map(|x| x as f32))),
        })
        .collect()
}

#[test]
fn bad_input_gives_clear_errors() {
    let d = tmp("bad");
    assert!(err(&d.join("missing.urdf")).contains("no such file"));
    std::fs::write(d.join("broken.json"), "{ not json").unwrap();
    assert!(err(&d.join("broken.json")).contains("malformed manifest"));
    std::fs::write(d.join("broken.urdf"), "<robot><link></robot>").unwrap();
    assert!(err(&d.join("broken.urdf")).contains("malformed URDF"));

    let open = tmp("open");
    let text = cube_obj(0.3)
        .lines()
        .take(19)
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(open.join("open.obj"), &text).unwrap();
    // An open mesh is no solid: it is planned as a surface, and a note says why,
    // naming the open edge by its ends as the file has them.
    let a = load_path(&open);
    let note = a
        .notes
        .iter()
        .find(|n| n.contains("part 'open'") && n.contains("planned as a surface"))
        .unwrap_or_else(|| panic!("{:?}", a.notes));
    let ends = note
        .split("open: edge (")
        .nth(1)
        .and_then(|rest| rest.split(") has no opposite edge").next())
        .unwrap_or_else(|| panic!("{note}"));
    let file: Vec<Vec<f64>> = text
        .lines()
        .filter_map(|l| l.strip_prefix("v "))
        .map(|v| v.split(' ').map(|x| x.parse().unwrap()).collect())
        .collect();
    for end in ends.split(")–(") {
        let p: Vec<f64> = end.split(", ").map(|x| x.parse().unwrap()).collect();
        assert!(file.contains(&p), "{end} is no vertex of the file: {note}");
    }
    // The five faces left, each a square (its two triangles in one plane).
    let pieces = &a.parts[0].pieces;
    assert!(
        pieces
            .iter()
            .all(|p| p.is_flat() && p.vertices().len() == 4),
        "{pieces:?}"
    );
    assert_eq!(pieces.len(), 5);

    let nan = tmp("nan");
    std::fs::write(
        nan.join("nan.obj"),
        cube_obj(0.0).replacen("v 0 0 0", "v NaN 0 0", 1),
    )
    .unwrap();
    let e = err(&nan);
    assert!(e.contains("not finite"), "{e}");

    let empty = tmp("empty");
    std::fs::write(empty.join("e.obj"), "v 0 0 0\n").unwrap();
    assert!(err(&empty).contains("no triangles"));

    let nonconvex = tmp("nonconvex");
    std::fs::write(
        nonconvex.join("u.obj"),
        std::fs::read_to_string(repo("meshes/rings/ring_a.obj"))
            .unwrap()
            .replace("o ring_a_1\n", "")
            .replace("o ring_a_2\n", "")
            .replace("o ring_a_3\n", ""),
    )
    .unwrap();
    // Its pieces share faces: one mesh of them is non-manifold, so a surface.
    let a = load_path(&nonconvex);
    assert!(
        a.notes
            .iter()
            .any(|n| n.contains("non-manifold") && n.contains("surface")),
        "{:?}",
        a.notes
    );

    std::fs::write(
        d.join("dup.json"),
        r#"{"parts": [{"name": "x", "mesh": "c.obj"}, {"name": "x", "mesh": "c.obj"}]}"#,
    )
    .unwrap();
    std::fs::write(d.join("c.obj"), cube_obj(0.0)).unwrap();
    assert!(err(&d.join("dup.json")).contains("duplicate part name"));

    std::fs::write(d.join("pkg.urdf"), r#"<robot name="r"><link name="a"><collision><geometry><mesh filename="package://nowhere_pkg/a.obj"/></geometry></collision></link></robot>"#).unwrap();
    let e = err(&d.join("pkg.urdf"));
    assert!(e.contains("cannot resolve") && e.contains("'a'"), "{e}");

    std::fs::write(d.join("joint.urdf"), r#"<robot name="r"><link name="a"/><joint name="j" type="fixed"><parent link="a"/><child link="ghost"/></joint></robot>"#).unwrap();
    assert!(err(&d.join("joint.urdf")).contains("unknown link 'ghost'"));
}

#[test]
fn overlapping_parts_are_reported_with_both_names_and_depth() {
    let d = tmp("overlap");
    std::fs::write(d.join("a.obj"), cube_obj(0.0)).unwrap();
    std::fs::write(d.join("b.obj"), cube_obj(0.5)).unwrap();
    let a = load_path(&d);
    let e = ndbg::blocking::Ndbg::build(&a, a.tolerance)
        .err()
        .expect("overlap")
        .to_string();
    assert!(
        e.contains("'a'") && e.contains("'b'") && e.contains("5.000e-1"),
        "{e}"
    );
}

#[test]
fn urdf_primitives_and_non_fixed_joints() {
    let d = tmp("prim");
    std::fs::write(
        d.join("p.urdf"),
        r#"<robot name="prims">
  <link name="base"><collision><geometry><box size="4 4 1"/></geometry></collision></link>
  <link name="post"><collision><origin xyz="0 0 1"/><geometry><cylinder radius="0.5" length="1"/></geometry></collision></link>
  <link name="ball"><visual><origin xyz="0 0 2"/><geometry><sphere radius="0.5"/></geometry></visual></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="post"/><origin xyz="0 0 0"/><axis xyz="0 0 1"/><limit lower="0" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="fixed"><parent link="post"/><child link="ball"/><origin xyz="0 0 0.5"/></joint>
</robot>"#,
    )
    .unwrap();
    let a = load_path(&d.join("p.urdf"));
    assert_eq!(a.part_names(), vec!["base", "post", "ball"]);
    assert_eq!(a.notes.len(), 1, "{:?}", a.notes);
    let (lo, hi) = a.bounds();
    assert!(
        (hi.z - 3.0).abs() < 1e-9 && (lo.z + 0.5).abs() < 1e-9,
        "{lo:?} {hi:?}"
    );
}

#[test]
fn sgal_puzzles_load_with_the_stated_counts() {
    let Some(data) = shared_data() else { return };
    let puzzles = sgal_puzzles(&data);
    assert_eq!(puzzles.len(), 16);
    for (dir, entry) in puzzles {
        let a = load_path(&data.join(format!("sgal/{dir}/assembly.json")));
        assert_eq!(
            a.parts.len() as u64,
            entry["parts"].as_u64().unwrap(),
            "{dir}"
        );
        assert_eq!(
            a.piece_count() as u64,
            entry["convex_pieces"].as_u64().unwrap(),
            "{dir}"
        );
        assert_eq!(
            a.triangle_count() as u64,
            entry["triangles"].as_u64().unwrap(),
            "{dir}"
        );
    }
}
