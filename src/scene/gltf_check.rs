//! A glTF file checked before Bevy's glTF loader reads it: what would make
//! that loader read outside the asset folder, allocate without bound or
//! panic is refused with a message that names the part of the file (the
//! GLB header or chunk, the buffer, image, view, accessor or primitive).
//!
//! What is checked, each where Bevy's loader or the `gltf` crate under it
//! would otherwise go wrong: a GLB header's length (the `gltf` crate
//! subtracts its own 12 bytes from it); URIs as Bevy reads them (%-decoded:
//! UTF-8, inside the asset folder; a buffer's data URI of a buffer's type
//! and valid base64); each buffer holding the bytes it declares, each view
//! inside its buffer, each accessor (and a sparse accessor's indices and
//! values) inside its view, at least one element; and each primitive's
//! vertices: every attribute and morph target as many as `POSITION`,
//! `POSITION`'s bounds three numbers each, every index below the vertex
//! count.
//!
//! [`parse_gltf`] parses the file and checks its URIs; the caller reads the
//! external buffers it lists and [`check_gltf_bounds`] checks the rest
//! against them. The scene loader does both for each glTF mesh of a scene;
//! the `render` example for a model given by path.

use std::{borrow::Cow, path::Path};

use base64::Engine;

use super::{limits, validate::asset_path_problem};

/// A parsed glTF file and the asset paths of its external buffers.
pub struct GltfFile {
    /// The file, parsed and validated by the `gltf` crate.
    pub gltf: gltf::Gltf,
    /// Each buffer stored in a file of its own: (buffer index, its asset
    /// path, the glTF's folder joined with its URI).
    pub external_buffers: Vec<(usize, String)>,
}

/// The MIME types Bevy's glTF loader reads a buffer's data URI of.
const BUFFER_MIME_TYPES: [&str; 2] = ["application/octet-stream", "application/gltf-buffer"];

/// Parses `bytes`, the glTF (`.gltf` or `.glb`) at asset path `path`, and
/// checks each buffer's and image's URI as Bevy's loader reads it
/// (%-decoded): a `data:` URI, or a relative path that stays in the asset
/// folder.
pub fn parse_gltf(path: &str, bytes: &[u8]) -> Result<GltfFile, String> {
    check_glb_header(bytes).map_err(|e| format!("{path}: {e}"))?;
    let invalid = |e: gltf::Error| format!("{path}: invalid glTF file: {}", describe(&e));
    let gltf = gltf::Gltf::from_slice_without_validation(bytes).map_err(invalid)?;
    validate(&gltf)
        .map_err(|e| format!("{path}: {e}"))?
        .map_err(invalid)?;
    let folder = Path::new(path).parent().unwrap_or(Path::new(""));
    // The asset path a URI names (`None` for a `data:` URI), as Bevy's
    // loader joins it: the glTF's folder and the %-decoded URI.
    let resolve = |what: String, uri: &str| -> Result<Option<String>, String> {
        let decoded = decode_uri(uri).map_err(|e| format!("{path}: {what}'s uri {e}"))?;
        if decoded.starts_with("data:") {
            return Ok(None);
        }
        let joined = folder.join(&*decoded).to_string_lossy().replace('\\', "/");
        match asset_path_problem(&joined) {
            Some(problem) => Err(format!("{path}: {what}'s uri \"{uri}\" {problem}")),
            None => Ok(Some(joined)),
        }
    };
    let mut external_buffers = Vec::new();
    for buffer in gltf.buffers() {
        if let gltf::buffer::Source::Uri(uri) = buffer.source()
            && let Some(asset) = resolve(format!("buffer {}", buffer.index()), uri)?
        {
            external_buffers.push((buffer.index(), asset));
        }
    }
    for (i, image) in gltf.as_json().images.iter().enumerate() {
        if let Some(uri) = &image.uri {
            resolve(format!("image {i}"), uri)?;
        }
    }
    Ok(GltfFile {
        gltf,
        external_buffers,
    })
}

/// The `gltf` crate's validation of a parsed file (what its `from_slice`
/// does, which Bevy's loader calls), after the one check it relies on but
/// does not make first: it indexes the accessors with each primitive's
/// `POSITION` and panics on an index past them (and an animation channel's
/// target and an image's source, which it leaves unchecked). The outer
/// error is that.
fn validate(gltf: &gltf::Gltf) -> Result<Result<(), gltf::Error>, String> {
    use gltf::json::{mesh::Semantic, validation::Checked, validation::Validate};
    let root = gltf.as_json();
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            if let Some(i) = primitive
                .attributes
                .get(&Checked::Valid(Semantic::Positions))
                && i.value() >= root.accessors.len()
            {
                return Err(format!(
                    "mesh {m} primitive {p}'s POSITION is accessor {}, but the file has {}",
                    i.value(),
                    root.accessors.len()
                ));
            }
        }
    }
    // Nor does it validate an animation's channels (but their samplers'
    // indices): their target's node and property, which the `gltf` crate
    // unwraps.
    for (a, animation) in root.animations.iter().enumerate() {
        for (c, channel) in animation.channels.iter().enumerate() {
            let node = channel.target.node.value();
            if node >= root.nodes.len() {
                return Err(format!(
                    "animation {a} channel {c}'s target is node {node}, but the file has {}",
                    root.nodes.len()
                ));
            }
            if let Checked::Invalid = channel.target.path {
                return Err(format!(
                    "animation {a} channel {c}'s target path is none of translation, rotation, \
                     scale and weights"
                ));
            }
        }
    }
    // Nor that an image has a source: a URI, or a view with a MIME type.
    for (i, image) in root.images.iter().enumerate() {
        if image.uri.is_none() && (image.buffer_view.is_none() || image.mime_type.is_none()) {
            return Err(format!(
                "image {i} has neither a uri nor a bufferView with a mimeType"
            ));
        }
    }
    let mut errors = Vec::new();
    root.validate(root, gltf::json::Path::new, &mut |path, error| {
        errors.push((path(), error));
    });
    Ok(match errors.is_empty() {
        true => Ok(()),
        false => Err(gltf::Error::Validation(errors)),
    })
}

/// A URI %-decoded, as Bevy's loader reads it (which panics on one that is
/// not UTF-8 then).
fn decode_uri(uri: &str) -> Result<Cow<'_, str>, String> {
    percent_encoding::percent_decode_str(uri)
        .decode_utf8()
        .map_err(|_| format!("\"{uri}\" is not UTF-8 once its %-escapes are decoded"))
}

/// A GLB's header (when `bytes` starts with the GLB magic): its length may
/// not be less than the header's own 12 bytes, which the `gltf` crate
/// takes from it.
fn check_glb_header(bytes: &[u8]) -> Result<(), String> {
    if let Some(length) = bytes
        .strip_prefix(b"glTF")
        .and_then(|rest| rest.get(4..8))
        .map(|l| u32::from_le_bytes([l[0], l[1], l[2], l[3]]))
        && length < 12
    {
        return Err(format!(
            "the GLB header gives the file's length as {length} bytes, less than the header's \
             own 12"
        ));
    }
    Ok(())
}

/// A `gltf` crate error in words; a GLB's names the header or chunk (the
/// crate's own words do not).
fn describe(error: &gltf::Error) -> String {
    use gltf::binary::Error as Glb;
    let chunk = |ty: &gltf::binary::ChunkType| match ty {
        gltf::binary::ChunkType::Json => "JSON",
        gltf::binary::ChunkType::Bin => "BIN",
    };
    match error {
        gltf::Error::Binary(Glb::Magic(magic)) => {
            format!("the GLB header's magic is {magic:?}, not \"glTF\"")
        }
        gltf::Error::Binary(Glb::Version(version)) => {
            format!("the GLB header's version is {version}; glTF 2.0's GLB is version 2")
        }
        gltf::Error::Binary(Glb::Length {
            length,
            length_read,
        }) => format!(
            "the GLB header gives the chunks' length as {length} bytes, but the file holds \
             {length_read} after the header"
        ),
        gltf::Error::Binary(Glb::ChunkLength {
            ty,
            length,
            length_read,
        }) => format!(
            "the GLB {} chunk's length is given as {length} bytes, but {length_read} follow its \
             header",
            chunk(ty)
        ),
        gltf::Error::Binary(Glb::ChunkType(ty)) => {
            format!("a GLB {} chunk where it does not belong", chunk(ty))
        }
        gltf::Error::Binary(Glb::UnknownChunkType(ty)) => {
            format!("a GLB chunk of unknown type {ty:?}")
        }
        gltf::Error::Binary(Glb::Io(e)) => format!("the GLB ends inside a header ({e})"),
        other => other.to_string(),
    }
}

/// The bytes of `buffer` of `file` as Bevy's loader reads them: the GLB's
/// BIN chunk, a data URI decoded, or the external file's (`external`).
fn buffer_bytes<'a>(
    path: &str,
    file: &'a GltfFile,
    buffer: &gltf::Buffer<'_>,
    external: &'a [Vec<u8>],
) -> Result<Cow<'a, [u8]>, String> {
    let name = format!("{path}: buffer {}", buffer.index());
    match buffer.source() {
        gltf::buffer::Source::Bin => {
            Ok(Cow::Borrowed(file.gltf.blob.as_deref().unwrap_or_default()))
        }
        gltf::buffer::Source::Uri(uri) => {
            let decoded = decode_uri(uri).map_err(|e| format!("{name}'s uri {e}"))?;
            let Some(data_uri) = decoded.strip_prefix("data:") else {
                let k = file
                    .external_buffers
                    .iter()
                    .position(|(i, _)| *i == buffer.index());
                return Ok(Cow::Borrowed(
                    k.and_then(|k| external.get(k))
                        .map_or(&[][..], Vec::as_slice),
                ));
            };
            let (header, data) = data_uri.split_once(',').unwrap_or((data_uri, ""));
            let (mime, base64) = match header.strip_suffix(";base64") {
                Some(mime) => (mime, true),
                None => (header, false),
            };
            if !BUFFER_MIME_TYPES.contains(&mime) {
                return Err(format!(
                    "{name}'s data URI is of type \"{mime}\", not one of {BUFFER_MIME_TYPES:?}"
                ));
            }
            if !base64 {
                return Ok(Cow::Owned(data.as_bytes().to_vec()));
            }
            base64::engine::general_purpose::STANDARD
                .decode(data)
                .map(Cow::Owned)
                .map_err(|e| format!("{name}'s data URI is not valid base64 ({e})"))
        }
    }
}

/// The byte where `count` elements of `size` bytes, `stride` apart, end
/// from `offset` (saturating: a file's numbers may be anything).
fn span_end(offset: usize, stride: u64, count: u64, size: u64) -> u64 {
    let span = match count {
        0 => 0,
        n => stride.saturating_mul(n - 1).saturating_add(size),
    };
    (offset as u64).saturating_add(span)
}

/// Checks, for the glTF `file` at asset path `path`, with `external[i]`
/// the bytes of the file of `file.external_buffers[i]` (empty where one is
/// missing): each buffer holds the bytes it declares, each buffer view lies
/// inside its buffer, each accessor has an element and lies inside its view
/// (its offset plus stride times count less one plus the element size), a
/// sparse accessor's indices and values inside theirs, an accessor without
/// a view (zeros) is at most [`limits::MAX_MESH_VERTICES`] elements; and
/// each primitive's attributes and morph targets have `POSITION`'s count,
/// `POSITION` has bounds of three numbers, its indices stay below the
/// count.
pub fn check_gltf_bounds(path: &str, file: &GltfFile, external: &[Vec<u8>]) -> Result<(), String> {
    let gltf = &file.gltf;
    let mut buffers = Vec::new();
    for buffer in gltf.buffers() {
        let bytes = buffer_bytes(path, file, &buffer, external)?;
        if bytes.len() < buffer.length() {
            return Err(format!(
                "{path}: buffer {} declares {} bytes, but its data holds {}",
                buffer.index(),
                buffer.length(),
                bytes.len()
            ));
        }
        buffers.push(bytes);
    }
    for view in gltf.views() {
        let end = view.offset() as u64 + view.length() as u64;
        if end > view.buffer().length() as u64 {
            return Err(format!(
                "{path}: buffer view {} ends at byte {end} of buffer {}, which holds {}",
                view.index(),
                view.buffer().index(),
                view.buffer().length()
            ));
        }
    }
    for accessor in gltf.accessors() {
        check_accessor(path, &accessor)?;
    }
    check_typed_reads(path, gltf)?;
    check_skins_in_scenes(path, gltf)?;
    for mesh in gltf.meshes() {
        for primitive in mesh.primitives() {
            check_primitive(path, &mesh, &primitive, &buffers)?;
        }
    }
    Ok(())
}

/// The accessors Bevy's loader reads through the `gltf` crate's typed
/// readers, which take the type glTF asks for as given (and panic, or
/// debug-assert, on another): a primitive's indices (`SCALAR` of unsigned
/// integers), morph targets (`VEC3` of floats: the crate reads no other),
/// a skin's inverse bind matrices (`MAT4` of floats), an animation's key
/// times (`SCALAR` of floats) and values (by the property animated).
fn check_typed_reads(path: &str, gltf: &gltf::Gltf) -> Result<(), String> {
    use gltf::accessor::{DataType as T, Dimensions as D};
    let expect = |what: String, accessor: gltf::Accessor<'_>, dims: D, types: &[T]| {
        if accessor.dimensions() == dims && types.contains(&accessor.data_type()) {
            return Ok(());
        }
        Err(format!(
            "{path}: {what} accessor {} is {:?} of {:?}; glTF asks for {dims:?} of {types:?}",
            accessor.index(),
            accessor.dimensions(),
            accessor.data_type()
        ))
    };
    for mesh in gltf.meshes() {
        for primitive in mesh.primitives() {
            let name = format!("mesh {} primitive {}'s", mesh.index(), primitive.index());
            // Bevy reads no other positions (nor `KHR_mesh_quantization`'s),
            // and works normals out of them where there are none.
            if let Some(positions) = primitive.get(&gltf::Semantic::Positions) {
                expect(format!("{name} POSITION"), positions, D::Vec3, &[T::F32])?;
            }
            if let Some(indices) = primitive.indices() {
                expect(
                    format!("{name} indices"),
                    indices,
                    D::Scalar,
                    &[T::U8, T::U16, T::U32],
                )?;
            }
            for (t, target) in primitive.morph_targets().enumerate() {
                for accessor in [target.positions(), target.normals(), target.tangents()]
                    .into_iter()
                    .flatten()
                {
                    expect(
                        format!("{name} morph target {t}"),
                        accessor,
                        D::Vec3,
                        &[T::F32],
                    )?;
                }
            }
        }
    }
    for skin in gltf.skins() {
        if let Some(matrices) = skin.inverse_bind_matrices() {
            let what = format!("skin {}'s inverse bind matrices", skin.index());
            expect(what, matrices, D::Mat4, &[T::F32])?;
        }
    }
    for animation in gltf.animations() {
        for channel in animation.channels() {
            use gltf::animation::Property as P;
            let name = format!(
                "animation {} channel {}'s",
                animation.index(),
                channel.index()
            );
            let sampler = channel.sampler();
            expect(
                format!("{name} key times"),
                sampler.input(),
                D::Scalar,
                &[T::F32],
            )?;
            let integers = [T::I8, T::U8, T::I16, T::U16, T::F32];
            let (dims, types): (D, &[T]) = match channel.target().property() {
                P::Translation | P::Scale => (D::Vec3, &[T::F32]),
                P::Rotation => (D::Vec4, &integers),
                P::MorphTargetWeights => (D::Scalar, &integers),
            };
            expect(format!("{name} values"), sampler.output(), dims, types)?;
        }
    }
    Ok(())
}

/// Bevy's loader spawns each scene's node trees and gives a skinned mesh
/// its joints' entities from them: a joint outside the tree of a scene that
/// draws the skin would panic there.
fn check_skins_in_scenes(path: &str, gltf: &gltf::Gltf) -> Result<(), String> {
    for scene in gltf.scenes() {
        let mut in_scene = vec![false; gltf.nodes().len()];
        let mut stack: Vec<gltf::Node<'_>> = scene.nodes().collect();
        while let Some(node) = stack.pop() {
            if !std::mem::replace(&mut in_scene[node.index()], true) {
                stack.extend(node.children());
            }
        }
        for node in gltf.nodes().filter(|n| in_scene[n.index()]) {
            let Some(skin) = node.skin() else { continue };
            if let Some(joint) = skin.joints().find(|j| !in_scene[j.index()]) {
                return Err(format!(
                    "{path}: skin {}'s joint node {} is not in scene {}, where node {} is drawn \
                     with the skin",
                    skin.index(),
                    joint.index(),
                    scene.index(),
                    node.index()
                ));
            }
        }
    }
    Ok(())
}

/// One accessor's elements inside their views (see [`check_gltf_bounds`]).
fn check_accessor(path: &str, accessor: &gltf::Accessor<'_>) -> Result<(), String> {
    let (count, size) = (accessor.count() as u64, accessor.size() as u64);
    let name = format!("{path}: accessor {}", accessor.index());
    if count == 0 {
        return Err(format!(
            "{name} has no elements (count 0; glTF asks for 1 or more)"
        ));
    }
    match accessor.view() {
        None if count > limits::MAX_MESH_VERTICES => {
            return Err(format!(
                "{name} claims {count} elements with no data, more than the limit of {}",
                limits::MAX_MESH_VERTICES
            ));
        }
        None => {}
        Some(view) => {
            let stride = view.stride().map_or(size, |s| s as u64);
            if stride < size {
                return Err(format!(
                    "{name}'s elements are {size} bytes, more than its buffer view {}'s stride \
                     of {stride}",
                    view.index()
                ));
            }
            let end = span_end(accessor.offset(), stride, count, size);
            if end > view.length() as u64 {
                return Err(format!(
                    "{name} claims {count} elements of {size} bytes (ending at byte {end}), but \
                     its buffer view {} holds {} bytes",
                    view.index(),
                    view.length()
                ));
            }
        }
    }
    let Some(sparse) = accessor.sparse() else {
        return Ok(());
    };
    let sparse_count = sparse.count() as u64;
    if sparse_count == 0 || sparse_count > count {
        return Err(format!(
            "{name}'s sparse count is {sparse_count}; it must be 1 to the accessor's {count}"
        ));
    }
    // As the `gltf` crate reads them: a view's stride, else the element's size.
    let (indices, values) = (sparse.indices(), sparse.values());
    let index_size = indices.index_type().size() as u64;
    let parts = [
        ("indices", indices.view(), indices.offset(), index_size),
        ("values", values.view(), values.offset(), size),
    ];
    for (what, view, offset, size) in parts {
        let stride = view.stride().map_or(size, |s| s as u64);
        let end = span_end(offset, stride, sparse_count, size);
        if end > view.length() as u64 {
            return Err(format!(
                "{name}'s sparse {what}: {sparse_count} of {size} bytes end at byte {end}, but \
                 their buffer view {} holds {} bytes",
                view.index(),
                view.length()
            ));
        }
    }
    Ok(())
}

/// One primitive's vertices (see [`check_gltf_bounds`]); `buffers` are the
/// file's buffers' bytes.
fn check_primitive(
    path: &str,
    mesh: &gltf::Mesh<'_>,
    primitive: &gltf::Primitive<'_>,
    buffers: &[Cow<'_, [u8]>],
) -> Result<(), String> {
    let name = format!(
        "{path}: mesh {} primitive {}",
        mesh.index(),
        primitive.index()
    );
    let Some(position) = primitive.get(&gltf::Semantic::Positions) else {
        return Ok(());
    };
    let vertices = position.count();
    let bound = |b: Option<gltf::json::Value>| {
        b.and_then(|b| b.as_array().cloned())
            .is_some_and(|b| b.len() == 3 && b.iter().all(gltf::json::Value::is_number))
    };
    if !bound(position.min()) || !bound(position.max()) {
        return Err(format!(
            "{name}: its POSITION accessor {} needs min and max of three numbers each",
            position.index()
        ));
    }
    let mut others: Vec<(String, gltf::Accessor<'_>)> = primitive
        .attributes()
        .map(|(semantic, accessor)| (format!("its {semantic:?} accessor"), accessor))
        .collect();
    for (t, target) in primitive.morph_targets().enumerate() {
        let parts = [
            ("POSITION", target.positions()),
            ("NORMAL", target.normals()),
            ("TANGENT", target.tangents()),
        ];
        for (what, accessor) in parts {
            if let Some(accessor) = accessor {
                others.push((format!("its morph target {t}'s {what} accessor"), accessor));
            }
        }
    }
    for (what, accessor) in others {
        if accessor.count() != vertices {
            return Err(format!(
                "{name}: {what} {} has {} elements, but POSITION has {vertices}",
                accessor.index(),
                accessor.count()
            ));
        }
    }
    let reader = primitive.reader(|b| buffers.get(b.index()).map(|bytes| &**bytes));
    let largest = match reader.read_indices() {
        Some(indices) => indices.into_u32().max(),
        None => return Ok(()),
    };
    match largest {
        Some(largest) if largest as usize >= vertices => Err(format!(
            "{name}: an index is {largest}, but POSITION has {vertices} vertices"
        )),
        _ => Ok(()),
    }
}

/// Both checks on the glTF at asset path `path` in the asset folder
/// `assets` on disk (what a command-line tool has instead of an asset
/// loader): its external buffers are the files' (empty where one is
/// missing). A file that cannot be read at all is left to Bevy's loader.
#[cfg(not(target_family = "wasm"))]
pub fn check_gltf_on_disk(assets: &Path, path: &str) -> Result<(), String> {
    let Ok(bytes) = std::fs::read(assets.join(path)) else {
        return Ok(());
    };
    let file = parse_gltf(path, &bytes)?;
    let external: Vec<Vec<u8>> = file
        .external_buffers
        .iter()
        .map(|(_, buffer)| std::fs::read(assets.join(buffer)).unwrap_or_default())
        .collect();
    check_gltf_bounds(path, &file, &external)
}
