//! The prismatic form-closure grasp of order 1 (`ndbg grasp`, Wilson & Latombe §6):
//! with its fingers rebuilt as a gripper part from the report alone (a point-plane
//! contact each), no subassembly can translate relative to the rest and the fingers
//! along any of several hundred directions, each DBG evaluated from scratch there; and
//! fingers touch only faces nothing covers.

mod common;

use common::*;
use ndbg::blocking::{Local, Ndbg, Pairs};
use ndbg::geom::{ConvexPiece, TriMesh, Vec3};
use ndbg::model::{Intake, Part, PartSet};
use ndbg::plan::{grasp, Grasp};
use ndbg::{graph, Assembly};

/// `a` with the fingers of `g` as one more part: a tiny tetrahedron each, standing
/// on the plane through its point across its normal.
fn held(a: &Assembly, g: &Grasp) -> Assembly {
    let height = 8.0 * a.tolerance.contact();
    let pieces: Vec<ConvexPiece> = g
        .fingers
        .iter()
        .map(|f| {
            let n = Vec3::from(f.normal);
            let mut p = a.frame.to_model(Vec3::from(f.point));
            if a.planar {
                // A 2D finger's point is reported in the plane; the prisms lie above it.
                let (lo, hi) = a
                    .parts
                    .iter()
                    .flat_map(|q| &q.pieces)
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), q| {
                        (lo.min(q.bounds().0.z), hi.max(q.bounds().1.z))
                    });
                p.z = (lo + hi) / 2.0;
            }
            let (u, v) = ndbg::geom::basis(n);
            let r = 2.0 * height;
            ConvexPiece::hull(&[p + u * r, p + v * r, p - (u + v) * r, p + n * height]).unwrap()
        })
        .collect();
    let mut b = a.clone();
    let mut mesh = TriMesh::default();
    pieces.iter().for_each(|q| mesh.append(&q.as_mesh()));
    b.parts.push(Part {
        name: "fingers".into(),
        mesh,
        pieces,
        intake: Intake::Given,
        repairs: 0,
        axes: Vec::new(),
    });
    b
}

fn directions(planar: bool) -> Vec<Vec3> {
    let k = 400;
    let mut dirs: Vec<Vec3> = (0..k)
        .map(|i| {
            if planar {
                let t = std::f64::consts::TAU * (i as f64 + 0.37) / k as f64;
                Vec3::new(t.cos(), t.sin(), 0.0)
            } else {
                direction(i as u64 + 1)
            }
        })
        .collect();
    let axes = [Vec3::X, Vec3::Y, Vec3::Z, -Vec3::X, -Vec3::Y, -Vec3::Z];
    dirs.extend(axes.iter().filter(|d| !planar || d.z == 0.0));
    dirs
}

#[test]
fn fingers_hold_every_subassembly_still() {
    let models = [
        "urdf/peg_in_hole.urdf",
        "urdf/flashlight.urdf",
        "urdf/stack.urdf",
        "urdf/rings.urdf",
        "meshes/puzzle2d.json",
        "meshes/enclosed2d.json",
    ];
    // An IKEA export too, whose surfaces' faces take fingers as solids' do.
    let ikea = shared_data().map(|d| d.join("ikea/Chair_stefan"));
    let paths = models
        .iter()
        .map(|m| repo(m))
        .chain(ikea)
        .collect::<Vec<_>>();
    for path in &paths {
        let a = load_path(path);
        let m = path.display();
        let g = grasp(&a, &a.part_names(), &a.part_volumes()).unwrap();
        assert!(g.complete, "{m}");
        // A rigid body needs 4 fingers in space (3 in the plane) against translation.
        assert!(
            g.fingers.len() >= if a.planar { 3 } else { 4 },
            "{m}: {g:?}"
        );
        let b = held(&a, &g);
        let n = b.parts.len();
        let local =
            Ndbg::build_with(&b, b.tolerance, Pairs::All, std::sync::Arc::new(Local)).unwrap();
        let all = PartSet::full(n);
        for d in directions(a.planar) {
            let arcs = local.dbg_at(d);
            let arcs = arcs.arcs();
            for p in 0..n as u32 {
                assert_eq!(
                    graph::reached(arcs, &all, p).len(),
                    n,
                    "{m}: part {p} moves along {d}"
                );
            }
        }
        // Without the fingers, something moves.
        let bare =
            Ndbg::build_with(&a, a.tolerance, Pairs::All, std::sync::Arc::new(Local)).unwrap();
        let k = a.parts.len();
        assert!(
            directions(a.planar).iter().any(|&d| {
                let arcs = bare.dbg_at(d);
                (0..k as u32).any(|p| graph::reached(arcs.arcs(), &PartSet::full(k), p).len() < k)
            }) || k == 1,
            "{m}"
        );
        // Each finger touches its part's surface, outside every other part.
        for f in &g.fingers {
            let part = a.parts.iter().find(|p| p.name == f.part).unwrap();
            let mut x = a.frame.to_model(Vec3::from(f.point));
            if a.planar {
                x.z = part.pieces[0].centroid().z;
            }
            let on = part.pieces.iter().any(|q| {
                q.vertices()
                    .iter()
                    .map(|v| (*v - x).dot(Vec3::from(f.normal)))
                    .fold(f64::NEG_INFINITY, f64::max)
                    .abs()
                    < 1e-9 * a.tolerance.size()
            });
            assert!(
                on,
                "{m}: finger on {} at {:?} is on no face of it",
                f.part, f.point
            );
        }
    }
}

/// Through the command line: JSON with the fingers, exit 0 when complete.
#[test]
fn cli_grasp_reports_fingers() {
    let (code, out, err) = ndbg(&[
        "grasp",
        repo("urdf/flashlight.urdf").to_str().unwrap(),
        "--json",
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    let g: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(g["complete"], true);
    let fingers = g["fingers"].as_array().unwrap();
    assert!(fingers.len() >= 4);
    for f in fingers {
        assert!(["handle", "receptacle", "stick", "cap"].contains(&f["part"].as_str().unwrap()));
        let n: Vec<f64> = serde_json::from_value(f["normal"].clone()).unwrap();
        assert!((n.iter().map(|x| x * x).sum::<f64>() - 1.0).abs() < 1e-9);
    }
}

/// The same number of fingers, on the same parts, at scales 1e-6 and 1e6 and turned.
#[test]
fn grasp_is_the_same_in_every_pose_and_scale() {
    for m in ["urdf/flashlight.urdf", "urdf/stack.urdf"] {
        let parts_of = |a: &Assembly| {
            let g = grasp(a, &a.part_names(), &a.part_volumes()).unwrap();
            assert!(g.complete, "{m}");
            let mut parts: Vec<String> = g.fingers.into_iter().map(|f| f.part).collect();
            parts.sort();
            parts
        };
        let a = load_path(&repo(m));
        let base = parts_of(&a);
        for scale in [1e-6, 1e6] {
            let options = ndbg::io::LoadOptions {
                scale,
                ..Default::default()
            };
            let b = ndbg::io::load(&repo(m), &options).unwrap();
            assert_eq!(parts_of(&b), base, "{m} at scale {scale}");
        }
        assert_eq!(parts_of(&rotated(&a, rotation(5))), base, "{m} turned");
    }
}

/// One part alone is held too: 4 fingers at least against every translation of it.
#[test]
fn a_single_part_takes_fingers() {
    let mut a = load_path(&repo("meshes/peg_in_hole/assembly.json"));
    a.parts.retain(|p| p.name == "peg");
    let g = grasp(&a, &a.part_names(), &a.part_volumes()).unwrap();
    assert!(g.complete && g.fingers.len() >= 4, "{g:?}");
    assert!(g.fingers.iter().all(|f| f.part == "peg"));
}
