//! The eframe application: menus, panels, the 3D view, dialogs, shortcuts, dropped files,
//! screenshots, and the prompt before unsaved work is lost.
//!
//! The parts: this module holds the application's state, its commands and its frame;
//! `file_actions` what it does with files (opening, the dialogs' answers, saving, exports,
//! screenshots, dropped files); `menu_bar_ui` the menus, the status bar and the prompt.

mod file_actions;
mod menu_bar_ui;

use std::path::{Path, PathBuf};
use std::sync::{Arc, mpsc};
use std::time::Instant;

use cagefree_core::HandleMode;
use egui::ViewportCommand;

use super::file_dialogs::{FileAction, FileDialogs};
use super::help_ui::help_ui;
use super::shortcuts::{Command, pressed_commands};
use super::side_panel_ui::{FrameTimes, SidePanel, side_panel_ui};
use super::timeline_ui::timeline_ui;
use super::transform_modal_ui::start_transform;
use super::viewport_ui::viewport_ui;
use crate::app::model::background::{Wake, Waker};
use crate::app::model::editor::Editor;
use crate::app::model::point_transform::TransformKind;
use crate::app::model::recent_files::RecentFiles;
use crate::app::model::selection::Selection;
use crate::app::model::timeline::Timeline;
use crate::app::model::view_settings::ViewSettings;
use crate::app::model::viewport::Viewport;
use crate::render::ViewportRenderer;

/// A background task that finishes asks for a frame, so that its result shows at once.
impl Wake for egui::Context {
    fn wake(&self) {
        self.request_repaint();
    }
}

/// What background tasks wake: this window.
fn waker(ctx: &egui::Context) -> Waker {
    Some(Arc::new(ctx.clone()))
}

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
        let mut editor = Editor::with_default_scene(waker(&cc.egui_ctx), options.blocking)?;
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
                selection.all(self.editor.document().control_points.len());
                self.editor.set_selection(selection);
            }
            Command::Deselect => self.editor.set_selection(Selection::default()),
            Command::InvertSelection => {
                let mut selection = self.editor.selected().clone();
                selection.invert(self.editor.document().control_points.len());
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
                let next = match self.editor.document().handles {
                    HandleMode::Paper => HandleMode::Interpolating,
                    HandleMode::Interpolating => HandleMode::Paper,
                };
                self.editor.set_mode(next);
            }
            Command::Help => self.show_help ^= true,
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

impl eframe::App for EditorApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let start = Instant::now();
        let ctx = ui.ctx().clone();
        self.editor.poll_background();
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
        if self.timeline.tick(&mut self.editor) {
            ctx.request_repaint();
        }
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
