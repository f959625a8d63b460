//! Snapshot images of the editor's panels, rendered by egui_kittest through wgpu (lavapipe in
//! CI), so a change to what the side panel or the menus show is seen. Regenerate with
//! `UPDATE_SNAPSHOTS=1 cargo test -p cagefree-editor --test app_snapshots` and look at the images
//! in `crates/editor/tests/snapshots/` before committing them.

use cagefree_editor::app::{AppOptions, EditorApp};
use egui::vec2;
use egui_kittest::{Harness, SnapshotOptions};

fn harness() -> Harness<'static, EditorApp> {
    Harness::builder()
        .with_size(vec2(1100.0, 760.0))
        .wgpu()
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
    harness.snapshot_options(
        "editor_teapot",
        &SnapshotOptions::new().max_failed_pixels(LIVE_TIMING_PIXELS),
    );
}
