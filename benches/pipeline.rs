//! Phase benches: load, blocking cones + arrangement + DBGs, and planning, on the
//! bundled models and (when present) the SGAL puzzles.

use criterion::{criterion_group, criterion_main, Criterion};
use ndbg::io::{load, LoadOptions};
use ndbg::ndbg::Ndbg;
use ndbg::plan::{plan, Context, Strategy};
use std::path::{Path, PathBuf};

fn inputs() -> Vec<(String, PathBuf)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut v: Vec<(String, PathBuf)> = ["flashlight", "peg_in_hole", "t_peg", "rings", "stack"]
        .iter()
        .map(|m| (m.to_string(), root.join(format!("urdf/{m}.urdf"))))
        .collect();
    for m in [
        "cage_all_on",
        "knot",
        "split_star_decomposed-8",
        "stick_maze_4_separable",
    ] {
        let p = root.join(format!("../shared/data/sgal/{m}/assembly.json"));
        if p.exists() {
            v.push((m.to_string(), p));
        }
    }
    v
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("pipeline");
    g.sample_size(10);
    for (name, path) in inputs() {
        let opts = LoadOptions::default();
        g.bench_function(format!("load/{name}"), |b| {
            b.iter(|| load(&path, &opts).unwrap())
        });
        let a = load(&path, &opts).unwrap();
        let tol = a.tolerance(opts.relative_tolerance);
        g.bench_function(format!("ndbg/{name}"), |b| {
            b.iter(|| Ndbg::build(&a, tol).unwrap())
        });
        let n = Ndbg::build(&a, tol).unwrap();
        let names = a.part_names();
        let w: Vec<f64> = a
            .parts
            .iter()
            .map(|p| p.pieces.iter().map(|q| q.volume()).sum())
            .collect();
        let ctx = Context {
            ndbg: &n,
            names: &names,
            weights: &w,
        };
        g.bench_function(format!("plan/{name}"), |b| {
            b.iter(|| plan(&ctx, Strategy::Single))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
