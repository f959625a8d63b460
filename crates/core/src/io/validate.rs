//! The checks every mesh passes on its way in and out: the deformation code downstream may then
//! index without bounds surprises and never sees a NaN, and no file is written with a value its
//! format cannot hold.

use std::path::Path;

use crate::Mesh;

use super::{MeshFormat, MeshIoError, Place};

/// Rejects meshes without vertices or triangles, with non-finite coordinates, with more vertices
/// than `u32` indices address, or with a triangle corner past the last vertex.
pub(crate) fn validate_mesh(mesh: &Mesh, file: &Path) -> Result<(), MeshIoError> {
    let file = || file.to_owned();
    if mesh.positions.is_empty() {
        return Err(MeshIoError::NoVertices { file: file() });
    }
    if mesh.triangles.is_empty() {
        return Err(MeshIoError::NoTriangles { file: file() });
    }
    let vertex_count = mesh.positions.len();
    if u32::try_from(vertex_count - 1).is_err() {
        return Err(MeshIoError::TooManyVertices {
            file: file(),
            count: vertex_count,
        });
    }
    if let Some(vertex) = mesh.positions.iter().position(|p| !p.is_finite()) {
        return Err(MeshIoError::NonFiniteCoordinate {
            file: file(),
            vertex,
            position: mesh.positions[vertex].to_array(),
        });
    }
    for (triangle, corners) in mesh.triangles.iter().enumerate() {
        if let Some(&index) = corners.iter().find(|&&i| i as usize >= vertex_count) {
            return Err(MeshIoError::IndexOutOfRange {
                file: file(),
                place: Place::Triangle(triangle),
                index: i64::from(index),
                vertex_count,
                first_index: 0,
            });
        }
    }
    Ok(())
}

/// Rejects a mesh with a coordinate that `format` would narrow to an infinite `f32` (beyond
/// about ±3.4e38): the file would hold `inf`, which no reader accepts, in place of the pose.
pub(crate) fn validate_f32_range(
    mesh: &Mesh,
    format: MeshFormat,
    file: &Path,
) -> Result<(), MeshIoError> {
    if !format.stores_f32() {
        return Ok(());
    }
    match mesh.positions.iter().position(|p| !p.as_vec3().is_finite()) {
        None => Ok(()),
        Some(vertex) => Err(MeshIoError::OutsideF32Range {
            file: file.to_owned(),
            format,
            vertex,
            position: mesh.positions[vertex].to_array(),
        }),
    }
}
