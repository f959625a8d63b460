//! The interactive editor: an eframe window around [`Editor`], which holds the document, its
//! undo history and the deformer that follows it.
//!
//! Structural edits (insert, delete, reorder) on a deformed mesh first make the current shape
//! the rest shape ("bake"), so the shape never jumps; the help window says so.

mod background;
mod box_select;
mod camera_control;
mod coordinates_ui;
mod document;
mod editor;
mod editor_app;
mod file_dialogs;
mod gizmo;
mod help_ui;
mod history;
mod keyframes;
mod mirror;
mod picking;
mod point_transform;
mod pose_library;
mod pose_tools;
mod posing_panel_ui;
mod posing_ui;
mod recent_files;
mod selection;
mod shortcuts;
mod side_panel_ui;
mod solver;
mod timeline_ui;
mod transform_modal;
mod view_settings;
mod viewport_ui;

use std::path::PathBuf;

pub use camera_control::AxisView;
pub use document::{Document, MeshOrigin};
pub use editor::Editor;
pub use editor_app::{AppOptions, EditorApp};
pub use history::History;
pub use mirror::{Mirror, MirrorPlane, Partner};
pub use picking::{insertion_point, ray_through};
pub use pose_tools::{Pivot, PoseTools};
pub use selection::Selection;
pub use solver::{Shape, Solver};
pub use view_settings::ViewSettings;
pub use viewport_ui::Viewport;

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
