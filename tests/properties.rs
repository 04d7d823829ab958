//! Property tests: random rigid motions and scales of the bundled models give the same
//! partitions (moving sets and cell kinds), cell counts and plan (splits and kinds).

mod common;

use common::*;
use ndbg::blocking::CellKind;
use ndbg::io::{load, LoadOptions};
use ndbg::plan::{partitions, plan, Strategy};
use ndbg::Assembly;
use parry3d_f64::glamx::{DQuat, DVec3};
use proptest::prelude::*;

type Splits = Vec<(Vec<String>, Vec<String>, CellKind)>;
type Answer = (Vec<(Vec<String>, CellKind)>, [usize; 3], Splits);

fn answer(a: &Assembly) -> Answer {
    let s = Solved::of(a);
    let ctx = s.ctx();
    let mut parts: Vec<_> = partitions(&ctx)
        .into_iter()
        .map(|p| (p.moving, p.cell))
        .collect();
    parts.sort_by(|x, y| x.0.cmp(&y.0));
    let c = s.ndbg.counts();
    let steps = plan(&ctx, Strategy::Single)
        .steps
        .into_iter()
        .map(|s| (s.from, s.moving, s.cell))
        .collect();
    (parts, [c.vertices, c.edges, c.faces], steps)
}

const MODELS: [&str; 5] = ["flashlight", "pen", "peg_in_hole", "t_peg", "stack"];

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn rigid_motions_and_scales_keep_the_answer(
        model in 0..MODELS.len(),
        q in (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0),
        shift in (-1e3f64..1e3, -1e3f64..1e3, -1e3f64..1e3),
        exponent in -6.0f64..6.0,
    ) {
        let path = repo(&format!("urdf/{}.urdf", MODELS[model]));
        let reference = answer(&load_path(&path));
        let q = DQuat::from_xyzw(q.0, q.1, q.2, q.3);
        prop_assume!(q.length() > 0.1);
        let scale = 10f64.powf(exponent);
        let a = load(&path, &LoadOptions { scale, ..LoadOptions::default() }).unwrap();
        // A rotation and a translation (model units: up to about one model size).
        let moved = {
            let mut m = rotated(&a, q.normalize());
            m.map_vertices(|v| v + DVec3::new(shift.0, shift.1, shift.2) * 1e-3);
            m
        };
        prop_assert_eq!(answer(&moved), reference);
    }
}
