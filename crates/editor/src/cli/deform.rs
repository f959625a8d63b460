//! `cagefree deform`: the mesh in the scene's deformed pose, written as OBJ, PLY, GLB or STL.

use super::loaded_scene::LoadedScene;
use cagefree_core::io::write_mesh;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct DeformArgs {
    /// Scene file (JSON).
    #[arg(long)]
    pub scene: PathBuf,
    /// Output mesh: .obj, .ply, .glb or .stl.
    #[arg(long)]
    pub out: PathBuf,
}

pub fn run(args: &DeformArgs) -> anyhow::Result<()> {
    let loaded = LoadedScene::open(&args.scene)?;
    write_mesh(&args.out, &loaded.deformed_mesh()?, None)?;
    Ok(())
}
