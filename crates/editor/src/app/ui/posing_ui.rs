//! The posing tools in the 3D view: what they do with the pointer (a transform under way, a
//! box being drawn, a gizmo handle pressed, the 3D cursor placed) and what they draw over it.

use egui::{Color32, FontId, Painter, Stroke, StrokeKind};
use glam::{DVec3, Vec2};

use super::box_select_ui::box_select_ui;
use super::gizmo::{AXIS_COLORS, gizmo_press, handle_under, paint_gizmo};
use super::transform_modal_ui::transform_modal_ui;
use crate::app::model::camera_control::world_per_pt;
use crate::app::model::editor::Editor;
use crate::app::model::picking::{marker_under, ray_through};
use crate::app::model::point_transform::{Constraint, View};
use crate::app::model::transform_modal::transform_pivot;
use crate::app::model::viewport::Viewport;

/// Gives the posing tools the pointer first; returns whether one took it this frame (the view
/// then neither orbits nor inserts nor drags a point).
pub fn posing_input(
    ui: &egui::Ui,
    response: &egui::Response,
    editor: &mut Editor,
    viewport: &mut Viewport,
) -> bool {
    if viewport.transform.is_some() {
        transform_modal_ui(ui, response, editor, viewport);
        return true;
    }
    if box_select_ui(ui, response, editor, viewport) {
        return true;
    }
    let rect = viewport.rect();
    let to_view = |p: egui::Pos2| Vec2::new(p.x - rect.min.x, p.y - rect.min.y);
    let (shift, pressed, origin) = ui.input(|i| {
        (
            i.modifiers.shift,
            i.pointer.primary_pressed(),
            i.pointer.press_origin().map(to_view),
        )
    });
    // A point's marker wins over a handle across it.
    if response.is_pointer_button_down_on()
        && pressed
        && let (Some(pivot), Some(press)) = (transform_pivot(editor), origin)
        && marker_under(
            &viewport.camera,
            viewport.size_pt,
            press,
            editor
                .document()
                .control_points
                .iter()
                .map(|p| p.deformed.as_vec3()),
        )
        .is_none()
        && gizmo_press(editor, viewport, pivot, press)
    {
        return true;
    }
    if response.secondary_clicked()
        && shift
        && let Some(at) = response.interact_pointer_pos().map(to_view)
    {
        place_cursor(editor, viewport, at);
        return true;
    }
    false
}

/// Shift + right click: the 3D cursor goes onto the surface under the pointer, or, off the
/// mesh, to the same depth as before under the pointer (as in Blender).
fn place_cursor(editor: &mut Editor, viewport: &Viewport, at: Vec2) {
    let ray = ray_through(&viewport.camera, viewport.size_pt, at);
    let cursor = match editor.hits(&ray).first() {
        Some(hit) => ray.at(hit.t),
        None => {
            let normal = (viewport.camera.rotation() * glam::Vec3::Z).as_dvec3();
            let current = editor.tools().cursor;
            let Some(hit) = ray.plane_hit(current, normal) else {
                return;
            };
            hit
        }
    };
    if cursor.is_finite() {
        editor.tools_mut().cursor = cursor;
    }
}

/// On screen, how long each axis of a selected point's tripod is drawn, in points.
const TRIPOD_LENGTH_PT: f32 = 18.0;

/// Each selected point's orientation as a small tripod of its turned X, Y and Z axes (in the
/// gizmo's colours), as Blender draws a bone's axes: what the R tool turned.
fn paint_orientations(
    painter: &Painter,
    editor: &Editor,
    viewport: &Viewport,
    on_screen: &impl Fn(DVec3) -> Option<egui::Pos2>,
) {
    let eye = viewport.camera.eye();
    for index in editor.selected().points() {
        let Some(point) = editor.document().control_points.get(index) else {
            continue;
        };
        let depth = (point.deformed.as_vec3() - eye).length();
        let length =
            f64::from(world_per_pt(&viewport.camera, viewport.size_pt.y, depth) * TRIPOD_LENGTH_PT);
        let Some(from) = on_screen(point.deformed) else {
            continue;
        };
        for (axis, color) in DVec3::AXES.into_iter().zip(AXIS_COLORS) {
            if let Some(to) = on_screen(point.deformed + point.rotation * axis * length) {
                painter.line_segment([from, to], Stroke::new(2.5, color));
            }
        }
    }
}

/// Draws the 3D cursor, the box being drawn, the gizmo or the transform's axis and header.
pub fn paint_posing(painter: &Painter, editor: &Editor, viewport: &Viewport, hover: Option<Vec2>) {
    let rect = viewport.rect();
    let view = View {
        camera: viewport.camera,
        size_pt: viewport.size_pt,
    };
    let on_screen = |p: DVec3| {
        viewport
            .camera
            .pixel_from_world(p.as_vec3(), viewport.size_pt)
            .map(|at| rect.min + egui::vec2(at.x, at.y))
    };
    if let Some(at) = on_screen(editor.tools().cursor) {
        painter.circle_stroke(at, 9.0, Stroke::new(2.0, Color32::from_rgb(230, 40, 40)));
        painter.circle_stroke(at, 9.0, Stroke::new(1.0, Color32::WHITE));
        for (a, b) in [(-14.0, -5.0), (5.0, 14.0)] {
            painter.line_segment(
                [at + egui::vec2(a, 0.0), at + egui::vec2(b, 0.0)],
                Stroke::new(1.0, Color32::BLACK),
            );
            painter.line_segment(
                [at + egui::vec2(0.0, a), at + egui::vec2(0.0, b)],
                Stroke::new(1.0, Color32::BLACK),
            );
        }
    }
    paint_orientations(painter, editor, viewport, &on_screen);
    if let Some(area) = viewport.box_select.rect() {
        let area = egui::Rect::from(area).translate(rect.min.to_vec2());
        painter.rect_filled(area, 0.0, Color32::from_white_alpha(20));
        painter.rect_stroke(
            area,
            0.0,
            Stroke::new(1.0, Color32::WHITE),
            StrokeKind::Inside,
        );
    }
    if viewport.box_select.armed {
        header(
            painter,
            rect,
            "Box select: drag a box (Shift+drag removes from the selection)",
        );
    }
    match &viewport.transform {
        Some(modal) => {
            let axis = match modal.constraint {
                Constraint::Axis(axis) => Some(axis),
                Constraint::Plane(_) | Constraint::Free => None,
            };
            // The axis through the pivot, across the whole view (its far ends may lie behind
            // the eye, so it is drawn along its direction on screen at the pivot).
            if let Some(axis) = axis {
                let step = 0.01 * f64::from(viewport.camera.distance);
                if let (Some(at), Some(next)) = (
                    on_screen(modal.pivot),
                    on_screen(modal.pivot + DVec3::AXES[axis] * step),
                ) && (next - at).length() > 1e-3
                {
                    let direction = (next - at).normalized() * (rect.width() + rect.height());
                    painter.line_segment(
                        [at - direction, at + direction],
                        Stroke::new(1.5, AXIS_COLORS[axis]),
                    );
                }
            }
            header(painter, rect, &modal.header());
        }
        None => {
            if let Some(pivot) = transform_pivot(editor) {
                let hovered = hover.and_then(|at| handle_under(&view, pivot, at));
                paint_gizmo(painter, rect.min, &view, pivot, hovered);
            }
        }
    }
}

fn header(painter: &Painter, rect: egui::Rect, text: &str) {
    let at = rect.left_top() + egui::vec2(10.0, 10.0);
    let galley =
        painter.layout_no_wrap(text.to_owned(), FontId::proportional(13.0), Color32::WHITE);
    let background = egui::Rect::from_min_size(at, galley.size()).expand(5.0);
    painter.rect_filled(background, 4.0, Color32::from_black_alpha(170));
    painter.galley(at, galley, Color32::WHITE);
}
