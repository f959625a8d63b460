//! The triangles of one glTF primitive, read from its accessors with checked arithmetic (see the
//! module above for why).

use std::borrow::Cow;
use std::path::Path;

use ::gltf::accessor::{DataType, Dimensions};
use ::gltf::mesh::Mode;
use ::gltf::{Accessor, Semantic};
use glam::{DMat4, Vec3};

use crate::Mesh;
use crate::io::{MeshFormat, MeshIoError, Place};

/// What can be wrong with one primitive; turned into a [`MeshIoError`] by the caller, which
/// knows the file.
pub(super) enum PrimitiveError {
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
    pub(super) fn into_mesh_io_error(self, file: &Path, format: MeshFormat) -> MeshIoError {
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

pub(super) fn append_primitive(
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
