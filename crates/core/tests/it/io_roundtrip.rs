//! Every writer read back by its reader; colours checked with the format crates themselves.

use std::path::{Path, PathBuf};

use cagefree_core::Mesh;
use cagefree_core::io::{MeshFormat, MeshIoError, read_mesh, write_mesh};
use glam::DVec3;

/// A tetrahedron whose coordinates are not exact in `f32`, plus a fifth vertex no triangle uses
/// (formats that index vertices must keep it). Triangles name vertices first in order 0, 1, 2, 3,
/// so STL's first-occurrence welding gives back the same numbering.
fn tetrahedron() -> Mesh {
    Mesh {
        positions: vec![
            DVec3::new(0.1, 0.2, 0.3),
            DVec3::new(1.5, -0.25, 1e-7),
            DVec3::new(-0.7, 1.1, 0.45),
            DVec3::new(0.3, 0.3, -1.9),
            DVec3::new(10.0, 10.0, 10.0),
        ],
        triangles: vec![[0, 1, 2], [0, 3, 1], [1, 3, 2], [2, 3, 0]],
    }
}

fn teapot() -> Mesh {
    read_mesh(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/teapot.obj"))
        .expect("the embedded teapot reads")
}

fn colors(mesh: &Mesh) -> Vec<[u8; 3]> {
    (0..mesh.vertex_count())
        .map(|i| {
            [
                (i * 37 % 256) as u8,
                (i * 11 % 256) as u8,
                255 - (i % 256) as u8,
            ]
        })
        .collect()
}

fn written(folder: &Path, name: &str, mesh: &Mesh, colors: Option<&[[u8; 3]]>) -> PathBuf {
    let path = folder.join(name);
    write_mesh(&path, mesh, colors).unwrap_or_else(|error| panic!("{error}"));
    path
}

fn in_f32(mesh: &Mesh) -> Vec<DVec3> {
    mesh.positions
        .iter()
        .map(|p| p.as_vec3().as_dvec3())
        .collect()
}

#[test]
fn obj_and_ply_round_trip_exactly() {
    let folder = tempfile::tempdir().unwrap();
    for mesh in [tetrahedron(), teapot()] {
        for name in ["mesh.obj", "mesh.ply"] {
            let back = read_mesh(&written(folder.path(), name, &mesh, None)).unwrap();
            assert_eq!(back, mesh, "{name}");
        }
    }
}

#[test]
fn glb_round_trips_in_f32() {
    let folder = tempfile::tempdir().unwrap();
    for mesh in [tetrahedron(), teapot()] {
        let back = read_mesh(&written(folder.path(), "mesh.glb", &mesh, None)).unwrap();
        assert_eq!(back.positions, in_f32(&mesh));
        assert_eq!(back.triangles, mesh.triangles);
    }
}

#[test]
fn stl_round_trips_welded_in_f32() {
    let folder = tempfile::tempdir().unwrap();
    let mesh = tetrahedron();
    let back = read_mesh(&written(folder.path(), "mesh.stl", &mesh, None)).unwrap();
    // The unused fifth vertex has no triangle to carry it.
    assert_eq!(back.positions, in_f32(&mesh)[..4]);
    assert_eq!(back.triangles, mesh.triangles);

    let teapot = teapot();
    let back = read_mesh(&written(folder.path(), "teapot.stl", &teapot, None)).unwrap();
    assert_eq!(back.vertex_count(), teapot.vertex_count());
    let teapot_f32 = in_f32(&teapot);
    for (original, welded) in teapot.triangles.iter().zip(&back.triangles) {
        assert_eq!(
            original.map(|i| teapot_f32[i as usize]),
            welded.map(|i| back.positions[i as usize])
        );
    }
}

#[test]
fn stl_normals_are_the_unit_face_normals() {
    let folder = tempfile::tempdir().unwrap();
    let mesh = tetrahedron();
    let path = written(folder.path(), "mesh.stl", &mesh, None);
    let stl = stl_io::read_stl(&mut std::fs::File::open(path).unwrap()).unwrap();
    for (face, corners) in stl.faces.iter().zip(&mesh.triangles) {
        let [a, b, c] = corners.map(|i| mesh.positions[i as usize]);
        let expected = (b - a).cross(c - a).normalize().as_vec3();
        let normal = glam::Vec3::from_array(face.normal.0);
        assert!(
            (normal - expected).length() < 1e-6,
            "{normal} vs {expected}"
        );
    }
}

#[test]
fn ply_keeps_vertex_colors() {
    use ply_rs_bw::ply::Property;

    let folder = tempfile::tempdir().unwrap();
    let mesh = teapot();
    let colors = colors(&mesh);
    let path = written(folder.path(), "heat.ply", &mesh, Some(&colors));
    assert_eq!(read_mesh(&path).unwrap(), mesh);

    let ply = ply_rs_bw::parser::Parser::<ply_rs_bw::ply::DefaultElement>::new()
        .read_ply(&mut std::fs::File::open(&path).unwrap())
        .unwrap();
    let vertices = &ply.payload["vertex"];
    assert_eq!(vertices.len(), colors.len());
    for (vertex, color) in vertices.iter().zip(&colors) {
        let channel = |name: &str| match vertex[name] {
            Property::UChar(value) => value,
            ref other => panic!("{name} is {other:?}"),
        };
        assert_eq!([channel("red"), channel("green"), channel("blue")], *color);
    }
}

#[test]
fn glb_keeps_vertex_colors_as_linear_color_0() {
    let folder = tempfile::tempdir().unwrap();
    let mesh = tetrahedron();
    let colors = [
        [0, 0, 0],
        [255, 255, 255],
        [188, 188, 188],
        [10, 128, 250],
        [1, 2, 3],
    ];
    let path = written(folder.path(), "heat.glb", &mesh, Some(&colors));

    let gltf = gltf::Gltf::open(&path).unwrap();
    let primitive = gltf.meshes().next().unwrap().primitives().next().unwrap();
    let accessor = primitive.get(&gltf::Semantic::Colors(0)).unwrap();
    assert_eq!(accessor.count(), colors.len());
    let view = accessor.view().unwrap();
    let blob = gltf.blob.as_ref().unwrap();
    let bytes = &blob[view.offset() + accessor.offset()..][..view.length()];
    let linear: Vec<f32> = bytes
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes(b.try_into().unwrap()))
        .collect();
    assert_eq!(linear[..3], [0.0, 0.0, 0.0]);
    assert_eq!(linear[3..6], [1.0, 1.0, 1.0]);
    // sRGB 188 is linear 0.5 (to two decimals), not 188/255 = 0.74.
    assert!((linear[6] - 0.5).abs() < 0.005, "{}", linear[6]);
}

#[test]
fn extension_is_case_insensitive() {
    let folder = tempfile::tempdir().unwrap();
    let mesh = tetrahedron();
    for name in ["MESH.PLY", "Mesh.Obj", "mesh.GLB", "mesh.Stl"] {
        let path = written(folder.path(), name, &mesh, None);
        assert_eq!(
            read_mesh(&path).unwrap().triangles,
            mesh.triangles,
            "{name}"
        );
    }
    assert_eq!(
        MeshFormat::from_path(Path::new("a/b.GlTf")).unwrap(),
        MeshFormat::Gltf
    );
}

#[test]
fn writes_leave_only_the_target_file() {
    let folder = tempfile::tempdir().unwrap();
    let mesh = tetrahedron();
    for format in MeshFormat::ALL {
        let path = folder.path().join(format!("mesh.{}", format.extension()));
        std::fs::write(&path, b"old contents").unwrap();
        write_mesh(&path, &mesh, None).unwrap();
        assert_ne!(std::fs::read(&path).unwrap(), b"old contents");
    }
    let mut names: Vec<String> = std::fs::read_dir(folder.path())
        .unwrap()
        .map(|entry| entry.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "mesh.glb",
            "mesh.gltf",
            "mesh.obj",
            "mesh.off",
            "mesh.ply",
            "mesh.stl"
        ]
    );
}

#[test]
fn failed_writes_leave_no_file() {
    let folder = tempfile::tempdir().unwrap();
    let mut broken = tetrahedron();
    broken.triangles.push([0, 1, 7]);
    let path = folder.path().join("broken.ply");
    let error = write_mesh(&path, &broken, None).unwrap_err();
    assert!(
        matches!(error, MeshIoError::IndexOutOfRange { index: 7, .. }),
        "{error}"
    );

    let missing_folder = folder.path().join("no/such/folder/mesh.obj");
    let error = write_mesh(&missing_folder, &tetrahedron(), None).unwrap_err();
    assert!(matches!(error, MeshIoError::Write { .. }), "{error}");
    assert!(std::fs::read_dir(folder.path()).unwrap().next().is_none());
}

#[test]
fn colors_need_a_format_that_holds_them_and_one_per_vertex() {
    let folder = tempfile::tempdir().unwrap();
    let mesh = tetrahedron();
    let colors = colors(&mesh);
    for name in ["mesh.obj", "mesh.stl", "mesh.off"] {
        let error = write_mesh(&folder.path().join(name), &mesh, Some(&colors)).unwrap_err();
        assert!(
            matches!(error, MeshIoError::ColorsUnsupported { .. }),
            "{error}"
        );
        assert!(error.to_string().contains(".ply, .gltf or .glb"), "{error}");
    }
    let error = write_mesh(&folder.path().join("mesh.ply"), &mesh, Some(&colors[1..])).unwrap_err();
    assert!(
        matches!(
            error,
            MeshIoError::ColorCountMismatch {
                colors: 4,
                vertices: 5,
                ..
            }
        ),
        "{error}"
    );
}

/// Every format read is written too, so `deform` takes any extension that a scene's mesh may
/// have, and the unknown-extension message lists exactly those.
#[test]
fn gltf_and_off_are_written_and_read_back() {
    let folder = tempfile::tempdir().unwrap();
    let mesh = tetrahedron();
    let off = read_mesh(&written(folder.path(), "mesh.off", &mesh, None)).unwrap();
    assert_eq!(off, mesh);
    let gltf = read_mesh(&written(folder.path(), "mesh.gltf", &mesh, None)).unwrap();
    assert_eq!(gltf.positions, in_f32(&mesh));
    assert_eq!(gltf.triangles, mesh.triangles);
    let text = std::fs::read_to_string(folder.path().join("mesh.gltf")).unwrap();
    assert!(
        text.contains("data:application/octet-stream;base64,"),
        "{text}"
    );

    let error = write_mesh(&folder.path().join("mesh.xyz"), &tetrahedron(), None).unwrap_err();
    assert!(
        matches!(error, MeshIoError::UnknownExtension { .. }),
        "{error}"
    );
    assert!(
        error
            .to_string()
            .contains("use one of .obj, .ply, .gltf, .glb, .stl or .off"),
        "{error}"
    );
}
