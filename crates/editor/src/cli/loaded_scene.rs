//! A scene file with its mesh read and its posing engine built: what `coords`, `deform`,
//! `info` and `render` start from.

use super::output_file::refuse_input;
use anyhow::Context as _;
use cagefree_core::io::read_scene;
use cagefree_core::posing::{BuildOptions, PosedMesh};
use cagefree_core::{Mesh, Scene};
use std::path::{Path, PathBuf};

#[derive(Debug)]
pub struct LoadedScene {
    pub scene: Scene,
    /// The mesh file the scene names.
    pub mesh_path: PathBuf,
    pub engine: PosedMesh,
}

impl LoadedScene {
    pub fn open(scene_path: &Path) -> anyhow::Result<Self> {
        Self::open_for(scene_path, None)
    }

    /// Opens the scene for a command that writes `output`, refusing before the coordinates are
    /// computed when `output` is one of the files read: the scene (checked before it is read),
    /// its mesh, or one of the mesh's files (glTF buffers and images).
    pub fn open_to_write(scene_path: &Path, output: &Path) -> anyhow::Result<Self> {
        Self::open_for(scene_path, Some(output))
    }

    fn open_for(scene_path: &Path, output: Option<&Path>) -> anyhow::Result<Self> {
        let refuse = |input: &Path, role: &str| match output {
            Some(output) => refuse_input(output, input, role),
            None => Ok(()),
        };
        refuse(scene_path, "the scene")?;
        let read = read_scene(scene_path)?;
        refuse(&read.mesh_path, "the scene's mesh")?;
        for input in &read.mesh_inputs {
            refuse(input, "a file of the scene's mesh")?;
        }
        let engine = PosedMesh::for_scene(&read.scene, &BuildOptions::default())
            .with_context(|| format!("scene {}: control_points", scene_path.display()))?;
        Ok(Self {
            scene: read.scene,
            mesh_path: read.mesh_path,
            engine,
        })
    }

    /// The mesh in the scene's deformed pose (eq. 2 under the scene's handle mode), in file
    /// order.
    pub fn deformed_mesh(&self) -> anyhow::Result<Mesh> {
        Ok(self
            .engine
            .deformed_mesh(&self.scene.deformed_points(), self.scene.handles)?)
    }
}
