//! A scene file with its mesh read and its coordinates computed: what `coords`, `deform`,
//! `info` and `render` all start from.

use anyhow::Context as _;
use cagefree_core::io::read_mesh;
use cagefree_core::io::scene::Scene;
use cagefree_core::{Deformer, Mesh};
use std::path::Path;

#[derive(Debug)]
pub struct LoadedScene {
    pub scene: Scene,
    pub mesh: Mesh,
    pub deformer: Deformer,
}

impl LoadedScene {
    pub fn open(scene_path: &Path) -> anyhow::Result<Self> {
        let scene = Scene::load(scene_path)?;
        let mesh = read_mesh(&scene.mesh_path)?;
        let deformer = Deformer::new(&mesh.positions, &scene.rest_points())
            .with_context(|| format!("scene {}: control_points", scene_path.display()))?;
        Ok(Self {
            scene,
            mesh,
            deformer,
        })
    }

    /// The mesh in the scene's deformed pose (eq. 2 under the scene's handle mode).
    pub fn deformed_mesh(&self) -> anyhow::Result<Mesh> {
        let positions = self
            .deformer
            .deform(&self.scene.deformed_points(), self.scene.handles)?;
        Ok(Mesh {
            positions,
            triangles: self.mesh.triangles.clone(),
        })
    }
}
