//! A small transform gizmo for mouse-only posing: three move arrows and three rotation rings at
//! the pivot of the selection. Dragging an arrow is G with that axis, dragging a ring R about
//! it; letting go confirms, as Blender's gizmos do.

use egui::{Color32, Painter, Pos2, Stroke};
use glam::{DVec3, Vec2};

use crate::app::model::camera_control::world_per_pt;
use crate::app::model::editor::Editor;
use crate::app::model::point_transform::{Constraint, TransformKind, View};
use crate::app::model::transform_modal::TransformModal;
use crate::app::model::viewport::Viewport;

/// On-screen length of an arrow and radius of a ring.
const ARROW_PT: f32 = 70.0;
const RING_PT: f32 = 48.0;
/// How close to a handle, in points, a press still takes it.
const GRAB_PT: f32 = 6.0;
/// The arrows start this far from the pivot, so that a press on a point's marker there drags
/// the point.
const ARROW_START_PT: f32 = 14.0;
const RING_SEGMENTS: usize = 64;

pub const AXIS_COLORS: [Color32; 3] = [
    Color32::from_rgb(235, 70, 80),
    Color32::from_rgb(120, 210, 60),
    Color32::from_rgb(70, 140, 255),
];

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Handle {
    Arrow(usize),
    Ring(usize),
}

/// The gizmo as it appears on screen (view points).
struct Shapes {
    centre: Vec2,
    arrow_tips: [Option<Vec2>; 3],
    rings: [Vec<Vec2>; 3],
}

impl Shapes {
    /// Where the arrow to `tip` starts.
    fn arrow_start(&self, tip: Vec2) -> Vec2 {
        self.centre + (tip - self.centre).normalize_or_zero() * ARROW_START_PT
    }
}

fn shapes(view: &View, pivot: DVec3) -> Option<Shapes> {
    let camera = &view.camera;
    let centre = camera.pixel_from_world(pivot.as_vec3(), view.size_pt)?;
    let depth = (pivot.as_vec3() - camera.eye()).length();
    let per_pt = f64::from(world_per_pt(camera, view.size_pt.y, depth));
    let project = |p: DVec3| camera.pixel_from_world(p.as_vec3(), view.size_pt);
    let arrow_tips = std::array::from_fn(|axis| {
        project(pivot + DVec3::AXES[axis] * (per_pt * f64::from(ARROW_PT)))
    });
    let rings = std::array::from_fn(|axis| {
        let (u, v) = (DVec3::AXES[(axis + 1) % 3], DVec3::AXES[(axis + 2) % 3]);
        (0..=RING_SEGMENTS)
            .filter_map(|s| {
                let angle = std::f64::consts::TAU * s as f64 / RING_SEGMENTS as f64;
                let offset = (u * angle.cos() + v * angle.sin()) * (per_pt * f64::from(RING_PT));
                project(pivot + offset)
            })
            .collect()
    });
    Some(Shapes {
        centre,
        arrow_tips,
        rings,
    })
}

fn distance_to_segment(p: Vec2, a: Vec2, b: Vec2) -> f32 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_squared().max(1e-6)).clamp(0.0, 1.0);
    p.distance(a + t * ab)
}

/// The handle under `pointer`: arrows win over rings where they cross.
pub fn handle_under(view: &View, pivot: DVec3, pointer: Vec2) -> Option<Handle> {
    let shapes = shapes(view, pivot)?;
    let arrow = (0..3)
        .filter_map(|axis| {
            let tip = shapes.arrow_tips[axis]?;
            Some((
                axis,
                distance_to_segment(pointer, shapes.arrow_start(tip), tip),
            ))
        })
        .filter(|(_, d)| *d <= GRAB_PT)
        .min_by(|a, b| a.1.total_cmp(&b.1));
    if let Some((axis, _)) = arrow {
        return Some(Handle::Arrow(axis));
    }
    (0..3)
        .filter_map(|axis| {
            let distance = shapes.rings[axis]
                .windows(2)
                .map(|w| distance_to_segment(pointer, w[0], w[1]))
                .fold(f32::INFINITY, f32::min);
            (distance <= GRAB_PT).then_some((axis, distance))
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(axis, _)| Handle::Ring(axis))
}

/// Draws the gizmo at `pivot`, `hovered` highlighted; `origin` is the view's top left.
pub fn paint_gizmo(
    painter: &Painter,
    origin: Pos2,
    view: &View,
    pivot: DVec3,
    hovered: Option<Handle>,
) {
    let Some(shapes) = shapes(view, pivot) else {
        return;
    };
    let at = |p: Vec2| origin + egui::vec2(p.x, p.y);
    let width = |handle| if hovered == Some(handle) { 4.0 } else { 2.0 };
    for (axis, (ring, color)) in shapes.rings.iter().zip(AXIS_COLORS).enumerate() {
        let points: Vec<Pos2> = ring.iter().map(|&p| at(p)).collect();
        painter.add(egui::Shape::line(
            points,
            Stroke::new(width(Handle::Ring(axis)), color.gamma_multiply(0.8)),
        ));
    }
    for (axis, (tip, color)) in shapes.arrow_tips.iter().zip(AXIS_COLORS).enumerate() {
        let Some(tip) = *tip else {
            continue;
        };
        let stroke = Stroke::new(width(Handle::Arrow(axis)), color);
        painter.line_segment([at(shapes.arrow_start(tip)), at(tip)], stroke);
        let direction = (tip - shapes.centre).normalize_or_zero();
        let side = Vec2::new(-direction.y, direction.x);
        let head = [tip + direction * 8.0, tip + side * 5.0, tip - side * 5.0];
        painter.add(egui::Shape::convex_polygon(
            head.iter().map(|&p| at(p)).collect(),
            color,
            Stroke::NONE,
        ));
    }
}

/// A press on a handle starts its transform, which ends when the button is let go. Returns
/// whether it did.
pub fn gizmo_press(
    editor: &mut Editor,
    viewport: &mut Viewport,
    pivot: DVec3,
    press: Vec2,
) -> bool {
    let view = View {
        camera: viewport.camera,
        size_pt: viewport.size_pt,
    };
    let Some(handle) = handle_under(&view, pivot, press) else {
        return false;
    };
    let (kind, axis) = match handle {
        Handle::Arrow(axis) => (TransformKind::Grab, axis),
        Handle::Ring(axis) => (TransformKind::Rotate, axis),
    };
    viewport.transform = TransformModal::start(editor, kind, press).map(|mut modal| {
        modal.constraint = Constraint::Axis(axis);
        modal.ends_on_release = true;
        modal
    });
    viewport.transform.is_some()
}
