//! The interactive editor: an eframe window around [`Editor`], which holds the document, its
//! undo history and the deformer that follows it.
//!
//! Structural edits (insert, delete, reorder) on a deformed mesh first make the current shape
//! the rest shape ("bake"), so the shape never jumps; the help window says so.

mod model;
mod ui;

use std::path::PathBuf;

pub use model::camera_control::AxisView;
pub use model::document::{Document, MeshOrigin};
pub use model::editor::Editor;
pub use model::history::History;
pub use model::mirror::{Mirror, MirrorPlane, Partner};
pub use model::picking::{insertion_point, ray_through};
pub use model::pose_tools::{Pivot, PoseTools};
pub use model::selection::Selection;
pub use model::solver::{Shape, Solver};
pub use model::view_settings::ViewSettings;
pub use model::viewport::Viewport;
pub use ui::editor_app::{AppOptions, EditorApp};

/// Opens the editor window on `initial` (a mesh or a scene), or on the embedded teapot.
pub fn run(initial: Option<PathBuf>) -> anyhow::Result<()> {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("cagefree")
            .with_inner_size([1280.0, 800.0])
            .with_drag_and_drop(true),
        renderer: eframe::Renderer::Wgpu,
        ..Default::default()
    };
    eframe::run_native(
        "cagefree",
        options,
        Box::new(move |cc| {
            let app = EditorApp::new(cc, initial, AppOptions::interactive())?;
            Ok(Box::new(app))
        }),
    )
    .map_err(|error| anyhow::anyhow!("the editor window could not start: {error}"))
}
