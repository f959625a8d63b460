//! glTF 2.0, as `.gltf` (JSON, buffers as data URIs or files in its folder) or `.glb`, in and
//! out.
//!
//! Reads every triangle primitive (triangles, strips, fans) of every mesh in the default scene
//! (the first scene when none is marked default), with node transforms applied. The vertices are
//! the concatenation of the primitives' vertices in depth-first node order.
//!
//! The gltf crate parses and validates the JSON and the GLB container; accessor data is read
//! here with checked arithmetic because the crate's own accessor iterators assume a valid file
//! (they subtract 1 from `count` and trust offsets) and would panic on a corrupt one.

use std::borrow::Cow;
use std::collections::BTreeMap;
use std::io::{BufRead, Read, Write};
use std::path::{Path, PathBuf};

use ::gltf::accessor::{DataType, Dimensions};
use ::gltf::buffer::Source;
use ::gltf::json;
use ::gltf::mesh::Mode;
use ::gltf::{Accessor, Document, Gltf, Semantic};
use base64::Engine as _;
use glam::{DMat4, Mat4, Vec3};
use json::accessor::{ComponentType, Type};
use json::buffer::Target;
use json::validation::Checked::Valid;
use json::validation::USize64;
use serde::Deserialize as _;

use super::input_file::open_regular_file;
use super::{MeshFormat, MeshIoError, Place, open_failed, write_failed};
use crate::Mesh;

const GLB_MAGIC: &[u8; 4] = b"glTF";
const GLB_HEADER_BYTES: usize = 12;

/// Reads the mesh, and lists the external files (buffers and images) that the document's URIs
/// name, each checked to lie in the document's folder.
pub(super) fn read(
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

/// What can be wrong with one primitive; turned into a [`MeshIoError`] by the caller, which
/// knows the file.
enum PrimitiveError {
    Malformed(String),
    Unsupported {
        feature: String,
        fix: &'static str,
    },
    IndexOutOfRange {
        triangle: usize,
        index: u32,
        vertex_count: usize,
    },
}

impl PrimitiveError {
    fn into_mesh_io_error(self, file: &Path, format: MeshFormat) -> MeshIoError {
        let file = file.to_owned();
        match self {
            Self::Malformed(detail) => MeshIoError::Malformed {
                file,
                format,
                detail,
            },
            Self::Unsupported { feature, fix } => MeshIoError::Unsupported {
                file,
                feature,
                fix: fix.to_owned(),
            },
            Self::IndexOutOfRange {
                triangle,
                index,
                vertex_count,
            } => MeshIoError::IndexOutOfRange {
                file,
                place: Place::Triangle(triangle),
                index: index.into(),
                vertex_count,
                first_index: 0,
            },
        }
    }
}

const REEXPORT: &str = "export it again with plain float positions and no compression extensions";

fn append_primitive(
    mesh: &mut Mesh,
    primitive: &::gltf::Primitive<'_>,
    world_from_node: DMat4,
    buffers: &[Cow<'_, [u8]>],
) -> Result<(), PrimitiveError> {
    let mode = primitive.mode();
    if !matches!(
        mode,
        Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan
    ) {
        return Ok(());
    }
    let positions = primitive.get(&Semantic::Positions).ok_or_else(|| {
        PrimitiveError::Malformed(format!(
            "mesh primitive {} has no POSITION attribute",
            primitive.index()
        ))
    })?;
    if (positions.data_type(), positions.dimensions()) != (DataType::F32, Dimensions::Vec3) {
        return Err(PrimitiveError::Unsupported {
            feature: format!(
                "{:?} {:?} positions (accessor {})",
                positions.data_type(),
                positions.dimensions(),
                positions.index()
            ),
            fix: REEXPORT,
        });
    }
    let first_vertex = mesh.positions.len();
    let vertex_count = positions.count();
    let flips_winding = world_from_node.determinant() < 0.0;
    for element in accessor_elements(&positions, buffers)? {
        let position = Vec3::from_array(std::array::from_fn(|axis| {
            f32::from_le_bytes(std::array::from_fn(|byte| element[4 * axis + byte]))
        }));
        mesh.positions
            .push(world_from_node.transform_point3(position.as_dvec3()));
    }

    let too_many =
        || PrimitiveError::Malformed("more vertices than 32-bit indices address".to_owned());
    let base = u32::try_from(first_vertex).map_err(|_| too_many())?;
    let end = u32::try_from(mesh.positions.len()).map_err(|_| too_many())?;
    let corners: Vec<u32> = match primitive.indices() {
        None => (0..end - base).collect(),
        Some(indices) => read_indices(&indices, buffers)?,
    };
    if mode == Mode::Triangles && !corners.len().is_multiple_of(3) {
        return Err(PrimitiveError::Malformed(format!(
            "mesh primitive {} lists {} corners, not a multiple of 3",
            primitive.index(),
            corners.len()
        )));
    }
    let local_triangles: Vec<[u32; 3]> = match mode {
        Mode::Triangles => corners
            .chunks_exact(3)
            .map(|t| [t[0], t[1], t[2]])
            .collect(),
        // The spec's strip order: triangle i is (v_i, v_i+1, v_i+2) for even i and
        // (v_i, v_i+2, v_i+1) for odd i, which keeps the winding consistent.
        Mode::TriangleStrip => corners
            .windows(3)
            .enumerate()
            .map(|(i, t)| {
                if i % 2 == 0 {
                    [t[0], t[1], t[2]]
                } else {
                    [t[0], t[2], t[1]]
                }
            })
            .collect(),
        _ => corners
            .get(1..)
            .unwrap_or_default()
            .windows(2)
            .map(|t| [corners[0], t[0], t[1]])
            .collect(),
    };
    for corners in local_triangles {
        if let Some(&index) = corners.iter().find(|&&i| i as usize >= vertex_count) {
            return Err(PrimitiveError::IndexOutOfRange {
                triangle: mesh.triangles.len(),
                index,
                vertex_count,
            });
        }
        let [a, b, c] = corners.map(|corner| base + corner);
        mesh.triangles
            .push(if flips_winding { [a, c, b] } else { [a, b, c] });
    }
    Ok(())
}

fn read_indices(
    indices: &Accessor<'_>,
    buffers: &[Cow<'_, [u8]>],
) -> Result<Vec<u32>, PrimitiveError> {
    if indices.dimensions() != Dimensions::Scalar {
        return Err(PrimitiveError::Malformed(format!(
            "index accessor {} is {:?}, not SCALAR",
            indices.index(),
            indices.dimensions()
        )));
    }
    let elements = accessor_elements(indices, buffers)?;
    Ok(match indices.data_type() {
        DataType::U8 => elements.map(|e| u32::from(e[0])).collect(),
        DataType::U16 => elements
            .map(|e| u32::from(u16::from_le_bytes([e[0], e[1]])))
            .collect(),
        DataType::U32 => elements
            .map(|e| u32::from_le_bytes([e[0], e[1], e[2], e[3]]))
            .collect(),
        other => {
            return Err(PrimitiveError::Malformed(format!(
                "index accessor {} has component type {other:?}; indices are unsigned integers",
                indices.index()
            )));
        }
    })
}

/// The bytes of each element of a non-sparse accessor, after checking that the accessor lies
/// inside its buffer view and the view inside its buffer.
fn accessor_elements<'b>(
    accessor: &Accessor<'_>,
    buffers: &'b [Cow<'_, [u8]>],
) -> Result<impl Iterator<Item = &'b [u8]>, PrimitiveError> {
    let index = accessor.index();
    if accessor.sparse().is_some() {
        return Err(PrimitiveError::Unsupported {
            feature: format!("a sparse accessor ({index})"),
            fix: REEXPORT,
        });
    }
    let view = accessor.view().ok_or_else(|| PrimitiveError::Unsupported {
        feature: format!("an accessor without buffer view ({index})"),
        fix: REEXPORT,
    })?;
    let element_bytes = accessor.size();
    let stride = view.stride().unwrap_or(element_bytes);
    let count = accessor.count();
    let data = &buffers[view.buffer().index()];
    let out_of_bounds = || {
        PrimitiveError::Malformed(format!(
            "accessor {index} ({count} elements of {element_bytes} bytes, stride {stride}) reaches past its buffer view {} or buffer",
            view.index()
        ))
    };
    if stride < element_bytes {
        return Err(out_of_bounds());
    }
    let view_end = view
        .offset()
        .checked_add(view.length())
        .ok_or_else(out_of_bounds)?;
    let view_bytes = data
        .get(view.offset()..view_end)
        .ok_or_else(out_of_bounds)?;
    let accessor_end = match count.checked_sub(1) {
        None => accessor.offset(),
        Some(last) => last
            .checked_mul(stride)
            .and_then(|bytes| bytes.checked_add(accessor.offset()))
            .and_then(|bytes| bytes.checked_add(element_bytes))
            .ok_or_else(out_of_bounds)?,
    };
    let accessor_bytes = view_bytes
        .get(accessor.offset()..accessor_end)
        .ok_or_else(out_of_bounds)?;
    Ok((0..count).map(move |i| &accessor_bytes[i * stride..i * stride + element_bytes]))
}

/// Writes one glTF document: a single mesh, node and scene; `f32` positions (all glTF allows)
/// with the min/max the spec requires, `u32` indices, and the optional colours as `COLOR_0`,
/// converted from sRGB to the linear float RGB glTF specifies so that viewers show the colours
/// given. GLB puts the data in its binary chunk; `.gltf` embeds it as a base64 data URI, so the
/// file stands alone and is replaced in one atomic write like every other format.
pub(super) fn write(
    out: &mut dyn Write,
    mesh: &Mesh,
    vertex_colors: Option<&[[u8; 3]]>,
    format: MeshFormat,
    file: &Path,
) -> Result<(), MeshIoError> {
    let mut document = GlbBuilder::default();
    let mut attributes = BTreeMap::new();
    let position_floats = mesh.positions.iter().flat_map(|p| p.as_vec3().to_array());
    attributes.insert(
        Valid(Semantic::Positions),
        document.push_floats(position_floats, Type::Vec3, FloatUse::BoundedAttribute),
    );
    if let Some(colors) = vertex_colors {
        let linear = colors
            .iter()
            .flatten()
            .map(|&channel| linear_from_srgb(channel));
        attributes.insert(
            Valid(Semantic::Colors(0)),
            document.push_floats(linear, Type::Vec3, FloatUse::Attribute),
        );
    }
    let indices = document.push_indices(mesh.triangles.iter().flatten().copied());
    let (mut root, bin) = document.finish(json::mesh::Primitive {
        attributes,
        extensions: None,
        extras: Default::default(),
        indices: Some(indices),
        material: None,
        mode: Valid(Mode::Triangles),
        targets: None,
    });
    if format == MeshFormat::Gltf {
        let encoded = base64::engine::general_purpose::STANDARD.encode(&bin);
        root.buffers[0].uri = Some(format!("data:application/octet-stream;base64,{encoded}"));
        return root
            .to_writer_pretty(out)
            .map_err(|error| write_failed(file)(std::io::Error::other(error)));
    }
    write_container(out, &root, bin, file)
}

/// Writes `root` and its binary buffer `bin` as a GLB container.
pub(super) fn write_container(
    out: &mut dyn Write,
    root: &json::Root,
    bin: Vec<u8>,
    file: &Path,
) -> Result<(), MeshIoError> {
    let json_bytes = root
        .to_vec()
        .map_err(|error| write_failed(file)(std::io::Error::other(error)))?;
    // The header, two chunk headers and the two chunks, each padded to 4 bytes.
    let total_bytes = (GLB_HEADER_BYTES + 16) as u64
        + json_bytes.len().next_multiple_of(4) as u64
        + bin.len() as u64;
    let length = u32::try_from(total_bytes).map_err(|_| MeshIoError::TooLargeToWrite {
        file: file.to_owned(),
        format: MeshFormat::Glb,
        detail: format!("{total_bytes} bytes, GLB holds at most {} bytes", u32::MAX),
    })?;
    let glb = ::gltf::binary::Glb {
        header: ::gltf::binary::Header {
            magic: *GLB_MAGIC,
            version: 2,
            length,
        },
        json: Cow::Owned(json_bytes),
        bin: Some(Cow::Owned(bin)),
    };
    glb.to_writer(out).map_err(|error| {
        write_failed(file)(match error {
            ::gltf::Error::Io(error) => error,
            other => std::io::Error::other(other.to_string()),
        })
    })
}

/// What `f32` data is for, which decides its view's target and whether its accessor carries
/// the `min`/`max` bounds the spec requires for some uses (positions, morph target positions,
/// animation times).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum FloatUse {
    Attribute,
    BoundedAttribute,
    /// Animation sampler data, which no GPU buffer binds: its view has no target.
    Animation,
    BoundedAnimation,
}

/// A glTF document under construction with one binary buffer, which every view points into.
#[derive(Default)]
pub(super) struct GlbBuilder {
    pub(super) root: json::Root,
    bin: Vec<u8>,
}

impl GlbBuilder {
    /// Appends tightly packed `f32` data and returns its accessor; bounds, where `use_` has
    /// them, are those of the values as stored.
    pub(super) fn push_floats(
        &mut self,
        floats: impl Iterator<Item = f32>,
        type_: Type,
        use_: FloatUse,
    ) -> json::Index<json::Accessor> {
        let start = self.bin.len();
        let components = type_.multiplicity();
        let bounded = matches!(
            use_,
            FloatUse::BoundedAttribute | FloatUse::BoundedAnimation
        );
        let mut min = vec![f32::INFINITY; components];
        let mut max = vec![f32::NEG_INFINITY; components];
        let mut component = 0;
        for value in floats {
            if bounded {
                min[component] = min[component].min(value);
                max[component] = max[component].max(value);
            }
            component = if component + 1 == components {
                0
            } else {
                component + 1
            };
            self.bin.extend_from_slice(&value.to_le_bytes());
        }
        let count = (self.bin.len() - start) / (4 * components);
        let target = match use_ {
            FloatUse::Attribute | FloatUse::BoundedAttribute => Some(Target::ArrayBuffer),
            FloatUse::Animation | FloatUse::BoundedAnimation => None,
        };
        let view = self.push_view(start, target);
        let [min, max] = if bounded && count > 0 {
            [Some(min), Some(max)].map(|bound| bound.map(json::Value::from))
        } else {
            [None, None]
        };
        self.push_accessor(view, count, ComponentType::F32, type_, min, max)
    }

    /// Makes room for `bytes` more bytes of data at once (a large document otherwise grows its
    /// buffer by copies).
    pub(super) fn reserve(&mut self, bytes: usize) {
        self.bin.reserve_exact(bytes);
    }

    pub(super) fn push_indices(
        &mut self,
        indices: impl Iterator<Item = u32>,
    ) -> json::Index<json::Accessor> {
        let start = self.bin.len();
        self.bin.extend(indices.flat_map(u32::to_le_bytes));
        let count = (self.bin.len() - start) / 4;
        let view = self.push_view(start, Some(Target::ElementArrayBuffer));
        self.push_accessor(view, count, ComponentType::U32, Type::Scalar, None, None)
    }

    /// A view of the bytes appended since `start` (always a multiple of 4, as glTF requires).
    fn push_view(
        &mut self,
        start: usize,
        target: Option<Target>,
    ) -> json::Index<json::buffer::View> {
        self.root.push(json::buffer::View {
            buffer: json::Index::new(0),
            byte_length: USize64::from(self.bin.len() - start),
            byte_offset: Some(USize64::from(start)),
            byte_stride: None,
            extensions: None,
            extras: Default::default(),
            name: None,
            target: target.map(Valid),
        })
    }

    fn push_accessor(
        &mut self,
        view: json::Index<json::buffer::View>,
        count: usize,
        component: ComponentType,
        type_: Type,
        min: Option<json::Value>,
        max: Option<json::Value>,
    ) -> json::Index<json::Accessor> {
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

    /// Adds the buffer, one mesh of `primitive`, its node and the default scene.
    pub(super) fn finish(mut self, primitive: json::mesh::Primitive) -> (json::Root, Vec<u8>) {
        self.root.asset.generator = Some("cagefree".to_owned());
        self.root.push(json::Buffer {
            byte_length: USize64::from(self.bin.len()),
            extensions: None,
            extras: Default::default(),
            name: None,
            uri: None,
        });
        let mesh = self.root.push(json::Mesh {
            extensions: None,
            extras: Default::default(),
            name: None,
            primitives: vec![primitive],
            weights: None,
        });
        let node = self.root.push(json::Node {
            mesh: Some(mesh),
            ..Default::default()
        });
        let scene = self.root.push(json::Scene {
            extensions: None,
            extras: Default::default(),
            name: None,
            nodes: vec![node],
        });
        self.root.scene = Some(scene);
        (self.root, self.bin)
    }
}

/// The sRGB transfer function, inverted: glTF vertex colours are linear.
fn linear_from_srgb(channel: u8) -> f32 {
    let encoded = f32::from(channel) / 255.0;
    if encoded <= 0.04045 {
        encoded / 12.92
    } else {
        ((encoded + 0.055) / 1.055).powf(2.4)
    }
}
