//! Every WGSL file in shaders/ must parse and validate with naga (the compiler inside wgpu), so a
//! broken shader fails the tests on machines without a GPU too.

// Helpers outside #[test] functions unwrap too; a panic is how a test reports.
#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};

fn shader_files() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shaders");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("cannot list {}: {e}", dir.display()))
        .map(|entry| entry.unwrap().path())
        .filter(|path| path.extension().is_some_and(|ext| ext == "wgsl"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_wgsl_file_parses_and_validates() {
    let files = shader_files();
    assert!(
        files.len() >= 2,
        "expected the scene and composite shaders, found {files:?}"
    );
    let mut failures = Vec::new();
    for path in &files {
        let source = std::fs::read_to_string(path).unwrap();
        let name = path.display().to_string();
        let module = match naga::front::wgsl::parse_str(&source) {
            Ok(module) => module,
            Err(error) => {
                failures.push(error.emit_to_string_with_path(&source, &name));
                continue;
            }
        };
        let mut validator = naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::default(),
        );
        if let Err(error) = validator.validate(&module) {
            failures.push(error.emit_to_string_with_path(&source, &name));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn entry_points_used_by_the_renderer_exist() {
    let scene = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shaders/scene.wgsl"),
    )
    .unwrap();
    let module = naga::front::wgsl::parse_str(&scene).unwrap();
    let names: Vec<&str> = module
        .entry_points
        .iter()
        .map(|e| e.name.as_str())
        .collect();
    for expected in [
        "vs_background",
        "fs_background",
        "vs_mesh",
        "fs_mesh",
        "vs_wire",
        "fs_wire",
        "vs_hull",
        "fs_hull",
        "vs_edge",
        "fs_edge_visible",
        "fs_edge_occluded",
        "vs_marker",
        "fs_marker_visible",
        "fs_marker_occluded",
    ] {
        assert!(
            names.contains(&expected),
            "{expected} missing from {names:?}"
        );
    }
}
