//! Files that are not what their name says, or hold more than their header declares: each is
//! refused with one line naming the file, the place and the fix, or read without reading on.

use std::path::{Path, PathBuf};

use cagefree_core::Mesh;
use cagefree_core::io::{MeshFormat, MeshIoError, Place, read_mesh, read_mesh_bytes, write_mesh};
use glam::DVec3;

fn read_error(bytes: &[u8], format: MeshFormat) -> MeshIoError {
    let error = read_mesh_bytes(bytes, format, "input-name").expect_err("the input is invalid");
    let message = error.to_string();
    assert!(message.contains("input-name"), "{message}");
    assert_eq!(message.lines().count(), 1, "{message}");
    assert!(!message.contains("ParseError"), "{message}");
    error
}

const ASCII_PLY_HEADER: &str = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n\
property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n\
end_header\n";

fn binary_ply(positions: &[[f32; 3]]) -> Vec<u8> {
    let mut ply = format!(
        "ply\nformat binary_little_endian 1.0\nelement vertex {}\nproperty float x\n\
property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n\
end_header\n",
        positions.len()
    )
    .into_bytes();
    ply.extend(positions.iter().flatten().flat_map(|v| v.to_le_bytes()));
    ply.push(3);
    ply.extend([0i32, 1, 2].iter().flat_map(|i| i.to_le_bytes()));
    ply
}

const TRIANGLE: [[f32; 3]; 3] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];

#[test]
fn ply_header_errors_name_the_line_and_what_it_should_say() {
    // Cut in the middle of a header line.
    let cut = &ASCII_PLY_HEADER[..ASCII_PLY_HEADER.find("property float y").unwrap() + 4];
    let error = read_error(cut.as_bytes(), MeshFormat::Ply);
    assert!(matches!(error, MeshIoError::Truncated { .. }), "{error}");
    assert!(error.to_string().contains("line 5"), "{error}");

    let negative = ASCII_PLY_HEADER.replace("element face 1", "element face -1");
    let error = read_error(negative.as_bytes(), MeshFormat::Ply);
    let message = error.to_string();
    assert!(matches!(error, MeshIoError::Malformed { .. }), "{message}");
    assert!(
        message.contains("header line 7")
            && message.contains("element face -1")
            && message.contains("`element <name> <count>`, with a count of 0 or more")
            && message.contains("repair it or export it again"),
        "{message}"
    );

    let typo = ASCII_PLY_HEADER.replace("property float y", "property flaot y");
    let message = read_error(typo.as_bytes(), MeshFormat::Ply).to_string();
    assert!(
        message.contains("header line 5") && message.contains("property <type> <name>"),
        "{message}"
    );
    let orphan = "ply\nformat ascii 1.0\nproperty float x\nend_header\n";
    let message = read_error(orphan.as_bytes(), MeshFormat::Ply).to_string();
    assert!(
        message.contains("header line 3") && message.contains("an `element` line before"),
        "{message}"
    );
    let message = read_error(b"PLY\nformat ascii 1.0\n", MeshFormat::Ply).to_string();
    assert!(message.contains("header line 1"), "{message}");
}

#[test]
fn ply_ascii_body_errors_name_the_line_and_nan_is_a_non_finite_vertex() {
    let body = |vertices: &str| format!("{ASCII_PLY_HEADER}{vertices}3 0 1 2\n");
    let nan = body("0 0 0\n1 nan 0\n0 1 0\n");
    assert!(matches!(
        read_error(nan.as_bytes(), MeshFormat::Ply),
        MeshIoError::NonFiniteCoordinate { vertex: 1, .. }
    ));
    let word = body("0 0 0\n1 one 0\n0 1 0\n");
    let message = read_error(word.as_bytes(), MeshFormat::Ply).to_string();
    assert!(
        message.contains("line 11")
            && message.contains("expected a number for the property `y` of vertex 1")
            && message.contains("\"one\""),
        "{message}"
    );
    let short = body("0 0 0\n1 0\n0 1 0\n");
    let message = read_error(short.as_bytes(), MeshFormat::Ply).to_string();
    assert!(
        message.contains("line 11") && message.contains("found the end of the line"),
        "{message}"
    );
    // Windows line ends read the same.
    let crlf = body("0 0 0\n1 0 0\n0 1 0\n").replace('\n', "\r\n");
    let mesh = read_mesh_bytes(crlf.as_bytes(), MeshFormat::Ply, "crlf.ply").unwrap();
    assert_eq!(mesh.triangles, [[0, 1, 2]]);
}

#[test]
fn ply_face_index_errors_name_the_face() {
    let ply = format!("{ASCII_PLY_HEADER}0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n");
    let error = read_error(ply.as_bytes(), MeshFormat::Ply);
    assert!(
        matches!(
            error,
            MeshIoError::IndexOutOfRange {
                place: Place::Face(0),
                index: 3,
                vertex_count: 3,
                first_index: 0,
                ..
            }
        ),
        "{error}"
    );
}

#[test]
fn obj_with_cr_crlf_or_lf_line_ends_reads_the_same() {
    let lf = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3 4\n";
    let expected = read_mesh_bytes(lf.as_bytes(), MeshFormat::Obj, "lf.obj").unwrap();
    assert_eq!(expected.positions.len(), 4);
    assert_eq!(expected.triangles, [[0, 1, 2], [0, 2, 3]]);
    for ending in ["\r\n", "\r"] {
        let text = lf.replace('\n', ending);
        let mesh = read_mesh_bytes(text.as_bytes(), MeshFormat::Obj, "other.obj").unwrap();
        assert_eq!(mesh, expected, "{ending:?}");
    }
    // Line numbers count a CRLF as one line end.
    let bad = "v 0 0 0\r\nv 1 0 0\r\nv x 1 0\r\n";
    let message = read_error(bad.as_bytes(), MeshFormat::Obj).to_string();
    assert!(message.contains("line 3"), "{message}");
}

#[test]
fn obj_index_errors_name_the_line_and_the_index_as_written() {
    let obj = "# a quad and a bad triangle\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n\
f 1 2 3\nf 1 3 99\nf 1 2 100\n";
    let error = read_error(obj.as_bytes(), MeshFormat::Obj);
    assert!(
        matches!(
            error,
            MeshIoError::IndexOutOfRange {
                place: Place::Line(8),
                index: 99,
                vertex_count: 4,
                first_index: 1,
                ..
            }
        ),
        "{error}"
    );
    let message = error.to_string();
    assert!(
        message.contains("line 8: vertex index 99") && message.contains("numbered from 1"),
        "{message}"
    );
    // A face may name a vertex defined further down.
    let forward = "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n";
    let mesh = read_mesh_bytes(forward.as_bytes(), MeshFormat::Obj, "forward.obj").unwrap();
    assert_eq!(mesh.triangles, [[0, 1, 2]]);
    let forward_bad = "f 1 2 5\nf 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";
    assert!(matches!(
        read_error(forward_bad.as_bytes(), MeshFormat::Obj),
        MeshIoError::IndexOutOfRange {
            place: Place::Line(1),
            index: 5,
            ..
        }
    ));
}

#[test]
fn off_index_errors_name_the_line() {
    let off = b"OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 5\n";
    assert!(matches!(
        read_error(off, MeshFormat::Off),
        MeshIoError::IndexOutOfRange {
            place: Place::Line(7),
            index: 5,
            first_index: 0,
            ..
        }
    ));
}

#[test]
fn a_nul_byte_in_a_text_format_is_refused_at_its_line() {
    let obj = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n\0\0\0\0";
    let message = read_error(obj, MeshFormat::Obj).to_string();
    assert!(
        message.contains("line 5") && message.contains("binary data"),
        "{message}"
    );
}

/// A small mesh followed by a terabyte of sparse zeros (what a crash can leave, or a hostile
/// file): reading must stop where the format says the data ends, without reading on.
#[test]
fn data_after_the_declared_mesh_is_not_read() {
    let folder = tempfile::tempdir().unwrap();
    let padded = |name: &str, bytes: &[u8]| -> PathBuf {
        let path = folder.path().join(name);
        std::fs::write(&path, bytes).unwrap();
        let file = std::fs::OpenOptions::new().write(true).open(&path).unwrap();
        file.set_len(1 << 40)
            .expect("the file system takes sparse files");
        path
    };
    let triangle = Mesh {
        positions: TRIANGLE
            .iter()
            .map(|p| glam::Vec3::from_array(*p).as_dvec3())
            .collect(),
        triangles: vec![[0, 1, 2]],
    };
    let mut stl = vec![0u8; 80];
    stl.extend(1u32.to_le_bytes());
    stl.extend([0u8; 12]);
    stl.extend(TRIANGLE.iter().flatten().flat_map(|v| v.to_le_bytes()));
    stl.extend([0u8; 2]);
    let off = b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    let written = tempfile::tempdir().unwrap();
    let glb = written.path().join("t.glb");
    write_mesh(&glb, &triangle, None).unwrap();
    let gltf = written.path().join("t.gltf");
    write_mesh(&gltf, &triangle, None).unwrap();
    for (name, bytes) in [
        ("binary.ply", binary_ply(&TRIANGLE)),
        ("binary.stl", stl),
        ("ascii.off", off.to_vec()),
        ("mesh.glb", std::fs::read(&glb).unwrap()),
        ("mesh.gltf", std::fs::read(&gltf).unwrap()),
    ] {
        let mesh = read_mesh(&padded(name, &bytes)).unwrap_or_else(|error| panic!("{error}"));
        assert_eq!(mesh, triangle, "{name}");
    }
    // Text formats without a count read to the end, so the zeros are refused where they start.
    let obj = padded("text.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    let error = read_mesh(&obj).unwrap_err();
    assert!(error.to_string().contains("line 5"), "{error}");
}

#[cfg(unix)]
#[test]
fn files_that_are_not_regular_files_are_refused() {
    let folder = tempfile::tempdir().unwrap();
    let directory = folder.path().join("folder.ply");
    std::fs::create_dir(&directory).unwrap();
    let fifo = folder.path().join("pipe.obj");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap();
    assert!(made.success());
    let zero = folder.path().join("zero.ply");
    std::os::unix::fs::symlink("/dev/zero", &zero).unwrap();
    for (path, kind) in [
        (&directory, "a directory"),
        (&fifo, "a FIFO"),
        (&zero, "a device"),
    ] {
        let error = read_mesh(path).unwrap_err();
        let message = error.to_string();
        assert!(matches!(error, MeshIoError::NotAFile { .. }), "{message}");
        assert!(
            message.contains(kind) && message.contains(&path.display().to_string()),
            "{message}"
        );
    }
}

#[test]
fn poses_beyond_f32_are_refused_by_the_formats_that_store_f32() {
    let folder = tempfile::tempdir().unwrap();
    let mesh = Mesh {
        positions: vec![DVec3::ZERO, DVec3::X, DVec3::new(0.0, 4e38, 0.0), DVec3::Z],
        triangles: vec![[0, 1, 2], [0, 2, 3]],
    };
    for format in MeshFormat::ALL {
        let path = folder.path().join(format!("pose.{}", format.extension()));
        let written = write_mesh(&path, &mesh, None);
        if !format.stores_f32() {
            written.unwrap_or_else(|error| panic!("{error}"));
            assert_eq!(read_mesh(&path).unwrap().positions, mesh.positions);
            continue;
        }
        let error = written.unwrap_err();
        let message = error.to_string();
        assert!(
            matches!(error, MeshIoError::OutsideF32Range { vertex: 2, .. }),
            "{message}"
        );
        assert!(
            message.contains("vertex 2") && message.contains("4e38") && message.contains(".ply"),
            "{message}"
        );
        assert!(!path.exists(), "{}", path.display());
    }
    // The largest f32 itself is fine.
    let mut largest = mesh;
    largest.positions[2].y = f64::from(f32::MAX);
    write_mesh(&folder.path().join("largest.stl"), &largest, None).unwrap();
    assert!(Path::new(&folder.path().join("largest.stl")).exists());
}
