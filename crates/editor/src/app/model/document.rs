//! What the user edits: a [`Scene`] (rest mesh, control points, modes, keys) and where its mesh
//! came from, which decides how a saved scene refers to it.

use std::ops::{Deref, DerefMut};
use std::path::PathBuf;
use std::sync::Arc;

use cagefree_core::{Mesh, Scene};
use glam::DVec3;

/// Where the rest mesh came from, which decides how a saved scene refers to it.
#[derive(Clone, Debug, PartialEq)]
pub enum MeshOrigin {
    /// Exactly the mesh in this file.
    File(PathBuf),
    /// Built into the program (the default teapot), or a file's mesh after a bake: a scene saved
    /// from it writes the rest mesh next to itself.
    Unsaved { name: String },
}

impl MeshOrigin {
    pub fn name(&self) -> String {
        match self {
            Self::File(path) => path.file_name().map_or_else(
                || path.display().to_string(),
                |n| n.to_string_lossy().into_owned(),
            ),
            Self::Unsaved { name } => name.clone(),
        }
    }
}

/// A [`Scene`] as the editor holds it: the scene plus where its mesh came from. Whether it is
/// saved is the history's to say (it knows which state was saved). Cloned whole into the undo
/// history; the scene's fields are reached through it (`document.control_points`).
#[derive(Clone, Debug, PartialEq)]
pub struct Document {
    pub scene: Scene,
    pub mesh_origin: MeshOrigin,
}

impl Deref for Document {
    type Target = Scene;

    fn deref(&self) -> &Scene {
        &self.scene
    }
}

impl DerefMut for Document {
    fn deref_mut(&mut self) -> &mut Scene {
        &mut self.scene
    }
}

impl Document {
    /// `mesh` with the 8 points around its bounding box, so it can be deformed at once.
    pub fn with_surrounding_points(mesh: Arc<Mesh>, mesh_origin: MeshOrigin) -> Self {
        Self {
            scene: Scene::with_surrounding_points(mesh),
            mesh_origin,
        }
    }

    /// [`Scene::bake`]: the pose becomes the rest shape, a mesh no file holds.
    pub fn bake(&mut self, deformed_vertices: Vec<DVec3>) {
        if !self.is_deformed() {
            return;
        }
        self.scene.bake(deformed_vertices);
        self.mesh_origin = MeshOrigin::Unsaved {
            name: format!(
                "{} (posed)",
                self.mesh_origin.name().trim_end_matches(" (posed)")
            ),
        };
    }
}
