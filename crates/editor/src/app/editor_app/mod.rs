//! The eframe application: menus, panels, the 3D view, dialogs, shortcuts, dropped files,
//! screenshots, and the prompt before unsaved work is lost.

use std::path::{Path, PathBuf};
use std::sync::{Arc, mpsc};
use std::time::Instant;

use cagefree_core::{HandleMode, Mesh};
use egui::{Id, Modal, ViewportCommand};

use super::editor::Editor;
use super::file_dialogs::{FileAction, FileDialogs};
use super::help_ui::help_ui;
use super::point_transform::TransformKind;
use super::recent_files::RecentFiles;
use super::selection::Selection;
use super::shortcuts::{Command, pressed_commands, shortcut_text};
use super::side_panel_ui::{FrameTimes, SidePanel, side_panel_ui};
use super::timeline_ui::{Timeline, timeline_ui};
use super::transform_modal::start_transform;
use super::view_settings::ViewSettings;
use super::viewport_ui::{Viewport, viewport_ui};
use crate::render::{ViewportRenderer, colormap};

/// How the application is set up: a user's window, or a test harness.
#[derive(Clone, Debug)]
pub struct AppOptions {
    /// Where the recent-files list is kept; `None`: in memory only.
    pub recent_files_store: Option<PathBuf>,
    /// Wait for background work inside each frame, so every frame ends settled (tests).
    pub blocking: bool,
    /// The options egui-wgpu renders with, which the viewport's composite must match.
    pub renderer_options: egui_wgpu::RendererOptions,
}

impl AppOptions {
    pub fn interactive() -> Self {
        Self {
            recent_files_store: RecentFiles::default_store(),
            blocking: false,
            renderer_options: egui_wgpu::RendererOptions::default(),
        }
    }

    pub fn for_tests() -> Self {
        Self {
            recent_files_store: None,
            blocking: true,
            renderer_options: egui_wgpu::RendererOptions::PREDICTABLE,
        }
    }
}

/// Where a screenshot was written, or why it was not.
type ScreenshotResult = Result<PathBuf, ScreenshotError>;

/// Why a screenshot was not written.
#[derive(Debug, thiserror::Error)]
enum ScreenshotError {
    #[error("the captured image is {width}x{height} px but holds {pixels} pixels (a bug)")]
    WrongSize {
        width: usize,
        height: usize,
        pixels: usize,
    },
    #[error("could not write {}: {source}", .path.display())]
    Write {
        path: PathBuf,
        source: image::ImageError,
    },
}

/// An action that would drop unsaved work, waiting for the user's answer.
#[derive(Clone, Debug)]
enum Discarding {
    Open(PathBuf),
    PickFileToOpen,
    Quit,
}

pub struct EditorApp {
    editor: Editor,
    viewport: Viewport,
    settings: ViewSettings,
    side_panel: SidePanel,
    timeline: Timeline,
    show_help: bool,
    discarding: Option<Discarding>,
    dialogs: FileDialogs,
    recent: RecentFiles,
    render_state: Option<egui_wgpu::RenderState>,
    times: FrameTimes,
    screenshot_results: (
        mpsc::Sender<ScreenshotResult>,
        mpsc::Receiver<ScreenshotResult>,
    ),
    /// The user agreed to quit with unsaved changes.
    quitting: bool,
}

impl EditorApp {
    /// The editor on the embedded teapot, or on `initial` (a mesh or a scene) once it is read.
    pub fn new(
        cc: &eframe::CreationContext<'_>,
        initial: Option<PathBuf>,
        options: AppOptions,
    ) -> anyhow::Result<Self> {
        let render_state = cc.wgpu_render_state.clone();
        if let Some(render_state) = &render_state {
            ViewportRenderer::install(render_state, &options.renderer_options);
        }
        let mut editor = Editor::with_default_scene(Some(cc.egui_ctx.clone()), options.blocking)?;
        let mut recent = RecentFiles::load(options.recent_files_store);
        if let Some(path) = initial {
            if let Err(error) = recent.add(&path) {
                editor.fail(error.to_string());
            }
            editor.open(path);
        }
        Ok(Self {
            editor,
            viewport: Viewport::default(),
            settings: ViewSettings::default(),
            side_panel: SidePanel::default(),
            timeline: Timeline::default(),
            show_help: false,
            discarding: None,
            dialogs: FileDialogs::default(),
            recent,
            render_state,
            times: FrameTimes::default(),
            screenshot_results: mpsc::channel(),
            quitting: false,
        })
    }

    pub fn editor(&self) -> &Editor {
        &self.editor
    }

    pub fn editor_mut(&mut self) -> &mut Editor {
        &mut self.editor
    }

    pub fn viewport(&self) -> &Viewport {
        &self.viewport
    }

    pub fn timeline(&self) -> &Timeline {
        &self.timeline
    }

    /// Goes to `time_s` on the timeline, showing the animation's pose there.
    pub fn go_to_time(&mut self, time_s: f64) {
        self.timeline.go_to(&mut self.editor, time_s);
    }

    /// Opens `source`, first asking about unsaved work.
    fn request_open(&mut self, path: PathBuf) {
        if self.editor.has_unsaved_changes() {
            self.discarding = Some(Discarding::Open(path));
        } else {
            self.open(path);
        }
    }

    fn open(&mut self, path: PathBuf) {
        if let Err(error) = self.recent.add(&path) {
            self.editor.fail(error.to_string());
        }
        self.editor.open(path);
    }

    fn ask_for_file(&mut self, ctx: &egui::Context, action: FileAction) {
        let directory = self
            .editor
            .scene_path()
            .or_else(|| self.recent.paths().first().map(PathBuf::as_path))
            .and_then(Path::parent)
            .map(Path::to_owned);
        self.dialogs.ask(action, directory, &Some(ctx.clone()));
    }

    fn run_command(&mut self, ctx: &egui::Context, command: Command) {
        match command {
            Command::Undo => self.editor.undo(),
            Command::Redo => self.editor.redo(),
            Command::Open => {
                if self.editor.has_unsaved_changes() {
                    self.discarding = Some(Discarding::PickFileToOpen);
                } else {
                    self.ask_for_file(ctx, FileAction::Open);
                }
            }
            Command::SaveScene => match self.editor.scene_path().map(Path::to_owned) {
                Some(path) => self.save_scene(&path),
                None => self.ask_for_file(ctx, FileAction::SaveSceneAs),
            },
            Command::SaveSceneAs => self.ask_for_file(ctx, FileAction::SaveSceneAs),
            Command::ExportDeformedMesh => self.ask_for_file(ctx, FileAction::ExportDeformedMesh),
            Command::ExportHeatmap => {
                if self.editor.selection().is_some() {
                    self.ask_for_file(ctx, FileAction::ExportHeatmap);
                } else {
                    self.editor
                        .fail("select a control point first: the heatmap shows its coordinate");
                }
            }
            Command::Screenshot => self.ask_for_file(ctx, FileAction::Screenshot),
            Command::DeleteSelected => self.editor.delete_selected(),
            Command::SelectAll => {
                let mut selection = self.editor.selected().clone();
                selection.all(self.editor.document().points.len());
                self.editor.set_selection(selection);
            }
            Command::Deselect => self.editor.set_selection(Selection::default()),
            Command::InvertSelection => {
                let mut selection = self.editor.selected().clone();
                selection.invert(self.editor.document().points.len());
                self.editor.set_selection(selection);
            }
            Command::BoxSelect => self.viewport.box_select.armed = true,
            Command::Grab | Command::Rotate | Command::Scale => {
                let kind = match command {
                    Command::Grab => TransformKind::Grab,
                    Command::Rotate => TransformKind::Rotate,
                    _ => TransformKind::Scale,
                };
                let pointer = ctx.input(|i| i.pointer.latest_pos());
                start_transform(&mut self.editor, &mut self.viewport, kind, pointer);
            }
            Command::ResetSelected => self.editor.reset_selected(),
            Command::ResetAll => self.editor.reset_all(),
            Command::SetKey => self.timeline.set_key(&mut self.editor),
            Command::PlayPause => self.timeline.toggle_playing(),
            Command::ExportAnimation => self.ask_for_file(ctx, FileAction::ExportAnimation),
            Command::FrameAll => self.viewport.frame_requested = true,
            Command::View(view) => {
                view.apply(&mut self.viewport.camera);
                self.viewport.frame_requested = true;
            }
            Command::ToggleWireframe => self.settings.wireframe ^= true,
            Command::TogglePartitions => self.settings.partitions ^= true,
            Command::ToggleHeatmap => self.settings.heatmap ^= true,
            Command::ToggleLabels => self.settings.labels ^= true,
            Command::ToggleHandleMode => {
                let next = match self.editor.document().mode {
                    HandleMode::Paper => HandleMode::Interpolating,
                    HandleMode::Interpolating => HandleMode::Paper,
                };
                self.editor.set_mode(next);
            }
            Command::Help => self.show_help ^= true,
        }
    }

    fn save_scene(&mut self, path: &Path) {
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

    fn file_chosen(&mut self, ctx: &egui::Context, action: FileAction, path: PathBuf) {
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

    fn export_deformed(&self, path: &Path) -> anyhow::Result<()> {
        self.editor.refuse_rest_mesh(path)?;
        let mesh = self
            .editor
            .deformed_mesh()
            .ok_or_else(|| anyhow::anyhow!("the coordinates are still being computed"))?;
        cagefree_core::io::write_mesh(path, &mesh, None)?;
        Ok(())
    }

    /// The keys as a glTF binary, one morph target per key, as `cagefree animate` writes it.
    fn export_animation(&self, path: &Path) -> anyhow::Result<()> {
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
        let keys = animation.shapes(engine, document.mode)?;
        cagefree_core::io::write_shape_animation(path, engine.mesh(), &keys)?;
        Ok(())
    }

    /// The deformed mesh coloured by the selected point's coordinate, as the heatmap shows it.
    fn export_heatmap(&self, path: &Path) -> anyhow::Result<()> {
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
    fn handle_dropped_files(&mut self, ctx: &egui::Context) {
        let dropped = ctx.input(|i| i.raw.dropped_files.first().map(|f| f.path().to_owned()));
        if let Some(path) = dropped {
            self.request_open(path);
        }
    }

    fn menu_bar_ui(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        let mut run = None;
        let item = |ui: &mut egui::Ui, command: Command, run: &mut Option<Command>| {
            let shortcut = shortcut_text(ui.ctx(), command);
            let mut button = egui::Button::new(command.description());
            // A command without a key (Export animation) gets no empty shortcut column.
            if !shortcut.is_empty() {
                button = button.shortcut_text(shortcut);
            }
            if ui.add(button).clicked() {
                *run = Some(command);
            }
        };
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| {
                item(ui, Command::Open, &mut run);
                ui.menu_button("Open recent", |ui| {
                    if self.recent.paths().is_empty() {
                        ui.weak("nothing yet");
                    }
                    for path in self.recent.paths().to_vec() {
                        if ui.button(path.display().to_string()).clicked() {
                            self.request_open(path);
                        }
                    }
                });
                ui.separator();
                item(ui, Command::SaveScene, &mut run);
                item(ui, Command::SaveSceneAs, &mut run);
                item(ui, Command::ExportDeformedMesh, &mut run);
                item(ui, Command::ExportHeatmap, &mut run);
                item(ui, Command::ExportAnimation, &mut run);
                item(ui, Command::Screenshot, &mut run);
                ui.separator();
                if ui.button("Quit").clicked() {
                    ctx.send_viewport_cmd(ViewportCommand::Close);
                }
            });
            ui.menu_button("Edit", |ui| {
                let undo = self.editor.history().undo_label().map(str::to_owned);
                let redo = self.editor.history().redo_label().map(str::to_owned);
                let undo_text = undo.map_or("Undo".to_owned(), |label| format!("Undo {label}"));
                let redo_text = redo.map_or("Redo".to_owned(), |label| format!("Redo {label}"));
                let can_undo = self.editor.history().undo_label().is_some();
                let can_redo = self.editor.history().redo_label().is_some();
                if ui
                    .add_enabled(
                        can_undo,
                        egui::Button::new(undo_text)
                            .shortcut_text(shortcut_text(&ctx, Command::Undo)),
                    )
                    .clicked()
                {
                    run = Some(Command::Undo);
                }
                if ui
                    .add_enabled(
                        can_redo,
                        egui::Button::new(redo_text)
                            .shortcut_text(shortcut_text(&ctx, Command::Redo)),
                    )
                    .clicked()
                {
                    run = Some(Command::Redo);
                }
                ui.separator();
                item(ui, Command::DeleteSelected, &mut run);
                ui.separator();
                item(ui, Command::SelectAll, &mut run);
                item(ui, Command::Deselect, &mut run);
                item(ui, Command::InvertSelection, &mut run);
                item(ui, Command::BoxSelect, &mut run);
                ui.separator();
                item(ui, Command::Grab, &mut run);
                item(ui, Command::Rotate, &mut run);
                item(ui, Command::Scale, &mut run);
                ui.separator();
                item(ui, Command::ResetSelected, &mut run);
                item(ui, Command::ResetAll, &mut run);
                if ui.button("Add 8 surrounding points").clicked() {
                    self.editor.add_surrounding_points();
                }
            });
            ui.menu_button("View", |ui| {
                ui.checkbox(&mut self.settings.wireframe, "Wireframe (W)");
                ui.checkbox(&mut self.settings.partitions, "Partitions (P)");
                ui.checkbox(
                    &mut self.settings.heatmap,
                    "Heatmap of the selected point (H)",
                );
                ui.checkbox(&mut self.settings.labels, "Point numbers (L)");
                ui.separator();
                item(ui, Command::FrameAll, &mut run);
                for view in [
                    super::camera_control::AxisView::Front,
                    super::camera_control::AxisView::Back,
                    super::camera_control::AxisView::Right,
                    super::camera_control::AxisView::Left,
                    super::camera_control::AxisView::Top,
                    super::camera_control::AxisView::Bottom,
                ] {
                    item(ui, Command::View(view), &mut run);
                }
            });
            ui.menu_button("Handles", |ui| {
                let current = self.editor.document().mode;
                for mode in HandleMode::ALL {
                    if ui.radio(current == mode, mode.name()).clicked() && current != mode {
                        self.editor.set_mode(mode);
                    }
                }
                ui.separator();
                super::coordinates_ui::coordinates_menu_ui(ui, &mut self.editor);
            });
            ui.menu_button("Help", |ui| item(ui, Command::Help, &mut run));
        });
        if let Some(command) = run {
            self.run_command(&ctx, command);
        }
    }

    fn status_bar_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            if let Some(error) = self.editor.error().map(str::to_owned) {
                ui.colored_label(ui.visuals().error_fg_color, format!("Error: {error}"));
                if ui.small_button("Dismiss").clicked() {
                    self.editor.dismiss_error();
                }
            } else if let Some(notice) = self.editor.notice() {
                ui.label(notice);
            } else {
                ui.weak("Click the mesh to add a point, drag a point to deform, F1 for help.");
            }
        });
    }

    /// Asks what to do with unsaved work before an open or quit goes ahead.
    fn discard_prompt_ui(&mut self, ctx: &egui::Context) {
        let Some(discarding) = self.discarding.clone() else {
            return;
        };
        let mut answer = None;
        Modal::new(Id::unique("unsaved changes")).show(ctx, |ui| {
            ui.heading("Unsaved changes");
            ui.label("The current scene has changes that are not saved. Discard them?");
            ui.horizontal(|ui| {
                if ui.button("Discard changes").clicked() {
                    answer = Some(true);
                }
                if ui.button("Cancel").clicked() {
                    answer = Some(false);
                }
            });
        });
        match answer {
            Some(true) => {
                self.discarding = None;
                match discarding {
                    Discarding::Open(path) => self.open(path),
                    Discarding::PickFileToOpen => self.ask_for_file(ctx, FileAction::Open),
                    Discarding::Quit => {
                        self.quitting = true;
                        ctx.send_viewport_cmd(ViewportCommand::Close);
                    }
                }
            }
            Some(false) => self.discarding = None,
            None => {}
        }
    }
}

impl std::fmt::Debug for EditorApp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("EditorApp")
            .field("editor", &self.editor)
            .field("viewport", &self.viewport)
            .field("has_renderer", &self.render_state.is_some())
            .finish_non_exhaustive()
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

impl eframe::App for EditorApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let start = Instant::now();
        let ctx = ui.ctx().clone();
        self.editor.poll();
        self.handle_dropped_files(&ctx);
        // A transform under way takes every key itself (X is an axis then, not Delete).
        if self.viewport.transform.is_none() {
            for command in pressed_commands(&ctx) {
                self.run_command(&ctx, command);
            }
        }
        if let Some((action, path)) = self
            .dialogs
            .poll()
            .or_else(|| self.dialogs.typed_path_ui(&ctx))
        {
            self.file_chosen(&ctx, action, path);
        }
        while let Ok(result) = self.screenshot_results.1.try_recv() {
            match result {
                Ok(path) => {
                    self.editor
                        .notify(format!("Saved screenshot {}", path.display()));
                }
                Err(error) => self.editor.fail(format!("Screenshot failed: {error}")),
            }
        }
        if ctx.input(|i| i.viewport().close_requested())
            && self.editor.has_unsaved_changes()
            && !self.quitting
        {
            ctx.send_viewport_cmd(ViewportCommand::CancelClose);
            self.discarding = Some(Discarding::Quit);
        }

        egui::Panel::top("menu bar").show(ui, |ui| self.menu_bar_ui(ui));
        egui::Panel::bottom("status bar").show(ui, |ui| self.status_bar_ui(ui));
        self.timeline.tick(&ctx, &mut self.editor);
        egui::Panel::bottom("timeline").show(ui, |ui| {
            timeline_ui(ui, &mut self.editor, &mut self.timeline);
        });
        egui::Panel::right("side panel")
            .default_size(380.0)
            .show(ui, |ui| {
                side_panel_ui(ui, &mut self.editor, &mut self.side_panel, self.times);
            });
        egui::CentralPanel::default().show(ui, |ui| {
            viewport_ui(
                ui,
                &mut self.editor,
                &mut self.viewport,
                &self.settings,
                self.render_state.as_ref(),
            );
        });
        if self.editor.frame_done() {
            ctx.request_repaint();
        }
        help_ui(&ctx, &mut self.show_help);
        self.discard_prompt_ui(&ctx);

        // A drag or a typed number is one undo step, closed when the pointer and keyboard let go.
        if self.editor.is_in_gesture()
            && self.viewport.transform.is_none()
            && !ctx.input(|i| i.pointer.any_down())
            && !ctx.egui_wants_keyboard_input()
        {
            self.editor.end_gesture();
            // The next frame redraws the pose with the full sum of eq. 2 (see `Solver`).
            ctx.request_repaint();
        }
        if self.editor.progress().is_some() {
            ctx.request_repaint_after(std::time::Duration::from_millis(100));
        }
        let frame_ms = start.elapsed().as_secs_f64() * 1e3;
        self.times = FrameTimes {
            frame_ms: 0.8 * self.times.frame_ms + 0.2 * frame_ms,
            pose_ms: self.editor.solver().last_pose_ms,
            upload_ms: self.viewport.last_upload_ms,
        };
    }
}
