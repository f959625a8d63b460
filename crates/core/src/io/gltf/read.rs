//! Reading a glTF document: the JSON or the GLB container, its validation, its buffers (embedded,
//! data URIs or files in its folder), and the walk over the default scene's nodes.

use std::borrow::Cow;
use std::io::{BufRead, Read};
use std::path::{Path, PathBuf};

use ::gltf::buffer::Source;
use ::gltf::json;
use ::gltf::{Document, Gltf, Semantic};
use base64::Engine as _;
use glam::{DMat4, Mat4};
use json::validation::Checked::Valid;
use serde::Deserialize as _;

use super::primitives::append_primitive;
use super::{GLB_HEADER_BYTES, GLB_MAGIC};
use crate::Mesh;
use crate::io::input_file::open_regular_file;
use crate::io::{MeshFormat, MeshIoError, open_failed};

/// Reads the mesh, and lists the external files (buffers and images) that the document's URIs
/// name, each checked to lie in the document's folder.
pub(in crate::io) fn read(
    input: &mut dyn BufRead,
    input_bytes: u64,
    format: MeshFormat,
    file: &Path,
    folder: Option<&Path>,
) -> Result<(Mesh, Vec<PathBuf>), MeshIoError> {
    let malformed = |detail: String| MeshIoError::Malformed {
        file: file.to_owned(),
        format,
        detail,
    };
    let gltf = read_document(input, input_bytes, format, file)?;
    validate_document(&gltf, format, file)?;
    let (buffers, mut external_files) = load_buffers(&gltf, format, file, folder)?;
    for image in gltf.images() {
        if let ::gltf::image::Source::Uri { uri, .. } = image.source()
            && !uri.starts_with("data:")
        {
            let relative = relative_path(uri, file)?;
            external_files.extend(folder.map(|folder| folder.join(relative)));
        }
    }
    let scene = gltf
        .default_scene()
        .or_else(|| gltf.scenes().next())
        .ok_or_else(|| malformed("the document has no scene".to_owned()))?;

    let mut mesh = Mesh::default();
    let mut visited = vec![false; gltf.nodes().len()];
    let mut pending: Vec<_> = scene.nodes().map(|node| (node, DMat4::IDENTITY)).collect();
    pending.reverse();
    // Depth first, children in order; iterative so a deep hierarchy cannot overflow the stack.
    while let Some((node, world_from_parent)) = pending.pop() {
        if std::mem::replace(&mut visited[node.index()], true) {
            return Err(malformed(format!(
                "node {} is reached twice; the node hierarchy must be a tree",
                node.index()
            )));
        }
        let local = Mat4::from_cols_array_2d(&node.transform().matrix()).as_dmat4();
        let world_from_node = world_from_parent * local;
        if let Some(node_mesh) = node.mesh() {
            for primitive in node_mesh.primitives() {
                append_primitive(&mut mesh, &primitive, world_from_node, &buffers)
                    .map_err(|error| error.into_mesh_io_error(file, format))?;
            }
        }
        let first_child = pending.len();
        pending.extend(node.children().map(|child| (child, world_from_node)));
        pending[first_child..].reverse();
    }
    Ok((mesh, external_files))
}

/// Parses the JSON document or the GLB container, reading no further than it ends: a GLB's
/// header gives its length, and JSON ends with its closing brace; what follows is ignored.
fn read_document(
    input: &mut dyn BufRead,
    input_bytes: u64,
    format: MeshFormat,
    file: &Path,
) -> Result<Gltf, MeshIoError> {
    let read_failed = |source| MeshIoError::Read {
        file: file.to_owned(),
        source,
    };
    let mut header = Vec::with_capacity(GLB_HEADER_BYTES);
    (&mut *input)
        .take(GLB_HEADER_BYTES as u64)
        .read_to_end(&mut header)
        .map_err(read_failed)?;
    if !header.starts_with(GLB_MAGIC) {
        let mut json = std::io::Cursor::new(header).chain(input);
        let root = json::Root::deserialize(&mut serde_json::Deserializer::from_reader(&mut json))
            .map_err(|error| MeshIoError::Malformed {
            file: file.to_owned(),
            format,
            detail: error.to_string(),
        })?;
        return Ok(Gltf {
            document: Document::from_json_without_validation(root),
            blob: None,
        });
    }
    let length = check_glb_header(&header, input_bytes, format, file)?;
    let mut bytes = header;
    // The length is at most the file's (checked), so this reserves no more than it holds.
    bytes.reserve_exact(length - GLB_HEADER_BYTES);
    input
        .take((length - GLB_HEADER_BYTES) as u64)
        .read_to_end(&mut bytes)
        .map_err(read_failed)?;
    Gltf::from_slice_without_validation(&bytes).map_err(|error| match error {
        ::gltf::Error::Binary(
            ::gltf::binary::Error::Length { .. } | ::gltf::binary::Error::ChunkLength { .. },
        ) => MeshIoError::Truncated {
            file: file.to_owned(),
            format,
            detail: error.to_string(),
        },
        other => MeshIoError::Malformed {
            file: file.to_owned(),
            format,
            detail: other.to_string(),
        },
    })
}

/// The gltf crate's validation (every index in range, every enum known), which makes its
/// document accessors safe to call, minus one rule: POSITION accessors without `min`/`max`
/// bounds are accepted, as those are only a hint that some exporters leave out.
fn validate_document(gltf: &Gltf, format: MeshFormat, file: &Path) -> Result<(), MeshIoError> {
    use json::validation::{Error, Validate};

    let root = gltf.document.as_json();
    // gltf-json 1.4.1 looks up each primitive's POSITION accessor before checking that the
    // index exists, and panics on a dangling one: check those indices first.
    for (mesh, primitive) in root.meshes.iter().enumerate().flat_map(|(mesh, json)| {
        json.primitives
            .iter()
            .map(move |primitive| (mesh, primitive))
    }) {
        let positions = primitive.attributes.get(&Valid(Semantic::Positions));
        if let Some(index) = positions.filter(|index| index.value() >= root.accessors.len()) {
            return Err(MeshIoError::Malformed {
                file: file.to_owned(),
                format,
                detail: format!(
                    "mesh {mesh} takes its positions from accessor {}, but there are only {} accessors",
                    index.value(),
                    root.accessors.len()
                ),
            });
        }
    }
    let mut problems = Vec::new();
    root.validate(root, json::Path::new, &mut |path, error| {
        let path = path();
        let missing_bounds = error == Error::Missing
            && (path.as_str().ends_with(".min") || path.as_str().ends_with(".max"));
        if !missing_bounds {
            problems.push((path, error));
        }
    });
    if problems
        .iter()
        .any(|(_, error)| *error == Error::Unsupported)
    {
        return Err(MeshIoError::Unsupported {
            file: file.to_owned(),
            feature: format!("the glTF extensions {:?}", root.extensions_required),
            fix: "export it again without compression extensions (such as Draco or meshopt)"
                .to_owned(),
        });
    }
    if problems.is_empty() {
        return Ok(());
    }
    let listed: Vec<String> = problems
        .iter()
        .take(5)
        .map(|(path, error)| format!("{path}: {error}"))
        .collect();
    Err(MeshIoError::Malformed {
        file: file.to_owned(),
        format,
        detail: format!("{} problems, first {}", problems.len(), listed.join("; ")),
    })
}

/// The total length a GLB header gives, checked against the header's own size (the gltf crate
/// subtracts it unchecked) and the bytes there are.
fn check_glb_header(
    header: &[u8],
    input_bytes: u64,
    format: MeshFormat,
    file: &Path,
) -> Result<usize, MeshIoError> {
    let length = header
        .get(8..GLB_HEADER_BYTES)
        .and_then(|length| length.try_into().ok())
        .map(u32::from_le_bytes)
        .ok_or_else(|| MeshIoError::Truncated {
            file: file.to_owned(),
            format,
            detail: format!("{} bytes, shorter than the GLB header", header.len()),
        })?;
    if (length as usize) < GLB_HEADER_BYTES {
        return Err(MeshIoError::Malformed {
            file: file.to_owned(),
            format,
            detail: format!("the GLB header gives a total length of {length} bytes"),
        });
    }
    if u64::from(length) > input_bytes {
        return Err(MeshIoError::Truncated {
            file: file.to_owned(),
            format,
            detail: format!(
                "the GLB header gives a length of {length} bytes, but the file has {input_bytes}"
            ),
        });
    }
    Ok(length as usize)
}

/// The bytes of each buffer, in the document's order.
type BufferBytes<'g> = Vec<Cow<'g, [u8]>>;

/// The bytes of every buffer (the GLB binary chunk, a base64 data URI, or when reading from a
/// folder a file in it), and the buffer files read.
fn load_buffers<'g>(
    gltf: &'g Gltf,
    format: MeshFormat,
    file: &Path,
    folder: Option<&Path>,
) -> Result<(BufferBytes<'g>, Vec<PathBuf>), MeshIoError> {
    let malformed = |detail: String| MeshIoError::Malformed {
        file: file.to_owned(),
        format,
        detail,
    };
    let mut files = Vec::new();
    let buffers = gltf
        .buffers()
        .map(|buffer| {
            let index = buffer.index();
            let data: Cow<'g, [u8]> = match buffer.source() {
                Source::Bin => Cow::Borrowed(gltf.blob.as_deref().ok_or_else(|| {
                    malformed(format!(
                        "buffer {index} refers to the GLB binary chunk, which is missing"
                    ))
                })?),
                Source::Uri(uri) if uri.starts_with("data:") => {
                    Cow::Owned(decode_data_uri(uri).ok_or_else(|| {
                        malformed(format!("buffer {index} has an invalid data URI"))
                    })?)
                }
                Source::Uri(uri) => {
                    let relative = relative_path(uri, file)?;
                    let Some(folder) = folder else {
                        return Err(MeshIoError::Unsupported {
                            file: file.to_owned(),
                            feature: format!(
                                "an external buffer file ({uri}) but was not read from a folder"
                            ),
                            fix: "read it from its file, or export it as .glb".to_owned(),
                        });
                    };
                    let path = folder.join(relative);
                    let data = read_buffer_file(&path, buffer.length(), format)?;
                    files.push(path);
                    Cow::Owned(data)
                }
            };
            if data.len() < buffer.length() {
                return Err(MeshIoError::Truncated {
                    file: file.to_owned(),
                    format,
                    detail: format!(
                        "buffer {index} declares {} bytes but holds {}",
                        buffer.length(),
                        data.len()
                    ),
                });
            }
            Ok(data)
        })
        .collect::<Result<_, _>>()?;
    Ok((buffers, files))
}

fn decode_data_uri(uri: &str) -> Option<Vec<u8>> {
    let (_, encoded) = uri.strip_prefix("data:")?.split_once(";base64,")?;
    base64::engine::general_purpose::STANDARD
        .decode(encoded)
        .ok()
}

/// The file path a relative URI names. Like glTF viewers, refuses a URI that leaves the
/// document's folder: absolute paths, other schemes (`file:`, `http:`, a drive letter) and `..`,
/// also when percent-encoded (`%2e%2e`), so that a downloaded model cannot make cagefree read,
/// or a command overwrite, a file elsewhere.
fn relative_path(uri: &str, file: &Path) -> Result<PathBuf, MeshIoError> {
    let decoded = percent_encoding::percent_decode_str(uri).decode_utf8_lossy();
    let mut parts = decoded.split(['/', '\\']);
    let first = parts.clone().next().unwrap_or_default();
    let leaves_folder = decoded.is_empty()
        || first.is_empty()
        || first.contains(':')
        || parts.any(|part| part == "..");
    if leaves_folder {
        return Err(MeshIoError::UriOutsideFolder {
            file: file.to_owned(),
            uri: uri.to_owned(),
        });
    }
    Ok(PathBuf::from(decoded.as_ref()))
}

/// The first `length` bytes of a buffer file, which must be a regular file that long.
fn read_buffer_file(
    path: &Path,
    length: usize,
    format: MeshFormat,
) -> Result<Vec<u8>, MeshIoError> {
    let (buffer_file, file_bytes) = open_regular_file(path).map_err(open_failed(path))?;
    if file_bytes < length as u64 {
        return Err(MeshIoError::Truncated {
            file: path.to_owned(),
            format,
            detail: format!(
                "the glTF buffer declares {length} bytes, but the file has {file_bytes}"
            ),
        });
    }
    let mut data = Vec::with_capacity(length);
    buffer_file
        .take(length as u64)
        .read_to_end(&mut data)
        .map_err(|source| MeshIoError::Read {
            file: path.to_owned(),
            source,
        })?;
    Ok(data)
}
