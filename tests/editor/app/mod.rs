//! The editor: the real app driven through egui_kittest like a user ([`editing`], [`posing`],
//! [`snapshots`]), and its `Editor` model driven through its API ([`random_actions`],
//! [`document_edits`]).

mod document_edits;
mod editing;
mod input;
mod posing;
mod random_actions;
mod snapshots;

use cagefree_core::Mesh;
use cagefree_core::io::write_mesh;
use cagefree_core::posing::{BuildOptions, PosedMesh};
use cagefree_editor::app::{AppOptions, Document, EditorApp};
use egui::vec2;
use egui_kittest::wgpu::WgpuTestRenderer;
use egui_kittest::{Harness, LazyRenderer};
use glam::DVec3;
use std::path::PathBuf;

use crate::gpu;

/// The editor on the embedded teapot in a 1100 x 760 window. It draws nothing unless a test
/// renders (then on the shared device), so its viewport has no 3D renderer: the tests read
/// the editor's state.
pub fn harness() -> Harness<'static, EditorApp> {
    Harness::builder()
        .with_size(vec2(1100.0, 760.0))
        .renderer(LazyRenderer::new(|| {
            WgpuTestRenderer::from_setup(gpu::wgpu_setup())
        }))
        .build_eframe(|cc| EditorApp::new(cc, None, AppOptions::for_tests()).unwrap())
}

/// Eq. 2 from scratch for the document, to compare with what the editor shows.
pub fn eq2(document: &Document) -> Vec<DVec3> {
    PosedMesh::for_scene(&document.scene, &BuildOptions::default())
        .unwrap()
        .deformed_vertices(&document.deformed_points(), document.handles)
        .unwrap()
}

pub fn assert_shape_is_eq2(app: &EditorApp) {
    let expected = eq2(app.editor().document());
    let shown = app.editor().solver().shape().positions_in_file_order();
    assert_eq!(shown.len(), expected.len());
    for (shown, expected) in shown.iter().zip(&expected) {
        assert!(
            shown.as_dvec3().distance(*expected) < 1e-5,
            "{shown} vs {expected}"
        );
    }
}

/// A small closed mesh (an octahedron) to open alongside the teapot.
pub fn octahedron() -> Mesh {
    let positions = vec![
        DVec3::X,
        DVec3::NEG_X,
        DVec3::Y,
        DVec3::NEG_Y,
        DVec3::Z,
        DVec3::NEG_Z,
    ];
    let triangles = vec![
        [0, 2, 4],
        [2, 1, 4],
        [1, 3, 4],
        [3, 0, 4],
        [2, 0, 5],
        [1, 2, 5],
        [3, 1, 5],
        [0, 3, 5],
    ];
    Mesh {
        positions,
        triangles,
    }
}

/// The octahedron written as `octahedron.obj` into a fresh temporary folder (removed when the
/// returned guard drops); returns the folder and the file.
pub fn octahedron_file() -> (tempfile::TempDir, PathBuf) {
    let folder = tempfile::tempdir().unwrap();
    let path = folder.path().join("octahedron.obj");
    write_mesh(&path, &octahedron(), None).unwrap();
    (folder, path)
}
