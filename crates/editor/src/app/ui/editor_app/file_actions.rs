//! What the application does with files: open requests (asking first about unsaved work), the
//! file dialogs' answers, saving the scene, the exports, screenshots and dropped files.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use cagefree_core::Mesh;
use egui::ViewportCommand;

use super::{Discarding, EditorApp, ScreenshotError, waker};
use crate::app::ui::file_dialogs::FileAction;
use crate::render::colormap;

impl EditorApp {
    /// Opens `source`, first asking about unsaved work.
    pub(super) fn request_open(&mut self, path: PathBuf) {
        if self.editor.has_unsaved_changes() {
            self.discarding = Some(Discarding::Open(path));
        } else {
            self.open(path);
        }
    }

    pub(super) fn open(&mut self, path: PathBuf) {
        if let Err(error) = self.recent.add(&path) {
            self.editor.fail(error.to_string());
        }
        self.editor.open(path);
    }

    pub(super) fn ask_for_file(&mut self, ctx: &egui::Context, action: FileAction) {
        let directory = self
            .editor
            .scene_path()
            .or_else(|| self.recent.paths().first().map(PathBuf::as_path))
            .and_then(Path::parent)
            .map(Path::to_owned);
        self.dialogs.ask(action, directory, &waker(ctx));
    }

    pub(super) fn save_scene(&mut self, path: &Path) {
        match self.editor.save_scene(path) {
            Ok(()) => {
                self.editor.notify(format!("Saved {}", path.display()));
                if let Err(error) = self.recent.add(path) {
                    self.editor.fail(error.to_string());
                }
            }
            Err(error) => self.editor.fail(format!("Saving failed: {error:#}")),
        }
    }

    pub(super) fn file_chosen(&mut self, ctx: &egui::Context, action: FileAction, path: PathBuf) {
        let written = match action {
            FileAction::Open => {
                self.open(path);
                return;
            }
            FileAction::SaveSceneAs => {
                self.save_scene(&path);
                return;
            }
            FileAction::ExportDeformedMesh => self.export_deformed(&path),
            FileAction::ExportHeatmap => self.export_heatmap(&path),
            FileAction::ExportAnimation => self.export_animation(&path),
            FileAction::Screenshot => {
                let sender = self.screenshot_results.0.clone();
                let waker = ctx.clone();
                ctx.send_viewport_cmd(ViewportCommand::Screenshot(egui::ScreenshotCallback::new(
                    move |image| {
                        let _ = sender.send(save_png(&path, &image).map(|()| path));
                        waker.request_repaint();
                    },
                )));
                return;
            }
        };
        match written {
            Ok(()) => self.editor.notify(format!("Wrote {}", path.display())),
            Err(error) => self.editor.fail(format!("Export failed: {error:#}")),
        }
    }

    pub(super) fn export_deformed(&self, path: &Path) -> anyhow::Result<()> {
        self.editor.refuse_rest_mesh(path)?;
        let mesh = self
            .editor
            .deformed_mesh()
            .ok_or_else(|| anyhow::anyhow!("the coordinates are still being computed"))?;
        cagefree_core::io::write_mesh(path, &mesh, None)?;
        Ok(())
    }

    /// The keys as a glTF binary, one morph target per key, as `cagefree animate` writes it.
    pub(super) fn export_animation(&self, path: &Path) -> anyhow::Result<()> {
        anyhow::ensure!(
            path.extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("glb")),
            "an animation is written as a glTF binary: give the file the extension .glb"
        );
        self.editor.refuse_rest_mesh(path)?;
        let document = self.editor.document();
        let animation = document.animation.as_ref().ok_or_else(|| {
            anyhow::anyhow!("the scene has no keys yet: pose it and press I to set one")
        })?;
        let engine = self
            .editor
            .solver()
            .engine(document)
            .ok_or_else(|| anyhow::anyhow!("the coordinates are still being computed"))?;
        let shapes = engine.animation_shapes(animation, document.handles)?;
        cagefree_core::io::write_shape_animation(path, engine.mesh(), &shapes)?;
        Ok(())
    }

    /// The deformed mesh coloured by the selected point's coordinate, as the heatmap shows it.
    pub(super) fn export_heatmap(&self, path: &Path) -> anyhow::Result<()> {
        self.editor.refuse_rest_mesh(path)?;
        let point = self
            .editor
            .selection()
            .ok_or_else(|| anyhow::anyhow!("select a control point first"))?;
        let column = self
            .editor
            .solver()
            .column_in_file_order(self.editor.document(), point)
            .ok_or_else(|| anyhow::anyhow!("the coordinates are still being computed"))?;
        let [low, high] = colormap::zero_to_max(column.iter().map(|&alpha| alpha as f32));
        let colors: Vec<[u8; 3]> = column
            .iter()
            .map(|&alpha| {
                let [r, g, b, _] =
                    colormap::color_at((alpha as f32 - low) / (high - low)).to_array();
                [r, g, b]
            })
            .collect();
        let mesh: Mesh = self
            .editor
            .deformed_mesh()
            .ok_or_else(|| anyhow::anyhow!("the coordinates are still being computed"))?;
        cagefree_core::io::write_mesh(path, &mesh, Some(&colors))?;
        Ok(())
    }

    /// Files dropped on the window: the first one is opened.
    pub(super) fn handle_dropped_files(&mut self, ctx: &egui::Context) {
        let dropped = ctx.input(|i| i.raw.dropped_files.first().map(|f| f.path().to_owned()));
        if let Some(path) = dropped {
            self.request_open(path);
        }
    }
}

fn save_png(path: &Path, image: &Arc<egui::ColorImage>) -> Result<(), ScreenshotError> {
    let [width, height] = image.size;
    let bytes: Vec<u8> = image.pixels.iter().flat_map(|c| c.to_array()).collect();
    let buffer = image::RgbaImage::from_raw(width as u32, height as u32, bytes).ok_or(
        ScreenshotError::WrongSize {
            width,
            height,
            pixels: image.pixels.len(),
        },
    )?;
    buffer.save(path).map_err(|source| ScreenshotError::Write {
        path: path.to_owned(),
        source,
    })
}
