//! Native file dialogs (rfd through the XDG desktop portal, so no GTK is needed). A dialog
//! blocks whoever opens it, so it runs on a worker and the UI keeps drawing. Without a desktop
//! session bus there is no portal to ask, so the path is typed into a small window instead.

use std::path::PathBuf;

use crate::app::model::background::{Poll, Task, Waker};

/// What the chosen path is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FileAction {
    Open,
    SaveSceneAs,
    ExportDeformedMesh,
    ExportHeatmap,
    ExportAnimation,
    Screenshot,
}

const MESH_EXTENSIONS: &[&str] = &["obj", "ply", "glb", "gltf", "stl", "off"];

impl FileAction {
    fn title(self) -> &'static str {
        match self {
            Self::Open => "Open a mesh or a scene",
            Self::SaveSceneAs => "Save the scene",
            Self::ExportDeformedMesh => "Export the deformed mesh",
            Self::ExportHeatmap => "Export the heatmap as vertex colours",
            Self::ExportAnimation => "Export the animation",
            Self::Screenshot => "Save a screenshot",
        }
    }

    fn suggested_name(self) -> Option<&'static str> {
        match self {
            Self::Open => None,
            Self::SaveSceneAs => Some("scene.json"),
            Self::ExportDeformedMesh => Some("deformed.ply"),
            Self::ExportHeatmap => Some("heatmap.ply"),
            Self::ExportAnimation => Some("animation.glb"),
            Self::Screenshot => Some("cagefree.png"),
        }
    }

    fn dialog(self, directory: Option<PathBuf>) -> rfd::FileDialog {
        let mut dialog = rfd::FileDialog::new().set_title(self.title());
        if let Some(directory) = directory {
            dialog = dialog.set_directory(directory);
        }
        if let Some(name) = self.suggested_name() {
            dialog = dialog.set_file_name(name);
        }
        match self {
            Self::Open => dialog
                .add_filter("Meshes and scenes", &[MESH_EXTENSIONS, &["json"]].concat())
                .add_filter("Scenes", &["json"])
                .add_filter("Meshes", MESH_EXTENSIONS),
            Self::SaveSceneAs => dialog.add_filter("Scene", &["json"]),
            Self::ExportDeformedMesh => dialog.add_filter("Meshes", &["ply", "obj", "glb", "stl"]),
            Self::ExportHeatmap => dialog.add_filter("Coloured meshes", &["ply", "glb"]),
            Self::ExportAnimation => dialog.add_filter("glTF binary", &["glb"]),
            Self::Screenshot => dialog.add_filter("PNG image", &["png"]),
        }
    }
}

/// The desktop portal is reached over the session bus; without one no dialog can open.
fn portal_reachable() -> bool {
    std::env::var_os("DBUS_SESSION_BUS_ADDRESS").is_some()
}

#[derive(Debug)]
struct TypedPath {
    action: FileAction,
    text: String,
    /// The text field has been given the keyboard once, so typing starts at once.
    focused: bool,
}

/// At most one dialog at a time, like a desktop application.
#[derive(Debug, Default)]
pub struct FileDialogs {
    open: Option<(FileAction, Task<Option<PathBuf>>)>,
    /// The path being typed when there is no portal.
    typed: Option<TypedPath>,
}

impl FileDialogs {
    pub fn ask(&mut self, action: FileAction, directory: Option<PathBuf>, waker: &Waker) {
        if self.open.is_some() || self.typed.is_some() {
            return;
        }
        if !portal_reachable() {
            let folder = directory.unwrap_or_else(|| std::env::current_dir().unwrap_or_default());
            let path = folder.join(action.suggested_name().unwrap_or_default());
            self.typed = Some(TypedPath {
                action,
                text: path.display().to_string(),
                focused: false,
            });
            return;
        }
        let dialog = action.dialog(directory);
        let task = Task::spawn(format!("{action:?} dialog"), waker, move || match action {
            FileAction::Open => dialog.pick_file(),
            _ => dialog.save_file(),
        });
        self.open = Some((action, task));
    }

    /// The path chosen in a dialog that closed since the last call (cancelled: nothing).
    pub fn poll(&mut self) -> Option<(FileAction, PathBuf)> {
        let (action, task) = self.open.as_ref()?;
        let action = *action;
        match task.poll() {
            Poll::Pending => None,
            Poll::Done(path) => {
                self.open = None;
                path.map(|path| (action, path))
            }
            Poll::Lost => {
                self.open = None;
                None
            }
        }
    }

    /// The window for typing a path (no portal); returns the path when confirmed.
    pub fn typed_path_ui(&mut self, ctx: &egui::Context) -> Option<(FileAction, PathBuf)> {
        let typed = self.typed.as_mut()?;
        let action = typed.action;
        let mut answer = None;
        egui::Window::new(action.title())
            .collapsible(false)
            .resizable(false)
            .show(ctx, |ui| {
                ui.label(
                    "No file dialog is available (it needs xdg-desktop-portal); type the path:",
                );
                let edit = ui.add(egui::TextEdit::singleline(&mut typed.text).desired_width(420.0));
                if !std::mem::replace(&mut typed.focused, true) {
                    edit.request_focus();
                }
                let entered = edit.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
                ui.horizontal(|ui| {
                    if ui.button("OK").clicked() || entered {
                        answer = Some(true);
                    }
                    if ui.button("Cancel").clicked() {
                        answer = Some(false);
                    }
                });
            });
        let confirmed = answer?;
        let typed = self.typed.take()?;
        confirmed.then(|| (action, PathBuf::from(typed.text.trim())))
    }
}
