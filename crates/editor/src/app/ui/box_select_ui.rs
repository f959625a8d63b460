//! Box select, as Blender's: B and then a drag adds the points inside the box (Shift+drag
//! takes them away); without B, Ctrl+drag on empty space selects the points inside instead of
//! orbiting (Ctrl+Shift+drag adds them). The pointer's part; the state is `model::box_select`.

use egui::PointerButton;
use glam::Vec2;

use crate::app::model::box_select::{BoxMode, Dragging};
use crate::app::model::editor::Editor;
use crate::app::model::picking::marker_under;
use crate::app::model::selection::Selection;
use crate::app::model::viewport::Viewport;

/// Handles a box select in the view; returns whether it has the pointer this frame.
pub fn box_select_ui(
    ui: &egui::Ui,
    response: &egui::Response,
    editor: &mut Editor,
    viewport: &mut Viewport,
) -> bool {
    let rect = viewport.rect();
    let to_view = |p: egui::Pos2| Vec2::new(p.x - rect.min.x, p.y - rect.min.y);
    let (modifiers, origin, latest) = ui.input(|i| {
        (
            i.modifiers,
            i.pointer.press_origin().map(to_view),
            i.pointer.latest_pos().map(to_view),
        )
    });
    if response.drag_started_by(PointerButton::Primary)
        && let Some(from) = origin
    {
        let on_marker = marker_under(
            &viewport.camera,
            viewport.size_pt,
            from,
            editor
                .document()
                .control_points
                .iter()
                .map(|p| p.deformed.as_vec3()),
        );
        let mode = if viewport.box_select.armed {
            Some(if modifiers.shift {
                BoxMode::Remove
            } else {
                BoxMode::Add
            })
        } else if modifiers.command && on_marker.is_none() {
            Some(if modifiers.shift {
                BoxMode::Add
            } else {
                BoxMode::Replace
            })
        } else {
            None
        };
        if let Some(mode) = mode {
            viewport.box_select.armed = false;
            viewport.box_select.dragging = Some(Dragging {
                from,
                to: latest.unwrap_or(from),
                mode,
            });
        }
    }
    let Some(dragging) = &mut viewport.box_select.dragging else {
        return false;
    };
    if let Some(to) = latest {
        dragging.to = to;
    }
    if response.dragged_by(PointerButton::Primary) {
        return true;
    }
    let (mode, area) = (dragging.mode, viewport.box_select.rect());
    viewport.box_select.dragging = None;
    let Some(area) = area else {
        return true;
    };
    let inside: Vec<usize> = editor
        .document()
        .control_points
        .iter()
        .enumerate()
        .filter_map(|(index, point)| {
            let at = viewport
                .camera
                .pixel_from_world(point.deformed.as_vec3(), viewport.size_pt)?;
            area.contains(at).then_some(index)
        })
        .collect();
    let mut selection = match mode {
        BoxMode::Replace => Selection::default(),
        BoxMode::Add | BoxMode::Remove => editor.selected().clone(),
    };
    selection.extend(inside, mode == BoxMode::Remove);
    editor.set_selection(selection);
    true
}
