//! `cagefree animate`: the scene's keyframes as a glTF 2.0 binary, one morph target per key and
//! one animation that blends them at the key times.

use super::loaded_scene::LoadedScene;
use super::output_file::require_extension;
use anyhow::Context as _;
use cagefree_core::io::write_shape_animation;
use cagefree_core::{Animation, Scene};
use std::path::{Path, PathBuf};

#[derive(Debug, clap::Args)]
pub struct AnimateArgs {
    /// Scene file (JSON) with an "animation".
    #[arg(long, value_name = "S.json")]
    pub scene: PathBuf,
    /// Output file: a glTF binary (.glb).
    #[arg(long, value_name = "anim.glb")]
    pub out: PathBuf,
}

pub fn run(args: &AnimateArgs) -> anyhow::Result<()> {
    require_extension(&args.out, &["glb"], "an animation")?;
    let loaded = LoadedScene::open_to_write(&args.scene, &args.out)?;
    let animation = animation_of(&loaded.scene, &args.scene)?;
    let shapes = loaded
        .engine
        .animation_shapes(animation, loaded.scene.handles)
        .with_context(|| format!("scene {}: \"animation\"", args.scene.display()))?;
    write_shape_animation(&args.out, loaded.engine.mesh(), &shapes)?;
    Ok(())
}

/// The scene's animation, or the error that says how to give it one.
pub fn animation_of<'s>(scene: &'s Scene, scene_path: &Path) -> anyhow::Result<&'s Animation> {
    scene.animation.as_ref().with_context(|| {
        format!(
            "scene {} has no \"animation\"; add one, \"animation\": {{\"keys\": [{{\"time\": 0, \"deformed\": [[x, y, z], ...]}}, ...]}} with one position per control point (see docs/scene-file.md)",
            scene_path.display()
        )
    })
}
