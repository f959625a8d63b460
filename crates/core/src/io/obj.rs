//! Wavefront OBJ: the `v` and `f` statements. Normals, texture coordinates, groups and materials
//! do not affect the deformation and are skipped.
//!
//! Hand-written rather than tobj: tobj renumbers vertices per object in order of first use and
//! drops unused ones, which breaks "row `i` of the coordinates is vertex `i` of the file".

use std::io::Write;

use glam::DVec3;

use super::{MeshFormat, MeshIoError, write_failed};
use crate::Mesh;

/// Parses `v x y z [w | r g b]` and `f a b c ...` lines; polygons become triangle fans.
pub(super) fn read(bytes: &[u8], file: &str) -> Result<Mesh, MeshIoError> {
    let malformed = |line_number: usize, detail: String| MeshIoError::Malformed {
        file: file.to_owned(),
        format: MeshFormat::Obj,
        detail: format!("line {line_number}: {detail}"),
    };
    let mut mesh = Mesh::default();
    let mut corners = Vec::new();
    for (line_index, line) in bytes.split(|&byte| byte == b'\n').enumerate() {
        let line_number = line_index + 1;
        let statement = line.split(|&byte| byte == b'#').next().unwrap_or_default();
        let mut tokens = statement
            .split(|byte| byte.is_ascii_whitespace())
            .filter(|token| !token.is_empty());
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

fn parse_token<T: std::str::FromStr>(token: &[u8]) -> Option<T> {
    std::str::from_utf8(token).ok()?.parse().ok()
}

/// Writes `v` lines at full `f64` precision (Rust prints the shortest text that reads back to
/// the same number) and 1-based `f` lines.
pub(super) fn write(out: &mut dyn Write, mesh: &Mesh, file: &str) -> Result<(), MeshIoError> {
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
