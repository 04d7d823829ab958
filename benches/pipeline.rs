//! Phase benches on the bundled models and (when present) SGAL puzzles: load, every
//! piece pair's blocking cone, the arrangement, the whole NDBG (cones, arrangement,
//! DBGs), the exact DBG sweep over every cell, and planning; loading a generated
//! 1M-triangle STL assembly; grids of n³ touching cubes for n = 4…10; and AND/OR graphs
//! of the bundled products up to the 23-part gearbox; the nominal, strong and weak
//! NDBGs of the toleranced examples; the NDBG of infinitesimal translations, and
//! plans by two translations.

use criterion::{criterion_group, criterion_main, Criterion};
use ndbg::blocking::{walk, Known, Ndbg};
use ndbg::geom::blocking_cone;
use ndbg::io::{load, LoadOptions};
use ndbg::plan::{plan, Context, Motions, Strategy};
use ndbg::sphere::{DirectionSpace, Sphere};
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

/// A folder of 64 binary STL parts, each a convex UV sphere of 16,256 triangles
/// (1,040,384 in all), apart from each other.
fn million_triangle_folder() -> PathBuf {
    let dir = std::env::temp_dir().join("ndbg-bench-1m");
    if dir.join("done").exists() {
        return dir;
    }
    std::fs::create_dir_all(&dir).unwrap();
    let (rings, segments) = (64usize, 128usize);
    for part in 0..64 {
        let centre = [
            (part % 4) as f32 * 3.0,
            ((part / 4) % 4) as f32 * 3.0,
            (part / 16) as f32 * 3.0,
        ];
        // Poles and the seam exactly shared, so that the mesh welds closed.
        let at = |r: usize, k: usize| {
            if r == 0 || r == rings {
                let z = if r == 0 { 1.0 } else { -1.0 };
                return stl_io::Vector::new([centre[0], centre[1], centre[2] + z]);
            }
            let (sp, cp) = (std::f32::consts::PI * r as f32 / rings as f32).sin_cos();
            let (s, c) =
                (std::f32::consts::TAU * (k % segments) as f32 / segments as f32).sin_cos();
            stl_io::Vector::new([centre[0] + sp * c, centre[1] + sp * s, centre[2] + cp])
        };
        let mut tris = Vec::new();
        for r in 0..rings {
            for k in 0..segments {
                let (a, b, c, d) = (at(r, k), at(r, k + 1), at(r + 1, k), at(r + 1, k + 1));
                if r > 0 {
                    tris.push(stl_io::Triangle {
                        normal: stl_io::Vector::new([0.0; 3]),
                        vertices: [a, c, b],
                    });
                }
                if r + 1 < rings {
                    tris.push(stl_io::Triangle {
                        normal: stl_io::Vector::new([0.0; 3]),
                        vertices: [b, c, d],
                    });
                }
            }
        }
        let mut f = std::fs::File::create(dir.join(format!("part{part:02}.stl"))).unwrap();
        stl_io::write_stl(&mut f, tris.iter()).unwrap();
    }
    std::fs::write(dir.join("done"), "").unwrap();
    dir
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("pipeline");
    g.sample_size(10);
    let big = million_triangle_folder();
    g.bench_function("load/1M-triangles-64-parts", |b| {
        b.iter(|| load(&big, &LoadOptions::default()).unwrap())
    });
    for (name, path) in inputs() {
        let opts = LoadOptions::default();
        g.bench_function(format!("load/{name}"), |b| {
            b.iter(|| load(&path, &opts).unwrap())
        });
        let a = load(&path, &opts).unwrap();
        let tol = a.tolerance;
        g.bench_function(format!("ndbg/{name}"), |b| {
            b.iter(|| Ndbg::build(&a, tol).unwrap())
        });
        let n = Ndbg::build(&a, tol).unwrap();
        // The phases separately: every piece pair's cone, then the arrangement.
        g.bench_function(format!("cones/{name}"), |b| {
            b.iter(|| {
                let mut k = 0;
                for (i, p) in a.parts.iter().enumerate() {
                    for q in &a.parts[i + 1..] {
                        for x in &p.pieces {
                            for y in &q.pieces {
                                k += usize::from(blocking_cone(x, y, &tol).is_some());
                            }
                        }
                    }
                }
                k
            })
        });
        let cones: Vec<&ndbg::geom::Cone> = n.regions().iter().map(|r| &r.cone).collect();
        let unions: Vec<u32> = n
            .regions()
            .iter()
            .map(|r| r.blocked * n.part_count() as u32 + r.blocker)
            .collect();
        g.bench_function(format!("arrangement/{name}"), |b| {
            b.iter(|| Sphere.arrange(&cones, &unions, &tol, None))
        });
        // The included regions' DBG at every cell by the crossing rule, against the
        // exact DBG at every cell's point from scratch (included cones, then distant
        // pairs).
        g.bench_function(format!("dbg-walk/{name}"), |b| {
            b.iter(|| {
                walk(
                    n.arrangement(),
                    n.regions(),
                    n.cone_index(),
                    &tol,
                    &Known::default(),
                )
                .len()
            })
        });
        g.bench_function(format!("dbg-scratch/{name}"), |b| {
            b.iter(|| {
                n.cells()
                    .iter()
                    .map(|c| n.dbg_at(c.site().point).arcs().len())
                    .sum::<usize>()
            })
        });
        let names = a.part_names();
        let w = a.part_volumes();
        let ctx = Context::new(&n, &names, &w);
        g.bench_function(format!("plan/{name}"), |b| {
            b.iter(|| plan(&ctx, Strategy::Single))
        });
    }
    g.finish();
}

/// A grid of n³ touching unit cubes, built in memory.
fn cube_grid(n: usize) -> ndbg::Assembly {
    use ndbg::io::{build_assembly, primitives::cuboid, RawPart};
    let raw = (0..n * n * n)
        .map(|k| {
            let (x, y, z) = (k % n, (k / n) % n, k / (n * n));
            let mut m = cuboid([1.0, 1.0, 1.0]);
            m.map_vertices(|v| v + ndbg::geom::Vec3::new(x as f64, y as f64, z as f64));
            RawPart {
                name: format!("c{x}_{y}_{z}"),
                source: "bench".into(),
                mesh: m,
                pieces: Vec::new(),
                pieces_from_groups: false,
                axes: Vec::new(),
            }
        })
        .collect();
    build_assembly("grid".into(), raw, Vec::new(), &LoadOptions::default()).unwrap()
}

/// The NDBG (arrangement and every cell's DBG) and a plan of grids of n³ cubes.
fn grids(c: &mut Criterion) {
    let mut g = c.benchmark_group("grid");
    g.sample_size(10);
    for n in 4..=10 {
        let a = cube_grid(n);
        let tol = a.tolerance;
        g.bench_function(format!("ndbg/{n}^3"), |b| {
            b.iter(|| Ndbg::build(&a, tol).unwrap())
        });
        let nd = Ndbg::build(&a, tol).unwrap();
        let (names, w) = (a.part_names(), a.part_volumes());
        let ctx = Context::new(&nd, &names, &w);
        g.bench_function(format!("plan/{n}^3"), |b| {
            b.iter(|| plan(&ctx, Strategy::Single))
        });
    }
    g.finish();
}

/// The AND/OR graph of products with 4 to 23 parts: the NDBG refined for every
/// subassembly (what `ndbg andor` runs), and the graph alone over the refined NDBG.
fn and_or(c: &mut Criterion) {
    use ndbg::sequences::{and_or_graph, Weights};
    use ndbg::Session;
    let mut g = c.benchmark_group("andor");
    g.sample_size(10);
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for m in ["flashlight", "pen", "stack", "gearbox"] {
        let a = load(
            &root.join(format!("urdf/{m}.urdf")),
            &LoadOptions::default(),
        )
        .unwrap();
        let w = Weights::default();
        let session = || Session::new(a.clone()).unwrap();
        g.bench_function(format!("settled/{m}"), |b| {
            b.iter(|| session().and_or(false, 100_000, w).unwrap())
        });
        let (_, settled) = session().and_or(false, 100_000, w).unwrap();
        let ctx = settled.context();
        g.bench_function(format!("graph/{m}"), |b| {
            b.iter(|| and_or_graph(&ctx, false, 100_000, w).unwrap())
        });
    }
    g.finish();
}

/// The nominal, strong and weak NDBGs of toleranced examples (the 2D ones' weak with
/// its exact large cones).
fn toleranced(c: &mut Criterion) {
    use ndbg::blocking::{Motion, Pairs, Translation};
    use ndbg::variation::Toleranced;
    use std::sync::Arc;
    let mut g = c.benchmark_group("toleranced");
    g.sample_size(20);
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for m in [
        "stack_toleranced/assembly.json",
        "hole_clearance/assembly.json",
        "slot2d.json",
        "staggered2d.json",
    ] {
        let a = load(&root.join("meshes").join(m), &LoadOptions::default()).unwrap();
        let name = m.split(['/', '.']).next().unwrap();
        let motions: [(&str, Arc<dyn Motion>); 3] = [
            ("nominal", Arc::new(Translation)),
            ("strong", Arc::new(Toleranced::strong(&a).unwrap())),
            ("weak", Arc::new(Toleranced::weak(&a).unwrap())),
        ];
        for (kind, motion) in motions {
            g.bench_function(format!("{kind}/{name}"), |b| {
                b.iter(|| Ndbg::build_with(&a, a.tolerance, Pairs::Lazy, motion.clone()).unwrap())
            });
        }
    }
    g.finish();
}

/// The NDBG of infinitesimal translations against that of translations to infinity
/// on the bundled and SGAL models; plans by two translations of the drawer and the
/// 2D shelf against the translation-only plans that find them stuck, and by turns.
fn motions(c: &mut Criterion) {
    use ndbg::blocking::{Local, Pairs};
    use ndbg::Session;
    use std::sync::Arc;
    let mut g = c.benchmark_group("motions");
    g.sample_size(10);
    for (name, path) in inputs() {
        let a = load(&path, &LoadOptions::default()).unwrap();
        g.bench_function(format!("translation/{name}"), |b| {
            b.iter(|| Ndbg::build(&a, a.tolerance).unwrap())
        });
        g.bench_function(format!("local/{name}"), |b| {
            b.iter(|| Ndbg::build_with(&a, a.tolerance, Pairs::Lazy, Arc::new(Local)).unwrap())
        });
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let two_step = Motions {
        two_step: true,
        turn: false,
    };
    let turn = Motions {
        two_step: false,
        turn: true,
    };
    for (m, kind, motions) in [
        ("drawer/assembly.json", "one-step", Motions::default()),
        ("drawer/assembly.json", "two-step", two_step),
        ("shelf2d.json", "one-step", Motions::default()),
        ("shelf2d.json", "two-step", two_step),
        ("bayonet/assembly.json", "turn", turn),
        ("lock/assembly.json", "turn", turn),
        ("screw/assembly.json", "turn", turn),
    ] {
        let a = load(&root.join("meshes").join(m), &LoadOptions::default()).unwrap();
        let name = m.split(['/', '.']).next().unwrap();
        g.bench_function(format!("plan-{kind}/{name}"), |b| {
            b.iter(|| {
                let session = Session::new(a.clone()).unwrap();
                session.plan(Strategy::Single, motions).unwrap()
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench, grids, and_or, toleranced, motions);
criterion_main!(benches);
