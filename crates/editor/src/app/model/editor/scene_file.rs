//! Scene files: opening one (or a bare mesh) off the UI thread, and saving the document as one.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use cagefree_core::io::{read_mesh, read_scene, write_scene};

use super::{Editor, Loaded, Loading};
use crate::app::model::background::Task;
use crate::app::model::document::{Document, MeshOrigin};
use crate::app::model::solver::build_engine;

impl Editor {
    /// Opens a mesh (with the 8 surrounding points) or a scene in the background. Unsaved work
    /// is the caller's to ask about; the current document stays until the new one is ready, and
    /// opening is undoable.
    pub fn open(&mut self, path: PathBuf) {
        self.load_generation += 1;
        let label = format!("Opening {}", path.display());
        let task = Task::spawn(label, &self.waker, move || load(&path));
        self.loading = Some(Loading {
            task,
            generation: self.load_generation,
        });
        self.poll();
    }

    /// Refuses `path` when it is the file the rest mesh was read from (compared as files, so a
    /// link or another spelling of it too): a scene or an export written there would replace
    /// the mesh the scene needs.
    pub fn refuse_rest_mesh(&self, path: &Path) -> anyhow::Result<()> {
        if let MeshOrigin::File(mesh_path) = &self.document.mesh_origin
            && same_file::is_same_file(path, mesh_path).unwrap_or(false)
        {
            anyhow::bail!(
                "{} is the rest mesh of this scene; writing there would replace it, choose another file",
                path.display()
            );
        }
        Ok(())
    }

    /// Saves the scene to `path` (atomically). A rest mesh that is not exactly a file on disk
    /// (the embedded teapot, a baked shape) is written next to it as `<scene>.rest.ply`.
    pub fn save_scene(&mut self, path: &Path) -> anyhow::Result<()> {
        self.refuse_rest_mesh(path)?;
        self.end_gesture();
        let mesh_path = match &self.document.mesh_origin {
            MeshOrigin::File(mesh_path) => mesh_path.clone(),
            MeshOrigin::Unsaved { .. } => {
                let mesh_path = path.with_extension("rest.ply");
                cagefree_core::io::write_mesh(&mesh_path, &self.document.mesh, None)?;
                mesh_path
            }
        };
        write_scene(path, &self.document.scene, &mesh_path)?;
        // The rest mesh is now that file; not an edit, so no undo step.
        self.document.mesh_origin = MeshOrigin::File(mesh_path);
        self.scene_path = Some(path.to_owned());
        self.saved_state = self.history.current_id();
        Ok(())
    }
}

/// Reads a mesh (given the 8 surrounding points) or a scene and solves it: everything an open
/// needs, off the UI thread.
fn load(path: &Path) -> anyhow::Result<Loaded> {
    let (document, scene_path) = if is_scene(path) {
        let read = read_scene(path)?;
        let document = Document {
            scene: read.scene,
            mesh_origin: MeshOrigin::File(read.mesh_path),
        };
        (document, Some(path.to_owned()))
    } else {
        let mesh = Arc::new(read_mesh(path)?);
        let origin = MeshOrigin::File(path.to_owned());
        (Document::with_surrounding_points(mesh, origin), None)
    };
    let engine = build_engine(&document.scene)?;
    Ok(Loaded {
        document,
        engine,
        scene_path,
    })
}

/// Scenes are JSON; everything else is taken for a mesh.
pub fn is_scene(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"))
}
