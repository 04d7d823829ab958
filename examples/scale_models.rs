//! Writes generated scale models for benchmarks (not committed: they are large):
//! grids of n³ touching unit cubes for n = 4…10, a 1000-part, ~1M-triangle grid
//! whose cubes have finely subdivided faces, and 4³ curved parts of ~16k triangles
//! each (1M in all), touching and apart.
//!
//! `cargo run --release --example scale_models -- OUT_DIR` writes
//! `OUT_DIR/grid{n}/assembly.json` (one OBJ per cube), `OUT_DIR/grid10_fine/`,
//! `OUT_DIR/spheres_touching/` and `OUT_DIR/spheres_apart/`.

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

/// A sphere of diameter 1 centred at `centre` as an OBJ: `stacks` rings of latitude
/// (even, so that the equator is one) by `slices` of longitude (a multiple of four, so
/// that the equator holds the points along ±x and ±y), counter-clockwise from outside.
/// Spheres one apart along an axis touch at one vertex each.
fn sphere_obj(centre: [f64; 3], stacks: usize, slices: usize) -> String {
    let mut s = String::new();
    let vertex = |s: &mut String, p: [f64; 3]| {
        let p = [0, 1, 2].map(|k| centre[k] + 0.5 * p[k]);
        writeln!(s, "v {:?} {:?} {:?}", p[0], p[1], p[2]).unwrap();
    };
    vertex(&mut s, [0.0, 0.0, 1.0]);
    for i in 1..stacks {
        let theta = std::f64::consts::PI * i as f64 / stacks as f64;
        for j in 0..slices {
            let phi = std::f64::consts::TAU * j as f64 / slices as f64;
            // Exact zeros where cos/sin should vanish, for the touching points.
            let (sin_t, cos_t) = if 2 * i == stacks {
                (1.0, 0.0)
            } else {
                theta.sin_cos()
            };
            let (sin_p, cos_p) = match (4 * j) / slices {
                _ if (4 * j) % slices != 0 => phi.sin_cos(),
                q => [(0.0, 1.0), (1.0, 0.0), (0.0, -1.0), (-1.0, 0.0)][q],
            };
            vertex(&mut s, [sin_t * cos_p, sin_t * sin_p, cos_t]);
        }
    }
    vertex(&mut s, [0.0, 0.0, -1.0]);
    let ring = |i: usize, j: usize| 2 + (i - 1) * slices + j % slices;
    let bottom = 2 + (stacks - 1) * slices;
    for j in 0..slices {
        writeln!(s, "f 1 {} {}", ring(1, j), ring(1, j + 1)).unwrap();
        let last = stacks - 1;
        writeln!(s, "f {bottom} {} {}", ring(last, j + 1), ring(last, j)).unwrap();
        for i in 1..last {
            let (a, b) = (ring(i, j), ring(i, j + 1));
            let (c, d) = (ring(i + 1, j + 1), ring(i + 1, j));
            writeln!(s, "f {a} {d} {c}\nf {a} {c} {b}").unwrap();
        }
    }
    s
}

/// Writes `parts` (name and OBJ text) into `dir` with a manifest.
fn assembly(dir: &Path, parts: impl Iterator<Item = (String, String)>) {
    fs::create_dir_all(dir).unwrap();
    let parts: Vec<serde_json::Value> = parts
        .map(|(name, obj)| {
            fs::write(dir.join(format!("{name}.obj")), obj).unwrap();
            serde_json::json!({"name": name, "mesh": format!("{name}.obj")})
        })
        .collect();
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

/// `n³` places of a grid `spacing` apart, with a name each.
fn places(n: usize, spacing: f64) -> impl Iterator<Item = (String, [f64; 3])> {
    (0..n * n * n).map(move |k| {
        let (x, y, z) = (k / (n * n), k / n % n, k % n);
        let at = [x, y, z].map(|c| c as f64 * spacing);
        (format!("p{x}_{y}_{z}"), at)
    })
}

/// A grid of `n³` touching unit cubes into `dir`.
fn grid(dir: &Path, n: usize, cuts: usize) {
    assembly(
        dir,
        places(n, 1.0).map(|(name, at)| (name, cube_obj(at, cuts))),
    );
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
    // 64 spheres of 2·128·63 = 16,128 triangles: 1,032,192 triangles.
    for (name, spacing) in [("spheres_touching", 1.0), ("spheres_apart", 1.05)] {
        let spheres = places(4, spacing).map(|(name, at)| (name, sphere_obj(at, 64, 128)));
        assembly(&out.join(name), spheres);
    }
    println!("wrote the scale models to {}", out.display());
}
