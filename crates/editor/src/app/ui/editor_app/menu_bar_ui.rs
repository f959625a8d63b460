//! The menu bar, the status bar and the prompt before unsaved work is lost.

use cagefree_core::HandleMode;
use egui::{Id, Modal, ViewportCommand};

use super::{Discarding, EditorApp};
use crate::app::ui::file_dialogs::FileAction;
use crate::app::ui::shortcuts::{Command, shortcut_text};

impl EditorApp {
    pub(super) fn menu_bar_ui(&mut self, ui: &mut egui::Ui) {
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
                    crate::app::model::camera_control::AxisView::Front,
                    crate::app::model::camera_control::AxisView::Back,
                    crate::app::model::camera_control::AxisView::Right,
                    crate::app::model::camera_control::AxisView::Left,
                    crate::app::model::camera_control::AxisView::Top,
                    crate::app::model::camera_control::AxisView::Bottom,
                ] {
                    item(ui, Command::View(view), &mut run);
                }
            });
            ui.menu_button("Handles", |ui| {
                let current = self.editor.document().handles;
                for mode in HandleMode::ALL {
                    if ui.radio(current == mode, mode.name()).clicked() && current != mode {
                        self.editor.set_mode(mode);
                    }
                }
                ui.separator();
                crate::app::ui::coordinates_ui::coordinates_menu_ui(ui, &mut self.editor);
            });
            ui.menu_button("Help", |ui| item(ui, Command::Help, &mut run));
        });
        if let Some(command) = run {
            self.run_command(&ctx, command);
        }
    }

    pub(super) fn status_bar_ui(&mut self, ui: &mut egui::Ui) {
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
    pub(super) fn discard_prompt_ui(&mut self, ctx: &egui::Context) {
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
