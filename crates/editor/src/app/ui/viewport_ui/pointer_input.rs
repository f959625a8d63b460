//! The pointer in the 3D view: camera navigation, hovering, clicks that select or insert, point
//! drags on the plane through the point facing the camera, and the context menu.

use egui::{PointerButton, Rect};
use glam::{DVec3, Vec2, Vec3};

use crate::app::model::camera_control::{orbit, pan, scroll_zoom_factor, world_per_pt, zoom};
use crate::app::model::editor::Editor;
use crate::app::model::picking::{insertion_point, marker_under, ray_through};
use crate::app::model::viewport::{PointDrag, Viewport};
use crate::app::ui::posing_ui::posing_input;
use crate::render::OrbitCamera;

pub(super) fn handle_input(
    ui: &egui::Ui,
    response: &egui::Response,
    rect: Rect,
    editor: &mut Editor,
    viewport: &mut Viewport,
) {
    let size_pt = viewport.size_pt;
    let to_view = |pos: egui::Pos2| Vec2::new(pos.x - rect.min.x, pos.y - rect.min.y);
    let (modifiers, pointer_delta, scroll, pinch) = ui.input(|i| {
        (
            i.modifiers,
            i.pointer.delta(),
            i.smooth_scroll_delta,
            i.zoom_delta(),
        )
    });
    let pointer = response.hover_pos().map(to_view);

    if viewport.drag.is_none() && !response.dragged() {
        viewport.hovered = pointer.and_then(|pointer| {
            let positions = editor
                .document()
                .control_points
                .iter()
                .map(|p| p.deformed.as_vec3());
            marker_under(&viewport.camera, size_pt, pointer, positions)
        });
    }

    if response.hovered() {
        if scroll.y != 0.0 {
            zoom(&mut viewport.camera, scroll_zoom_factor(scroll.y));
        }
        if pinch != 1.0 {
            zoom(&mut viewport.camera, pinch);
        }
    }

    if posing_input(ui, response, editor, viewport) {
        return;
    }
    let delta = Vec2::new(pointer_delta.x, pointer_delta.y);
    // What is under the cursor where the button went down: a slow frame may see the press and
    // the first moves together, when the cursor has already left the marker.
    let press_origin = ui.input(|i| i.pointer.press_origin()).map(to_view);
    let camera = viewport.camera;
    let marker_at = |editor: &Editor, at: Vec2| {
        let positions = editor
            .document()
            .control_points
            .iter()
            .map(|p| p.deformed.as_vec3());
        marker_under(&camera, size_pt, at, positions)
    };
    if response.is_pointer_button_down_on()
        && ui.input(|i| i.pointer.primary_pressed())
        && let Some(index) = press_origin.and_then(|origin| marker_at(editor, origin))
    {
        editor.prepare_drag(&[index]);
    }
    let grabbed = if response.drag_started_by(PointerButton::Primary) {
        press_origin.and_then(|origin| Some((origin, marker_at(editor, origin)?)))
    } else {
        None
    };
    if let Some((origin, index)) = grabbed {
        let position = editor.document().control_points[index].deformed.as_vec3();
        let on_plane = drag_plane_hit(&viewport.camera, size_pt, origin, position);
        viewport.drag = Some(PointDrag {
            index,
            grab_offset: on_plane.map_or(Vec3::ZERO, |hit| position - hit),
        });
        viewport.hovered = Some(index);
        editor.select(Some(index));
    }
    if let Some(drag) = viewport.drag {
        if response.dragged_by(PointerButton::Primary) {
            if let Some(pointer) = ui.input(|i| i.pointer.latest_pos()).map(to_view) {
                drag_point(editor, viewport, drag, pointer, delta, modifiers.shift);
            }
        } else {
            viewport.drag = None;
            editor.end_gesture();
        }
    } else if response.dragged_by(PointerButton::Primary)
        || (response.dragged_by(PointerButton::Middle) && !modifiers.shift)
    {
        orbit(&mut viewport.camera, delta);
    } else if response.dragged_by(PointerButton::Secondary)
        || (response.dragged_by(PointerButton::Middle) && modifiers.shift)
    {
        pan(&mut viewport.camera, delta, size_pt.y);
    }

    if response.clicked_by(PointerButton::Primary)
        && let Some(at) = response.interact_pointer_pos().map(to_view)
    {
        let on_marker = marker_at(editor, at);
        click(editor, viewport, at, on_marker, modifiers.shift);
        viewport.box_select.armed = false;
    }
    if response.secondary_clicked() {
        viewport.context_point = viewport.hovered.or(editor.selection());
    }
    response.context_menu(|ui| context_menu_ui(ui, editor, viewport));
}

/// A click selects the point under the cursor (with Shift, adds it to the selection or takes
/// it away), or inserts one on the surface (with Shift, in the middle of the model's
/// thickness), or clears the selection on empty space.
fn click(
    editor: &mut Editor,
    viewport: &Viewport,
    pointer: Vec2,
    on_marker: Option<usize>,
    shift: bool,
) {
    if let Some(index) = on_marker {
        if shift {
            let mut selection = editor.selected().clone();
            selection.toggle(index);
            editor.set_selection(selection);
        } else {
            editor.select(Some(index));
        }
        return;
    }
    let through_thickness = shift;
    let ray = ray_through(&viewport.camera, viewport.size_pt, pointer);
    let hits = editor.hits(&ray);
    let tolerance = editor
        .document()
        .mesh
        .bounds()
        .map_or(1e-9, |(lo, hi)| 1e-7 * lo.distance(hi));
    match insertion_point(&hits, &ray, through_thickness, tolerance) {
        Some(position) => editor.insert_point(position),
        None => editor.select(None),
    }
}

/// Where the ray through `pointer` meets the plane through `point` facing the camera.
fn drag_plane_hit(camera: &OrbitCamera, size_pt: Vec2, pointer: Vec2, point: Vec3) -> Option<Vec3> {
    let normal = (camera.rotation() * Vec3::NEG_Z).as_dvec3();
    let hit = ray_through(camera, size_pt, pointer).plane_hit(point.as_dvec3(), normal)?;
    Some(hit.as_vec3())
}

/// Moves the dragged point: in the view plane under the cursor, or with `along_view` towards
/// (drag down) or away from (drag up) the eye.
fn drag_point(
    editor: &mut Editor,
    viewport: &Viewport,
    drag: PointDrag,
    pointer: Vec2,
    delta: Vec2,
    along_view: bool,
) {
    let Some(current) = editor
        .document()
        .control_points
        .get(drag.index)
        .map(|p| p.deformed)
    else {
        return;
    };
    let camera = &viewport.camera;
    let current_f32 = current.as_vec3();
    let next: DVec3 = if along_view {
        let forward = camera.rotation() * Vec3::NEG_Z;
        let depth = (current_f32 - camera.eye())
            .dot(forward)
            .max(camera.distance * 0.01);
        let scale = world_per_pt(camera, viewport.size_pt.y, depth);
        current + (forward * (-delta.y * scale)).as_dvec3()
    } else {
        match drag_plane_hit(camera, viewport.size_pt, pointer, current_f32) {
            Some(hit) => (hit + drag.grab_offset).as_dvec3(),
            None => return,
        }
    };
    editor.set_deformed(drag.index, next);
}

fn context_menu_ui(ui: &mut egui::Ui, editor: &mut Editor, viewport: &mut Viewport) {
    if let Some(index) = viewport
        .context_point
        .filter(|&i| i < editor.document().control_points.len())
    {
        ui.label(format!("Point {index}"));
        if ui.button("Select").clicked() {
            editor.select(Some(index));
            ui.close();
        }
        if ui.button("Reset to rest position").clicked() {
            editor.reset_point(index);
            ui.close();
        }
        if ui.button("Delete").clicked() {
            editor.delete_point(index);
            ui.close();
        }
        ui.separator();
    }
    if ui.button("Frame all (F)").clicked() {
        viewport.frame_requested = true;
        ui.close();
    }
    if ui.button("Reset all points").clicked() {
        editor.reset_all();
        ui.close();
    }
}
