//! `cagefree deform`: every mesh format it lists, with the file's vertices, in range.

use super::{stderr_line, teapot_path, write_command, write_scene};

#[test]
fn deform_writes_every_format_with_the_files_vertex_count() {
    let dir = tempfile::tempdir().unwrap();
    for handles in ["paper", "interpolating"] {
        let scene = write_scene(dir.path(), handles);
        for ext in ["obj", "ply", "glb", "stl"] {
            let out = dir.path().join(format!("deformed-{handles}.{ext}"));
            let output = write_command("deform", &scene, &out);
            assert!(output.status.success(), "{output:?}");
            let mesh = cagefree_core::io::read_mesh(&out).unwrap();
            assert_eq!(mesh.triangles.len(), 992);
            if ext != "stl" {
                assert_eq!(mesh.positions.len(), 529);
            }
        }
    }
    let rest = cagefree_core::io::read_mesh(&teapot_path()).unwrap();
    let paper = cagefree_core::io::read_mesh(&dir.path().join("deformed-paper.obj")).unwrap();
    let moved = rest
        .positions
        .iter()
        .zip(&paper.positions)
        .filter(|(a, b)| a.distance(**b) > 1e-3)
        .count();
    assert!(
        moved > 100,
        "dragging an interior point moved only {moved} vertices"
    );
}

#[test]
fn deform_writes_every_format_it_lists_and_lists_every_format_it_writes() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(dir.path(), "paper");
    let output = write_command("deform", &scene, &dir.path().join("out.xyz"));
    let line = stderr_line(&output);
    let listed = line
        .split("use one of ")
        .nth(1)
        .unwrap_or_else(|| panic!("{line}"));
    let extensions: Vec<&str> = listed
        .split([',', ' '])
        .filter(|word| word.starts_with('.'))
        .collect();
    assert_eq!(
        extensions,
        [".obj", ".ply", ".gltf", ".glb", ".stl", ".off"]
    );
    for extension in extensions {
        let out = dir.path().join(format!("deformed{extension}"));
        let output = write_command("deform", &scene, &out);
        assert!(output.status.success(), "{extension}: {output:?}");
        assert_eq!(
            cagefree_core::io::read_mesh(&out).unwrap().triangles.len(),
            992
        );
    }
}

#[test]
fn deform_refuses_a_pose_beyond_f32_where_the_format_stores_f32() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(dir.path(), "paper");
    let text = std::fs::read_to_string(&scene)
        .unwrap()
        .replace("\"deformed\": [0, 5, 0]", "\"deformed\": [0, 1e100, 0]");
    std::fs::write(&scene, text).unwrap();
    for extension in ["glb", "gltf", "stl"] {
        let out = dir.path().join(format!("huge.{extension}"));
        std::fs::write(&out, "old").unwrap();
        let output = write_command("deform", &scene, &out);
        assert!(!output.status.success(), "{output:?}");
        let line = stderr_line(&output);
        assert!(
            line.contains("vertex") && line.contains("outside the range of the 32-bit floats"),
            "{line}"
        );
        assert_eq!(std::fs::read_to_string(&out).unwrap(), "old");
    }
    let output = write_command("deform", &scene, &dir.path().join("huge.ply"));
    assert!(output.status.success(), "{output:?}");
}
