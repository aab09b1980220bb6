//! A glTF file checked before Bevy's glTF loader reads it: what would make
//! that loader read outside the asset folder, allocate without bound or
//! panic (a buffer URI that climbs out, an accessor longer than its buffer
//! view) is refused with a message that names the buffer, image, view or
//! accessor.
//!
//! [`parse_gltf`] parses the file and checks its URIs; the caller reads the
//! external buffers it lists (their lengths are all that is needed) and
//! [`check_gltf_bounds`] checks every accessor, view and buffer against
//! them. The scene loader does both for each glTF mesh of a scene; the
//! `render` example for a model given by path.

use std::path::Path;

use super::{limits, validate::asset_path_problem};

/// A parsed glTF file and the asset paths of its external buffers.
pub struct GltfFile {
    /// The file, parsed and validated by the `gltf` crate.
    pub gltf: gltf::Gltf,
    /// Each buffer stored in a file of its own: (buffer index, its asset
    /// path, the glTF's folder joined with its URI).
    pub external_buffers: Vec<(usize, String)>,
}

/// Parses `bytes`, the glTF (`.gltf` or `.glb`) at asset path `path`, and
/// checks each buffer's and image's URI: a `data:` URI, or a relative path
/// that stays in the asset folder.
pub fn parse_gltf(path: &str, bytes: &[u8]) -> Result<GltfFile, String> {
    let gltf =
        gltf::Gltf::from_slice(bytes).map_err(|e| format!("{path}: invalid glTF file: {e}"))?;
    let folder = Path::new(path).parent().unwrap_or(Path::new(""));
    // The asset path a URI names (`None` for a `data:` URI), as Bevy's
    // loader joins it: the glTF's folder and the URI.
    let resolve = |what: String, uri: &str| -> Result<Option<String>, String> {
        if uri.starts_with("data:") {
            return Ok(None);
        }
        let joined = folder.join(uri).to_string_lossy().replace('\\', "/");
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

/// How many bytes a `data:` URI holds (base64 or not).
fn data_uri_len(uri: &str) -> usize {
    let Some((header, data)) = uri.split_once(',') else {
        return 0;
    };
    if header.ends_with(";base64") {
        let padding = data.bytes().rev().take_while(|&b| b == b'=').count();
        (data.len() / 4 * 3).saturating_sub(padding)
    } else {
        data.len()
    }
}

/// Checks, for the glTF `file` at asset path `path`, that each buffer holds
/// the bytes it declares (`external_lengths[i]`: the length of the file of
/// `file.external_buffers[i]`), that each buffer view lies inside its
/// buffer, and each accessor inside its view (its offset plus stride times
/// count less one plus the element size); an accessor without a view
/// (zeros) is at most [`limits::MAX_MESH_VERTICES`] elements.
pub fn check_gltf_bounds(
    path: &str,
    file: &GltfFile,
    external_lengths: &[usize],
) -> Result<(), String> {
    let gltf = &file.gltf;
    for buffer in gltf.buffers() {
        let held = match buffer.source() {
            gltf::buffer::Source::Bin => gltf.blob.as_ref().map_or(0, Vec::len),
            gltf::buffer::Source::Uri(uri) if uri.starts_with("data:") => data_uri_len(uri),
            gltf::buffer::Source::Uri(_) => file
                .external_buffers
                .iter()
                .position(|(i, _)| *i == buffer.index())
                .and_then(|k| external_lengths.get(k).copied())
                .unwrap_or(0),
        };
        if held < buffer.length() {
            return Err(format!(
                "{path}: buffer {} declares {} bytes, but its data holds {held}",
                buffer.index(),
                buffer.length()
            ));
        }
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
        let (count, size) = (accessor.count() as u64, accessor.size() as u64);
        let Some(view) = accessor.view() else {
            if count > limits::MAX_MESH_VERTICES {
                return Err(format!(
                    "{path}: accessor {} claims {count} elements with no data, more than the \
                     limit of {}",
                    accessor.index(),
                    limits::MAX_MESH_VERTICES
                ));
            }
            continue;
        };
        let stride = view.stride().map_or(size, |s| s as u64);
        let span = match count {
            0 => 0,
            n => stride.saturating_mul(n - 1).saturating_add(size),
        };
        let end = (accessor.offset() as u64).saturating_add(span);
        if end > view.length() as u64 {
            return Err(format!(
                "{path}: accessor {} claims {count} elements of {size} bytes (ending at byte \
                 {end}), but its buffer view {} holds {} bytes",
                accessor.index(),
                view.index(),
                view.length()
            ));
        }
    }
    Ok(())
}

/// Both checks on the glTF at asset path `path` in the asset folder
/// `assets` on disk (what a command-line tool has instead of an asset
/// loader): its external buffers' lengths are the files' (0 where one is
/// missing). A file that cannot be read at all is left to Bevy's loader.
#[cfg(not(target_family = "wasm"))]
pub fn check_gltf_on_disk(assets: &Path, path: &str) -> Result<(), String> {
    let Ok(bytes) = std::fs::read(assets.join(path)) else {
        return Ok(());
    };
    let file = parse_gltf(path, &bytes)?;
    let lengths: Vec<usize> = file
        .external_buffers
        .iter()
        .map(|(_, buffer)| std::fs::metadata(assets.join(buffer)).map_or(0, |m| m.len() as usize))
        .collect();
    check_gltf_bounds(path, &file, &lengths)
}
