//! A scene file with its mesh read and its posing engine built: what `coords`, `deform`,
//! `info` and `render` start from.

use super::output_file::refuse_input;
use anyhow::Context as _;
use cagefree_core::io::read_mesh_and_inputs;
use cagefree_core::io::scene::Scene;
use cagefree_core::posing::{BuildParams, PosedMesh};
use cagefree_core::{CageError, Mesh};
use std::path::Path;
use std::sync::Arc;

#[derive(Debug)]
pub struct LoadedScene {
    pub scene: Scene,
    pub engine: PosedMesh,
}

impl LoadedScene {
    pub fn open(scene_path: &Path) -> anyhow::Result<Self> {
        Self::open_for(scene_path, None)
    }

    /// Opens the scene for a command that writes `output`, refusing before the coordinates are
    /// computed when `output` is one of the files read.
    pub fn open_to_write(scene_path: &Path, output: &Path) -> anyhow::Result<Self> {
        Self::open_for(scene_path, Some(output))
    }

    fn open_for(scene_path: &Path, output: Option<&Path>) -> anyhow::Result<Self> {
        let (scene, mesh) = read_scene_and_mesh(scene_path, output)?;
        let engine = build_engine(&scene, mesh)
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

/// The posing engine of `scene`'s rest state on `mesh`, in the scene's coordinate mode.
pub fn build_engine(scene: &Scene, mesh: Mesh) -> Result<PosedMesh, CageError> {
    let params = BuildParams {
        coordinates: scene.coordinates,
        ..BuildParams::default()
    };
    PosedMesh::build(Arc::new(mesh), &scene.rest_points(), params)
}

/// Reads the scene and its mesh. With an `output`, refuses it when it is the scene, the mesh or
/// one of the mesh's files (glTF buffers and images): the scene is checked before it is read,
/// the mesh files as soon as the mesh names them.
fn read_scene_and_mesh(scene_path: &Path, output: Option<&Path>) -> anyhow::Result<(Scene, Mesh)> {
    let refuse = |input: &Path, role: &str| match output {
        Some(output) => refuse_input(output, input, role),
        None => Ok(()),
    };
    refuse(scene_path, "the scene")?;
    let scene = Scene::load(scene_path)?;
    refuse(&scene.mesh_path, "the scene's mesh")?;
    let (mesh, inputs) = read_mesh_and_inputs(&scene.mesh_path)?;
    for input in &inputs {
        refuse(input, "a file of the scene's mesh")?;
    }
    Ok((scene, mesh))
}
