//! The side panel's posing section: what transforms turn about, the 3D cursor, the mirror.

use egui::DragValue;

use crate::app::model::editor::Editor;
use crate::app::model::mirror::{AXIS_NAMES, MirrorPlane, Partner};
use crate::app::model::pose_tools::Pivot;

pub fn posing_panel_ui(ui: &mut egui::Ui, editor: &mut Editor) {
    ui.strong("Posing");
    ui.label(format!(
        "{} of {} points selected",
        editor.selected().len(),
        editor.document().control_points.len()
    ));
    ui.horizontal(|ui| {
        ui.label("Pivot:");
        for pivot in Pivot::ALL {
            let current = editor.tools().pivot;
            if ui
                .selectable_label(current == pivot, pivot.name())
                .clicked()
            {
                editor.tools_mut().pivot = pivot;
            }
        }
    });
    ui.horizontal(|ui| {
        ui.label("3D cursor");
        let mut cursor = editor.tools().cursor.to_array();
        for (axis, value) in AXIS_NAMES.iter().zip(&mut cursor) {
            ui.add(DragValue::new(value).speed(0.01).prefix(format!("{axis} ")));
        }
        editor.tools_mut().cursor = glam::DVec3::from_array(cursor);
    })
    .response
    .on_hover_text("Shift + right click in the view places it");
    mirror_ui(ui, editor);
}

fn mirror_ui(ui: &mut egui::Ui, editor: &mut Editor) {
    let offset = editor.tools().mirror.offset();
    let mirror = &mut editor.tools_mut().mirror;
    ui.horizontal(|ui| {
        ui.checkbox(&mut mirror.enabled, "Mirror").on_hover_text(
            "Inserting a point inserts its mirror image too; moving, rotating or scaling \
                 points moves their partners by the mirrored transform",
        );
        for (axis, name) in AXIS_NAMES.iter().enumerate() {
            if ui.selectable_label(mirror.axis == axis, *name).clicked() {
                mirror.axis = axis;
            }
        }
    });
    if !mirror.enabled {
        return;
    }
    ui.horizontal(|ui| {
        ui.label("plane");
        let centred = mirror.plane == MirrorPlane::BoundsCentre;
        if ui.selectable_label(centred, "mesh centre").clicked() {
            mirror.plane = MirrorPlane::BoundsCentre;
        }
        let mut at = offset;
        let typed = ui.add(
            DragValue::new(&mut at)
                .speed(0.01)
                .prefix(format!("{} = ", AXIS_NAMES[mirror.axis])),
        );
        if typed.changed() {
            mirror.plane = MirrorPlane::At(at);
        }
    });
    let unpaired = mirror.reflection().map_or(0, |reflection| {
        reflection
            .partners(&editor.document().rest_points())
            .iter()
            .filter(|p| **p == Partner::Unpaired)
            .count()
    });
    if unpaired > 0 {
        ui.colored_label(
            ui.visuals().warn_fg_color,
            match unpaired {
                1 => "1 point has no mirror partner (drawn magenta)".to_owned(),
                n => format!("{n} points have no mirror partner (drawn magenta)"),
            },
        );
    }
}
