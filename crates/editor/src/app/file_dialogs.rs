//! Native file dialogs (rfd through the XDG desktop portal, so no GTK is needed). A dialog
//! blocks whoever opens it, so it runs on a worker and the UI keeps drawing.

use std::path::PathBuf;

use super::background::{Poll, Task, Waker};

/// What the chosen path is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FileAction {
    Open,
    SaveSceneAs,
    ExportDeformedMesh,
    ExportHeatmap,
    Screenshot,
}

const MESH_EXTENSIONS: &[&str] = &["obj", "ply", "glb", "gltf", "stl", "off"];

impl FileAction {
    fn dialog(self, directory: Option<PathBuf>) -> rfd::FileDialog {
        let dialog = rfd::FileDialog::new();
        let dialog = match directory {
            Some(directory) => dialog.set_directory(directory),
            None => dialog,
        };
        match self {
            Self::Open => dialog
                .set_title("Open a mesh or a scene")
                .add_filter("Meshes and scenes", &[MESH_EXTENSIONS, &["json"]].concat())
                .add_filter("Scenes", &["json"])
                .add_filter("Meshes", MESH_EXTENSIONS),
            Self::SaveSceneAs => dialog
                .set_title("Save the scene")
                .add_filter("Scene", &["json"])
                .set_file_name("scene.json"),
            Self::ExportDeformedMesh => dialog
                .set_title("Export the deformed mesh")
                .add_filter("Meshes", &["ply", "obj", "glb", "stl"])
                .set_file_name("deformed.ply"),
            Self::ExportHeatmap => dialog
                .set_title("Export the heatmap as vertex colours")
                .add_filter("Coloured meshes", &["ply", "glb"])
                .set_file_name("heatmap.ply"),
            Self::Screenshot => dialog
                .set_title("Save a screenshot")
                .add_filter("PNG image", &["png"])
                .set_file_name("cagefree.png"),
        }
    }
}

/// At most one dialog at a time, like a desktop application.
#[derive(Debug, Default)]
pub struct FileDialogs {
    open: Option<(FileAction, Task<Option<PathBuf>>)>,
}

impl FileDialogs {
    pub fn ask(&mut self, action: FileAction, directory: Option<PathBuf>, waker: &Waker) {
        if self.open.is_some() {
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
}
