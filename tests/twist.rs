//! Infinitesimal twists (`partitions --motion local --turn`, Wilson & Latombe §5.2's
//! hybrid): about a line, turning and advancing along it at once. Their circle's
//! advances are translations, and block as the NDBG of infinitesimal translations
//! says on every bundled model, about lines found and arbitrary; the bayonet cap and
//! the key turn free of their contacts, the screw screws; a polygonal shaft fitted
//! exactly in its bore only slides, and turns once it has room.

mod common;

use common::*;
use ndbg::blocking::{Local, Pairs, Touching, TwistCircle};
use ndbg::geom::axis::Axis;
use ndbg::geom::Vec3;
use ndbg::report::LinePartitions;
use ndbg::{Assembly, Session};
use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::sync::Arc;

fn local(a: &Assembly) -> Session {
    Session::build_with(a.clone(), Pairs::Lazy, Arc::new(Local)).unwrap()
}

/// On every bundled model, about its shared lines, the vertical line through its
/// middle and two random lines: the twists that only advance (π/2 along the line,
/// 3π/2 against it) have the DBG of the infinitesimal translations along it.
#[test]
fn advancing_twists_block_as_translations_along_the_line() {
    let models = [
        "flashlight",
        "pen",
        "gearbox",
        "peg_in_hole",
        "t_peg",
        "rings",
        "drawer",
        "bayonet",
        "lock",
        "screw",
        "stack",
    ];
    for (k, m) in models.into_iter().enumerate() {
        let a = load_path(&repo(&format!("urdf/{m}.urdf")));
        let session = local(&a);
        let ndbg = session.context().ndbg();
        let touching = Touching::of(&a, ndbg.contacts());
        let (lo, hi) = a.bounds();
        let middle = (lo + hi) / 2.0;
        let mut lines: Vec<Axis> = ndbg::plan::shared_lines(&a)
            .into_iter()
            .map(|l| l.axis)
            .collect();
        lines.push(Axis {
            point: middle,
            direction: Vec3::Z,
        });
        for seed in [2 * k as u64 + 1, 2 * k as u64 + 2] {
            lines.push(Axis {
                point: middle + direction(seed + 100) * (hi - lo).length() * 0.2,
                direction: direction(seed),
            });
        }
        for line in &lines {
            let circle = TwistCircle::of(&a, &touching, line);
            for (angle, d) in [
                (FRAC_PI_2, line.direction),
                (3.0 * FRAC_PI_2, -line.direction),
            ] {
                let mut along = ndbg.dbg_at(d).arcs().to_vec();
                along.sort_unstable();
                assert_eq!(circle.dbg_at(angle), along, "{m}: {line:?} at {angle}");
            }
        }
    }
}

/// The bayonet cap and the key each turn free of their only contact (resting on the
/// post's top, on the chamber's floor), the screw screws by its thread's pitch; in
/// every pose and scale, about the one line each model's parts share.
#[test]
fn the_cap_and_the_key_turn_and_the_screw_screws_free_of_their_contacts() {
    for (m, moving, pitch) in [
        ("bayonet", "cap", None),
        ("lock", "key", None),
        ("screw", "screw", Some(1.5)),
    ] {
        for (label, q, scale, a) in posed(&format!("urdf/{m}.urdf"), &[7]) {
            let session = local(&a);
            let lines = LinePartitions::all(&session.context(), &a);
            assert_eq!(lines.len(), 1, "{m}, {label}: {lines:?}");
            let line = &lines[0];
            assert!(
                Vec3::from(line.direction).cross(q * Vec3::Z).length() < 1e-9,
                "{m}, {label}"
            );
            let twist = line
                .partitions
                .iter()
                .find(|t| t.moving == [moving])
                .unwrap_or_else(|| panic!("{m}, {label}: {lines:?}"));
            assert!(twist.translation_frees, "{m}, {label}");
            match pitch {
                None => {
                    assert!(
                        twist.turn.abs() == 1.0 && twist.advance == 0.0,
                        "{m}, {label}: {twist:?}"
                    );
                    assert!(line.pitches.is_empty());
                }
                Some(p) => {
                    let screwed = TAU * twist.advance / twist.turn;
                    assert!(
                        (screwed - p * scale).abs() < 1e-9 * scale,
                        "{label}: {twist:?}"
                    );
                    assert_eq!(line.pitches.len(), 1);
                    assert!((line.pitches[0] - p * scale).abs() < 1e-9 * scale);
                }
            }
        }
    }
}

/// The OBJ text of a convex prism over a regular `sides`-gon about z, one group.
fn prism(name: &str, corners: &[[f64; 2]], z: [f64; 2], base: usize) -> String {
    let n = corners.len();
    let mut s = format!("o {name}\n");
    for h in z {
        for [x, y] in corners {
            s += &format!("v {x} {y} {h}\n");
        }
    }
    let v = |k: usize| base + k + 1;
    s += &format!(
        "f {}\n",
        (0..n)
            .rev()
            .map(|k| v(k).to_string())
            .collect::<Vec<_>>()
            .join(" ")
    );
    s += &format!(
        "f {}\n",
        (0..n)
            .map(|k| v(n + k).to_string())
            .collect::<Vec<_>>()
            .join(" ")
    );
    for k in 0..n {
        let j = (k + 1) % n;
        s += &format!("f {} {} {} {}\n", v(k), v(j), v(n + j), v(n + k));
    }
    s
}

/// A 12-gon shaft through a 12-gon bore in a ring (one piece per side), its collar
/// resting on the ring, in a folder.
fn shaft_in_bore(name: &str, shaft: f64) -> Assembly {
    let at = |r: f64, k: usize| {
        let t = TAU * k as f64 / 12.0;
        [r * t.cos(), r * t.sin()]
    };
    let dir = std::env::temp_dir().join(format!("ndbg-twist-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let round: Vec<[f64; 2]> = (0..12).map(|k| at(shaft, k)).collect();
    let collar: Vec<[f64; 2]> = (0..12).map(|k| at(1.5, k)).collect();
    let text = prism("shaft", &round, [-1.0, 3.0], 0) + &prism("collar", &collar, [2.0, 2.5], 24);
    std::fs::write(dir.join("shaft.obj"), text).unwrap();
    let ring: String = (0..12)
        .map(|k| {
            prism(
                &format!("side{k}"),
                &[at(1.0, k), at(2.0, k), at(2.0, k + 1), at(1.0, k + 1)],
                [0.0, 2.0],
                8 * k,
            )
        })
        .collect();
    std::fs::write(dir.join("ring.obj"), ring).unwrap();
    let a = load_path(&dir);
    std::fs::remove_dir_all(&dir).unwrap();
    a
}

/// Fitted exactly, the shaft's facets lie on the bore's: a turn digs its corners in,
/// so only advancing up (its collar on the ring) frees it. With room, it turns on
/// its collar, either way.
#[test]
fn a_polygonal_shaft_fitted_in_its_bore_only_slides() {
    let fitted = shaft_in_bore("fitted", 1.0);
    let session = local(&fitted);
    let lines = LinePartitions::all(&session.context(), &fitted);
    assert_eq!(lines.len(), 1, "{lines:?}");
    assert!(!lines[0].partitions.is_empty());
    for t in &lines[0].partitions {
        assert!(t.turn == 0.0 && t.translation_frees, "{t:?}");
    }
    let ndbg = session.context().ndbg();
    let touching = Touching::of(&fitted, ndbg.contacts());
    let circle = TwistCircle::of(&fitted, &touching, &lines_axis(&fitted));
    for angle in [0.0, PI, 0.3, FRAC_PI_2 - 0.01] {
        assert_eq!(circle.dbg_at(angle).len(), 2, "{angle}");
    }
    // Up, the shaft leaves (the ring, moving down the shaft, meets the collar).
    assert_eq!(circle.dbg_at(FRAC_PI_2).len(), 1);
    let loose = shaft_in_bore("loose", 0.9);
    let session = local(&loose);
    let lines = LinePartitions::all(&session.context(), &loose);
    let turns: Vec<f64> = lines[0].partitions.iter().map(|t| t.turn).collect();
    assert_eq!(turns.len(), 1, "{lines:?}");
    assert_eq!(turns[0].abs(), 1.0, "{lines:?}");
    let ndbg = session.context().ndbg();
    let touching = Touching::of(&loose, ndbg.contacts());
    let circle = TwistCircle::of(&loose, &touching, &lines_axis(&loose));
    for angle in [0.0, PI] {
        assert!(circle.dbg_at(angle).is_empty(), "{angle}");
    }
}

fn lines_axis(a: &Assembly) -> Axis {
    ndbg::plan::shared_lines(a)[0].axis
}

/// Through the command line: `--turn` adds the twists' partitions to those of local
/// translations, and without `--motion local` it is a usage error.
#[test]
fn partitions_by_twists_through_the_command_line() {
    let input = repo("urdf/bayonet.urdf");
    let input = input.to_string_lossy();
    let (code, out, err) = ndbg(&[
        "partitions",
        &input,
        "--motion",
        "local",
        "--turn",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let report: serde_json::Value = serde_json::from_str(&out).unwrap();
    let turns = report["turns"].as_array().unwrap();
    assert_eq!(turns.len(), 1);
    assert_eq!(
        turns[0]["partitions"][0]["moving"],
        serde_json::json!(["cap"])
    );
    assert_eq!(
        turns[0]["partitions"][0]["turn"].as_f64().unwrap().abs(),
        1.0
    );
    let (code, _, err) = ndbg(&["partitions", &input, "--turn"]);
    assert_ne!(code, 0);
    assert!(err.contains("--motion local"), "{err}");
    let (_, out, _) = ndbg(&["partitions", &input, "--json"]);
    assert!(!out.contains("\"turns\""));
}
