//! The help window: every shortcut and gesture, and what structural edits do to a posed mesh.

use super::shortcuts::{Command, GESTURES, SHORTCUTS, shortcut_text};

pub fn help_ui(ctx: &egui::Context, open: &mut bool) {
    egui::Window::new("Help")
        .open(open)
        .default_width(560.0)
        .default_height(620.0)
        .show(ctx, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                ui.strong("Mouse and trackpad");
                egui::Grid::new("gestures").striped(true).show(ui, |ui| {
                    for (gesture, what) in GESTURES {
                        ui.label(*gesture);
                        ui.label(*what);
                        ui.end_row();
                    }
                });
                ui.add_space(8.0);
                ui.strong("Keyboard");
                egui::Grid::new("shortcuts").striped(true).show(ui, |ui| {
                    // In the order of the commands, not of the matching table.
                    let mut commands: Vec<Command> = SHORTCUTS.iter().map(|(c, _)| *c).collect();
                    commands.sort();
                    commands.dedup();
                    for command in commands {
                        ui.monospace(shortcut_text(ctx, command));
                        ui.label(command.description());
                        ui.end_row();
                    }
                });
                ui.add_space(8.0);
                ui.strong("Inserting, deleting or reordering while the mesh is deformed");
                ui.label(
                    "The current shape becomes the new rest shape: every point's rest position \
                     becomes where it was dragged, the mesh keeps exactly the shape on screen, \
                     and the coordinates are recomputed for it. Nothing jumps. Undo brings back \
                     the previous rest shape and pose.",
                );
                ui.add_space(4.0);
                ui.strong("Handles");
                ui.label(
                    "paper: eq. 2 as written; the mesh near an interior point moves about half \
                     as far as the point. interpolating: interior points are solved for so the \
                     mesh at each one follows it exactly.",
                );
            });
        });
}
