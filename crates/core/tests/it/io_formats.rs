//! The variants each text and binary reader meets in the wild, written out byte by byte.

use cagefree_core::Mesh;
use cagefree_core::io::{MeshFormat, read_mesh_bytes};
use glam::DVec3;

fn read(bytes: &[u8], format: MeshFormat) -> Mesh {
    read_mesh_bytes(bytes, format, "test").unwrap_or_else(|error| panic!("{error}"))
}

/// A unit square in z = 0 as one quad, plus the apex (0.5, 0.5, 1).
fn square_positions() -> Vec<DVec3> {
    vec![
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(1.0, 0.0, 0.0),
        DVec3::new(1.0, 1.0, 0.0),
        DVec3::new(0.0, 1.0, 0.0),
        DVec3::new(0.5, 0.5, 1.0),
    ]
}

/// The quad 0 1 2 3 as a fan, then the triangle 0 1 4.
const SQUARE_TRIANGLES: [[u32; 3]; 3] = [[0, 1, 2], [0, 2, 3], [0, 1, 4]];

#[test]
fn obj_polygons_relative_indices_and_attributes() {
    let obj = b"# comment\r\nmtllib a.mtl\r\no square\r\nv 0 0 0\r\nv 1 0 0 1.0\r\n\
v 1 1 0 0.5 0.5 0.5\r\nv 0 1 0\r\nvt 0 0\r\nvn 0 0 1\r\ng top\r\nusemtl m\r\n\
f 1/1/1 2/1/1 3//1 4 # quad\r\nv 0.5 0.5 1\r\nl 1 2\r\nf -5 -4 -1\r\n";
    let mesh = read(obj, MeshFormat::Obj);
    assert_eq!(mesh.positions, square_positions());
    assert_eq!(mesh.triangles, SQUARE_TRIANGLES);
}

#[test]
fn obj_keeps_unused_vertices_and_forward_references() {
    let obj = b"f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 5\n";
    let mesh = read(obj, MeshFormat::Obj);
    assert_eq!(mesh.vertex_count(), 4);
    assert_eq!(mesh.triangles, [[0, 1, 2]]);
}

const PLY_VERTEX_LINES: &str = "0 0 0 9\n1 0 0 9\n1 1 0 9\n0 1 0 9\n0.5 0.5 1 9\n";

#[test]
fn ascii_ply_with_polygons_extra_properties_and_elements() {
    let ply = format!(
        "ply\nformat ascii 1.0\ncomment made by hand\nelement vertex 5\nproperty float x\n\
property float y\nproperty double z\nproperty uchar confidence\nelement face 2\n\
property list uchar uint vertex_index\nproperty int flags\nelement edge 1\n\
property int vertex1\nproperty int vertex2\nend_header\n{PLY_VERTEX_LINES}\
4 0 1 2 3 7\n3 0 1 4 7\n0 1\n"
    );
    let mesh = read(ply.as_bytes(), MeshFormat::Ply);
    assert_eq!(mesh.positions, square_positions());
    assert_eq!(mesh.triangles, SQUARE_TRIANGLES);
}

/// The same square, binary, in either byte order, with faces before vertices.
fn binary_ply(
    format: &str,
    to_bytes_f32: fn(f32) -> [u8; 4],
    to_bytes_u16: fn(u16) -> [u8; 2],
) -> Vec<u8> {
    let mut bytes = format!(
        "ply\nformat {format} 1.0\nelement face 2\nproperty list uchar ushort vertex_indices\n\
element vertex 5\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
    )
    .into_bytes();
    for face in [&[0u16, 1, 2, 3][..], &[0, 1, 4]] {
        bytes.push(face.len() as u8);
        for &corner in face {
            bytes.extend(to_bytes_u16(corner));
        }
    }
    for position in square_positions() {
        for coordinate in position.to_array() {
            bytes.extend(to_bytes_f32(coordinate as f32));
        }
    }
    bytes
}

#[test]
fn binary_ply_both_byte_orders() {
    for bytes in [
        binary_ply("binary_little_endian", f32::to_le_bytes, u16::to_le_bytes),
        binary_ply("binary_big_endian", f32::to_be_bytes, u16::to_be_bytes),
    ] {
        let mesh = read(&bytes, MeshFormat::Ply);
        assert_eq!(mesh.positions, square_positions());
        assert_eq!(mesh.triangles, SQUARE_TRIANGLES);
    }
}

#[test]
fn off_variants() {
    let plain =
        b"OFF\n# the square\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 1\n4 0 1 2 3\n3 0 1 4\n";
    let counts_on_keyword_line =
        b"OFF 5 2 7\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 1\n4 0 1 2 3\n3 0 1 4\n";
    let colored =
        b"COFF\r\n5 2 0\r\n0 0 0 255 0 0 255\r\n1 0 0 0 255 0 255\r\n1 1 0 0 0 255 255\r\n\
0 1 0 1 1 1 1\r\n0.5 0.5 1 9 9 9 9\r\n\r\n4 0 1 2 3 0.5 0.5 0.5\r\n3 0 1 4 1 0 0\r\n";
    let normals = b"NOFF\n5 2 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n1 1 0 0 0 1\n0 1 0 0 0 1\n0.5 0.5 1 0 0 1\n4 0 1 2 3\n3 0 1 4\n";
    for off in [&plain[..], counts_on_keyword_line, colored, normals] {
        let mesh = read(off, MeshFormat::Off);
        assert_eq!(mesh.positions, square_positions());
        assert_eq!(mesh.triangles, SQUARE_TRIANGLES);
    }
}

const STL_FACETS: &str = "facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 1 1 0\n endloop\nendfacet\n\
facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 1 0\n  vertex 0 1 0\n endloop\nendfacet\n\
facet normal 0 -1 0\n outer loop\n  vertex -0 0 0\n  vertex 1 0 0\n  vertex 0.5 0.5 1\n endloop\nendfacet\n";

#[test]
fn ascii_stl_is_welded_in_first_occurrence_order() {
    for stl in [
        format!("solid square\n{STL_FACETS}endsolid square\n"),
        format!("solid\r\n{}endsolid\r\n", STL_FACETS.replace('\n', "\r\n")),
        format!("solid a\n{STL_FACETS}endsolid a\nsolid b\nendsolid b\n"),
    ] {
        let mesh = read(stl.as_bytes(), MeshFormat::Stl);
        assert_eq!(mesh.positions, square_positions());
        // -0 welds with 0.
        assert_eq!(mesh.triangles, SQUARE_TRIANGLES);
    }
}

/// Many exporters start the free-text binary header with "solid"; the size decides.
#[test]
fn binary_stl_whose_header_starts_with_solid() {
    let mut bytes = b"solid this is binary".to_vec();
    bytes.resize(80, b' ');
    bytes.extend(3u32.to_le_bytes());
    let p = square_positions();
    for corners in SQUARE_TRIANGLES {
        bytes.extend([0f32; 3].iter().flat_map(|c| c.to_le_bytes()));
        for corner in corners {
            for coordinate in p[corner as usize].to_array() {
                bytes.extend((coordinate as f32).to_le_bytes());
            }
        }
        bytes.extend([0, 0]);
    }
    let mesh = read(&bytes, MeshFormat::Stl);
    assert_eq!(mesh.positions, square_positions());
    assert_eq!(mesh.triangles, SQUARE_TRIANGLES);
}
