//! A scene file with its mesh read and its posing engine built: what `coords`, `deform` and
//! `info` start from.

use anyhow::Context as _;
use cagefree_core::Mesh;
use cagefree_core::io::read_mesh;
use cagefree_core::io::scene::Scene;
use cagefree_core::posing::{BuildParams, PosedMesh};
use std::path::Path;
use std::sync::Arc;

#[derive(Debug)]
pub struct LoadedScene {
    pub scene: Scene,
    pub engine: PosedMesh,
}

impl LoadedScene {
    pub fn open(scene_path: &Path) -> anyhow::Result<Self> {
        let scene = Scene::load(scene_path)?;
        let mesh = Arc::new(read_mesh(&scene.mesh_path)?);
        let engine = PosedMesh::build(mesh, &scene.rest_points(), BuildParams::default())
            .with_context(|| format!("scene {}: control_points", scene_path.display()))?;
        Ok(Self { scene, engine })
    }

    /// The mesh in the scene's deformed pose (eq. 2 under the scene's handle mode), in file
    /// order.
    pub fn deformed_mesh(&self) -> anyhow::Result<Mesh> {
        let positions = self
            .engine
            .deformed_vertices(&self.scene.deformed_points(), self.scene.handles)?;
        Ok(Mesh {
            positions,
            triangles: self.engine.mesh().triangles.clone(),
        })
    }
}
