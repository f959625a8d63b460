//! The pose library's menu in the timeline bar: store the current pose under a name, apply a
//! stored one to the selection or to every point, remove one.

use crate::app::model::editor::Editor;
use crate::app::model::pose_library::PoseLibrary;

/// The library's menu in the timeline bar.
pub fn pose_library_ui(ui: &mut egui::Ui, editor: &mut Editor, library: &mut PoseLibrary) {
    ui.menu_button("Pose library", |ui| {
        ui.horizontal(|ui| {
            ui.add(egui::TextEdit::singleline(&mut library.new_name).hint_text("name"));
            if ui.button("Store current pose").clicked() {
                let name = std::mem::take(&mut library.new_name);
                library.store(editor, &name);
            }
        });
        if library.poses.is_empty() {
            ui.weak("no poses yet");
        }
        let mut apply = None;
        let mut remove = None;
        for (index, pose) in library.poses.iter().enumerate() {
            ui.horizontal(|ui| {
                ui.label(&pose.name);
                if ui.button("Apply to selection").clicked() {
                    apply = Some((index, false));
                }
                if ui.button("Apply to all").clicked() {
                    apply = Some((index, true));
                }
                if ui.small_button("Remove").clicked() {
                    remove = Some(index);
                }
            });
        }
        if let Some((index, all)) = apply {
            library.apply(editor, index, all);
        }
        if let Some(index) = remove {
            library.poses.remove(index);
        }
    });
}
