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
                ui.strong("Moving, rotating and scaling the selection (G, R, S)");
                ui.label(
                    "As in Blender: the mouse drives the transform; X, Y or Z holds it to that \
                     global axis, Shift+X/Y/Z to the plane without it (a rotation in a plane \
                     turns about its normal), and pressing the same key again frees it. Type a \
                     number for the amount (a distance, degrees, a factor; - negates, \
                     Backspace erases): R Z 90 Enter turns a quarter turn about Z. Enter or a \
                     left click confirm, Esc or a right click put everything back. Rotations \
                     and scales turn about the selection's median point or the 3D cursor \
                     (side panel). A whole transform is one undo step. Alt+G puts the \
                     selected points back at rest (A, then Alt+G: all of them).",
                );
                ui.add_space(4.0);
                ui.strong("Mirror");
                ui.label(
                    "With the mirror on (side panel), points whose mirror images lie on each \
                     other are paired; inserting a point inserts its mirror image too (unless \
                     it lies on the plane), and moving points moves their partners by the \
                     mirrored transform. Points without a partner are drawn magenta.",
                );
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
