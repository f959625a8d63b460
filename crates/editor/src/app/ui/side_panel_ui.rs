//! The side panel: handle mode, the paper's Table 1 columns live, warnings, the control points in
//! insertion order with numeric editing, and numeric insertion.

use cagefree_core::HandleMode;
use cagefree_core::posing::{POOR_CELL_QUALITY, PointKind};
use egui::{DragValue, RichText};
use glam::DVec3;

use super::posing_panel_ui::posing_panel_ui;
use crate::app::model::editor::Editor;

/// Timings of the last frame, shown so a user can see what dragging costs.
#[derive(Clone, Copy, Debug, Default)]
pub struct FrameTimes {
    /// Whole UI frame on the CPU, smoothed.
    pub frame_ms: f64,
    /// Eq. 2 and normals of the last pose change.
    pub pose_ms: f64,
    /// Vertex upload to the GPU.
    pub upload_ms: f64,
}

/// State of the panel's own fields.
#[derive(Debug, Default)]
pub struct SidePanel {
    /// The position typed for a numeric insertion.
    new_point: [f64; 3],
}

pub fn side_panel_ui(
    ui: &mut egui::Ui,
    editor: &mut Editor,
    panel: &mut SidePanel,
    times: FrameTimes,
) {
    egui::ScrollArea::vertical().show(ui, |ui| {
        document_ui(ui, editor);
        ui.separator();
        statistics_ui(ui, editor, times);
        ui.separator();
        posing_panel_ui(ui, editor);
        ui.separator();
        points_ui(ui, editor);
        ui.separator();
        insert_ui(ui, editor, panel);
    });
}

fn document_ui(ui: &mut egui::Ui, editor: &mut Editor) {
    let title = editor.document().mesh_origin.name();
    let unsaved = if editor.has_unsaved_changes() {
        " •"
    } else {
        ""
    };
    ui.heading(format!("{title}{unsaved}"));
    if let Some(path) = editor.scene_path() {
        ui.weak(format!("scene: {}", path.display()));
    }
    if let Some((label, elapsed)) = editor.progress() {
        ui.horizontal(|ui| {
            ui.spinner();
            ui.label(format!("{label}… {:.1} s", elapsed.as_secs_f64()));
        });
    }
    ui.horizontal(|ui| {
        ui.label("Handles:");
        let current = editor.document().handles;
        for mode in HandleMode::ALL {
            if ui.selectable_label(current == mode, mode.name()).clicked() && current != mode {
                editor.set_mode(mode);
            }
        }
    })
    .response
    .on_hover_text(
        "paper: eq. 2 as written (the mesh near an interior point moves about half as far as \
         the point). interpolating: the mesh at an interior point follows it exactly.",
    );
    super::coordinates_ui::coordinates_ui(ui, editor);
}

fn statistics_ui(ui: &mut egui::Ui, editor: &mut Editor, times: FrameTimes) {
    let vertex_count = editor.document().mesh.vertex_count();
    let point_count = editor.document().control_points.len();
    let Some(engine) = editor.solver().engine(editor.document()) else {
        ui.label(format!(
            "{vertex_count} model points, {point_count} control points"
        ));
        ui.weak("Coordinates are being computed…");
        return;
    };
    let timings = engine.timings();
    let interior = engine.interior_count();
    let convexes = engine.convex_count();
    let outside = engine.outside_count();
    let quality = engine.worst_cell_quality();
    let memory_mib = engine.coordinates_memory_bytes() as f64 / (1024.0 * 1024.0);
    egui::Grid::new("table 1")
        .num_columns(2)
        .striped(true)
        .show(ui, |ui| {
            let mut row = |name: &str, value: String| {
                ui.label(name);
                ui.monospace(value);
                ui.end_row();
            };
            row("Model points", vertex_count.to_string());
            row("|Q|", point_count.to_string());
            row("Interior Q", interior.to_string());
            row("Convexes", convexes.to_string());
            row(
                "Worst cell quality",
                quality.map_or_else(|| "-".to_owned(), |q| format!("{q:.3}")),
            );
            row(
                "Connectivity (ms)",
                format!("{:.3}", timings.connectivity_ms),
            );
            row("GBC (ms)", format!("{:.1}", timings.gbc_ms));
            row("Coordinates (MiB)", format!("{memory_mib:.1}"));
            row("Frame (ms)", format!("{:.1}", times.frame_ms));
            row("Eq. 2 + normals (ms)", format!("{:.1}", times.pose_ms));
            row("Upload (ms)", format!("{:.1}", times.upload_ms));
        });
    if quality.is_some_and(|q| q < POOR_CELL_QUALITY) {
        ui.colored_label(
            ui.visuals().warn_fg_color,
            "Warning: a cell of partition 1 is poorly shaped: the coordinates ramp steeply across \
             it. Move interior points away from the hull's faces and from each other.",
        );
    }
    if outside > 0 {
        ui.colored_label(
            ui.visuals().warn_fg_color,
            format!(
                "Warning: {outside} vertices lie outside the hull of the control points: they follow \
                 a continuous extension, not the paper's coordinates."
            ),
        );
        if ui
            .button("Add 8 surrounding points")
            .on_hover_text("Adds the corners of the mesh's bounding box, grown by a margin")
            .clicked()
        {
            editor.add_surrounding_points();
        }
    }
}

/// What a row of the points list asks for; applied after the list is drawn, since it may
/// change the list.
#[derive(Clone, Copy, Debug)]
enum RowAction {
    Select(usize),
    Toggle(usize),
    Reorder { from: usize, to: usize },
    Reset(usize),
    Delete(usize),
}

fn points_ui(ui: &mut egui::Ui, editor: &mut Editor) {
    ui.horizontal(|ui| {
        ui.strong("Control points");
        ui.weak("(insertion order = partition order)");
    });
    let kinds: Vec<Option<PointKind>> = {
        let engine = editor.solver().engine(editor.document());
        (0..editor.document().control_points.len())
            .map(|i| engine.map(|engine| engine.point_kind(i)))
            .collect()
    };
    let count = kinds.len();
    let mut action = None;
    for (index, kind) in kinds.into_iter().enumerate() {
        let point = editor.document().control_points[index];
        let moved = !point.is_at_rest();
        ui.horizontal(|ui| {
            let kind_name = match kind {
                Some(PointKind::Hull) => "hull",
                Some(PointKind::Interior) => "interior",
                None => "…",
            };
            // One width for every row, whatever its kind and state, so that the buttons line up
            // and moving a point never widens the panel (and shrinks the viewport).
            let text = format!(
                "{index:>2}  {kind_name:<8} {}",
                if moved { '*' } else { ' ' }
            );
            let selected = editor.selected().contains(index);
            let label = ui
                .selectable_label(selected, RichText::new(text).monospace())
                .on_hover_text(if moved {
                    "* moved from its rest position (Reset puts it back)"
                } else {
                    "at its rest position"
                });
            if label.clicked() {
                action = Some(if ui.input(|i| i.modifiers.shift) {
                    RowAction::Toggle(index)
                } else {
                    RowAction::Select(index)
                });
            }
            if ui
                .add_enabled(index > 0, egui::Button::new("Up").small())
                .on_hover_text("Earlier in the partition order")
                .clicked()
            {
                action = Some(RowAction::Reorder {
                    from: index,
                    to: index - 1,
                });
            }
            if ui
                .add_enabled(index + 1 < count, egui::Button::new("Down").small())
                .on_hover_text("Later in the partition order")
                .clicked()
            {
                action = Some(RowAction::Reorder {
                    from: index,
                    to: index + 1,
                });
            }
            if ui
                .add_enabled(moved, egui::Button::new("Reset").small())
                .clicked()
            {
                action = Some(RowAction::Reset(index));
            }
            if ui.small_button("Delete").clicked() {
                action = Some(RowAction::Delete(index));
            }
        });
        if editor.selection() == Some(index) {
            selected_point_ui(ui, editor, index);
        }
    }
    match action {
        Some(RowAction::Select(index)) => editor.select(Some(index)),
        Some(RowAction::Toggle(index)) => {
            let mut selection = editor.selected().clone();
            selection.toggle(index);
            editor.set_selection(selection);
        }
        Some(RowAction::Reorder { from, to }) => editor.reorder_point(from, to),
        Some(RowAction::Reset(index)) => editor.reset_point(index),
        Some(RowAction::Delete(index)) => editor.delete_point(index),
        None => {}
    }
    ui.horizontal(|ui| {
        if ui.button("Reset all").clicked() {
            editor.reset_all();
        }
    });
}

/// Numeric editing of the selected point's position (one undo step per edit).
fn selected_point_ui(ui: &mut egui::Ui, editor: &mut Editor, index: usize) {
    let point = editor.document().control_points[index];
    // Scaled by the control points' extent, which encloses the mesh: the mesh's own bounds would
    // be a pass over every vertex in every frame that shows this.
    let points = &editor.document().control_points;
    let (lo, hi) = points.iter().fold((point.rest, point.rest), |(lo, hi), p| {
        (lo.min(p.rest), hi.max(p.rest))
    });
    let speed = (0.002 * lo.distance(hi)).max(1e-6);
    ui.indent("selected point", |ui| {
        let mut deformed = point.deformed.to_array();
        let mut changed = false;
        ui.horizontal(|ui| {
            ui.label("position");
            for (axis, value) in ["x", "y", "z"].iter().zip(&mut deformed) {
                changed |= ui
                    .add(
                        DragValue::new(value)
                            .speed(speed)
                            .prefix(format!("{axis} ")),
                    )
                    .changed();
            }
        });
        if changed {
            editor.set_deformed(index, DVec3::from_array(deformed));
        }
        ui.weak(format!(
            "rest ({:.4}, {:.4}, {:.4})",
            point.rest.x, point.rest.y, point.rest.z
        ));
    });
}

fn insert_ui(ui: &mut egui::Ui, editor: &mut Editor, panel: &mut SidePanel) {
    ui.strong("Insert a point at");
    ui.horizontal(|ui| {
        for (axis, value) in ["x", "y", "z"].iter().zip(&mut panel.new_point) {
            ui.add(DragValue::new(value).speed(0.01).prefix(format!("{axis} ")));
        }
        if ui.button("Insert").clicked() {
            editor.insert_point(DVec3::from_array(panel.new_point));
        }
    });
    ui.weak("Or click the mesh (Shift: inside it).");
}
