//! STL, ascii or binary in, binary out.
//!
//! STL stores every triangle with its own three corners, so reading welds corners at exactly
//! equal positions and numbers vertices in order of first occurrence: the one format whose
//! vertex rows are not the file's.
//!
//! Read by hand, written with stl_io. stl_io decides "ascii" by a leading `solid `, but many
//! binary exporters start their free-text 80-byte header with `solid` too; here a file whose
//! size matches the binary layout is binary, whatever its header says. The ascii reader takes
//! `solid` without a name, several solids and CRLF line ends.

use std::collections::HashMap;
use std::io::Write;

use glam::{DVec3, Vec3};

use super::{MeshFormat, MeshIoError, write_failed};
use crate::Mesh;

const BINARY_HEADER_BYTES: usize = 80;
const BINARY_PREFIX_BYTES: usize = BINARY_HEADER_BYTES + 4;
/// Normal and three corners as `f32`, then a 2-byte attribute.
const BINARY_TRIANGLE_BYTES: usize = 50;

pub(super) fn read(bytes: &[u8], file: &str) -> Result<Mesh, MeshIoError> {
    let declared_binary_size = declared_triangle_count(bytes)
        .map(|count| BINARY_PREFIX_BYTES as u64 + BINARY_TRIANGLE_BYTES as u64 * u64::from(count));
    let is_ascii = bytes.starts_with(b"solid") && declared_binary_size != Some(bytes.len() as u64);
    let corners = if is_ascii {
        read_ascii_corners(bytes, file)?
    } else {
        read_binary_corners(bytes, file)?
    };
    Ok(weld(&corners))
}

fn declared_triangle_count(bytes: &[u8]) -> Option<u32> {
    let count = bytes.get(BINARY_HEADER_BYTES..BINARY_PREFIX_BYTES)?;
    Some(u32::from_le_bytes(count.try_into().ok()?))
}

fn read_binary_corners(bytes: &[u8], file: &str) -> Result<Vec<Vec3>, MeshIoError> {
    let truncated = |detail: String| MeshIoError::Truncated {
        file: file.to_owned(),
        format: MeshFormat::Stl,
        detail,
    };
    let count = declared_triangle_count(bytes).ok_or_else(|| {
        truncated(format!(
            "{} bytes, shorter than the {BINARY_PREFIX_BYTES}-byte binary STL header",
            bytes.len()
        ))
    })?;
    let triangle_bytes = &bytes[BINARY_PREFIX_BYTES..];
    let count = count as usize;
    if triangle_bytes.len() / BINARY_TRIANGLE_BYTES < count {
        return Err(truncated(format!(
            "the header declares {count} triangles ({} bytes), but only {} bytes follow it",
            count as u64 * BINARY_TRIANGLE_BYTES as u64,
            triangle_bytes.len()
        )));
    }
    let f32_at = |record: &[u8], offset: usize| {
        f32::from_le_bytes([
            record[offset],
            record[offset + 1],
            record[offset + 2],
            record[offset + 3],
        ])
    };
    Ok(triangle_bytes
        .chunks_exact(BINARY_TRIANGLE_BYTES)
        .take(count)
        .flat_map(|record| {
            // Bytes 0..12 hold the facet normal, which the mesh recomputes anyway.
            [12, 24, 36].map(|offset| {
                Vec3::new(
                    f32_at(record, offset),
                    f32_at(record, offset + 4),
                    f32_at(record, offset + 8),
                )
            })
        })
        .collect())
}

/// Collects the `vertex x y z` corners of every `outer loop ... endloop`, checking that each
/// loop has three and that the file ends with `endsolid`. Line based: only a line's first token
/// is a keyword, so solid names never are.
fn read_ascii_corners(bytes: &[u8], file: &str) -> Result<Vec<Vec3>, MeshIoError> {
    let malformed = |line_number: usize, detail: String| MeshIoError::Malformed {
        file: file.to_owned(),
        format: MeshFormat::Stl,
        detail: format!("line {line_number}: {detail}"),
    };
    let mut corners = Vec::new();
    let mut loop_corners = 0;
    let mut ended = false;
    for (line_index, line) in bytes.split(|&byte| byte == b'\n').enumerate() {
        let line_number = line_index + 1;
        let mut tokens = line
            .split(|byte| byte.is_ascii_whitespace())
            .filter(|token| !token.is_empty());
        match tokens.next() {
            Some(b"vertex") => {
                let mut coordinate = || {
                    let token = tokens.next().unwrap_or_default();
                    std::str::from_utf8(token)
                        .ok()
                        .and_then(|text| text.parse::<f32>().ok())
                        .ok_or_else(|| {
                            malformed(
                                line_number,
                                format!(
                                    "`vertex` needs three numbers, found {:?}",
                                    String::from_utf8_lossy(token)
                                ),
                            )
                        })
                };
                corners.push(Vec3::new(coordinate()?, coordinate()?, coordinate()?));
                loop_corners += 1;
            }
            Some(b"outer") => loop_corners = 0,
            Some(b"endloop") if loop_corners != 3 => {
                return Err(malformed(
                    line_number,
                    format!("a facet with {loop_corners} corners; STL facets are triangles"),
                ));
            }
            Some(b"facet") => ended = false,
            Some(b"endsolid") => ended = true,
            _ => {}
        }
    }
    if !ended || !corners.len().is_multiple_of(3) {
        return Err(MeshIoError::Truncated {
            file: file.to_owned(),
            format: MeshFormat::Stl,
            detail: format!(
                "the ascii STL stops after {} corners without `endsolid`",
                corners.len()
            ),
        });
    }
    Ok(corners)
}

/// Merges corners at bit-identical positions (`-0.0` counts as `0.0`), numbering vertices in
/// order of first occurrence.
fn weld(corners: &[Vec3]) -> Mesh {
    let mut index_of_position = HashMap::with_capacity(corners.len() / 4);
    let mut mesh = Mesh {
        positions: Vec::with_capacity(corners.len() / 4),
        triangles: Vec::with_capacity(corners.len() / 3),
    };
    let mut index = |corner: Vec3| {
        let key = (corner + Vec3::ZERO).to_array().map(f32::to_bits);
        *index_of_position.entry(key).or_insert_with(|| {
            mesh.positions.push(corner.as_dvec3());
            (mesh.positions.len() - 1) as u32
        })
    };
    let triangles: Vec<[u32; 3]> = corners
        .chunks_exact(3)
        .map(|triangle| [index(triangle[0]), index(triangle[1]), index(triangle[2])])
        .collect();
    mesh.triangles = triangles;
    mesh
}

/// Writes binary STL with facet normals from the corners' cross product (`f32`, as STL stores).
pub(super) fn write(mut out: &mut dyn Write, mesh: &Mesh, file: &str) -> Result<(), MeshIoError> {
    if u32::try_from(mesh.triangles.len()).is_err() {
        return Err(MeshIoError::TooLargeToWrite {
            file: file.to_owned(),
            format: MeshFormat::Stl,
            detail: format!(
                "{} triangles, binary STL counts at most {}",
                mesh.triangles.len(),
                u32::MAX
            ),
        });
    }
    let triangles: Vec<stl_io::Triangle> = mesh
        .triangles
        .iter()
        .map(|corners| {
            let [a, b, c] = corners.map(|i| mesh.positions[i as usize]);
            let normal = (b - a).cross(c - a).normalize_or_zero().as_vec3();
            stl_io::Triangle {
                normal: stl_io::Normal::new(normal.to_array()),
                vertices: [a, b, c].map(|p: DVec3| stl_io::Vertex::new(p.as_vec3().to_array())),
            }
        })
        .collect();
    stl_io::write_stl(&mut out, triangles.iter()).map_err(write_failed(file))
}
