//! The real meshes of /work/shared/models (see its README for the counts) and the embedded
//! teapot read with the counts their sources give.

use std::path::{Path, PathBuf};

use cagefree_core::io::{MeshFormat, read_mesh, read_mesh_bytes};

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn model(name: &str) -> PathBuf {
    repo_root().join("../shared/models").join(name)
}

fn assert_counts(name: &str, vertices: usize, triangles: usize) {
    let mesh = read_mesh(&model(name)).unwrap_or_else(|error| panic!("{error}"));
    assert_eq!(
        (mesh.vertex_count(), mesh.triangles.len()),
        (vertices, triangles),
        "{name}"
    );
}

#[test]
fn teapot_obj() {
    assert_counts("teapot.obj", 529, 992);
}

#[test]
fn bunny_obj() {
    assert_counts("bunny.obj", 34_835, 69_666);
}

#[test]
fn armadillo_obj() {
    assert_counts("armadillo.obj", 26_002, 52_000);
}

#[test]
fn dragon_binary_ply() {
    assert_counts("dragon.ply", 437_645, 871_414);
}

#[test]
fn bunny_sub2_binary_ply() {
    assert_counts("bunny-sub2.ply", 557_330, 1_114_656);
}

#[test]
fn embedded_teapot_reads_from_bytes() {
    let bytes = std::fs::read(repo_root().join("assets/teapot.obj")).unwrap();
    let mesh = read_mesh_bytes(&bytes, MeshFormat::Obj, "teapot.obj").unwrap();
    assert_eq!((mesh.vertex_count(), mesh.triangles.len()), (529, 992));
}

/// Row `i` is vertex `i` of the file: the first and last `v` lines of bunny.obj.
#[test]
fn obj_vertices_keep_file_order() {
    let path = model("bunny.obj");
    let text = std::fs::read_to_string(&path).unwrap();
    let vertex_lines: Vec<&str> = text.lines().filter(|l| l.starts_with("v ")).collect();
    let mesh = read_mesh(&path).unwrap();
    assert_eq!(mesh.vertex_count(), vertex_lines.len());
    for (line, position) in [
        (vertex_lines[0], mesh.positions[0]),
        (
            vertex_lines[vertex_lines.len() - 1],
            mesh.positions[mesh.vertex_count() - 1],
        ),
    ] {
        let numbers: Vec<f64> = line[2..]
            .split_whitespace()
            .map(|t| t.parse().unwrap())
            .collect();
        assert_eq!(position.to_array().to_vec(), numbers[..3]);
    }
}

/// The dragon's first vertex and first face, decoded here independently of the reader.
#[test]
fn binary_ply_first_vertex_and_face_match_the_bytes() {
    let bytes = std::fs::read(model("dragon.ply")).unwrap();
    let header_end = bytes
        .windows(11)
        .position(|w| w == b"end_header\n")
        .unwrap()
        + 11;
    let f32_at = |offset: usize| {
        f64::from(f32::from_le_bytes(
            bytes[offset..offset + 4].try_into().unwrap(),
        ))
    };
    let first_vertex = [0, 4, 8].map(|o| f32_at(header_end + o));
    let faces_start = header_end + 437_645 * 12;
    assert_eq!(bytes[faces_start], 3);
    let first_face = [1, 5, 9].map(|o| {
        u32::from_le_bytes(
            bytes[faces_start + o..faces_start + o + 4]
                .try_into()
                .unwrap(),
        )
    });

    let mesh = read_mesh_bytes(&bytes, MeshFormat::Ply, "dragon.ply").unwrap();
    assert_eq!(mesh.positions[0].to_array(), first_vertex);
    assert_eq!(mesh.triangles[0], first_face);
}
