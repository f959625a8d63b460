//! Object File Format (Geomview OFF, as CGAL and many datasets write it), ascii in and out.
//!
//! Small enough to write by hand. Line based: each vertex line starts with `x y z` and each face
//! line with `n i_1 ... i_n`; whatever follows (normals, colours, texture coordinates of the
//! `NOFF`, `COFF`, `STOFF` variants) is skipped, which avoids having to know how many colour
//! components a given exporter writes.

use std::io::{BufRead, Write};
use std::path::Path;

use glam::DVec3;

use super::lines::{Lines, parse_token, tokens, without_comment};
use super::{MeshFormat, MeshIoError, Place, write_failed};
use crate::Mesh;

/// A line's number and its tokens.
type NumberedTokens = (usize, Vec<Vec<u8>>);

/// Reads the vertices and faces the header counts, and nothing after them: whatever follows
/// the last face (a trailing comment, padding) is ignored.
pub(super) fn read(
    input: &mut dyn BufRead,
    input_bytes: u64,
    file: &Path,
) -> Result<Mesh, MeshIoError> {
    let malformed = |line_number: usize, detail: String| {
        MeshIoError::malformed_line(file, MeshFormat::Off, line_number, &detail)
    };
    let truncated = |detail: String| MeshIoError::Truncated {
        file: file.to_owned(),
        format: MeshFormat::Off,
        detail,
    };
    let mut lines = Lines::new(input, 1);
    // The next line that holds something other than a comment, as its number and tokens.
    let mut next = || -> Result<Option<NumberedTokens>, MeshIoError> {
        while let Some((number, line)) = lines
            .next_line()
            .map_err(|error| error.into_mesh_io_error(file, MeshFormat::Off))?
        {
            let tokens = owned_tokens(line);
            if !tokens.is_empty() {
                return Ok(Some((number, tokens)));
            }
        }
        Ok(None)
    };

    let (header_line, header) =
        next()?.ok_or_else(|| truncated("the file has no OFF header".to_owned()))?;
    let keyword = &header[0];
    check_keyword(keyword, header.get(1).map(Vec::as_slice), file).map_err(|detail| {
        detail.unwrap_or_else(|| {
            malformed(
                header_line,
                format!(
                    "expected the keyword OFF, found {:?}",
                    String::from_utf8_lossy(keyword)
                ),
            )
        })
    })?;
    // The counts may follow the keyword on its own line or stand on the next.
    let (counts_line, counts) = if header.len() > 1 {
        (header_line, header[1..].to_vec())
    } else {
        next()?.ok_or_else(|| {
            truncated("the file ends before the vertex and face counts".to_owned())
        })?
    };
    let [vertex_count, face_count] =
        [0, 1].map(|i| counts.get(i).and_then(|token| parse_token::<usize>(token)));
    let (Some(vertex_count), Some(face_count)) = (vertex_count, face_count) else {
        return Err(malformed(
            counts_line,
            "expected the counts `vertices faces edges`".to_owned(),
        ));
    };

    // Every vertex line takes at least 6 bytes ("0 0 0\n"), every face line 8: a header that
    // claims more than the file can hold must not reserve memory for it.
    let input_bytes = usize::try_from(input_bytes).unwrap_or(usize::MAX);
    let mut mesh = Mesh {
        positions: Vec::with_capacity(vertex_count.min(input_bytes / 6)),
        triangles: Vec::with_capacity(face_count.min(input_bytes / 8)),
    };
    for vertex in 0..vertex_count {
        let (line_number, values) = next()?.ok_or_else(|| {
            truncated(format!(
                "the header declares {vertex_count} vertices, but the file ends after {vertex}"
            ))
        })?;
        let coordinates = values.get(..3).and_then(|xyz| {
            let [x, y, z] = [0, 1, 2].map(|i| parse_token::<f64>(&xyz[i]));
            Some(DVec3::new(x?, y?, z?))
        });
        mesh.positions.push(coordinates.ok_or_else(|| {
            malformed(
                line_number,
                "a vertex line needs three numbers `x y z`".to_owned(),
            )
        })?);
    }
    for face in 0..face_count {
        let (line_number, values) = next()?.ok_or_else(|| {
            truncated(format!(
                "the header declares {face_count} faces, but the file ends after {face}"
            ))
        })?;
        let corners = parse_face(&values).map_err(|detail| malformed(line_number, detail))?;
        // OFF lists every vertex before the faces, so each index is checked where it stands.
        if let Some(&index) = corners.iter().find(|&&i| i as usize >= vertex_count) {
            return Err(MeshIoError::IndexOutOfRange {
                file: file.to_owned(),
                place: Place::Line(line_number),
                index: index.into(),
                vertex_count,
                first_index: 0,
            });
        }
        mesh.triangles.extend(
            corners[2..]
                .iter()
                .zip(&corners[1..])
                .map(|(&c, &b)| [corners[0], b, c]),
        );
    }
    Ok(mesh)
}

/// Writes ascii OFF with the coordinates at full `f64` precision (the shortest text that reads
/// back to the same number).
pub(super) fn write(out: &mut dyn Write, mesh: &Mesh, file: &Path) -> Result<(), MeshIoError> {
    let write_all = |out: &mut dyn Write| -> std::io::Result<()> {
        writeln!(
            out,
            "OFF\n{} {} 0",
            mesh.vertex_count(),
            mesh.triangles.len()
        )?;
        for p in &mesh.positions {
            writeln!(out, "{} {} {}", p.x, p.y, p.z)?;
        }
        for [a, b, c] in &mesh.triangles {
            writeln!(out, "3 {a} {b} {c}")?;
        }
        Ok(())
    };
    write_all(out).map_err(write_failed(file))
}

/// Accepts `OFF` with the optional `ST`, `C`, `N` prefixes. Fails with `Some(error)` for OFF
/// that cagefree does not read (`4OFF`/`nOFF`, which are not 3-D, and binary OFF) and with
/// `None` when the keyword is not OFF at all.
fn check_keyword(
    keyword: &[u8],
    next: Option<&[u8]>,
    file: &Path,
) -> Result<(), Option<MeshIoError>> {
    let unsupported = |feature: &str| {
        Err(Some(MeshIoError::Unsupported {
            file: file.to_owned(),
            feature: feature.to_owned(),
            fix: "convert it to ascii 3-D OFF, PLY or OBJ (e.g. with MeshLab)".to_owned(),
        }))
    };
    let prefix = keyword.strip_suffix(b"OFF").ok_or(None)?;
    let prefix = prefix.strip_prefix(b"ST").unwrap_or(prefix);
    let prefix = prefix.strip_prefix(b"C").unwrap_or(prefix);
    let prefix = prefix.strip_prefix(b"N").unwrap_or(prefix);
    if !prefix.is_empty() {
        return unsupported("OFF of a dimension other than 3");
    }
    if next == Some(b"BINARY") {
        return unsupported("binary OFF");
    }
    Ok(())
}

/// The 0-based corners of a face line `n i_1 ... i_n [colour]`, at least three.
fn parse_face(values: &[Vec<u8>]) -> Result<Vec<u32>, String> {
    let corner_count = parse_token::<usize>(&values[0])
        .ok_or_else(|| "a face line must start with its corner count".to_owned())?;
    if corner_count < 3 {
        return Err(format!(
            "a face with {corner_count} corners; a face needs at least 3"
        ));
    }
    let indices = values
        .get(1..)
        .and_then(|rest| rest.get(..corner_count))
        .ok_or_else(|| {
            format!("the face line has fewer than the {corner_count} indices it announces")
        })?;
    indices
        .iter()
        .map(|token| {
            parse_token::<u32>(token).ok_or_else(|| {
                format!(
                    "face index {:?} is not a vertex number (0 to 4294967295)",
                    String::from_utf8_lossy(token)
                )
            })
        })
        .collect()
}

/// The whitespace-separated tokens of a line, without its `#` comment.
fn owned_tokens(line: &[u8]) -> Vec<Vec<u8>> {
    tokens(without_comment(line)).map(<[u8]>::to_vec).collect()
}
