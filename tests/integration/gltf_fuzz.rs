//! A seeded, bounded fuzz test of what reads glTF: the pre-check
//! (`scene::gltf_check`) and Bevy's glTF loader behind it, with this
//! crate's conversion of what it loads.
//!
//! The seed is a small file that uses what the mutations aim at: a skinned,
//! morphed, textured quad (a sparse morph target among its two), a second
//! mesh without normals (Bevy works them out through the indices), an
//! animation of a node and of the morph weights, a camera, a point and a
//! spot light (`KHR_lights_punctual`), written both as `.gltf` (a base64
//! buffer) and as `.glb` (a BIN chunk). Each case changes one to three
//! things in it: a length, offset, stride, count or index set to a hostile
//! number, a type or URI to a hostile string, an array element removed or
//! repeated (morph targets among them), a sparse block added to an
//! accessor, a field removed or its type changed, bytes of the buffer
//! overwritten (indices past the vertices), and for a `.glb` its header's
//! and chunks' lengths and types, or the file cut short.
//!
//! Every case goes through the pre-check: it must not panic or take long,
//! and a refusal must start with the file's name and name the field, the
//! GLB part, or the line and column where the file is wrong. Each case it
//! accepts is loaded by Bevy's glTF loader (in batches, in one app without
//! a GPU, `PhongGltfPlugin` converting), and its scene spawned: no loader
//! may panic, the app must not panic, every load must end in bounded
//! updates. The whole runs in a child process whose allocator refuses any
//! one allocation past [`MAX_ALLOCATION`], so an unbounded one aborts it
//! with the case it was on; the parent kills a child that hangs.
//!
//! `BEVY_PHONG_GLTF_FUZZ_CASES` (default 10 000) and
//! `BEVY_PHONG_GLTF_FUZZ_SEED` change the run.

use std::{
    fs,
    io::Write,
    panic::{AssertUnwindSafe, catch_unwind},
    path::PathBuf,
    process::{Command, Stdio},
    sync::atomic::Ordering,
    time::{Duration, Instant},
};

use bevy::{
    asset::{AssetLoadError, LoadState},
    gltf::{Gltf, GltfAssetLabel},
    prelude::*,
};
use bevy_phong::{
    interop::GltfScope,
    scene::gltf_check::{check_gltf_bounds, parse_gltf},
};
use gltf::json::Value;

use crate::fuzz::Rng;

/// The largest single allocation the child process grants: 256 MiB, four
/// times the most a file within the limits may make Bevy allocate at once
/// (an accessor without data: `MAX_MESH_VERTICES` elements of a 64-byte
/// matrix). The seed's files are a few kilobytes.
const MAX_ALLOCATION: usize = 256 << 20;

/// Cases the pre-check accepted, loaded by Bevy's loader together.
const BATCH: usize = 64;

/// The seed's buffer: what each part holds, at the byte it starts (the
/// buffer views below list the same).
fn seed_buffer() -> Vec<u8> {
    let mut b = Vec::new();
    let floats = |b: &mut Vec<u8>, xs: &[f32]| xs.iter().for_each(|x| b.extend(x.to_le_bytes()));
    // 0: four positions.
    floats(
        &mut b,
        &[-1., -1., 0., 1., -1., 0., 1., 1., 0., -1., 1., 0.],
    );
    // 48: four normals.
    floats(&mut b, &[0., 0., 1.].repeat(4));
    // 96: four UVs.
    floats(&mut b, &[0., 1., 1., 1., 1., 0., 0., 0.]);
    // 128: six u16 indices, then two bytes' padding.
    [0u16, 1, 2, 0, 2, 3]
        .iter()
        .for_each(|i| b.extend(i.to_le_bytes()));
    b.extend([0; 4]);
    // 144: morph target 0, four displacements.
    floats(&mut b, &[0., 0., 0.5].repeat(4));
    // 192: the sparse target's indices (u16: vertices 1 and 3).
    [1u16, 3].iter().for_each(|i| b.extend(i.to_le_bytes()));
    // 196: its two displacements.
    floats(&mut b, &[0., 0.2, 0., 0., -0.2, 0.]);
    // 220: four vertices' joints (u16 x 4, all joint 0).
    b.extend([0; 32]);
    // 252: their weights.
    floats(&mut b, &[1., 0., 0., 0.].repeat(4));
    // 316: one inverse bind matrix (the identity).
    floats(
        &mut b,
        &[
            1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1.,
        ],
    );
    // 380: two key times.
    floats(&mut b, &[0., 1.]);
    // 388: two translations.
    floats(&mut b, &[2., 0., 0., 2., 1., 0.]);
    // 412: two keys of two morph weights.
    floats(&mut b, &[0., 0., 1., 0.5]);
    assert_eq!(b.len(), 428);
    b
}

/// The seed's JSON; `BUFFER` and `IMAGE` stand for the data URIs.
const SEED_JSON: &str = r#"{
  "asset": {"version": "2.0"},
  "extensionsUsed": ["KHR_lights_punctual"],
  "extensions": {"KHR_lights_punctual": {"lights": [
    {"type": "point", "color": [1, 0.9, 0.8], "intensity": 20, "range": 30},
    {"type": "spot", "intensity": 10, "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.6}}
  ]}},
  "scene": 0,
  "scenes": [{"nodes": [0, 2, 3, 4, 5, 6]}],
  "nodes": [
    {"name": "skinned", "mesh": 0, "skin": 0},
    {"name": "joint", "translation": [0, 0, 0]},
    {"name": "plain", "mesh": 1, "translation": [2, 0, 0]},
    {"name": "camera", "camera": 0, "translation": [0, 0, 5]},
    {"name": "bulb", "translation": [0, 2, 2], "extensions": {"KHR_lights_punctual": {"light": 0}}},
    {"name": "spot", "translation": [0, 3, 0], "rotation": [-0.3827, 0, 0, 0.9239],
     "extensions": {"KHR_lights_punctual": {"light": 1}}},
    {"name": "joint's parent", "children": [1], "scale": [1, 1, 1]}
  ],
  "skins": [{"joints": [1], "inverseBindMatrices": 8}],
  "cameras": [{"type": "perspective",
               "perspective": {"yfov": 0.8, "znear": 0.1, "zfar": 100, "aspectRatio": 1.5}}],
  "meshes": [
    {"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2,
                                    "JOINTS_0": 6, "WEIGHTS_0": 7},
                     "indices": 3, "material": 0, "mode": 4,
                     "targets": [{"POSITION": 4}, {"POSITION": 5}]}],
     "weights": [0.5, 0]},
    {"primitives": [{"attributes": {"POSITION": 0}, "indices": 3}]}
  ],
  "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [1, 0.5, 0.2, 1],
                                          "baseColorTexture": {"index": 0},
                                          "metallicFactor": 0, "roughnessFactor": 0.5},
                 "emissiveFactor": [0.1, 0, 0], "alphaMode": "BLEND", "doubleSided": true}],
  "textures": [{"source": 0, "sampler": 0}],
  "samplers": [{"magFilter": 9729, "minFilter": 9987, "wrapS": 10497, "wrapT": 33071}],
  "images": [{"uri": "IMAGE"}],
  "animations": [{
    "channels": [{"sampler": 0, "target": {"node": 2, "path": "translation"}},
                 {"sampler": 1, "target": {"node": 0, "path": "weights"}}],
    "samplers": [{"input": 9, "output": 10, "interpolation": "LINEAR"},
                 {"input": 9, "output": 11, "interpolation": "STEP"}]
  }],
  "buffers": [{"byteLength": 428, "uri": "BUFFER"}],
  "bufferViews": [
    {"buffer": 0, "byteOffset": 0, "byteLength": 48},
    {"buffer": 0, "byteOffset": 48, "byteLength": 48},
    {"buffer": 0, "byteOffset": 96, "byteLength": 32},
    {"buffer": 0, "byteOffset": 128, "byteLength": 12},
    {"buffer": 0, "byteOffset": 144, "byteLength": 48},
    {"buffer": 0, "byteOffset": 192, "byteLength": 4},
    {"buffer": 0, "byteOffset": 196, "byteLength": 24},
    {"buffer": 0, "byteOffset": 220, "byteLength": 32},
    {"buffer": 0, "byteOffset": 252, "byteLength": 64},
    {"buffer": 0, "byteOffset": 316, "byteLength": 64},
    {"buffer": 0, "byteOffset": 380, "byteLength": 8},
    {"buffer": 0, "byteOffset": 388, "byteLength": 24},
    {"buffer": 0, "byteOffset": 412, "byteLength": 16}
  ],
  "accessors": [
    {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
     "min": [-1, -1, 0], "max": [1, 1, 0]},
    {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"},
    {"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC2"},
    {"bufferView": 3, "componentType": 5123, "count": 6, "type": "SCALAR"},
    {"bufferView": 4, "componentType": 5126, "count": 4, "type": "VEC3",
     "min": [0, 0, 0.5], "max": [0, 0, 0.5]},
    {"componentType": 5126, "count": 4, "type": "VEC3", "min": [0, -0.2, 0], "max": [0, 0.2, 0],
     "sparse": {"count": 2, "indices": {"bufferView": 5, "componentType": 5123},
                "values": {"bufferView": 6}}},
    {"bufferView": 7, "componentType": 5123, "count": 4, "type": "VEC4"},
    {"bufferView": 8, "componentType": 5126, "count": 4, "type": "VEC4"},
    {"bufferView": 9, "componentType": 5126, "count": 1, "type": "MAT4"},
    {"bufferView": 10, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [1]},
    {"bufferView": 11, "componentType": 5126, "count": 2, "type": "VEC3"},
    {"bufferView": 12, "componentType": 5126, "count": 4, "type": "SCALAR"}
  ]
}"#;

/// Standard base64 with padding (what a glTF data URI holds).
pub(crate) fn base64(bytes: &[u8]) -> String {
    const DIGITS: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::new();
    for chunk in bytes.chunks(3) {
        let n = chunk
            .iter()
            .enumerate()
            .fold(0u32, |n, (i, &b)| n | u32::from(b) << (16 - 8 * i));
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(DIGITS[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// A 2 x 2 PNG (the seed's texture), made with the `image` crate.
fn seed_png() -> Vec<u8> {
    let pixels = image::RgbaImage::from_fn(2, 2, |x, y| {
        image::Rgba([255 * x as u8, 255 * y as u8, 128, 255])
    });
    let mut png = Vec::new();
    pixels
        .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .expect("a PNG");
    png
}

/// A GLB of `json` and the BIN chunk `bin` (none when empty): the header
/// (magic, version 2, total length), the JSON chunk padded with spaces and
/// the BIN chunk with zeros to four bytes.
fn glb(json: &[u8], bin: &[u8]) -> Vec<u8> {
    let pad = |n: usize| n.div_ceil(4) * 4;
    let (json_len, bin_len) = (pad(json.len()), pad(bin.len()));
    let total = 12 + 8 + json_len + if bin.is_empty() { 0 } else { 8 + bin_len };
    let mut out = Vec::with_capacity(total);
    out.extend(b"glTF");
    out.extend(2u32.to_le_bytes());
    out.extend((total as u32).to_le_bytes());
    out.extend((json_len as u32).to_le_bytes());
    out.extend(b"JSON");
    out.extend(json);
    out.resize(20 + json_len, b' ');
    if !bin.is_empty() {
        out.extend((bin_len as u32).to_le_bytes());
        out.extend(b"BIN\0");
        out.extend(bin);
        out.resize(total, 0);
    }
    out
}

/// What a number in the file may become (beside its neighbours and double).
const HOSTILE_NUMBERS: [f64; 20] = [
    0.0,
    1.0,
    -1.0,
    2.0,
    3.0,
    7.0,
    255.0,
    256.0,
    65535.0,
    65536.0,
    2147483647.0,
    2147483648.0,
    4294967295.0,
    4294967296.0,
    9007199254740992.0,
    1.8446744073709552e19,
    1e300,
    -1e300,
    0.5,
    1e-40,
];

/// What a string in the file may become: other accessor types, modes and
/// paths, and URIs that climb out, are absolute, name a missing file, hold
/// bad base64 or point at the network.
const HOSTILE_STRINGS: [&str; 30] = [
    "VEC2",
    "VEC3",
    "VEC4",
    "SCALAR",
    "MAT2",
    "MAT3",
    "MAT4",
    "bogus",
    "",
    "LINEAR",
    "STEP",
    "CUBICSPLINE",
    "translation",
    "rotation",
    "scale",
    "weights",
    "OPAQUE",
    "MASK",
    "spot",
    "directional",
    "../../secret.bin",
    "/etc/passwd",
    "missing.bin",
    "C:\\x.bin",
    "%2e%2e/%2e%2e/x.bin",
    "http://127.0.0.1:1/x.bin",
    "data:application/octet-stream;base64,AAAA",
    "data:application/octet-stream;base64,!!!!",
    "data:,",
    "data:image/png;base64,iVBORw0KGgo=",
];

/// The fields whose numbers say where data is and how much: most mutations
/// aim at them.
const STRUCTURAL: [&str; 36] = [
    "byteLength",
    "byteOffset",
    "byteStride",
    "count",
    "bufferView",
    "buffer",
    "componentType",
    "indices",
    "material",
    "mode",
    "POSITION",
    "NORMAL",
    "TEXCOORD_0",
    "JOINTS_0",
    "WEIGHTS_0",
    "sampler",
    "input",
    "output",
    "node",
    "mesh",
    "skin",
    "camera",
    "light",
    "source",
    "index",
    "inverseBindMatrices",
    "joints",
    "skeleton",
    "children",
    "nodes",
    "scene",
    "targets",
    "sparse",
    "values",
    "weights",
    "texCoord",
];

/// One step into a JSON value.
#[derive(Clone)]
enum Step {
    Key(String),
    Index(usize),
}

/// Every value in `value` with the path to it and the key it sits under
/// (its nearest).
fn paths(
    value: &Value,
    path: &mut Vec<Step>,
    key: Option<&str>,
    out: &mut Vec<(Vec<Step>, Option<String>)>,
) {
    out.push((path.clone(), key.map(str::to_string)));
    match value {
        Value::Object(map) => {
            for (k, v) in map {
                path.push(Step::Key(k.clone()));
                paths(v, path, Some(k), out);
                path.pop();
            }
        }
        Value::Array(items) => {
            for (i, v) in items.iter().enumerate() {
                path.push(Step::Index(i));
                paths(v, path, key, out);
                path.pop();
            }
        }
        _ => {}
    }
}

fn at_mut<'a>(value: &'a mut Value, path: &[Step]) -> &'a mut Value {
    path.iter().fold(value, |v, step| match step {
        Step::Key(k) => &mut v[k.as_str()],
        Step::Index(i) => &mut v[*i],
    })
}

/// A number value: one of the hostile numbers, or the old one's neighbour
/// or double.
fn hostile_number(old: Option<f64>, rng: &mut Rng) -> Value {
    let n = match (old, rng.below(4)) {
        (Some(o), 0) => o + 1.0,
        (Some(o), 1) => o - 1.0,
        (Some(o), 2) => o * 2.0,
        _ => *rng.pick(&HOSTILE_NUMBERS),
    };
    if n.fract() == 0.0 && (0.0..1.8e19).contains(&n) {
        Value::from(n as u64)
    } else if n.fract() == 0.0 && (-9e18..0.0).contains(&n) {
        Value::from(n as i64)
    } else {
        Value::from(n)
    }
}

/// A sparse block with hostile counts, offsets and index types.
fn hostile_sparse(rng: &mut Rng) -> Value {
    let count = if rng.below(2) == 0 {
        Value::from(rng.below(6) as u64)
    } else {
        hostile_number(None, rng)
    };
    let mut sparse = gltf::json::deserialize::from_str::<Value>(
        r#"{"indices": {"bufferView": 5, "componentType": 5123}, "values": {"bufferView": 6}}"#,
    )
    .expect("JSON");
    sparse["count"] = count;
    sparse["indices"]["byteOffset"] = Value::from(rng.below(9) as u64);
    sparse["indices"]["componentType"] = Value::from(*rng.pick(&[5121u64, 5123, 5125, 5126]));
    sparse["indices"]["bufferView"] = Value::from(rng.below(13) as u64);
    sparse["values"]["bufferView"] = Value::from(rng.below(13) as u64);
    sparse["values"]["byteOffset"] = Value::from(rng.below(30) as u64);
    sparse
}

/// One mutation of the JSON `value`.
fn mutate_json(value: &mut Value, rng: &mut Rng) {
    let mut all = Vec::new();
    paths(value, &mut Vec::new(), None, &mut all);
    // Mostly a value under a structural key.
    let structural: Vec<_> = all
        .iter()
        .filter(|(_, key)| key.as_deref().is_some_and(|k| STRUCTURAL.contains(&k)))
        .collect();
    let (path, _) = if rng.below(10) < 7 && !structural.is_empty() {
        (*rng.pick(&structural)).clone()
    } else {
        rng.pick(&all).clone()
    };
    let target = at_mut(value, &path);
    match rng.below(10) {
        // Another type altogether.
        0 => {
            *target = rng
                .pick(&[
                    Value::Null,
                    Value::from("x"),
                    Value::Array(vec![]),
                    Value::from(true),
                    gltf::json::deserialize::from_str("{}").expect("JSON"),
                ])
                .clone();
        }
        _ => match target {
            Value::Number(n) => *target = hostile_number(n.as_f64(), rng),
            Value::String(_) => *target = Value::from(*rng.pick(&HOSTILE_STRINGS)),
            Value::Array(items) => match rng.below(5) {
                0 if !items.is_empty() => {
                    items.remove(rng.below(items.len()));
                }
                1 | 2 if !items.is_empty() => {
                    let copy = items[rng.below(items.len())].clone();
                    items.push(copy);
                }
                3 => items.clear(),
                _ => items.push(hostile_number(None, rng)),
            },
            Value::Object(map) => {
                let keys: Vec<String> = map.keys().cloned().collect();
                match rng.below(4) {
                    0 if !keys.is_empty() => {
                        map.remove(rng.pick(&keys));
                    }
                    1 if map.contains_key("componentType") => {
                        map.insert("sparse".into(), hostile_sparse(rng));
                    }
                    2 if map.contains_key("attributes") => {
                        // A morph target naming any accessor.
                        let target = gltf::json::deserialize::from_str::<Value>(&format!(
                            r#"{{"POSITION": {}}}"#,
                            rng.below(13)
                        ))
                        .expect("JSON");
                        match map.get_mut("targets").and_then(Value::as_array_mut) {
                            Some(targets) => targets.push(target),
                            None => {
                                map.insert("targets".into(), Value::Array(vec![target]));
                            }
                        }
                    }
                    _ => {
                        let key =
                            *rng.pick(&["byteStride", "sparse", "min", "max", "bufferView", "uri"]);
                        let new = match key {
                            "sparse" => hostile_sparse(rng),
                            "uri" => Value::from(*rng.pick(&HOSTILE_STRINGS)),
                            "min" | "max" => Value::Array(vec![hostile_number(None, rng)]),
                            _ => hostile_number(None, rng),
                        };
                        map.insert(key.into(), new);
                    }
                }
            }
            _ => *target = hostile_number(None, rng),
        },
    }
}

/// Bytes of the buffer overwritten: an index past the vertices, NaNs, a
/// joint past the skin's.
fn mutate_buffer(buffer: &mut [u8], rng: &mut Rng) {
    let at = if rng.below(2) == 0 {
        128 + rng.below(12) // the indices
    } else {
        rng.below(buffer.len())
    };
    let with = *rng.pick(&[0xff, 0x7f, 0xc0, 0x04, 0x00]);
    for byte in buffer.iter_mut().skip(at).take(1 + rng.below(4)) {
        *byte = with;
    }
}

/// A hostile u32 for a GLB length field, near `fair`.
fn hostile_length(fair: u32, rng: &mut Rng) -> u32 {
    *rng.pick(&[
        0,
        1,
        11,
        12,
        13,
        fair.wrapping_sub(1),
        fair.wrapping_add(1),
        fair.wrapping_add(4),
        fair / 2,
        u32::MAX,
        u32::MAX - 11,
    ])
}

/// One mutation of a GLB's framing: its header's or a chunk's length or
/// type, the file cut short, bytes added or flipped.
fn mutate_glb(bytes: &mut Vec<u8>, rng: &mut Rng) {
    let read = |b: &[u8], at: usize| u32::from_le_bytes(b[at..at + 4].try_into().expect("4 bytes"));
    let write =
        |b: &mut Vec<u8>, at: usize, v: u32| b[at..at + 4].copy_from_slice(&v.to_le_bytes());
    let bin_at = 20 + read(bytes, 12) as usize;
    match rng.below(8) {
        0 => {
            let fair = read(bytes, 8);
            write(bytes, 8, hostile_length(fair, rng));
        }
        1 => {
            let fair = read(bytes, 12);
            write(bytes, 12, hostile_length(fair, rng));
        }
        2 if bin_at + 8 <= bytes.len() => {
            let fair = read(bytes, bin_at);
            write(bytes, bin_at, hostile_length(fair, rng));
        }
        3 => {
            let at = *rng.pick(&[16, bin_at + 4]);
            if at + 4 <= bytes.len() {
                let ty = *rng.pick(&[*b"BIN\0", *b"JSON", *b"XXXX", [0; 4]]);
                bytes[at..at + 4].copy_from_slice(&ty);
            }
        }
        4 => write(bytes, 4, *rng.pick(&[0, 1, 3, u32::MAX])),
        5 => {
            let keep = rng.below(bytes.len());
            bytes.truncate(keep);
        }
        6 => bytes.extend((0..1 + rng.below(16)).map(|_| rng.next() as u8)),
        _ => {
            let at = rng.below(bytes.len());
            bytes[at] ^= 1 << rng.below(8);
        }
    }
}

/// One mutation of a `.gltf`'s text: a byte flipped, a stretch deleted, the
/// file cut short.
fn mutate_text(bytes: &mut Vec<u8>, rng: &mut Rng) {
    let at = rng.below(bytes.len());
    match rng.below(3) {
        0 => bytes[at] ^= 1 << rng.below(8),
        1 => {
            let end = (at + 1 + rng.below(40)).min(bytes.len());
            bytes.drain(at..end);
        }
        _ => bytes.truncate(at),
    }
}

/// Case `case` of the run seeded with `seed`: the file's bytes and its
/// extension.
fn make_case(case: u64, seed: u64, buffer: &[u8], png: &str) -> (Vec<u8>, &'static str) {
    let mut rng = Rng((seed ^ case.wrapping_mul(0x9e37_79b9_7f4a_7c15)) | 1);
    let binary = case % 2 == 1;
    let mut json: Value = gltf::json::deserialize::from_str(SEED_JSON).expect("the seed's JSON");
    json["images"][0]["uri"] = Value::from(format!("data:image/png;base64,{png}"));
    let mut buffer = buffer.to_vec();
    // Cases 0 and 1 are the seed as it is.
    let mutations = if case < 2 { 0 } else { 1 + rng.below(3) };
    if mutations > 0 && rng.below(5) == 0 {
        mutate_buffer(&mut buffer, &mut rng);
    }
    if binary {
        json["buffers"][0]
            .as_object_mut()
            .expect("the buffer")
            .remove("uri");
    } else {
        json["buffers"][0]["uri"] = Value::from(format!(
            "data:application/octet-stream;base64,{}",
            base64(&buffer)
        ));
    }
    for _ in 0..mutations {
        mutate_json(&mut json, &mut rng);
    }
    let text = gltf::json::serialize::to_vec(&json).expect("JSON");
    let mut bytes = if binary { glb(&text, &buffer) } else { text };
    if mutations > 0 && rng.below(4) == 0 {
        if binary {
            mutate_glb(&mut bytes, &mut rng);
        } else {
            mutate_text(&mut bytes, &mut rng);
        }
    }
    (bytes, if binary { "glb" } else { "gltf" })
}

/// Whether the pre-check's refusal `message` of the file `path` names where
/// the file is wrong: after the file's name, a part of it (an accessor,
/// view, buffer, image, mesh; a GLB header or chunk; a JSON path as the
/// `gltf` crate's validation writes it) or the line and column of a JSON
/// syntax error.
fn names_where(path: &str, message: &str) -> bool {
    let Some(rest) = message.strip_prefix(&format!("{path}: ")) else {
        return false;
    };
    const PARTS: [&str; 18] = [
        "skin ",
        "animation ",
        "accessor ",
        "buffer view ",
        "buffer ",
        "image ",
        "mesh ",
        "GLB ",
        "chunk",
        " line ",
        "accessors[",
        "bufferViews[",
        "buffers[",
        "meshes[",
        "nodes[",
        "scenes[",
        "animations[",
        "extensions",
    ];
    // The `gltf` crate's validation: "invalid glTF: PATH: what;" for each.
    let validation = rest
        .split_once("invalid glTF: ")
        .and_then(|(_, paths)| paths.split_once(": "))
        .is_some_and(|(path, _)| !path.is_empty() && !path.contains(' '));
    validation || PARTS.iter().any(|part| rest.contains(part))
}

/// How a run went.
#[derive(Default, Debug)]
struct Tally {
    refused: usize,
    loaded: usize,
    refused_by_bevy: usize,
}

/// The asset folder the child writes the accepted cases into.
fn folder() -> PathBuf {
    std::env::temp_dir().join(format!("bevy_phong_gltf_fuzz_{}", std::process::id()))
}

/// One update of `app`; a panic in it fails the run naming `cases`.
fn update(app: &mut App, cases: &[(u64, String)]) {
    if catch_unwind(AssertUnwindSafe(|| app.update())).is_err() {
        panic!("the app panicked while loading or converting cases {cases:?}");
    }
}

/// Bevy's loader on `batch` (files written in `folder`): each load ends,
/// none panics; the scenes of those that load are spawned and converted.
/// In an app of its own, dropped after: without a renderer, despawning
/// what a glTF scene spawns panics in Bevy's render-world sync hooks.
fn load_batch(folder: &std::path::Path, batch: &[(u64, String)], tally: &mut Tally) {
    let mut app = crate::gltf::gltf_app_in(folder, GltfScope::default());
    let app = &mut app;
    let server = app.world().resource::<AssetServer>().clone();
    let handles: Vec<Handle<Gltf>> = batch
        .iter()
        .map(|(_, file)| server.load(file.clone()))
        .collect();
    let started = Instant::now();
    loop {
        update(app, batch);
        let pending = handles
            .iter()
            .filter(|h| {
                matches!(
                    server.load_state(*h),
                    LoadState::Loading | LoadState::NotLoaded
                )
            })
            .count();
        if pending == 0 {
            break;
        }
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "{pending} of cases {batch:?} still loading after two minutes"
        );
        std::thread::sleep(Duration::from_millis(1));
    }
    let mut roots = Vec::new();
    for ((case, file), handle) in batch.iter().zip(&handles) {
        match server.load_state(handle) {
            LoadState::Failed(error) => {
                if let AssetLoadError::AssetLoaderPanic { .. } = *error {
                    panic!("Bevy's glTF loader panicked on case {case} ({file}): {error}");
                }
                tally.refused_by_bevy += 1;
            }
            _ => {
                tally.loaded += 1;
                let scenes = app
                    .world()
                    .resource::<Assets<Gltf>>()
                    .get(handle)
                    .map_or(0, |g| g.scenes.len());
                if scenes > 0 {
                    let scene = server.load(GltfAssetLabel::Scene(0).from_asset(file.clone()));
                    roots.push(app.world_mut().spawn(WorldAssetRoot(scene)).id());
                }
            }
        }
    }
    // The scenes spawn and convert (their materials, lights, cameras).
    for _ in 0..6 {
        update(app, batch);
    }
    assert!(
        roots
            .iter()
            .all(|&root| app.world().get_entity(root).is_ok())
    );
    for (_, file) in batch {
        fs::remove_file(folder.join(file)).ok();
    }
}

/// The fuzz run itself, in the child process (alone in its process, so
/// that the allocation cap is its own). Alone (no variable) it does nothing.
#[test]
#[ignore = "the child process of mutated_gltf_files_are_refused_by_field_or_load_without_a_panic"]
fn gltf_fuzz_child() {
    let Ok(role) = std::env::var("BEVY_PHONG_GLTF_FUZZ_CHILD") else {
        return;
    };
    if role == "cap" {
        // The cap itself: one byte past it must abort the process.
        crate::ALLOCATION_CAP.store(MAX_ALLOCATION, Ordering::Relaxed);
        let past: Vec<u8> = Vec::with_capacity(MAX_ALLOCATION + 1);
        std::hint::black_box(&past);
        return;
    }
    let cases: u64 = std::env::var("BEVY_PHONG_GLTF_FUZZ_CASES")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(10_000);
    let seed: u64 = std::env::var("BEVY_PHONG_GLTF_FUZZ_SEED")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(0x5eed_61f7);
    let folder = folder();
    fs::create_dir_all(folder.join("fuzz")).expect("the fuzz folder");
    crate::ALLOCATION_CAP.store(MAX_ALLOCATION, Ordering::Relaxed);
    let (buffer, png) = (seed_buffer(), base64(&seed_png()));
    let mut progress = std::io::stdout();
    let mut tally = Tally::default();
    let mut batch = Vec::new();
    let started = Instant::now();
    for case in 0..cases {
        let (bytes, extension) = make_case(case, seed, &buffer, &png);
        let file = format!("fuzz/c{case}.{extension}");
        writeln!(progress, "case {case}").ok();
        let checked = Instant::now();
        let verdict = catch_unwind(|| {
            let parsed = parse_gltf(&file, &bytes)?;
            // No external buffer exists in the fuzz's folder.
            let external: Vec<Vec<u8>> =
                parsed.external_buffers.iter().map(|_| Vec::new()).collect();
            check_gltf_bounds(&file, &parsed, &external)
        });
        assert!(
            checked.elapsed() < Duration::from_secs(2),
            "the pre-check took {:?} on case {case}",
            checked.elapsed()
        );
        match verdict {
            Err(_) => panic!("the pre-check panicked on case {case} (seed {seed})"),
            Ok(Err(message)) => {
                assert!(case >= 2, "the seed itself was refused: {message}");
                assert!(
                    names_where(&file, &message),
                    "case {case}'s refusal names no field: {message}"
                );
                tally.refused += 1;
            }
            Ok(Ok(())) => {
                fs::write(folder.join(&file), &bytes).expect("the case's file");
                batch.push((case, file));
            }
        }
        if batch.len() == BATCH || case + 1 == cases && !batch.is_empty() {
            let before = tally.loaded;
            load_batch(&folder, &batch, &mut tally);
            if batch[0].0 == 0 {
                assert!(tally.loaded - before >= 2, "the seed itself did not load");
            }
            batch.clear();
        }
    }
    crate::ALLOCATION_CAP.store(usize::MAX, Ordering::Relaxed);
    fs::remove_dir_all(&folder).ok();
    println!(
        "{cases} cases in {:.1} s: {} refused by the pre-check, {} loaded by Bevy, {} refused by \
         Bevy's loader",
        started.elapsed().as_secs_f64(),
        tally.refused,
        tally.loaded,
        tally.refused_by_bevy
    );
}

#[test]
fn the_fuzz_childs_allocation_cap_aborts_it() {
    let output = Command::new(std::env::current_exe().expect("the test binary"))
        .args([
            "gltf_fuzz::gltf_fuzz_child",
            "--exact",
            "--ignored",
            "--test-threads=1",
        ])
        .env("BEVY_PHONG_GLTF_FUZZ_CHILD", "cap")
        .output()
        .expect("the child runs");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        !output.status.success(),
        "the child survived an allocation past the cap"
    );
    // 256 MiB + 1 = 268435457 bytes.
    assert!(
        stderr.contains("memory allocation of 268435457 bytes failed"),
        "{stderr}"
    );
}

#[test]
fn mutated_gltf_files_are_refused_by_field_or_load_without_a_panic() {
    let test_binary = std::env::current_exe().expect("the test binary");
    let log = std::env::temp_dir().join(format!("bevy_phong_gltf_fuzz_{}.log", std::process::id()));
    let mut child = Command::new(&test_binary)
        .args([
            "gltf_fuzz::gltf_fuzz_child",
            "--exact",
            "--ignored",
            "--nocapture",
            "--test-threads=1",
        ])
        .env("BEVY_PHONG_GLTF_FUZZ_CHILD", "1")
        // Panics in a line each, their messages in the tail kept below.
        .env("RUST_BACKTRACE", "0")
        .stdout(fs::File::create(&log).expect("the log"))
        .stderr(Stdio::piped())
        .spawn()
        .expect("the child starts");
    let stderr = child.stderr.take().expect("stderr");
    // Its stderr (Bevy's warnings on the cases it refuses) read as it comes,
    // the last lines kept.
    let tail = std::thread::spawn(move || {
        use std::io::BufRead;
        let mut last = std::collections::VecDeque::new();
        for line in std::io::BufReader::new(stderr)
            .lines()
            .map_while(Result::ok)
        {
            last.push_back(line);
            if last.len() > 30 {
                last.pop_front();
            }
        }
        last.into_iter().collect::<Vec<_>>().join("\n")
    });
    let started = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("the child's state") {
            break Some(status);
        }
        if started.elapsed() > Duration::from_secs(600) {
            child.kill().ok();
            child.wait().ok();
            break None;
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let stderr = tail.join().unwrap_or_default();
    let out = fs::read_to_string(&log).unwrap_or_default();
    fs::remove_file(&log).ok();
    let last_case = out
        .lines()
        .rev()
        .find(|l| l.starts_with("case "))
        .unwrap_or("no case");
    match status {
        None => panic!("the fuzz hung at {last_case} (killed after ten minutes)\n{stderr}"),
        Some(status) if !status.success() => {
            panic!("the fuzz failed ({status}) at {last_case}\n{stderr}")
        }
        Some(_) => {}
    }
    let summary = out
        .lines()
        .find(|l| l.contains(" cases in "))
        .expect("the child's summary");
    println!("{summary}");
}

/// The real files in `assets/models` (the Khronos sample models, made by
/// others, and the features file): each passes the pre-check, which must
/// refuse only what is broken.
#[test]
fn every_model_in_the_assets_passes_the_pre_check() {
    use bevy_phong::scene::gltf_check::check_gltf_on_disk;
    let assets = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/assets"));
    let mut folders = vec![assets.join("models")];
    let mut checked = Vec::new();
    while let Some(folder) = folders.pop() {
        for entry in fs::read_dir(&folder).expect("the models folder") {
            let path = entry.expect("an entry").path();
            if path.is_dir() {
                folders.push(path);
            } else if path.extension().is_some_and(|e| e == "gltf" || e == "glb") {
                let inside = path.strip_prefix(assets).expect("inside the assets");
                let inside = inside.to_string_lossy().replace('\\', "/");
                assert_eq!(check_gltf_on_disk(assets, &inside), Ok(()), "{inside}");
                checked.push(inside);
            }
        }
    }
    // Box (both forms), BoxTextured, Duck, ClearCoatTest, Features.
    assert!(checked.len() >= 6, "{checked:?}");
}
