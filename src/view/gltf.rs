//! `ndbg export --gltf`: the exploded view as binary glTF 2.0 (gltf-json, the glTF
//! crates' own model), for Blender or any glTF viewer: one node per part (its mesh
//! and material), one animation per step moving that step's subassembly, and one
//! animation of the whole plan, a second per step. Lengths are the input's; glTF's
//! y is up, so the root node turns the input's z up.

use super::{colour, Keyframes};
use crate::error::{Error, Result};
use crate::model::Assembly;
use crate::plan::Plan;
use gltf_json as json;
use json::validation::Checked::Valid;
use json::validation::USize64;
use std::borrow::Cow;

/// The BIN chunk being written, and the glTF document that describes it.
struct Writer {
    root: json::Root,
    bin: Vec<u8>,
}

/// What an accessor holds.
enum Data<'a> {
    Points(&'a [[f32; 3]]),
    Rotations(&'a [[f32; 4]]),
    Indices(&'a [u32]),
    Times(&'a [f32]),
}

impl Writer {
    /// `data` appended to the BIN chunk with its view and accessor (`target` for the
    /// GPU buffers of meshes; bounds where glTF requires them).
    fn accessor(
        &mut self,
        data: Data,
        target: Option<json::buffer::Target>,
    ) -> json::Index<json::Accessor> {
        let (bytes, count, type_, component, bounds): (Vec<u8>, usize, _, _, _) = match data {
            Data::Points(p) => {
                let (lo, hi) = p.iter().fold(
                    ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]),
                    |(lo, hi), q| {
                        (
                            [0, 1, 2].map(|i| lo[i].min(q[i])),
                            [0, 1, 2].map(|i| hi[i].max(q[i])),
                        )
                    },
                );
                let bytes = p.iter().flatten().flat_map(|x| x.to_le_bytes()).collect();
                let bounds = target.map(|_| {
                    (
                        json::Value::from(lo.to_vec()),
                        json::Value::from(hi.to_vec()),
                    )
                });
                (
                    bytes,
                    p.len(),
                    json::accessor::Type::Vec3,
                    json::accessor::ComponentType::F32,
                    bounds,
                )
            }
            Data::Rotations(q) => (
                q.iter().flatten().flat_map(|x| x.to_le_bytes()).collect(),
                q.len(),
                json::accessor::Type::Vec4,
                json::accessor::ComponentType::F32,
                None,
            ),
            Data::Indices(i) => {
                let bytes = i.iter().flat_map(|x| x.to_le_bytes()).collect();
                (
                    bytes,
                    i.len(),
                    json::accessor::Type::Scalar,
                    json::accessor::ComponentType::U32,
                    None,
                )
            }
            Data::Times(t) => {
                let bytes = t.iter().flat_map(|x| x.to_le_bytes()).collect();
                let (lo, hi) = (t[0], t[t.len() - 1]);
                let bounds = Some((json::Value::from(vec![lo]), json::Value::from(vec![hi])));
                (
                    bytes,
                    t.len(),
                    json::accessor::Type::Scalar,
                    json::accessor::ComponentType::F32,
                    bounds,
                )
            }
        };
        let offset = self.bin.len();
        self.bin.extend_from_slice(&bytes);
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let view = self.root.push(json::buffer::View {
            buffer: json::Index::new(0),
            byte_length: USize64::from(bytes.len()),
            byte_offset: Some(USize64::from(offset)),
            byte_stride: None,
            extensions: None,
            extras: Default::default(),
            name: None,
            target: target.map(Valid),
        });
        let (min, max) = bounds.unzip();
        self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64::from(count),
            component_type: Valid(json::accessor::GenericComponentType(component)),
            extensions: None,
            extras: Default::default(),
            type_: Valid(type_),
            min,
            max,
            name: None,
            normalized: false,
            sparse: None,
        })
    }

    /// An animation of the parts `moving` (node, its translations at the `times`, and
    /// its rotations where it turns).
    fn animation(
        &mut self,
        name: String,
        times: json::Index<json::Accessor>,
        moving: &[(json::Index<json::Node>, Track)],
    ) {
        let mut channels = Vec::new();
        let mut samplers = Vec::new();
        for (node, track) in moving {
            let mut outputs = vec![(
                self.accessor(Data::Points(&track.translations), None),
                json::animation::Property::Translation,
            )];
            if let Some(rotations) = &track.rotations {
                outputs.push((
                    self.accessor(Data::Rotations(rotations), None),
                    json::animation::Property::Rotation,
                ));
            }
            for (output, path) in outputs {
                channels.push(json::animation::Channel {
                    sampler: json::Index::new(samplers.len() as u32),
                    target: json::animation::Target {
                        extensions: None,
                        extras: Default::default(),
                        node: *node,
                        path: Valid(path),
                    },
                    extensions: None,
                    extras: Default::default(),
                });
                samplers.push(json::animation::Sampler {
                    extensions: None,
                    extras: Default::default(),
                    input: times,
                    interpolation: Valid(json::animation::Interpolation::Linear),
                    output,
                });
            }
        }
        self.root.push(json::Animation {
            extensions: None,
            extras: Default::default(),
            channels,
            name: Some(name),
            samplers,
        });
    }
}

/// One node's keyframes: translations, and rotations if it ever turns.
struct Track {
    translations: Vec<[f32; 3]>,
    rotations: Option<Vec<[f32; 4]>>,
}

/// The binary glTF of `plan`'s exploded view over `assembly`.
pub fn glb(assembly: &Assembly, plan: &Plan) -> Result<Vec<u8>> {
    let unit = assembly.frame.unit;
    let user = |v: crate::geom::Vec3| (v / unit).to_array().map(|x| x as f32);
    let mut w = Writer {
        root: json::Root::default(),
        bin: Vec::new(),
    };
    let mut nodes = Vec::new();
    for (k, part) in assembly.parts.iter().enumerate() {
        let points: Vec<[f32; 3]> = part.mesh.vertices.iter().map(|v| user(*v)).collect();
        let indices: Vec<u32> = part.mesh.triangles.iter().flatten().copied().collect();
        let positions = w.accessor(
            Data::Points(&points),
            Some(json::buffer::Target::ArrayBuffer),
        );
        let indices = w.accessor(
            Data::Indices(&indices),
            Some(json::buffer::Target::ElementArrayBuffer),
        );
        let [r, g, b] = colour(k);
        let material = w.root.push(json::Material {
            double_sided: true,
            name: Some(part.name.clone()),
            pbr_metallic_roughness: json::material::PbrMetallicRoughness {
                base_color_factor: json::material::PbrBaseColorFactor([r, g, b, 1.0]),
                metallic_factor: json::material::StrengthFactor(0.0),
                roughness_factor: json::material::StrengthFactor(0.8),
                ..Default::default()
            },
            ..Default::default()
        });
        let mesh = w.root.push(json::Mesh {
            extensions: None,
            extras: Default::default(),
            name: Some(part.name.clone()),
            primitives: vec![json::mesh::Primitive {
                attributes: [(Valid(json::mesh::Semantic::Positions), positions)].into(),
                extensions: None,
                extras: Default::default(),
                indices: Some(indices),
                material: Some(material),
                mode: Valid(json::mesh::Mode::Triangles),
                targets: None,
            }],
            weights: None,
        });
        nodes.push(w.root.push(json::Node {
            mesh: Some(mesh),
            name: Some(part.name.clone()),
            ..Default::default()
        }));
    }
    // z up to glTF's y up: a quarter turn about x, after the model's origin.
    let turn = parry3d_f64::glamx::DQuat::from_rotation_x(-std::f64::consts::FRAC_PI_2);
    let origin = (turn * assembly.frame.origin).to_array().map(|x| x as f32);
    let q = turn.to_array().map(|x| x as f32);
    let root = w.root.push(json::Node {
        children: Some(nodes.clone()),
        name: Some(assembly.name.clone()),
        rotation: Some(json::scene::UnitQuaternion(q)),
        translation: Some(origin),
        ..Default::default()
    });
    w.root.push(json::Scene {
        extensions: None,
        extras: Default::default(),
        name: Some(assembly.name.clone()),
        nodes: vec![root],
    });
    w.root.scene = Some(json::Index::new(0));

    let frames = Keyframes::of(assembly, plan);
    // Per keyframe and part: the translation (user units) and the rotation.
    let poses: Vec<Vec<([f32; 3], [f32; 4])>> = frames
        .poses
        .iter()
        .map(|at| {
            at.iter()
                .map(|p| {
                    let (_, q, t) = p.to_scale_rotation_translation();
                    (user(t), q.to_array().map(|x| x as f32))
                })
                .collect()
        })
        .collect();
    let turns: Vec<bool> = (0..nodes.len())
        .map(|k| poses.iter().any(|at| at[k].1 != [0.0, 0.0, 0.0, 1.0]))
        .collect();
    let track = |k: usize, frames: std::ops::Range<usize>| Track {
        translations: frames.clone().map(|f| poses[f][k].0).collect(),
        rotations: turns[k].then(|| frames.map(|f| poses[f][k].1).collect()),
    };
    let n = plan.steps.len();
    if n > 0 {
        let last = poses.len();
        let times = w.accessor(Data::Times(&frames.times), None);
        let moved: Vec<_> = (0..nodes.len())
            .filter(|&k| (1..last).any(|f| poses[f - 1][k] != poses[f][k]))
            .map(|k| (nodes[k], track(k, 0..last)))
            .collect();
        w.animation("disassembly".into(), times, &moved);
        // Steps share their times' accessor: [0, 1], or [0, 0.5, 1] for two legs.
        let mut shared: Vec<(Vec<f32>, json::Index<json::Accessor>)> = Vec::new();
        for (s, step) in plan.steps.iter().enumerate() {
            let span = frames.starts[s]..frames.starts.get(s + 1).map_or(last, |e| e + 1);
            let local: Vec<f32> = frames.times[span.clone()]
                .iter()
                .map(|t| t - s as f32)
                .collect();
            let times = match shared.iter().find(|(t, _)| *t == local) {
                Some((_, index)) => *index,
                None => {
                    let index = w.accessor(Data::Times(&local), None);
                    shared.push((local, index));
                    index
                }
            };
            let moving: Vec<_> = (0..nodes.len())
                .filter(|&k| poses[span.start][k] != poses[span.end - 1][k])
                .map(|k| (nodes[k], track(k, span.clone())))
                .collect();
            w.animation(
                format!("step {}: {}", s + 1, step.moving.join(", ")),
                times,
                &moving,
            );
        }
    }
    w.root.push(json::Buffer {
        byte_length: USize64::from(w.bin.len()),
        extensions: None,
        extras: Default::default(),
        name: None,
        uri: None,
    });
    let text = json::serialize::to_vec(&w.root).expect("a glTF document serializes");
    // A GLB's length field has 32 bits.
    if text.len() + w.bin.len() > u32::MAX as usize - 64 {
        return Err(Error::Usage(format!(
            "assembly '{}' is too large for binary glTF (4 GiB at most)",
            assembly.name
        )));
    }
    gltf::binary::Glb {
        header: gltf::binary::Header {
            magic: *b"glTF",
            version: 2,
            length: 0,
        },
        json: Cow::Owned(text),
        bin: Some(Cow::Owned(w.bin)),
    }
    .to_vec()
    .map_err(|e| Error::Usage(format!("binary glTF: {e}")))
}
