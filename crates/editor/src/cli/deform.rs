//! `cagefree deform`: the mesh in the scene's deformed pose, in any format cagefree reads.

use super::loaded_scene::LoadedScene;
use cagefree_core::io::{MeshFormat, write_mesh};
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct DeformArgs {
    /// Scene file (JSON).
    #[arg(long)]
    pub scene: PathBuf,
    /// Output mesh, in any of the formats cagefree reads; the extension picks the format.
    #[arg(long)]
    pub out: PathBuf,
}

pub fn run(args: &DeformArgs) -> anyhow::Result<()> {
    MeshFormat::from_path(&args.out)?;
    let loaded = LoadedScene::open_to_write(&args.scene, &args.out)?;
    write_mesh(&args.out, &loaded.deformed_mesh()?, None)?;
    Ok(())
}
