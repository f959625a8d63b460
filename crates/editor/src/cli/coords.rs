//! `cagefree coords`: the N x M matrix of coordinates at rest, as a `.npy` file.

use super::loaded_scene::LoadedScene;
use super::output_file::require_extension;
use anyhow::Context as _;
use npyz::WriterBuilder as _;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct CoordsArgs {
    /// Scene file (JSON).
    #[arg(long)]
    pub scene: PathBuf,
    /// Output `.npy` file: float64, rows = mesh vertices in file order, columns = control
    /// points in scene order.
    #[arg(long)]
    pub out: PathBuf,
}

pub fn run(args: &CoordsArgs) -> anyhow::Result<()> {
    require_extension(&args.out, &["npy"], "the coordinate matrix")?;
    let loaded = LoadedScene::open_to_write(&args.scene, &args.out)?;
    let engine = &loaded.engine;
    let shape = [engine.vertex_count() as u64, engine.points().len() as u64];
    let dense = engine.dense_coordinates_in_file_order();
    cagefree_core::io::write_atomically(&args.out, |out| {
        let mut writer = npyz::WriteOptions::<f64>::new()
            .default_dtype()
            .shape(&shape)
            .writer(out)
            .begin_nd()?;
        writer.extend(dense.iter().copied())?;
        writer.finish()?;
        Ok::<(), std::io::Error>(())
    })
    .with_context(|| {
        format!(
            "cannot write {}; check that its folder exists and is writable",
            args.out.display()
        )
    })?;
    Ok(())
}
