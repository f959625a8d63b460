//! Golden images of the editor's panels, rendered by egui_kittest on the shared lavapipe device,
//! so a change to what the side panel or the menus show is seen; [`crate::golden`] compares
//! them and says how to update them.

use cagefree_editor::app::{AppOptions, EditorApp};
use egui::vec2;
use egui_kittest::Harness;
use egui_kittest::wgpu::WgpuTestRenderer;

use crate::golden::check_golden_within;
use crate::gpu;

/// The editor on the teapot, drawing with its 3D viewport on the shared device.
fn harness() -> Harness<'static, EditorApp> {
    Harness::builder()
        .with_size(vec2(1100.0, 760.0))
        .renderer(WgpuTestRenderer::from_setup(gpu::wgpu_setup()))
        .build_eframe(|cc| {
            EditorApp::new(cc, None, AppOptions::for_tests())
                .expect("the editor starts on the teapot")
        })
}

/// The side panel shows live timings (connectivity, GBC, frame ms) whose digits change from run
/// to run: about 100 pixels. A changed panel, label or layout changes tens of thousands.
const LIVE_TIMING_PIXELS: usize = 1500;

#[test]
fn editor_on_the_embedded_teapot() {
    let mut harness = harness();
    harness.run_steps(4);
    let image = harness.render().unwrap();
    gpu::assert_no_error();
    check_golden_within("editor_teapot", &image, LIVE_TIMING_PIXELS);
}
