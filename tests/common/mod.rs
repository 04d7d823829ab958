//! Helpers shared by the integration tests.
#![allow(dead_code)]

use ndbg::geom::Vec3;
use ndbg::io::{load, LoadOptions};
use ndbg::plan::{Motions, Plan, Strategy};
use ndbg::Assembly;
use parry3d_f64::glamx::DQuat;
use std::path::{Path, PathBuf};

/// Translations to infinity only, and with each further motion.
pub const ONE: Motions = Motions {
    two_step: false,
    turn: false,
};
pub const TWO_STEP: Motions = Motions {
    two_step: true,
    turn: false,
};
pub const TURN: Motions = Motions {
    two_step: false,
    turn: true,
};

/// The plan of `a` (one part at a time) with the further `motions`.
pub fn planned(a: &Assembly, motions: Motions) -> Plan {
    ndbg::Session::new(a.clone())
        .unwrap()
        .plan(Strategy::Single, motions)
        .unwrap()
        .0
}

pub fn repo(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// `../shared/data`, or `None` (with a message) when it is absent. With
/// `NDBG_REQUIRE_SHARED=1` (as in CI) its absence fails the test instead.
pub fn shared_data() -> Option<PathBuf> {
    let dir = repo("../shared/data");
    if dir.is_dir() {
        return Some(dir);
    }
    if std::env::var("NDBG_REQUIRE_SHARED").as_deref() == Ok("1") {
        panic!("NDBG_REQUIRE_SHARED=1 but {} is missing", dir.display());
    }
    eprintln!(
        "SKIPPED: {} is absent (set NDBG_REQUIRE_SHARED=1 to make this a failure)",
        dir.display()
    );
    None
}

/// Runs the `ndbg` binary: exit code, stdout, stderr. A run over a minute is killed
/// and fails the test (a hang is a defect).
pub fn ndbg(args: &[&str]) -> (i32, String, String) {
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_ndbg"))
        .args(args)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let start = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > std::time::Duration::from_secs(60) {
            child.kill().unwrap();
            panic!("ndbg {args:?} did not finish in 60 s");
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    let out = child.wait_with_output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The SGAL puzzle folders listed in `index.json`.
pub fn sgal_puzzles(data: &Path) -> Vec<(String, serde_json::Value)> {
    let index: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(data.join("sgal/index.json")).unwrap())
            .unwrap();
    index["puzzles"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (p["dir"].as_str().unwrap().to_string(), p.clone()))
        .collect()
}

pub fn load_path(path: &Path) -> Assembly {
    load(path, &LoadOptions::default()).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The bundled models, by manifest.
pub fn bundled() -> Vec<(String, Assembly)> {
    ["flashlight", "pen", "peg_in_hole", "t_peg", "rings"]
        .iter()
        .map(|m| {
            (
                m.to_string(),
                load_path(&repo(&format!("meshes/{m}/assembly.json"))),
            )
        })
        .chain(std::iter::once((
            "stack".to_string(),
            load_path(&repo("urdf/stack.urdf")),
        )))
        .collect()
}

/// A deterministic pseudo-random unit quaternion (xorshift on `seed`).
pub fn rotation(seed: u64) -> DQuat {
    let mut x = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    let mut next = || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    loop {
        let q = DQuat::from_xyzw(next(), next(), next(), next());
        if q.length() > 0.1 && q.length() <= 1.0 {
            return q.normalize();
        }
    }
}

/// The input at `path` at scales 1e-6, 1 and 1e6, each as given and turned by the
/// rotations of `seeds`: a label, the rotation, the scale and the assembly.
pub fn posed(path: &str, seeds: &[u64]) -> Vec<(String, DQuat, f64, Assembly)> {
    let mut all = Vec::new();
    for scale in [1e-6, 1.0, 1e6] {
        let options = LoadOptions {
            scale,
            ..LoadOptions::default()
        };
        let loaded = load(&repo(path), &options).unwrap();
        all.push((
            format!("scale {scale}"),
            DQuat::IDENTITY,
            scale,
            loaded.clone(),
        ));
        for &seed in seeds {
            let q = rotation(seed);
            let label = format!("scale {scale}, rotation {seed}");
            all.push((label, q, scale, rotated(&loaded, q)));
        }
    }
    all
}

pub fn rotated(a: &Assembly, q: DQuat) -> Assembly {
    let mut r = a.clone();
    r.map_vertices(|v: Vec3| q * v);
    r
}

/// A deterministic pseudo-random unit vector.
pub fn direction(seed: u64) -> Vec3 {
    rotation(seed) * Vec3::Z
}

/// `m` as the text of an OBJ file.
pub fn obj(m: &ndbg::geom::TriMesh) -> String {
    let mut s = String::new();
    for v in &m.vertices {
        s += &format!("v {} {} {}\n", v.x, v.y, v.z);
    }
    for t in &m.triangles {
        s += &format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    s
}

/// The closed boundary of a union of unit voxels (no two voxels may meet only along an
/// edge), outward triangles.
pub fn voxel_mesh(cells: &[[i32; 3]]) -> ndbg::geom::TriMesh {
    let set: std::collections::HashSet<[i32; 3]> = cells.iter().copied().collect();
    let mut m = ndbg::geom::TriMesh::default();
    for c in cells {
        for axis in 0..3 {
            for dir in [-1i32, 1] {
                let mut n = *c;
                n[axis] += dir;
                if set.contains(&n) {
                    continue;
                }
                let (a1, a2) = ((axis + 1) % 3, (axis + 2) % 3);
                let base = m.vertices.len() as u32;
                for (s, t) in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
                    let mut p = [c[0] as f64, c[1] as f64, c[2] as f64];
                    p[axis] += if dir > 0 { 1.0 } else { 0.0 };
                    p[a1] += s;
                    p[a2] += t;
                    m.vertices.push(Vec3::from(p));
                }
                if dir > 0 {
                    m.triangles
                        .extend([[base, base + 1, base + 2], [base, base + 2, base + 3]]);
                } else {
                    m.triangles
                        .extend([[base, base + 2, base + 1], [base, base + 3, base + 2]]);
                }
            }
        }
    }
    m.welded()
}

/// An assembly's NDBG with the part names and weights the planner reads, so that a
/// test can make a `Context` in one line.
pub struct Solved {
    pub ndbg: ndbg::blocking::Ndbg,
    pub names: Vec<String>,
    pub weights: Vec<f64>,
}

impl Solved {
    pub fn of(a: &Assembly) -> Solved {
        Solved {
            ndbg: ndbg::blocking::Ndbg::build(a, a.tolerance).unwrap(),
            names: a.part_names(),
            weights: a.part_volumes(),
        }
    }

    pub fn ctx(&self) -> ndbg::plan::Context<'_> {
        ndbg::plan::Context::new(&self.ndbg, &self.names, &self.weights)
    }
}

/// A 3×3 square ring of unit voxels around a hole.
pub const RING: [[i32; 3]; 8] = [
    [0, 0, 0],
    [1, 0, 0],
    [2, 0, 0],
    [0, 1, 0],
    [2, 1, 0],
    [0, 2, 0],
    [1, 2, 0],
    [2, 2, 0],
];
