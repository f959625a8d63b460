//! STL, ascii or binary in, binary out.
//!
//! STL stores every triangle with its own three corners, so reading welds corners at exactly
//! equal positions and numbers vertices in order of first occurrence: the one format whose
//! vertex rows are not the file's.
//!
//! Read and written by hand: the binary layout is a fixed 50-byte record, and readers that
//! decide "ascii" by a leading `solid ` (stl_io does) misread the many binary exporters that
//! start their free-text 80-byte header with `solid` too; here a file whose size matches the
//! binary layout is binary, whatever its header says. The ascii reader takes
//! `solid` without a name, several solids and any line ends (LF, CRLF, CR). Data after a binary
//! STL's declared triangles is ignored.

use std::collections::HashMap;
use std::io::{self, BufRead, Read, Write};
use std::path::Path;

use glam::Vec3;

use super::lines::{LineError, Lines, parse_token, tokens};
use super::{MeshFormat, MeshIoError, write_failed};
use crate::Mesh;

const BINARY_HEADER_BYTES: usize = 80;
const BINARY_PREFIX_BYTES: usize = BINARY_HEADER_BYTES + 4;
/// Normal and three corners as `f32`, then a 2-byte attribute.
const BINARY_TRIANGLE_BYTES: usize = 50;

/// Reads binary STL's declared triangles and nothing after them; ascii STL to its end.
pub(super) fn read(
    input: &mut dyn BufRead,
    input_bytes: u64,
    file: &Path,
) -> Result<Mesh, MeshIoError> {
    let read_failed = |source| MeshIoError::Read {
        file: file.to_owned(),
        source,
    };
    let mut prefix = Vec::with_capacity(BINARY_PREFIX_BYTES);
    (&mut *input)
        .take(BINARY_PREFIX_BYTES as u64)
        .read_to_end(&mut prefix)
        .map_err(read_failed)?;
    let declared_count = declared_triangle_count(&prefix);
    let declared_binary_size = declared_count
        .map(|count| BINARY_PREFIX_BYTES as u64 + BINARY_TRIANGLE_BYTES as u64 * u64::from(count));
    let is_ascii = prefix.starts_with(b"solid") && declared_binary_size != Some(input_bytes);
    let corners = if is_ascii {
        read_ascii_corners(&mut io::Cursor::new(&prefix).chain(input), file).map_err(|error| {
            // A binary STL may start its free-text header with `solid` too.
            let binary_size = declared_binary_size.map_or(String::new(), |size| {
                format!(", and its {input_bytes} bytes are not the {size} bytes of the triangles its binary header would declare")
            });
            match error {
                AsciiError::Line(LineError::Binary(line)) => MeshIoError::Malformed {
                    file: file.to_owned(),
                    format: MeshFormat::Stl,
                    detail: format!("the file starts like ascii STL (`solid`) but line {line} holds binary data{binary_size}"),
                },
                AsciiError::Line(error) => error.into_mesh_io_error(file, MeshFormat::Stl),
                AsciiError::Mesh(error) => error,
            }
        })?
    } else {
        read_binary_corners(&prefix, input, input_bytes, file)?
    };
    Ok(weld(&corners))
}

fn declared_triangle_count(prefix: &[u8]) -> Option<u32> {
    let count = prefix.get(BINARY_HEADER_BYTES..BINARY_PREFIX_BYTES)?;
    Some(u32::from_le_bytes(count.try_into().ok()?))
}

fn read_binary_corners(
    prefix: &[u8],
    input: &mut dyn BufRead,
    input_bytes: u64,
    file: &Path,
) -> Result<Vec<Vec3>, MeshIoError> {
    let truncated = |detail: String| MeshIoError::Truncated {
        file: file.to_owned(),
        format: MeshFormat::Stl,
        detail,
    };
    let count = declared_triangle_count(prefix).ok_or_else(|| {
        truncated(format!(
            "{} bytes, shorter than the {BINARY_PREFIX_BYTES}-byte binary STL header",
            prefix.len()
        ))
    })?;
    let triangle_bytes = input_bytes.saturating_sub(BINARY_PREFIX_BYTES as u64);
    let needed_bytes = u64::from(count) * BINARY_TRIANGLE_BYTES as u64;
    let short = || {
        truncated(format!(
            "the header declares {count} triangles ({needed_bytes} bytes), but only {triangle_bytes} bytes follow it"
        ))
    };
    if triangle_bytes < needed_bytes {
        return Err(short());
    }
    let f32_at = |record: &[u8], offset: usize| {
        f32::from_le_bytes([
            record[offset],
            record[offset + 1],
            record[offset + 2],
            record[offset + 3],
        ])
    };
    // The count is bounded by the file's size (checked above), so this reserves no more than
    // the file can hold.
    let mut corners = Vec::with_capacity(3 * count as usize);
    let mut record = [0u8; BINARY_TRIANGLE_BYTES];
    for _ in 0..count {
        input.read_exact(&mut record).map_err(|error| {
            if error.kind() == io::ErrorKind::UnexpectedEof {
                short()
            } else {
                MeshIoError::Read {
                    file: file.to_owned(),
                    source: error,
                }
            }
        })?;
        // Bytes 0..12 hold the facet normal, which the mesh recomputes anyway.
        corners.extend([12, 24, 36].map(|offset| {
            Vec3::new(
                f32_at(&record, offset),
                f32_at(&record, offset + 4),
                f32_at(&record, offset + 8),
            )
        }));
    }
    Ok(corners)
}

enum AsciiError {
    Line(LineError),
    Mesh(MeshIoError),
}

/// Collects the `vertex x y z` corners of every `outer loop ... endloop`, checking that each
/// loop has three and that the file ends with `endsolid`. Line based: only a line's first token
/// is a keyword, so solid names never are.
fn read_ascii_corners(input: &mut dyn BufRead, file: &Path) -> Result<Vec<Vec3>, AsciiError> {
    let malformed = |line_number: usize, detail: String| {
        AsciiError::Mesh(MeshIoError::malformed_line(
            file,
            MeshFormat::Stl,
            line_number,
            &detail,
        ))
    };
    let mut corners = Vec::new();
    let mut loop_corners = 0;
    let mut ended = false;
    let mut lines = Lines::new(input, 1);
    while let Some((line_number, line)) = lines.next_line().map_err(AsciiError::Line)? {
        let mut tokens = tokens(line);
        match tokens.next() {
            Some(b"vertex") => {
                let mut coordinate = || {
                    let token = tokens.next().unwrap_or_default();
                    parse_token::<f32>(token).ok_or_else(|| {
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
        return Err(AsciiError::Mesh(MeshIoError::Truncated {
            file: file.to_owned(),
            format: MeshFormat::Stl,
            detail: format!(
                "the ascii STL stops after {} corners without `endsolid`",
                corners.len()
            ),
        }));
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
pub(super) fn write(out: &mut dyn Write, mesh: &Mesh, file: &Path) -> Result<(), MeshIoError> {
    let Ok(count) = u32::try_from(mesh.triangles.len()) else {
        return Err(MeshIoError::TooLargeToWrite {
            file: file.to_owned(),
            format: MeshFormat::Stl,
            detail: format!(
                "{} triangles, binary STL counts at most {}",
                mesh.triangles.len(),
                u32::MAX
            ),
        });
    };
    let mut prefix = [0; BINARY_PREFIX_BYTES];
    prefix[BINARY_HEADER_BYTES..].copy_from_slice(&count.to_le_bytes());
    out.write_all(&prefix).map_err(write_failed(file))?;
    for corners in &mesh.triangles {
        let [a, b, c] = corners.map(|i| mesh.positions[i as usize]);
        let normal = (b - a).cross(c - a).normalize_or_zero();
        // The attribute word stays 0, as the format asks where it means nothing.
        let mut record = [0; BINARY_TRIANGLE_BYTES];
        let floats = [normal, a, b, c]
            .into_iter()
            .flat_map(|v| v.as_vec3().to_array());
        for (bytes, x) in record.chunks_exact_mut(4).zip(floats) {
            bytes.copy_from_slice(&x.to_le_bytes());
        }
        out.write_all(&record).map_err(write_failed(file))?;
    }
    Ok(())
}
