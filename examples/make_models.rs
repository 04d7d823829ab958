//! Writes the bundled example assemblies into `meshes/` and `urdf/`.
//!
//! `cargo run --example make_models` regenerates them byte for byte. Every part is a
//! union of convex pieces (axis-aligned boxes, or prisms over convex polygons where
//! a part is round), written as one OBJ per part with one group per piece, plus an
//! `assembly.json` manifest and a URDF per model.

use std::fmt::Write as _;
use std::fs;
use std::path::Path;

/// An axis-aligned box `[x0, y0, z0, x1, y1, z1]`.
type Cuboid = [f64; 6];

/// A model: its parts by name, each an OBJ file's text.
struct Model {
    name: &'static str,
    about: &'static str,
    parts: Vec<(String, String)>,
}

fn named(parts: Vec<(&str, Vec<Cuboid>)>) -> Vec<(String, String)> {
    parts
        .into_iter()
        .map(|(n, b)| (n.to_string(), obj(n, &b)))
        .collect()
}

/// A prism over a convex polygon (counter-clockwise in x, y) from z0 to z1.
struct Prism {
    polygon: Vec<[f64; 2]>,
    z: [f64; 2],
}

/// A convex piece by its corners and faces (corner indices, counter-clockwise from
/// outside). A face of four corners may be twisted (a thread's helical flank): it
/// is split along the diagonal that keeps the piece convex.
struct Piece {
    corners: Vec<[f64; 3]>,
    faces: Vec<Vec<usize>>,
}

impl From<&Prism> for Piece {
    fn from(p: &Prism) -> Piece {
        let n = p.polygon.len();
        let corners =
            p.z.iter()
                .flat_map(|&z| p.polygon.iter().map(move |&[x, y]| [x, y, z]))
                .collect();
        let mut faces = vec![(0..n).rev().collect(), (n..2 * n).collect()];
        faces.extend((0..n).map(|i| vec![i, (i + 1) % n, n + (i + 1) % n, n + i]));
        Piece { corners, faces }
    }
}

/// A convex hexahedron, corners indexed as a box's (bits 0, 1, 2 along its three
/// directions, right-handed).
fn hexahedron(corners: [[f64; 3]; 8]) -> Piece {
    let faces = [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ];
    Piece {
        corners: corners.to_vec(),
        faces: faces.iter().map(|f| f.to_vec()).collect(),
    }
}

/// A part's OBJ text, one group per piece.
fn pieces_obj(name: &str, pieces: &[Piece]) -> String {
    let mut s = format!(
        "# ndbg example part '{name}': {} convex pieces, one group each\n",
        pieces.len()
    );
    let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let mut base = 1;
    for (k, p) in pieces.iter().enumerate() {
        writeln!(s, "o {name}_{k}").unwrap();
        for [x, y, z] in &p.corners {
            writeln!(s, "v {x:?} {y:?} {z:?}").unwrap();
        }
        let c = &p.corners;
        for f in &p.faces {
            let triangles: Vec<[usize; 3]> = match f[..] {
                // Along a–c, d must not lie outside the plane of a, b, c.
                [a, b, m, d] => {
                    let outward = cross(sub(c[b], c[a]), sub(c[m], c[a]));
                    if dot(sub(c[d], c[a]), outward) <= 0.0 {
                        vec![[a, b, m], [a, m, d]]
                    } else {
                        vec![[a, b, d], [b, m, d]]
                    }
                }
                _ => (1..f.len() - 1).map(|i| [f[0], f[i], f[i + 1]]).collect(),
            };
            for t in triangles {
                writeln!(s, "f {} {} {}", base + t[0], base + t[1], base + t[2]).unwrap();
            }
        }
        base += p.corners.len();
    }
    s
}

/// A part's OBJ text from prisms.
fn prisms_obj(name: &str, prisms: &[Prism]) -> String {
    let pieces: Vec<Piece> = prisms.iter().map(Piece::from).collect();
    pieces_obj(name, &pieces)
}

/// The point at `radius` and `degrees` about the z axis.
fn polar(radius: f64, degrees: f64) -> [f64; 2] {
    let (s, c) = degrees.to_radians().sin_cos();
    [radius * c, radius * s]
}

/// A regular `sides`-gon of circumradius `radius` about the z axis.
fn disk(sides: usize, radius: f64, z: [f64; 2]) -> Prism {
    Prism {
        polygon: (0..sides)
            .map(|k| polar(radius, 360.0 * k as f64 / sides as f64))
            .collect(),
        z,
    }
}

/// The ring between `radii` about the z axis in `sides` segments, the segments
/// `gaps` lists (numbered from angle 0, counter-clockwise) left out.
fn ring(sides: usize, radii: [f64; 2], z: [f64; 2], gaps: &[usize]) -> Vec<Prism> {
    let at = |k: usize| 360.0 * k as f64 / sides as f64;
    (0..sides)
        .filter(|k| !gaps.contains(k))
        .map(|k| Prism {
            polygon: vec![
                polar(radii[0], at(k)),
                polar(radii[1], at(k)),
                polar(radii[1], at(k + 1)),
                polar(radii[0], at(k + 1)),
            ],
            z,
        })
        .collect()
}

/// A square thread's ridge about the z axis, 24 segments a turn, from angle 0 over
/// `turns`, between `radii`, `height` high, its bottom at `z0` at angle 0 and rising
/// by `pitch` a turn.
fn thread(radii: [f64; 2], height: f64, z0: f64, pitch: f64, turns: f64) -> Vec<Piece> {
    let count = (turns * 24.0).round() as usize;
    (0..count)
        .map(|k| {
            hexahedron(std::array::from_fn(|i| {
                let turn = (k + (i >> 1 & 1)) as f64 / 24.0;
                let [x, y] = polar(radii[i & 1], 360.0 * turn);
                [x, y, z0 + pitch * turn + height * (i >> 2) as f64]
            }))
        })
        .collect()
}

/// A screw in a tapped hole (mm): its square thread, pitch 1.5, in the block's, its
/// head resting on the block. No translation frees it; screwed out two turns and a
/// bit, it lifts off. The manifest lists the thread (the block's axis with its
/// pitch); the URDF does not (it has no place for one), and the thread is found in
/// the meshes.
fn write_screw(root: &Path) {
    let pitch = 1.5;
    let mut screw: Vec<Piece> = [disk(24, 2.0, [0.0, 3.5]), disk(24, 3.5, [3.5, 5.0])]
        .iter()
        .map(Piece::from)
        .collect();
    screw.extend(thread([1.9, 2.6], 0.5, 0.5, pitch, 1.5));
    let mut block: Vec<Piece> = ring(24, [2.8, 6.0], [0.0, 3.5], &[])
        .iter()
        .map(Piece::from)
        .collect();
    block.extend(thread([2.1, 2.9], 0.7, 1.15, pitch, 1.0));
    let m = Model {
        name: "screw",
        about: "a screw in a tapped hole: unscrewed (pitch 1.5 mm), then up",
        parts: vec![
            ("block".into(), pieces_obj("block", &block)),
            ("screw".into(), pieces_obj("screw", &screw)),
        ],
    };
    let dir = root.join("meshes").join(m.name);
    for (name, text) in &m.parts {
        write(&dir.join(format!("{name}.obj")), text);
    }
    let manifest = format!(
        "{{\n  \"name\": \"screw\",\n  \"about\": \"{}\",\n  \"units\": \"mm\",\n  \"parts\": [\n    {{\"name\": \"block\", \"mesh\": \"block.obj\", \"axes\": [{{\"point\": [0, 0, 0], \"direction\": [0, 0, 1], \"pitch\": {pitch:?}}}]}},\n    {{\"name\": \"screw\", \"mesh\": \"screw.obj\"}}\n  ]\n}}\n",
        m.about
    );
    write(&dir.join("assembly.json"), &manifest);
    write_urdf(root, &m);
}

fn bayonet() -> Model {
    // A cap over a post, its inner lip under the post's two lugs: no translation
    // frees it (up, the lip meets the lugs), but turned a quarter, the lip's two
    // gaps are under the lugs, and it lifts off.
    let lug = |degrees: f64| {
        let (s, c) = degrees.to_radians().sin_cos();
        let turn = |[x, y]: [f64; 2]| [x * c - y * s, x * s + y * c];
        Prism {
            polygon: [[2.9, -0.5], [4.0, -0.5], [4.0, 0.5], [2.9, 0.5]]
                .into_iter()
                .map(turn)
                .collect(),
            z: [4.0, 5.0],
        }
    };
    let plate = Prism {
        polygon: vec![[-7.0, -7.0], [7.0, -7.0], [7.0, 7.0], [-7.0, 7.0]],
        z: [-1.0, 0.0],
    };
    let base = vec![plate, disk(24, 3.0, [0.0, 6.0]), lug(0.0), lug(180.0)];
    let mut cap = vec![disk(24, 5.5, [6.0, 7.0])];
    cap.extend(ring(24, [4.4, 5.5], [2.5, 6.0], &[]));
    cap.extend(ring(24, [3.4, 4.4], [3.0, 3.8], &[5, 6, 17, 18]));
    Model {
        name: "bayonet",
        about: "bayonet cap: a quarter turn about the post, then up",
        parts: vec![
            ("base".into(), prisms_obj("base", &base)),
            ("cap".into(), prisms_obj("cap", &cap)),
        ],
    }
}

fn lock() -> Model {
    // A key in a warded lock: its round shank through the keyhole and into a pivot
    // hole at the back, its bit resting on the chamber's floor, turned away from the
    // keyhole's slot. No translation frees it (up, the bit meets the front plate);
    // turned a quarter, the bit is under the slot, and the key comes out.
    let lock = [
        ring(24, [1.05, 8.0], [0.0, 2.0], &[]),
        ring(24, [7.0, 8.0], [2.0, 6.0], &[]),
        ring(24, [1.05, 4.5], [6.0, 8.0], &[4, 5, 6, 7]),
        ring(24, [4.5, 8.0], [6.0, 8.0], &[]),
    ]
    .into_iter()
    .flatten()
    .collect::<Vec<Prism>>();
    let bit = Prism {
        polygon: vec![[0.9, -0.25], [4.0, -0.25], [4.0, 0.25], [0.9, 0.25]],
        z: [2.0, 4.0],
    };
    let bow = Prism {
        polygon: vec![[-4.0, -0.5], [4.0, -0.5], [4.0, 0.5], [-4.0, 0.5]],
        z: [10.0, 14.0],
    };
    let key = vec![disk(24, 1.0, [0.5, 10.0]), bit, bow];
    Model {
        name: "lock",
        about: "a key in a warded lock: a quarter turn, its bit under the keyhole's slot, then out",
        parts: vec![
            ("lock".into(), prisms_obj("lock", &lock)),
            ("key".into(), prisms_obj("key", &key)),
        ],
    }
}

fn obj(name: &str, boxes: &[Cuboid]) -> String {
    let pieces: Vec<Piece> = boxes
        .iter()
        .map(|b| {
            hexahedron(std::array::from_fn(|i| {
                let pick = |bit: usize, axis: usize| b[axis + 3 * (i >> bit & 1)];
                [pick(0, 0), pick(1, 1), pick(2, 2)]
            }))
        })
        .collect();
    pieces_obj(name, &pieces)
}

/// A square tube along x from `x0` to `x1`, hole half-width `r`, wall `w`.
fn square_tube(x0: f64, x1: f64, r: f64, w: f64) -> Vec<Cuboid> {
    let o = r + w;
    vec![
        [x0, r, -o, x1, o, o],
        [x0, -o, -o, x1, -r, o],
        [x0, -r, r, x1, r, o],
        [x0, -r, -o, x1, r, -r],
    ]
}

/// A plate `[x0,x1]×[y0,y1]×[z0,z1]` with square holes (given as `[x0,y0,x1,y1]`),
/// cut into boxes along the grid of hole edges.
fn plate_with_holes(outer: Cuboid, holes: &[[f64; 4]]) -> Vec<Cuboid> {
    let mut xs = vec![outer[0], outer[3]];
    let mut ys = vec![outer[1], outer[4]];
    for h in holes {
        xs.extend([h[0], h[2]]);
        ys.extend([h[1], h[3]]);
    }
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    ys.sort_by(f64::total_cmp);
    ys.dedup();
    let mut out = Vec::new();
    for x in xs.windows(2) {
        for y in ys.windows(2) {
            let (cx, cy) = ((x[0] + x[1]) / 2.0, (y[0] + y[1]) / 2.0);
            if !holes
                .iter()
                .any(|h| cx > h[0] && cx < h[2] && cy > h[1] && cy < h[3])
            {
                out.push([x[0], y[0], outer[2], x[1], y[1], outer[5]]);
            }
        }
    }
    out
}

fn flashlight() -> Model {
    // Along x: a square receptacle tube, the stick (batteries) filling it, and a cap
    // and a handle that fit over its ends like cups. Sanderson et al.'s Fig. 2.
    let cup = |plate: [f64; 2], rim: [f64; 2]| {
        let mut b = vec![[plate[0], -3.0, -3.0, plate[1], 3.0, 3.0]];
        b.extend(square_tube(rim[0], rim[1], 2.0, 1.0));
        b
    };
    Model {
        name: "flashlight",
        about:
            "flashlight of Sanderson, Zhang & Homem de Mello (1989): receptacle, stick, cap, handle",
        parts: named(vec![
            ("receptacle", square_tube(0.0, 10.0, 1.0, 1.0)),
            ("stick", vec![[0.0, -1.0, -1.0, 10.0, 1.0, 1.0]]),
            ("cap", cup([10.0, 11.0], [9.0, 10.0])),
            ("handle", cup([-1.0, 0.0], [0.0, 1.0])),
        ]),
    }
}

fn pen() -> Model {
    // A click ball-point pen along x, built so that its sequences are those of
    // Sanderson et al.'s pen (6 parts, 5 connections, 12 sequences). The barrel has a
    // nose; the spring rests on the nose inside; the refill fits the bore exactly and
    // its tip pokes out of the nose; the tail butts on the barrel's back end; the
    // button fits the tail's bore; the clip's ring grips the barrel and its lip hangs
    // behind the tail. Parts are listed so that the sorted contacts number as in the
    // paper: c1 tail–body, c2 tail–button, c3 body–spring, c4 body–ink, c5 body–clip.
    // So the ink goes in before tail and button both close the back (c4 ≤ c1 + c2),
    // the spring before the ink (c3 ≤ c4), and the clip after the tail (c1 ≤ c5).
    let mut body = square_tube(0.0, 20.0, 1.0, 1.0);
    body.extend(square_tube(-1.0, 0.0, 0.5, 1.5));
    let mut clip = square_tube(14.0, 22.5, 2.0, 0.5);
    clip.extend(square_tube(22.5, 23.0, 1.2, 1.3));
    Model {
        name: "pen",
        about:
            "ball-point pen after Sanderson et al. (1989): tail, body, button, spring, ink, clip",
        parts: named(vec![
            ("tail", square_tube(20.0, 22.0, 1.0, 0.8)),
            ("body", body),
            ("button", vec![[20.5, -1.0, -1.0, 24.0, 1.0, 1.0]]),
            ("spring", square_tube(0.0, 1.0, 0.5, 0.3)),
            (
                "ink",
                vec![
                    [2.0, -1.0, -1.0, 18.0, 1.0, 1.0],
                    [-1.5, -0.3, -0.3, 2.0, 0.3, 0.3],
                ],
            ),
            ("clip", clip),
        ]),
    }
}

fn gearbox() -> Model {
    // A 23-part gearbox along x, in millimetres: a housing (floor, side walls, and two
    // end walls with slots open at the top), a shaft lying in the slots with a collar
    // inside the left wall, sixteen gears and spacers filling the shaft from the collar
    // to the right wall, a cover on the walls and four bolts through the cover into
    // the end walls. Bolts come out first (up), then the cover, then the shaft with
    // everything on it (up through the slots); off the housing, gears and spacers
    // slide off the shaft's right end.
    let bolts = [[1.0, 6.0], [1.0, -6.0], [39.0, 6.0], [39.0, -6.0]];
    let hole = |[x, y]: [f64; 2]| [x - 0.5, y - 0.5, x + 0.5, y + 0.5];
    let mut housing = vec![
        [0.0, -10.0, -12.0, 40.0, 10.0, -10.0],
        [0.0, -12.0, -12.0, 40.0, -10.0, 10.0],
        [0.0, 10.0, -12.0, 40.0, 12.0, 10.0],
    ];
    for x in [0.0f64, 38.0] {
        // Below the bolt holes: beside and under the slot; then a layer with the holes.
        housing.extend([
            [x, -10.0, -10.0, x + 2.0, -2.0, 4.0],
            [x, 2.0, -10.0, x + 2.0, 10.0, 4.0],
            [x, -2.0, -10.0, x + 2.0, 2.0, -2.0],
        ]);
        let holes: Vec<[f64; 4]> = bolts
            .iter()
            .filter(|b| (b[0] - x - 1.0).abs() < 1e-9)
            .map(|&b| hole(b))
            .chain([[x, -2.0, x + 2.0, 2.0]])
            .collect();
        housing.extend(plate_with_holes(
            [x, -10.0, 4.0, x + 2.0, 10.0, 10.0],
            &holes,
        ));
    }
    let cover = plate_with_holes([0.0, -10.0, 10.0, 40.0, 10.0, 12.0], &bolts.map(hole));
    let mut parts: Vec<(String, Vec<Cuboid>)> = vec![
        ("housing".into(), housing),
        ("cover".into(), cover),
        (
            "shaft".into(),
            vec![
                [-4.0, -2.0, -2.0, 44.0, 2.0, 2.0],
                [2.0, -3.0, -3.0, 3.0, 3.0, 3.0],
            ],
        ),
    ];
    for (k, [x, y]) in bolts.iter().enumerate() {
        parts.push((
            format!("bolt{}", k + 1),
            vec![
                [x - 0.5, y - 0.5, 4.0, x + 0.5, y + 0.5, 12.0],
                [x - 1.0, y - 1.0, 12.0, x + 1.0, y + 1.0, 13.0],
            ],
        ));
    }
    // Gears (outer half-width 7) and spacers (4) alternate, 2.1875 mm each, from the
    // shaft's collar to the right wall.
    for k in 0..16 {
        let x0 = 3.0 + 2.1875 * k as f64;
        let (name, w) = if k % 2 == 0 {
            ("gear", 5.0)
        } else {
            ("spacer", 2.0)
        };
        parts.push((
            format!("{name}{:02}", k + 1),
            square_tube(x0, x0 + 2.1875, 2.0, w),
        ));
    }
    Model {
        name: "gearbox",
        about: "23-part gearbox: housing, cover, 4 bolts, shaft, 8 gears, 8 spacers (mm)",
        parts: parts
            .into_iter()
            .map(|(n, b)| {
                let text = obj(&n, &b);
                (n, text)
            })
            .collect(),
    }
}

fn peg_in_hole() -> Model {
    // A square peg in an exact-fit blind hole: it leaves only straight up (+z).
    let mut block = square_tube(0.0, 4.0, 1.0, 2.0);
    block.push([-1.0, -3.0, -3.0, 0.0, 3.0, 3.0]);
    let rotate = |b: &Cuboid| [b[1], b[2], b[0], b[4], b[5], b[3]];
    Model {
        name: "peg_in_hole",
        about: "square peg in an exact-fit blind hole: free along +z only (a vertex cell)",
        parts: named(vec![
            ("block", block.iter().map(rotate).collect()),
            ("peg", vec![[-1.0, -1.0, 0.0, 1.0, 1.0, 6.0]]),
        ]),
    }
}

fn t_peg() -> Model {
    // A T-shaped peg in a stepped hole (counterbore): it leaves only along +z.
    let mut block = plate_with_holes([-4.0, -4.0, 0.0, 4.0, 4.0, 3.0], &[[-1.0, -1.0, 1.0, 1.0]]);
    block.extend(plate_with_holes(
        [-4.0, -4.0, 3.0, 4.0, 4.0, 4.0],
        &[[-2.0, -2.0, 2.0, 2.0]],
    ));
    block.push([-4.0, -4.0, -1.0, 4.0, 4.0, 0.0]);
    Model {
        name: "t_peg",
        about: "T-peg in a stepped hole: one free direction, +z",
        parts: named(vec![
            ("block", block),
            (
                "t_peg",
                vec![
                    [-1.0, -1.0, 0.0, 1.0, 1.0, 3.0],
                    [-2.0, -2.0, 3.0, 2.0, 2.0, 4.0],
                ],
            ),
        ]),
    }
}

fn rings() -> Model {
    // Two square chain links through each other: no translation separates them.
    let a = vec![
        [-3.0, -0.5, -3.0, -2.0, 0.5, 3.0],
        [2.0, -0.5, -3.0, 3.0, 0.5, 3.0],
        [-2.0, -0.5, 2.0, 2.0, 0.5, 3.0],
        [-2.0, -0.5, -3.0, 2.0, 0.5, -2.0],
    ];
    let b = vec![
        [1.0, -3.0, -0.5, 2.0, 3.0, 0.5],
        [5.0, -3.0, -0.5, 6.0, 3.0, 0.5],
        [2.0, 2.0, -0.5, 5.0, 3.0, 0.5],
        [2.0, -3.0, -0.5, 5.0, -2.0, 0.5],
    ];
    Model {
        name: "rings",
        about: "two interlocked square rings: no plan exists",
        parts: named(vec![("ring_a", a), ("ring_b", b)]),
    }
}

fn drawer() -> Model {
    // A drawer in a cabinet behind a lip at its front, under the cabinet's top: no
    // one translation frees it (up meets the top, out the lip, every other way a
    // wall), but up (the one direction its contacts leave) and then out does.
    Model {
        name: "drawer",
        about: "drawer behind a front lip: up, then out (two translations)",
        parts: named(vec![
            (
                "cabinet",
                vec![
                    [0.0, 0.0, 0.0, 10.0, 6.0, 1.0],
                    [0.0, 0.0, 1.0, 1.0, 6.0, 6.0],
                    [1.0, 0.0, 1.0, 10.0, 1.0, 6.0],
                    [1.0, 5.0, 1.0, 10.0, 6.0, 6.0],
                    [0.0, 0.0, 6.0, 10.0, 6.0, 7.0],
                    [9.0, 1.0, 1.0, 10.0, 5.0, 2.0],
                ],
            ),
            ("drawer", vec![[1.0, 1.0, 1.0, 9.0, 5.0, 4.0]]),
        ]),
    }
}

fn write(path: &Path, text: &str) {
    fs::create_dir_all(path.parent().unwrap()).unwrap();
    fs::write(path, text).unwrap();
}

/// A model in its assembled pose: OBJ parts, manifest, and a URDF with fixed joints.
fn write_model(root: &Path, m: &Model) {
    write_manifest(root, m, None);
    write_urdf(root, m);
}

/// A model's URDF: its parts' OBJ files joined fixed to the first, in place.
fn write_urdf(root: &Path, m: &Model) {
    let mut urdf = format!(
        "<?xml version=\"1.0\"?>\n<!-- {} -->\n<robot name=\"{}\">\n",
        m.about, m.name
    );
    for (k, (name, _)) in m.parts.iter().enumerate() {
        writeln!(
            urdf,
            "  <link name=\"{name}\">\n    <collision>\n      <geometry><mesh filename=\"package://meshes/{}/{name}.obj\"/></geometry>\n    </collision>\n  </link>",
            m.name
        )
        .unwrap();
        if k > 0 {
            writeln!(
                urdf,
                "  <joint name=\"{}_{name}\" type=\"fixed\">\n    <parent link=\"{}\"/>\n    <child link=\"{name}\"/>\n  </joint>",
                m.parts[0].0, m.parts[0].0
            )
            .unwrap();
        }
    }
    urdf.push_str("</robot>\n");
    write(&root.join("urdf").join(format!("{}.urdf", m.name)), &urdf);
}

/// A model's OBJ parts and its manifest, with `tolerances` if given.
fn write_manifest(root: &Path, m: &Model, tolerances: Option<&serde_json::Value>) {
    let dir = root.join("meshes").join(m.name);
    let mut manifest = format!(
        "{{\n  \"name\": \"{}\",\n  \"about\": \"{}\",\n  \"parts\": [\n",
        m.name, m.about
    );
    for (k, (name, text)) in m.parts.iter().enumerate() {
        write(&dir.join(format!("{name}.obj")), text);
        let comma = if k + 1 < m.parts.len() { "," } else { "" };
        writeln!(
            manifest,
            "    {{\"name\": \"{name}\", \"mesh\": \"{name}.obj\"}}{comma}"
        )
        .unwrap();
    }
    manifest.push_str(&closing(tolerances));
    write(&dir.join("assembly.json"), &manifest);
}

/// The end of a generated JSON file after its parts: the tolerances, if any.
fn closing(tolerances: Option<&serde_json::Value>) -> String {
    match tolerances {
        Some(t) => format!("  ],\n  \"tolerances\": {t}\n}}\n"),
        None => "  ]\n}\n".into(),
    }
}

/// A bolted stack in millimetres: a base plate, three plates, four bolts with heads and
/// four nuts. Meshes are in each part's own frame; the URDF places them with joint
/// origins in metres and scales the meshes by 0.001.
fn write_stack(root: &Path) {
    let dir = root.join("meshes").join("stack");
    let holes = [
        [15.0, 15.0, 25.0, 25.0],
        [75.0, 15.0, 85.0, 25.0],
        [15.0, 75.0, 25.0, 85.0],
        [75.0, 75.0, 85.0, 85.0],
    ];
    let plate = plate_with_holes([0.0, 0.0, 0.0, 100.0, 100.0, 10.0], &holes);
    let base = plate_with_holes([-10.0, -10.0, 0.0, 110.0, 110.0, 15.0], &holes);
    let bolt = vec![
        [-5.0, -5.0, 0.0, 5.0, 5.0, 55.0],
        [-10.0, -10.0, 55.0, 10.0, 10.0, 62.0],
    ];
    let nut = plate_with_holes(
        [-10.0, -10.0, 0.0, 10.0, 10.0, 8.0],
        &[[-5.0, -5.0, 5.0, 5.0]],
    );
    write(&dir.join("base.obj"), &obj("base", &base));
    write(&dir.join("plate.obj"), &obj("plate", &plate));
    write(&dir.join("bolt.obj"), &obj("bolt", &bolt));
    write(&dir.join("nut.obj"), &obj("nut", &nut));
    let mut urdf = String::from(
        "<?xml version=\"1.0\"?>\n<!-- bolted stack: base, 3 plates, 4 bolts, 4 nuts; meshes in mm, placed in m -->\n<robot name=\"stack\">\n",
    );
    let mesh = |file: &str| {
        format!("<geometry><mesh filename=\"package://meshes/stack/{file}.obj\" scale=\"0.001 0.001 0.001\"/></geometry>")
    };
    let link = |name: &str, file: &str| {
        format!(
            "  <link name=\"{name}\">\n    <collision>{}</collision>\n  </link>\n",
            mesh(file)
        )
    };
    let joint = |name: &str, xyz: [f64; 3], rpy: [f64; 3]| {
        format!(
            "  <joint name=\"base_{name}\" type=\"fixed\">\n    <parent link=\"base\"/>\n    <child link=\"{name}\"/>\n    <origin xyz=\"{:?} {:?} {:?}\" rpy=\"{:?} {:?} {:?}\"/>\n  </joint>\n",
            xyz[0], xyz[1], xyz[2], rpy[0], rpy[1], rpy[2]
        )
    };
    urdf.push_str(&link("base", "base"));
    for k in 0..3 {
        let name = format!("plate{}", k + 1);
        urdf.push_str(&link(&name, "plate"));
        urdf.push_str(&joint(
            &name,
            [0.0, 0.0, 0.015 + 0.010 * k as f64],
            [0.0; 3],
        ));
    }
    for (k, h) in holes.iter().enumerate() {
        let (cx, cy) = ((h[0] + h[2]) / 2000.0, (h[1] + h[3]) / 2000.0);
        let bolt = format!("bolt{}", k + 1);
        urdf.push_str(&link(&bolt, "bolt"));
        urdf.push_str(&joint(&bolt, [cx, cy, -0.008], [0.0; 3]));
        let nut = format!("nut{}", k + 1);
        urdf.push_str(&link(&nut, "nut"));
        // Square nuts turned a quarter: the same shape, a real rotation to load.
        urdf.push_str(&joint(
            &nut,
            [cx, cy, -0.008],
            [0.0, 0.0, std::f64::consts::FRAC_PI_2],
        ));
    }
    urdf.push_str("</robot>\n");
    write(&root.join("urdf").join("stack.urdf"), &urdf);
}

/// A 2D assembly file: parts as lists of convex polygons (rectangles here), with
/// `tolerances` if given.
fn write_planar(
    root: &Path,
    name: &str,
    about: &str,
    parts: &[(&str, Vec<[f64; 4]>)],
    tolerances: Option<&serde_json::Value>,
) {
    let mut s = format!("{{\n  \"dimension\": 2,\n  \"name\": \"{name}\",\n  \"about\": \"{about}\",\n  \"parts\": [\n");
    for (k, (part, rects)) in parts.iter().enumerate() {
        let polys: Vec<String> = rects
            .iter()
            .map(|r| {
                format!(
                    "[[{:?}, {:?}], [{:?}, {:?}], [{:?}, {:?}], [{:?}, {:?}]]",
                    r[0], r[1], r[2], r[1], r[2], r[3], r[0], r[3]
                )
            })
            .collect();
        let comma = if k + 1 < parts.len() { "," } else { "" };
        writeln!(
            s,
            "    {{\"name\": \"{part}\", \"polygons\": [{}]}}{comma}",
            polys.join(", ")
        )
        .unwrap();
    }
    s.push_str(&closing(tolerances));
    write(&root.join("meshes").join(format!("{name}.json")), &s);
}

/// A closed 2D frame around the square [1, 4]²: floor, ceiling and two walls.
fn closed_frame() -> Vec<[f64; 4]> {
    vec![
        [0.0, 0.0, 5.0, 1.0],
        [0.0, 4.0, 5.0, 5.0],
        [0.0, 1.0, 1.0, 4.0],
        [4.0, 1.0, 5.0, 4.0],
    ]
}

/// Writes every bundled model under `root` (its `meshes/` and `urdf/`).
pub fn write_all(root: &Path) {
    for m in [
        flashlight(),
        pen(),
        gearbox(),
        peg_in_hole(),
        t_peg(),
        rings(),
        drawer(),
        bayonet(),
        lock(),
    ] {
        write_model(root, &m);
    }
    write_stack(root);
    write_screw(root);
    // A U-shaped frame, a peg in its slot (an exact fit: out along +y only), and a cap
    // lying across the frame's arms (it slides off along a half-circle of directions).
    write_planar(
        root,
        "puzzle2d",
        "2D: frame, peg in an exact-fit slot, cap across the arms",
        &[
            (
                "frame",
                vec![
                    [0.0, 0.0, 6.0, 1.0],
                    [0.0, 1.0, 2.0, 4.0],
                    [4.0, 1.0, 6.0, 4.0],
                ],
            ),
            ("peg", vec![[2.0, 1.0, 4.0, 4.0]]),
            ("cap", vec![[0.0, 4.0, 6.0, 5.0]]),
        ],
        None,
    );
    // A block shut in a closed frame: no translation frees either.
    write_planar(
        root,
        "enclosed2d",
        "2D: a block inside a closed frame, no plan exists",
        &[
            ("frame", closed_frame()),
            ("block", vec![[2.0, 2.0, 3.0, 3.0]]),
        ],
        None,
    );
    // A box in a shelf under a ceiling, behind a low stop, with a lid on top of the
    // box: the lid leaves sideways, then the box goes up (the one way its contacts
    // leave) and out over the stop.
    write_planar(
        root,
        "shelf2d",
        "2D: a box behind a stop under a ceiling, a lid on it: up, then out",
        &[
            (
                "shelf",
                vec![
                    [0.0, 0.0, 8.0, 1.0],
                    [0.0, 1.0, 1.0, 5.0],
                    [0.0, 5.0, 8.0, 6.0],
                    [7.0, 1.0, 8.0, 1.5],
                ],
            ),
            ("box", vec![[1.0, 1.0, 7.0, 3.0]]),
            ("lid", vec![[1.0, 3.0, 7.0, 3.5]]),
        ],
        None,
    );
    write_toleranced(root);
}

#[allow(dead_code)] // a test includes this file for `write_all`
fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    write_all(root);
    println!("wrote meshes/ and urdf/ under {}", root.display());
}

/// A face named by its outer normal and a point it goes through.
fn face(normal: [f64; 3], through: [f64; 3]) -> serde_json::Value {
    serde_json::json!({"normal": normal, "through": through})
}

/// A 2D edge named by its outer normal and a point it goes through.
fn edge(normal: [f64; 2], through: [f64; 2]) -> serde_json::Value {
    serde_json::json!({"normal": normal, "through": through})
}

/// A 2D peg resting in the slot of a U-shaped frame with `gap` on each side, every
/// edge toleranced by ±`zone`; the peg's place: its bottom on the slot's floor, its
/// left side `gap` from the slot's left wall (give or take `float`, if any).
fn slot2d(root: &Path, name: &str, about: &str, gap: f64, zone: f64, float: Option<f64>) {
    let (l, r) = (2.0 + gap, 4.0 - gap);
    let wall = serde_json::json!([edge([1.0, 0.0], [2.0, 2.0]), edge([-1.0, 0.0], [l, 2.0])]);
    let wall = match float {
        Some(f) => serde_json::json!({"between": wall, "zone": [-f, f]}),
        None => wall,
    };
    let tolerances = serde_json::json!({
        "zone": [-zone, zone],
        "relations": [{"parts": ["frame", "peg"], "constraints": [
            [edge([0.0, 1.0], [3.0, 1.0]), edge([0.0, -1.0], [3.0, 1.0])],
            wall]}]
    });
    write_planar(
        root,
        name,
        about,
        &[
            (
                "frame",
                vec![
                    [0.0, 0.0, 6.0, 1.0],
                    [0.0, 1.0, 2.0, 4.0],
                    [4.0, 1.0, 6.0, 4.0],
                ],
            ),
            ("peg", vec![[l, 1.0, r, 3.0]]),
        ],
        Some(&tolerances),
    );
}

/// A square peg standing in a blind square hole with `gap` on each side, every face
/// toleranced by ±`zone`; the peg's place: its bottom on the hole's floor, its −x
/// and −y sides `gap` from the hole's walls.
fn hole3d(root: &Path, name: &'static str, about: &'static str, gap: f64, zone: f64) {
    let mut block = plate_with_holes([-3.0, -3.0, 0.0, 3.0, 3.0, 4.0], &[[-1.0, -1.0, 1.0, 1.0]]);
    block.push([-3.0, -3.0, -1.0, 3.0, 3.0, 0.0]);
    let h = 1.0 - gap;
    let m = Model {
        name,
        about,
        parts: named(vec![
            ("block", block),
            ("peg", vec![[-h, -h, 0.0, h, h, 6.0]]),
        ]),
    };
    let tolerances = serde_json::json!({
        "zone": [-zone, zone],
        "relations": [{"parts": ["block", "peg"], "constraints": [
            [face([0.0, 0.0, 1.0], [0.0, 0.0, 0.0]), face([0.0, 0.0, -1.0], [0.0, 0.0, 0.0])],
            [face([1.0, 0.0, 0.0], [-1.0, 0.0, 2.0]), face([-1.0, 0.0, 0.0], [-h, 0.0, 2.0])],
            [face([0.0, 1.0, 0.0], [0.0, -1.0, 2.0]), face([0.0, -1.0, 0.0], [0.0, -h, 2.0])]]}]
    });
    write_manifest(root, &m, Some(&tolerances));
}

/// The bolted stack (its meshes, in millimetres) as a manifest with tolerances: plate
/// thicknesses (from each plate's bottom face), bolt heads and nuts ±0.05 mm, holes only larger (up to 0.1 mm) and
/// shanks only thinner, each part placed by its untoleranced outer faces (so holes
/// stay aligned), nuts on the base's underside. Every instance comes apart as the
/// nominal one does. With `offset`, the plates are placed by outer faces toleranced
/// ±0.2 mm as well: their holes may then misalign with the bolts.
fn stack_toleranced(root: &Path, name: &str, about: &str, offset: bool) {
    let holes = [[20.0, 20.0], [80.0, 20.0], [20.0, 80.0], [80.0, 80.0]];
    let mut parts = vec![serde_json::json!({"name": "base", "mesh": "../stack/base.obj"})];
    for k in 0..3 {
        parts.push(
            serde_json::json!({"name": format!("plate{}", k + 1), "mesh": "../stack/plate.obj",
            "pose": {"translation": [0.0, 0.0, 15.0 + 10.0 * k as f64]}}),
        );
    }
    let quarter = std::f64::consts::FRAC_1_SQRT_2;
    for (k, [x, y]) in holes.iter().enumerate() {
        parts.push(
            serde_json::json!({"name": format!("bolt{}", k + 1), "mesh": "../stack/bolt.obj",
            "pose": {"translation": [x, y, -8.0]}}),
        );
        parts.push(
            serde_json::json!({"name": format!("nut{}", k + 1), "mesh": "../stack/nut.obj",
            "pose": {"translation": [x, y, -8.0], "quaternion": [0.0, 0.0, quarter, quarter]}}),
        );
    }
    let zero = [0.0, 0.0];
    let thick = [-0.05, 0.05];
    let outer = if offset { [-0.2, 0.2] } else { zero };
    // Hole walls face into the hole: a larger hole moves them back.
    let hole_walls = |z0: f64| -> Vec<serde_json::Value> {
        let mut w = Vec::new();
        for (n, c) in [
            ([1.0, 0.0, 0.0], [15.0, 20.0]),
            ([-1.0, 0.0, 0.0], [25.0, 20.0]),
            ([0.0, 1.0, 0.0], [20.0, 15.0]),
            ([0.0, -1.0, 0.0], [20.0, 25.0]),
            ([1.0, 0.0, 0.0], [75.0, 20.0]),
            ([-1.0, 0.0, 0.0], [85.0, 20.0]),
            ([0.0, 1.0, 0.0], [20.0, 75.0]),
            ([0.0, -1.0, 0.0], [20.0, 85.0]),
        ] {
            w.push(serde_json::json!({"face": face(n, [c[0], c[1], z0]), "zone": [-0.1, 0.0]}));
        }
        w
    };
    let sides = |z: f64, at: [f64; 2], half: f64, zone: [f64; 2]| -> Vec<serde_json::Value> {
        [
            ([1.0, 0.0, 0.0], [at[0] + half, at[1]]),
            ([-1.0, 0.0, 0.0], [at[0] - half, at[1]]),
            ([0.0, 1.0, 0.0], [at[0], at[1] + half]),
            ([0.0, -1.0, 0.0], [at[0], at[1] - half]),
        ]
        .iter()
        .map(|(n, c)| serde_json::json!({"face": face(*n, [c[0], c[1], z]), "zone": zone}))
        .collect()
    };
    let mut specs = serde_json::Map::new();
    specs.insert("base".into(), serde_json::json!({"faces": hole_walls(7.5)}));
    for k in 0..3 {
        let z0 = 15.0 + 10.0 * k as f64;
        let mut faces = hole_walls(z0 + 5.0);
        // The thickness from the bottom face, the datum (§8).
        let bottom = face([0.0, 0.0, -1.0], [50.0, 5.0, z0]);
        faces.extend([serde_json::json!({"face": face([0.0, 0.0, 1.0], [50.0, 5.0, z0 + 10.0]), "zone": thick, "from": bottom}),
                      serde_json::json!({"face": bottom, "zone": thick})]);
        faces.extend(sides(z0 + 5.0, [50.0, 50.0], 50.0, outer));
        specs.insert(
            format!("plate{}", k + 1),
            serde_json::json!({"faces": faces}),
        );
    }
    for (k, [x, y]) in holes.iter().enumerate() {
        let mut bolt = sides(20.0, [*x, *y], 5.0, [-0.1, 0.0]);
        bolt.push(
            serde_json::json!({"face": face([0.0, 0.0, 1.0], [*x, *y, 54.0]), "zone": thick}),
        );
        specs.insert(format!("bolt{}", k + 1), serde_json::json!({"faces": bolt}));
        let mut nut = vec![
            serde_json::json!({"face": face([0.0, 0.0, -1.0], [*x + 7.5, *y, -8.0]), "zone": thick}),
        ];
        // The nut's bore walls face into the bore.
        nut.extend(
            [([-1.0, 0.0, 0.0], [*x + 5.0, *y]), ([1.0, 0.0, 0.0], [*x - 5.0, *y]),
             ([0.0, -1.0, 0.0], [*x, *y + 5.0]), ([0.0, 1.0, 0.0], [*x, *y - 5.0])]
                .iter()
                .map(|(n, c)| serde_json::json!({"face": face(*n, [c[0], c[1], -4.0]), "zone": [-0.1, 0.0]})),
        );
        specs.insert(format!("nut{}", k + 1), serde_json::json!({"faces": nut}));
    }
    let mut relations = Vec::new();
    let mut below = ("base".to_string(), -10.0, 15.0);
    for k in 0..3 {
        let name = format!("plate{}", k + 1);
        let z0 = 15.0 + 10.0 * k as f64;
        let (lower, lower_x, top) = below.clone();
        relations.push(serde_json::json!({"parts": [lower, name], "constraints": [
            [face([-1.0, 0.0, 0.0], [lower_x, 50.0, top - 1.0]), face([-1.0, 0.0, 0.0], [0.0, 50.0, z0 + 5.0])],
            [face([0.0, -1.0, 0.0], [50.0, lower_x, top - 1.0]), face([0.0, -1.0, 0.0], [50.0, 0.0, z0 + 5.0])],
            [face([0.0, 0.0, 1.0], [50.0, 5.0, top]), face([0.0, 0.0, -1.0], [50.0, 5.0, z0])]]}));
        below = (name, 0.0, z0 + 10.0);
    }
    for (k, [x, y]) in holes.iter().enumerate() {
        relations.push(serde_json::json!({"parts": ["base", format!("bolt{}", k + 1)], "constraints": [
            [face([-1.0, 0.0, 0.0], [-10.0, 50.0, 7.5]), face([-1.0, 0.0, 0.0], [x - 10.0, *y, 50.0])],
            [face([0.0, -1.0, 0.0], [50.0, -10.0, 7.5]), face([0.0, -1.0, 0.0], [*x, y - 10.0, 50.0])],
            [face([0.0, 0.0, -1.0], [50.0, 5.0, 0.0]), face([0.0, 0.0, -1.0], [*x, *y, -8.0])]]}));
        relations.push(serde_json::json!({"parts": ["base", format!("nut{}", k + 1)], "constraints": [
            [face([-1.0, 0.0, 0.0], [-10.0, 50.0, 7.5]), face([-1.0, 0.0, 0.0], [x - 10.0, *y, -4.0])],
            [face([0.0, -1.0, 0.0], [50.0, -10.0, 7.5]), face([0.0, -1.0, 0.0], [*x, y - 10.0, -4.0])],
            [face([0.0, 0.0, -1.0], [50.0, 5.0, 0.0]), face([0.0, 0.0, 1.0], [*x + 7.5, *y, 0.0])]]}));
    }
    let tolerances = serde_json::json!({"parts": specs, "relations": relations});
    let mut s = format!("{{\n  \"name\": \"{name}\",\n  \"about\": \"{about}\",\n  \"units\": \"mm\",\n  \"parts\": [\n");
    for (k, p) in parts.iter().enumerate() {
        let comma = if k + 1 < parts.len() { "," } else { "" };
        writeln!(s, "    {p}{comma}").unwrap();
    }
    s.push_str(&closing(Some(&tolerances)));
    write(&root.join("meshes").join(name).join("assembly.json"), &s);
}

/// The toleranced examples (Latombe & Wilson 1995).
fn write_toleranced(root: &Path) {
    slot2d(
        root,
        "slot2d",
        "2D toleranced: a peg in a slot with clearance 0.25, edges ±0.05: a guaranteed plan",
        0.25,
        0.05,
        None,
    );
    slot2d(
        root,
        "slot2d_floating",
        "2D toleranced: the slot2d peg placed only within ±0.04 of its distance from the wall (a floating assembly): a guaranteed plan",
        0.25,
        0.05,
        Some(0.04),
    );
    slot2d(root, "slot2d_tight", "2D toleranced: a peg in a slot with clearance 0.02, edges ±0.05: some instances interfere, a possible plan", 0.02, 0.05, None);
    // Latombe & Wilson's Fig. 7: the slot2d peg placed by faces that do not vary, so
    // its parameters only shape the parts: the strong blocking is the maximal
    // material instance's, the weak one the least material instance's.
    let fixed =
        |n: [f64; 2], p: [f64; 2]| serde_json::json!({"face": edge(n, p), "zone": [0.0, 0.0]});
    let tolerances = serde_json::json!({
        "zone": [-0.05, 0.05],
        "parts": {
            "frame": {"faces": [fixed([-1.0, 0.0], [0.0, 2.0]), fixed([0.0, 1.0], [3.0, 1.0])]},
            "peg": {"faces": [fixed([-1.0, 0.0], [2.25, 2.0]), fixed([0.0, -1.0], [3.0, 1.0])]}
        },
        "relations": [{"parts": ["frame", "peg"], "constraints": [
            [edge([0.0, 1.0], [3.0, 1.0]), edge([0.0, -1.0], [3.0, 1.0])],
            [edge([-1.0, 0.0], [0.0, 2.0]), edge([-1.0, 0.0], [2.25, 2.0])]]}]
    });
    write_planar(
        root,
        "fig7_2d",
        "2D toleranced, Latombe & Wilson Fig. 7: the small and large cones come from the maximal and least material parts",
        &[
            (
                "frame",
                vec![
                    [0.0, 0.0, 6.0, 1.0],
                    [0.0, 1.0, 2.0, 4.0],
                    [4.0, 1.0, 6.0, 4.0],
                ],
            ),
            ("peg", vec![[2.25, 1.0, 3.75, 3.0]]),
        ],
        Some(&tolerances),
    );
    // A block shut in a closed frame: no instance comes apart.
    let tolerances = serde_json::json!({
        "zone": [-0.05, 0.05],
        "relations": [{"parts": ["frame", "block"], "constraints": [
            [edge([0.0, 1.0], [2.0, 1.0]), edge([0.0, -1.0], [2.0, 1.0])],
            [edge([1.0, 0.0], [1.0, 2.0]), edge([-1.0, 0.0], [2.0, 1.5])]]}]
    });
    write_planar(
        root,
        "shut2d",
        "2D toleranced: a block on the floor of a closed frame: never assemblable",
        &[
            ("frame", closed_frame()),
            ("block", vec![[2.0, 1.0, 3.0, 2.0]]),
        ],
        Some(&tolerances),
    );
    // A block sliding on the floor of a frame closed by two staggered lid plates:
    // wherever it slides one plate is above it, though neither is in every instance,
    // so only a part pair's large cone (§6), no piece pair's, proves it shut.
    let tolerances = serde_json::json!({
        "zone": [-0.02, 0.02],
        "relations": [{"parts": ["frame", "block"], "constraints": [
            [edge([0.0, 1.0], [3.0, 1.0]), edge([0.0, -1.0], [3.0, 1.0])],
            {"between": [edge([1.0, 0.0], [1.0, 2.0]), edge([-1.0, 0.0], [3.25, 2.0])],
             "zone": [-2.1, 2.1]}]}]
    });
    write_planar(
        root,
        "staggered2d",
        "2D toleranced: a block sliding ±2.1 on the floor of a frame shut by two staggered lids; one lid or the other is always above it: never assemblable, though neither lid blocks it in every instance",
        &[
            (
                "frame",
                vec![
                    [0.0, 0.0, 8.0, 1.0],
                    [0.0, 1.0, 1.0, 6.0],
                    [7.0, 1.0, 8.0, 6.0],
                    [1.0, 4.0, 4.6, 5.0],
                    [3.4, 5.0, 7.0, 6.0],
                ],
            ),
            ("block", vec![[3.25, 1.0, 4.75, 2.5]]),
        ],
        Some(&tolerances),
    );
    // Latombe & Wilson's Fig. 8: the frame's lip ends where the peg's left side is;
    // the peg's place comes through the spacer. The lip's end (d2) and the spacer's
    // right side (d1) vary by ±0.1: the peg leaves straight up only where d2 <= d1.
    let tolerances = serde_json::json!({
        "parts": {
            "frame": {"faces": [{"face": edge([1.0, 0.0], [2.0, 6.5]), "zone": [-0.1, 0.1]}]},
            "spacer": {"faces": [{"face": edge([1.0, 0.0], [2.0, 3.0]), "zone": [-0.1, 0.1]}]}
        },
        "relations": [
            {"parts": ["frame", "spacer"], "constraints": [
                [edge([0.0, 1.0], [1.5, 1.0]), edge([0.0, -1.0], [1.5, 1.0])],
                [edge([1.0, 0.0], [1.0, 3.0]), edge([-1.0, 0.0], [1.0, 3.0])]]},
            {"parts": ["spacer", "peg"], "constraints": [
                [edge([0.0, -1.0], [1.5, 1.0]), edge([0.0, -1.0], [2.5, 1.0])],
                [edge([1.0, 0.0], [2.0, 3.0]), edge([-1.0, 0.0], [2.0, 3.0])]]}
        ]
    });
    write_planar(
        root,
        "lip2d",
        "2D toleranced, Latombe & Wilson Fig. 8: the peg leaves straight up only for some parameter values",
        &[
            (
                "frame",
                vec![
                    [0.0, 0.0, 8.0, 1.0],
                    [0.0, 1.0, 1.0, 7.0],
                    [1.0, 6.0, 2.0, 7.0],
                ],
            ),
            ("spacer", vec![[1.0, 1.0, 2.0, 6.0]]),
            ("peg", vec![[2.0, 1.0, 3.0, 5.0]]),
        ],
        Some(&tolerances),
    );
    hole3d(root, "hole_clearance", "3D toleranced: a square peg in a blind hole with clearance 0.1, faces ±0.02: a guaranteed plan", 0.1, 0.02);
    hole3d(root, "hole_tight", "3D toleranced: a square peg in a blind hole with clearance 0.01, faces ±0.02: a possible plan", 0.01, 0.02);
    stack_toleranced(root, "stack_toleranced", "the bolted stack (12 parts, mm) with toleranced plates, holes, bolts and nuts: a guaranteed plan", false);
    stack_toleranced(root, "stack_offset", "the bolted stack with the plates' places toleranced ±0.2 mm: holes may misalign with the bolts", true);
}
