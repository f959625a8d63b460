//! Wavefront OBJ: the `v` and `f` statements. Normals, texture coordinates, groups and materials
//! do not affect the deformation and are skipped.
//!
//! Hand-written rather than tobj: tobj renumbers vertices per object in order of first use and
//! drops unused ones, which breaks "row `i` of the coordinates is vertex `i` of the file".

use std::io::{BufRead, Write};
use std::path::Path;

use glam::DVec3;

use super::lines::{Lines, parse_token, tokens, without_comment};
use super::{MeshFormat, MeshIoError, Place, write_failed};
use crate::Mesh;

/// Parses `v x y z [w | r g b]` and `f a b c ...` lines; polygons become triangle fans.
pub(super) fn read(input: &mut dyn BufRead, file: &Path) -> Result<Mesh, MeshIoError> {
    let malformed = |line_number: usize, detail: String| {
        MeshIoError::malformed_line(file, MeshFormat::Obj, line_number, &detail)
    };
    let mut mesh = Mesh::default();
    let mut corners = Vec::new();
    // A face may name a vertex defined further down, so an index past the vertices read so far
    // is checked at the end. Kept: each line whose index exceeds every earlier one, since the
    // first bad line is among them, whatever the final vertex count.
    let mut forward_references: Vec<(usize, u32)> = Vec::new();
    let mut lines = Lines::new(input, 1);
    while let Some((line_number, line)) = lines
        .next_line()
        .map_err(|error| error.into_mesh_io_error(file, MeshFormat::Obj))?
    {
        let mut tokens = tokens(without_comment(line));
        match tokens.next() {
            Some(b"v") => {
                let mut coordinate = || -> Result<f64, MeshIoError> {
                    let token = tokens.next().unwrap_or_default();
                    parse_token(token).ok_or_else(|| {
                        malformed(
                            line_number,
                            format!(
                                "a vertex needs three numbers `v x y z`, found {:?}",
                                String::from_utf8_lossy(token)
                            ),
                        )
                    })
                };
                let position = DVec3::new(coordinate()?, coordinate()?, coordinate()?);
                mesh.positions.push(position);
            }
            Some(b"f") => {
                corners.clear();
                for token in tokens {
                    let corner = resolve_corner(token, mesh.positions.len())
                        .map_err(|detail| malformed(line_number, detail))?;
                    let is_new_maximum = forward_references
                        .last()
                        .is_none_or(|&(_, largest)| corner > largest);
                    if corner as usize >= mesh.positions.len() && is_new_maximum {
                        forward_references.push((line_number, corner));
                    }
                    corners.push(corner);
                }
                if corners.len() < 3 {
                    return Err(malformed(
                        line_number,
                        format!("a face needs at least 3 corners, found {}", corners.len()),
                    ));
                }
                let first = corners[0];
                mesh.triangles.extend(
                    corners[1..]
                        .windows(2)
                        .map(|pair| [first, pair[0], pair[1]]),
                );
            }
            _ => {}
        }
    }
    let vertex_count = mesh.positions.len();
    if let Some(&(line, corner)) = forward_references
        .iter()
        .find(|&&(_, corner)| corner as usize >= vertex_count)
    {
        return Err(MeshIoError::IndexOutOfRange {
            file: file.to_owned(),
            place: Place::Line(line),
            // Only indices counted from the front (1-based) can reach past the end.
            index: i64::from(corner) + 1,
            vertex_count,
            first_index: 1,
        });
    }
    Ok(mesh)
}

/// Turns one `f` corner (`v`, `v/vt`, `v/vt/vn` or `v//vn`, 1-based or negative = relative to the
/// vertices read so far) into a 0-based vertex index. Indices past the end are left for
/// `validate_mesh`: OBJ allows a face to name a vertex defined further down.
fn resolve_corner(token: &[u8], vertices_so_far: usize) -> Result<u32, String> {
    let vertex_part = token.split(|&byte| byte == b'/').next().unwrap_or_default();
    let text = String::from_utf8_lossy(token);
    let index: i64 =
        parse_token(vertex_part).ok_or_else(|| format!("face corner {text:?} is not an index"))?;
    let zero_based = match index {
        0 => return Err("face corner index 0; OBJ indices count from 1".to_owned()),
        1.. => index - 1,
        ..0 => i64::try_from(vertices_so_far).unwrap_or(i64::MAX) + index,
    };
    u32::try_from(zero_based).map_err(|_| {
        format!("face corner {text:?} lies outside the {vertices_so_far} vertices read so far")
    })
}

/// Writes `v` lines at full `f64` precision (Rust prints the shortest text that reads back to
/// the same number) and 1-based `f` lines.
pub(super) fn write(out: &mut dyn Write, mesh: &Mesh, file: &Path) -> Result<(), MeshIoError> {
    let write_all = |out: &mut dyn Write| -> std::io::Result<()> {
        writeln!(
            out,
            "# cagefree mesh: {} vertices, {} triangles",
            mesh.vertex_count(),
            mesh.triangles.len()
        )?;
        for p in &mesh.positions {
            writeln!(out, "v {} {} {}", p.x, p.y, p.z)?;
        }
        for triangle in &mesh.triangles {
            let [a, b, c] = triangle.map(|corner| u64::from(corner) + 1);
            writeln!(out, "f {a} {b} {c}")?;
        }
        Ok(())
    };
    write_all(out).map_err(write_failed(file))
}
