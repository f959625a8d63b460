//! The writing commands refuse to write over their inputs, under any name.

use std::path::Path;

use super::{scene_with_local_mesh, stderr_line, teapot_path, write_command, write_scene};

/// The same file under another name (hard link, symbolic link, `..` in the path) is refused as
/// an output before any work, and the input is left as it was.
#[cfg(unix)]
#[test]
fn writing_commands_refuse_their_inputs_under_any_name() {
    let dir = tempfile::tempdir().unwrap();
    let (scene, mesh) = scene_with_local_mesh(dir.path());
    let scene_before = std::fs::read(&scene).unwrap();
    let mesh_before = std::fs::read(&mesh).unwrap();
    let hard_link_to_scene = dir.path().join("scene-alias.npy");
    std::fs::hard_link(&scene, &hard_link_to_scene).unwrap();
    let glb_link_to_scene = dir.path().join("scene-alias.glb");
    std::fs::hard_link(&scene, &glb_link_to_scene).unwrap();
    let symlink_to_mesh = dir.path().join("link.obj");
    std::os::unix::fs::symlink(&mesh, &symlink_to_mesh).unwrap();
    std::fs::create_dir(dir.path().join("sub")).unwrap();
    let dotted_mesh = dir.path().join("sub/../teapot.obj");
    let cases: [(&str, &Path, &str); 5] = [
        ("coords", &hard_link_to_scene, "the scene"),
        ("animate", &glb_link_to_scene, "the scene"),
        ("deform", &mesh, "the scene's mesh"),
        ("deform", &symlink_to_mesh, "the scene's mesh"),
        ("deform", &dotted_mesh, "the scene's mesh"),
    ];
    for (command, out, role) in cases {
        let output = write_command(command, &scene, out);
        assert!(!output.status.success(), "{command} {out:?}: {output:?}");
        let line = stderr_line(&output);
        assert!(
            line.contains(role) && line.contains("choose another --out"),
            "{line}"
        );
    }
    assert_eq!(std::fs::read(&scene).unwrap(), scene_before);
    assert_eq!(std::fs::read(&mesh).unwrap(), mesh_before);
    assert!(
        std::fs::symlink_metadata(&symlink_to_mesh)
            .unwrap()
            .is_symlink()
    );
}

/// A glTF's buffer and image files are inputs too.
#[test]
fn writing_commands_refuse_the_files_of_a_gltf_mesh() {
    let dir = tempfile::tempdir().unwrap();
    // One triangle inside the scene's hull, its buffer in a file named like a mesh.
    let corners: [[f32; 3]; 3] = [[0.0, 0.0, 0.0], [4.0, 0.0, 0.0], [0.0, 4.0, 0.0]];
    let mut buffer: Vec<u8> = corners
        .iter()
        .flatten()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    buffer.extend([0u32, 1, 2].iter().flat_map(|i| i.to_le_bytes()));
    std::fs::write(dir.path().join("buffer.ply"), &buffer).unwrap();
    std::fs::write(dir.path().join("wood.png"), b"not read").unwrap();
    let gltf = serde_json::json!({
        "asset": {"version": "2.0"},
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
            {"bufferView": 1, "componentType": 5125, "count": 3, "type": "SCALAR"}
        ],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 36},
            {"buffer": 0, "byteOffset": 36, "byteLength": 12}
        ],
        "buffers": [{"byteLength": 48, "uri": "buffer.ply"}],
        "images": [{"uri": "wood.png"}]
    });
    std::fs::write(dir.path().join("triangle.gltf"), gltf.to_string()).unwrap();
    let scene = write_scene(dir.path(), "paper");
    let text = std::fs::read_to_string(&scene).unwrap().replace(
        &format!("{:?}", teapot_path().display().to_string()),
        "\"triangle.gltf\"",
    );
    std::fs::write(&scene, text).unwrap();

    for (command, name) in [("deform", "buffer.ply"), ("render", "wood.png")] {
        let out = dir.path().join(name);
        let before = std::fs::read(&out).unwrap();
        let output = write_command(command, &scene, &out);
        assert!(!output.status.success(), "{output:?}");
        let line = stderr_line(&output);
        assert!(line.contains("a file of the scene's mesh"), "{line}");
        assert_eq!(std::fs::read(&out).unwrap(), before);
    }
    let output = write_command("deform", &scene, &dir.path().join("deformed.ply"));
    assert!(output.status.success(), "{output:?}");
}
