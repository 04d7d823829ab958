//! A real CAD assembly nobody here wrote (ASAP's beam assembly): non-convex meshes
//! with tessellated round features, no pieces given, slight interference.

mod common;

use common::*;
use ndbg::blocking::Ndbg;
use ndbg::io::{load, LoadOptions};
use ndbg::plan::{plan, Context, Strategy};

const INTERFERENCE_TOLERANCE: f64 = 3e-6;

#[test]
fn cad_interference_is_reported_by_part_with_the_tolerance_that_accepts_it() {
    let Some(data) = shared_data() else { return };
    let path = data.join("asap/beam_assembly/assembly.json");
    let a = load(&path, &LoadOptions::default()).unwrap();
    let e = Ndbg::build(&a, a.tolerance)
        .err()
        .expect("the beams interfere");
    let message = e.to_string();
    assert!(message.contains("interpenetrate"), "{message}");
    let ndbg::Error::Overlap {
        suggested: Some(suggested),
        ..
    } = e
    else {
        panic!("CAD interference gets a suggestion: {message}");
    };
    assert!(
        message.contains(&format!("--tolerance {suggested:.0e}")),
        "{message}"
    );
    // The suggestion accepts every overlap, not only the one reported.
    let options = LoadOptions {
        relative_tolerance: suggested,
        ..LoadOptions::default()
    };
    let a = load(&path, &options).unwrap();
    Ndbg::build(&a, a.tolerance).expect("the suggested tolerance accepts the interference");
    assert_eq!(suggested, INTERFERENCE_TOLERANCE);
}

#[test]
fn cad_parts_decompose_exactly_and_come_apart() {
    let Some(data) = shared_data() else { return };
    let path = data.join("asap/beam_assembly/assembly.json");
    let options = LoadOptions {
        relative_tolerance: INTERFERENCE_TOLERANCE,
        ..LoadOptions::default()
    };
    let a = load(&path, &options).unwrap();
    let tol = a.tolerance;
    for p in &a.parts {
        assert!(
            p.pieces.len() > 10,
            "{}: tessellated holes need many pieces",
            p.name
        );
        let pieces: f64 = p.pieces.iter().map(|c| c.volume()).sum();
        let (volume, shell) = (p.mesh.volume(), tol.length() * p.mesh.area());
        assert!(
            (pieces - volume).abs() <= shell,
            "{}: {pieces} vs {volume}",
            p.name
        );
    }
    let n = Ndbg::build(&a, tol).unwrap();
    let (names, weights) = (a.part_names(), a.part_volumes());
    let ctx = Context::new(&n, &names, &weights);
    let p = plan(&ctx, Strategy::Single);
    assert!(p.feasible, "{:?}", p.stuck);
    assert_eq!(p.steps.len(), a.parts.len() - 1);
    let failures = ndbg::validate::replay(&a, &p).unwrap();
    assert!(failures.is_empty(), "{failures:?}");
}
