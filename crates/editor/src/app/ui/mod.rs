//! The editor's window: the eframe application, its panels and menus, the 3D view and what the
//! pointer and the keyboard do in it, the gizmo, the dialogs and the help. It reads and drives
//! the `model`; nothing in the model depends on it.

pub mod box_select_ui;
pub mod coordinates_ui;
pub mod editor_app;
pub mod file_dialogs;
pub mod gizmo;
pub mod help_ui;
pub mod pose_library_ui;
pub mod posing_panel_ui;
pub mod posing_ui;
pub mod shortcuts;
pub mod side_panel_ui;
pub mod timeline_ui;
pub mod transform_modal_ui;
pub mod viewport_ui;
