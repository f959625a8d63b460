//! Real meshes read with the counts their sources give: the embedded teapot (OBJ) and the
//! Stanford bunny of tests/data (binary PLY, see its README), and a generated mesh of the largest
//! benchmark mesh's size written as binary PLY. The suite reads nothing outside the repository.

use std::path::{Path, PathBuf};

use cagefree_core::Mesh;
use cagefree_core::io::{MeshFormat, read_mesh, read_mesh_bytes};

#[path = "../../../../tests/common/large_mesh.rs"]
mod large_mesh;

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn teapot_path() -> PathBuf {
    repo_root().join("assets/teapot.obj")
}

fn bunny_path() -> PathBuf {
    repo_root().join("tests/data/bunny.ply")
}

fn assert_counts(path: &Path, vertices: usize, triangles: usize) {
    let mesh = read_mesh(path).unwrap_or_else(|error| panic!("{error}"));
    assert_eq!(
        (mesh.vertex_count(), mesh.triangles.len()),
        (vertices, triangles),
        "{}",
        path.display()
    );
}

#[test]
fn teapot_obj() {
    assert_counts(&teapot_path(), 529, 992);
}

/// The counts tests/data/README.md gives.
#[test]
fn bunny_binary_ply() {
    assert_counts(&bunny_path(), 3_485, 6_966);
}

#[test]
fn embedded_teapot_reads_from_bytes() {
    let bytes = std::fs::read(teapot_path()).unwrap();
    let mesh = read_mesh_bytes(&bytes, MeshFormat::Obj, "teapot.obj").unwrap();
    assert_eq!((mesh.vertex_count(), mesh.triangles.len()), (529, 992));
}

/// Row `i` is vertex `i` of the file: every `v` line of the teapot, in order.
#[test]
fn obj_vertices_keep_file_order() {
    let path = teapot_path();
    let text = std::fs::read_to_string(&path).unwrap();
    let from_lines: Vec<[f64; 3]> = text
        .lines()
        .filter_map(|line| line.strip_prefix("v "))
        .map(|numbers| {
            let numbers: Vec<f64> = numbers
                .split_whitespace()
                .map(|t| t.parse().unwrap())
                .collect();
            [numbers[0], numbers[1], numbers[2]]
        })
        .collect();
    let mesh = read_mesh(&path).unwrap();
    let read: Vec<[f64; 3]> = mesh.positions.iter().map(|p| p.to_array()).collect();
    assert_eq!(read, from_lines);
}

/// The mesh of a little-endian binary PLY with `float x, y, z` and `uchar int` faces, decoded
/// here independently of the reader.
fn decode_float_int_ply(bytes: &[u8]) -> Mesh {
    let header_end = bytes
        .windows(11)
        .position(|w| w == b"end_header\n")
        .expect("a PLY header ends with end_header")
        + 11;
    let header = String::from_utf8_lossy(&bytes[..header_end]);
    let count = |element: &str| -> usize {
        header
            .lines()
            .find_map(|line| line.strip_prefix(&format!("element {element} ")))
            .and_then(|count| count.parse().ok())
            .expect("the header counts its vertices and faces")
    };
    let (vertices, faces) = (count("vertex"), count("face"));
    let four_bytes = |at: usize| -> [u8; 4] { std::array::from_fn(|i| bytes[at + i]) };
    let f32_at = |at: usize| f64::from(f32::from_le_bytes(four_bytes(at)));
    let positions = (0..vertices)
        .map(|v| {
            let at = header_end + 12 * v;
            glam::DVec3::new(f32_at(at), f32_at(at + 4), f32_at(at + 8))
        })
        .collect();
    let faces_start = header_end + 12 * vertices;
    assert_eq!(bytes.len(), faces_start + 13 * faces, "whole records only");
    let triangles = (0..faces)
        .map(|f| {
            let at = faces_start + 13 * f;
            assert_eq!(bytes[at], 3, "face {f} is a triangle");
            [1, 5, 9].map(|o| {
                let index = i32::from_le_bytes(four_bytes(at + o));
                u32::try_from(index).expect("no negative vertex index")
            })
        })
        .collect();
    Mesh {
        positions,
        triangles,
    }
}

/// `read` equals `expected`, or the first difference (a whole mesh is too long to print).
fn assert_same_mesh(read: &Mesh, expected: &Mesh) {
    assert_eq!(
        (read.vertex_count(), read.triangles.len()),
        (expected.vertex_count(), expected.triangles.len()),
        "counts"
    );
    let vertex = (0..read.vertex_count()).find(|&v| read.positions[v] != expected.positions[v]);
    assert_eq!(vertex, None, "first vertex that differs");
    let triangle = (0..read.triangles.len()).find(|&t| read.triangles[t] != expected.triangles[t]);
    assert_eq!(triangle, None, "first triangle that differs");
}

/// Every vertex and face of the bunny as its bytes say.
#[test]
fn binary_ply_vertices_and_faces_match_the_bytes() {
    let bytes = std::fs::read(bunny_path()).unwrap();
    let expected = decode_float_int_ply(&bytes);
    let mesh = read_mesh_bytes(&bytes, MeshFormat::Ply, "bunny.ply").unwrap();
    assert_same_mesh(&mesh, &expected);
}

/// A binary PLY of bunny-sub2's size (557,330 vertices, 1,114,656 triangles; the largest
/// benchmark mesh, which `cagefree bench` reads from ../shared) written here and read back whole.
#[test]
fn binary_ply_of_557k_vertices() {
    let mesh = large_mesh::large_sphere();
    assert_eq!(
        (mesh.vertex_count(), mesh.triangles.len()),
        (557_330, 1_114_656)
    );
    let mut bytes = format!(
        "ply\nformat binary_little_endian 1.0\nelement vertex {}\nproperty float x\n\
         property float y\nproperty float z\nelement face {}\n\
         property list uchar int vertex_indices\nend_header\n",
        mesh.vertex_count(),
        mesh.triangles.len()
    )
    .into_bytes();
    for p in &mesh.positions {
        for c in p.as_vec3().to_array() {
            bytes.extend(c.to_le_bytes());
        }
    }
    for t in &mesh.triangles {
        bytes.push(3);
        for &i in t {
            bytes.extend(i32::try_from(i).unwrap().to_le_bytes());
        }
    }
    assert_same_mesh(&decode_float_int_ply(&bytes), &mesh);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sphere-557k.ply");
    std::fs::write(&path, &bytes).unwrap();
    assert_same_mesh(&read_mesh(&path).unwrap(), &mesh);
}
