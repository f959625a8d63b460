//! Bad input gives a typed error that names the file and the fix, never a panic.

use std::path::{Path, PathBuf};

use cagefree_core::io::{MeshFormat, MeshIoError, Place, read_mesh, read_mesh_bytes};

fn read_error(bytes: &[u8], format: MeshFormat) -> MeshIoError {
    let error = read_mesh_bytes(bytes, format, "input-name").expect_err("the input is invalid");
    assert!(error.to_string().contains("input-name"), "{error}");
    error
}

/// The Stanford bunny of tests/data (binary PLY, a 263-byte header).
fn bunny() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/bunny.ply")
}

#[test]
fn truncated_binary_ply() {
    let bytes = std::fs::read(bunny()).unwrap();
    let header_end = bytes
        .windows(11)
        .position(|w| w == b"end_header\n")
        .unwrap()
        + 11;
    // The last face, the faces, and the vertices cut short.
    for length in [bytes.len() - 1, bytes.len() / 2, header_end + 37] {
        let error = read_error(&bytes[..length], MeshFormat::Ply);
        assert!(matches!(error, MeshIoError::Truncated { .. }), "{error}");
        assert!(error.to_string().contains("complete copy"), "{error}");
    }
    // Cut inside the header.
    let error = read_error(&bytes[..100], MeshFormat::Ply);
    assert!(matches!(error, MeshIoError::Truncated { .. }), "{error}");
}

#[test]
fn ply_header_claiming_10_to_the_12_faces_fails_at_once() {
    let ply = b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n\
property float y\nproperty float z\nelement face 1000000000000\nproperty list uchar int vertex_indices\n\
end_header\n";
    let mut bytes = ply.to_vec();
    bytes.extend([0u8; 36]);
    let error = read_error(&bytes, MeshFormat::Ply);
    assert!(matches!(error, MeshIoError::Truncated { .. }), "{error}");

    let empty_elements =
        b"ply\nformat binary_little_endian 1.0\nelement nothing 1000000000000\nend_header\n";
    let error = read_error(empty_elements, MeshFormat::Ply);
    assert!(matches!(error, MeshIoError::Truncated { .. }), "{error}");
}

#[test]
fn truncated_stl_glb_off() {
    let mut stl = vec![0u8; 80];
    stl.extend(2u32.to_le_bytes());
    stl.extend([0u8; 60]);
    assert!(matches!(
        read_error(&stl, MeshFormat::Stl),
        MeshIoError::Truncated { .. }
    ));
    assert!(matches!(
        read_error(&stl[..40], MeshFormat::Stl),
        MeshIoError::Truncated { .. }
    ));
    let ascii = b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n";
    assert!(matches!(
        read_error(ascii, MeshFormat::Stl),
        MeshIoError::Truncated { .. }
    ));

    let glb = b"glTF\x02\0\0\0\xff\0\0\0\x10\0\0\0JSON{}";
    assert!(matches!(
        read_error(glb, MeshFormat::Glb),
        MeshIoError::Truncated { .. }
    ));
    assert!(matches!(
        read_error(&glb[..10], MeshFormat::Glb),
        MeshIoError::Truncated { .. }
    ));

    let off = b"OFF\n4 1 0\n0 0 0\n1 0 0\n";
    assert!(matches!(
        read_error(off, MeshFormat::Off),
        MeshIoError::Truncated { .. }
    ));
}

#[test]
fn bad_indices() {
    let obj = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n";
    assert!(matches!(
        read_error(obj, MeshFormat::Obj),
        MeshIoError::IndexOutOfRange {
            place: Place::Line(4),
            index: 4,
            vertex_count: 3,
            first_index: 1,
            ..
        }
    ));
    let zero = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n";
    assert!(
        read_error(zero, MeshFormat::Obj)
            .to_string()
            .contains("count from 1")
    );
    let before_first = b"v 0 0 0\nf -1 -2 -3\n";
    assert!(matches!(
        read_error(before_first, MeshFormat::Obj),
        MeshIoError::Malformed { .. }
    ));

    let ply = b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n\
0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 3\n";
    assert!(matches!(
        read_error(ply, MeshFormat::Ply),
        MeshIoError::IndexOutOfRange {
            place: Place::Face(1),
            index: 3,
            ..
        }
    ));
    let negative = String::from_utf8_lossy(ply).replace("3 0 1 3", "3 0 -1 2");
    assert!(
        read_error(negative.as_bytes(), MeshFormat::Ply)
            .to_string()
            .contains("-1")
    );

    let off = b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n";
    assert!(matches!(
        read_error(off, MeshFormat::Off),
        MeshIoError::IndexOutOfRange { index: 5, .. }
    ));
}

#[test]
fn non_finite_coordinates() {
    let obj = b"v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n";
    assert!(matches!(
        read_error(obj, MeshFormat::Obj),
        MeshIoError::NonFiniteCoordinate { vertex: 1, .. }
    ));
    let off = b"OFF\n3 1 0\n0 0 0\n1 0 inf\n0 1 0\n3 0 1 2\n";
    assert!(matches!(
        read_error(off, MeshFormat::Off),
        MeshIoError::NonFiniteCoordinate { vertex: 1, .. }
    ));

    let mut ply = b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n\
property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n\
end_header\n"
        .to_vec();
    for value in [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, f32::NAN, 0.0] {
        ply.extend(f32::to_le_bytes(value));
    }
    ply.push(3);
    for corner in [0i32, 1, 2] {
        ply.extend(corner.to_le_bytes());
    }
    let error = read_error(&ply, MeshFormat::Ply);
    assert!(
        matches!(error, MeshIoError::NonFiniteCoordinate { vertex: 2, .. }),
        "{error}"
    );
    assert!(error.to_string().contains("repair that vertex"), "{error}");
}

#[test]
fn empty_meshes() {
    assert!(matches!(
        read_error(b"", MeshFormat::Obj),
        MeshIoError::NoVertices { .. }
    ));
    let points = b"v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    assert!(matches!(
        read_error(points, MeshFormat::Obj),
        MeshIoError::NoTriangles { .. }
    ));
    let point_cloud =
        b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n\
property float z\nend_header\n0 0 0\n";
    assert!(matches!(
        read_error(point_cloud, MeshFormat::Ply),
        MeshIoError::NoTriangles { .. }
    ));
    assert!(matches!(
        read_error(b"OFF\n0 0 0\n", MeshFormat::Off),
        MeshIoError::NoVertices { .. }
    ));
    assert!(matches!(
        read_error(b"solid e\nendsolid e\n", MeshFormat::Stl),
        MeshIoError::NoVertices { .. }
    ));
    let mut empty_binary_stl = vec![0u8; 80];
    empty_binary_stl.extend(0u32.to_le_bytes());
    assert!(matches!(
        read_error(&empty_binary_stl, MeshFormat::Stl),
        MeshIoError::NoVertices { .. }
    ));
    let no_meshes = br#"{"asset":{"version":"2.0"},"scenes":[{"nodes":[]}]}"#;
    assert!(matches!(
        read_error(no_meshes, MeshFormat::Gltf),
        MeshIoError::NoVertices { .. }
    ));
}

#[test]
fn unknown_or_missing_extension() {
    for name in ["mesh.xyz", "mesh", "mesh.ply.gz"] {
        let error = read_mesh(Path::new(name)).unwrap_err();
        assert!(
            matches!(error, MeshIoError::UnknownExtension { .. }),
            "{error}"
        );
        assert!(error.to_string().contains(".obj, .ply"), "{error}");
    }
}

#[test]
fn missing_file() {
    let error = read_mesh(Path::new("/no/such/mesh.ply")).unwrap_err();
    assert!(matches!(error, MeshIoError::Read { .. }), "{error}");
    assert!(error.to_string().contains("/no/such/mesh.ply"), "{error}");
}

#[test]
fn malformed_text() {
    let cases: [(&[u8], MeshFormat); 8] = [
        (b"v 0 0\nf 1 1 1\n", MeshFormat::Obj),
        (b"v 0 0 0\nf 1 x 1\n", MeshFormat::Obj),
        (b"v 0 0 0\nv 0 0 0\nf 1 2\n", MeshFormat::Obj),
        (
            b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n",
            MeshFormat::Ply,
        ),
        (b"not a ply", MeshFormat::Ply),
        (b"OFF\n1 1\n0 0\n", MeshFormat::Off),
        (b"PLY\n", MeshFormat::Off),
        (b"{not json", MeshFormat::Gltf),
    ];
    for (bytes, format) in cases {
        let error = read_error(bytes, format);
        assert!(matches!(error, MeshIoError::Malformed { .. }), "{error}");
    }
    let binary_off = read_error(b"OFF BINARY\n", MeshFormat::Off);
    assert!(
        matches!(binary_off, MeshIoError::Unsupported { .. }),
        "{binary_off}"
    );
}
