//! Writes generated scale models for benchmarks (not committed: they are large):
//! grids of n³ touching unit cubes for n = 4…10, and a 1000-part, ~1M-triangle grid
//! whose cubes have finely subdivided faces.
//!
//! `cargo run --release --example scale_models -- OUT_DIR` writes
//! `OUT_DIR/grid{n}/assembly.json` (one OBJ per cube) and `OUT_DIR/grid10_fine/`.

use std::fmt::Write as _;
use std::fs;
use std::path::Path;

/// A unit cube at `origin` as an OBJ, each face a `cuts × cuts` grid of quads (two
/// triangles each), counter-clockwise seen from outside.
fn cube_obj(origin: [f64; 3], cuts: usize) -> String {
    let mut s = String::new();
    let mut count = 0;
    for axis in 0..3 {
        for side in [0.0, 1.0] {
            let (u, w) = ((axis + 1) % 3, (axis + 2) % 3);
            // u × w = +axis: counter-clockwise from outside on the far side.
            let flip = side == 0.0;
            let point = |i: usize, j: usize| {
                let mut p = origin;
                p[axis] += side;
                p[u] += i as f64 / cuts as f64;
                p[w] += j as f64 / cuts as f64;
                p
            };
            let base = count;
            for i in 0..=cuts {
                for j in 0..=cuts {
                    let p = point(i, j);
                    writeln!(s, "v {:?} {:?} {:?}", p[0], p[1], p[2]).unwrap();
                    count += 1;
                }
            }
            let at = |i: usize, j: usize| base + i * (cuts + 1) + j + 1;
            for i in 0..cuts {
                for j in 0..cuts {
                    let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
                    for t in [[a, b, c], [a, c, d]] {
                        let t = if flip { [t[0], t[2], t[1]] } else { t };
                        writeln!(s, "f {} {} {}", t[0], t[1], t[2]).unwrap();
                    }
                }
            }
        }
    }
    s
}

/// Welds a grid of `n³` cubes into `dir` as OBJ parts plus a manifest.
fn grid(dir: &Path, n: usize, cuts: usize) {
    fs::create_dir_all(dir).unwrap();
    let mut parts = Vec::new();
    for x in 0..n {
        for y in 0..n {
            for z in 0..n {
                let name = format!("c{x}_{y}_{z}");
                let obj = cube_obj([x as f64, y as f64, z as f64], cuts);
                fs::write(dir.join(format!("{name}.obj")), obj).unwrap();
                parts.push(serde_json::json!({"name": name, "mesh": format!("{name}.obj")}));
            }
        }
    }
    let manifest = serde_json::json!({
        "name": dir.file_name().unwrap().to_string_lossy(),
        "parts": parts,
    });
    fs::write(
        dir.join("assembly.json"),
        serde_json::to_string_pretty(&manifest).unwrap(),
    )
    .unwrap();
}

fn main() {
    let out = std::env::args()
        .nth(1)
        .expect("usage: scale_models OUT_DIR");
    let out = Path::new(&out);
    for n in 4..=10 {
        grid(&out.join(format!("grid{n}")), n, 1);
    }
    // 1000 parts of 2·6·9² = 972 triangles: 972,000 triangles.
    grid(&out.join("grid10_fine"), 10, 9);
    println!("wrote grids to {}", out.display());
}
