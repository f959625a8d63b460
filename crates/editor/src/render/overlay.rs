//! Text and legends over the 3D view, painted with egui. The editor paints them on its viewport,
//! headless rendering on an offscreen egui pass, so a screenshot and the window look alike.

use std::f32::consts::FRAC_PI_2;

use egui::epaint::TextShape;
use egui::{Align2, Color32, FontId, Painter, Pos2, Rect, Stroke, StrokeKind, Vec2, pos2, vec2};

use super::camera::OrbitCamera;
use super::colormap;
use super::palette;
use super::render_options::RenderOptions;
use super::scene_geometry::{Heatmap, Marker, SceneGeometry};

const TEXT: Color32 = Color32::from_gray(235);
const PANEL_FILL: Color32 = Color32::from_black_alpha(160);
const TICK_COUNT: usize = 5;
const GRADIENT_STEPS: usize = 64;

/// Everything the overlay shows for `geometry` drawn with `options` into `view_rect`.
pub fn paint_overlay(
    painter: &Painter,
    view_rect: Rect,
    geometry: &SceneGeometry<'_>,
    options: &RenderOptions,
) {
    if options.marker_labels {
        paint_marker_labels(painter, view_rect, &options.camera, geometry.control_points);
    }
    if let Some(heatmap) = &geometry.heatmap {
        paint_legend(painter, view_rect, heatmap);
    }
}

/// The colorbar of `heatmap` at the right edge of `view_rect`: tick values on its left, the title
/// along its right side (as in matplotlib), so the legend stays a narrow column.
pub fn paint_legend(painter: &Painter, view_rect: Rect, heatmap: &Heatmap<'_>) {
    let [low, high] = heatmap.value_range;
    let font = FontId::proportional(12.0);
    let margin = 12.0;
    let padding = 6.0;
    let gap = 5.0;
    let bar_size = vec2(14.0, (0.45 * view_rect.height()).clamp(60.0, 260.0));
    let title = painter.layout_no_wrap(heatmap.label.to_owned(), font.clone(), TEXT);
    let ticks: Vec<_> = (0..TICK_COUNT)
        .map(|i| {
            let t = i as f32 / (TICK_COUNT - 1) as f32;
            let text = format_value(low + t * (high - low), high - low);
            (t, painter.layout_no_wrap(text, font.clone(), TEXT))
        })
        .collect();
    let tick_width = ticks
        .iter()
        .map(|(_, galley)| galley.size().x)
        .fold(0.0_f32, f32::max);
    // The rotated title runs along the bar: its height becomes a width.
    let content_size = vec2(
        tick_width + gap + bar_size.x + gap + title.size().y,
        bar_size.y.max(title.size().x),
    );
    let content = Rect::from_min_size(
        pos2(
            view_rect.right() - margin - padding - content_size.x,
            view_rect.center().y - 0.5 * content_size.y,
        ),
        content_size,
    );
    painter.rect_filled(content.expand(padding), 5.0, PANEL_FILL);
    let bar = Rect::from_center_size(
        pos2(
            content.left() + tick_width + gap + 0.5 * bar_size.x,
            content.center().y,
        ),
        bar_size,
    );
    painter.add(gradient_mesh(bar));
    painter.rect_stroke(bar, 0.0, Stroke::new(1.0, TEXT), StrokeKind::Outside);
    for (t, galley) in ticks {
        let y = bar.bottom() - t * bar.height();
        painter.line_segment(
            [pos2(bar.left() - 3.0, y), pos2(bar.left(), y)],
            Stroke::new(1.0, TEXT),
        );
        let rect = Align2::RIGHT_CENTER.anchor_size(pos2(bar.left() - gap, y), galley.size());
        painter.galley(rect.min, galley, TEXT);
    }
    // Rotated a quarter turn anticlockwise about its top left corner, reading upwards.
    let title_origin = pos2(bar.right() + gap, content.center().y + 0.5 * title.size().x);
    painter.add(TextShape::new(title_origin, title, TEXT).with_angle(-FRAC_PI_2));
}

/// Each marker's number beside it.
pub fn paint_marker_labels(
    painter: &Painter,
    view_rect: Rect,
    camera: &OrbitCamera,
    markers: &[Marker],
) {
    let font = FontId::proportional(11.0);
    let size_pt = glam::Vec2::new(view_rect.width(), view_rect.height());
    for marker in markers {
        let Some(at) = camera.pixel_from_world(marker.position, size_pt) else {
            continue;
        };
        let offset = palette::marker_radius_pt(marker.kind) + 1.0;
        let anchor = view_rect.min + vec2(at.x + offset, at.y - offset);
        let text = marker.label.to_string();
        painter.text(
            anchor + Vec2::splat(1.0),
            Align2::LEFT_BOTTOM,
            &text,
            font.clone(),
            Color32::BLACK,
        );
        painter.text(anchor, Align2::LEFT_BOTTOM, &text, font.clone(), TEXT);
    }
}

/// The colormap from `rect`'s bottom (low values) to its top (high values).
fn gradient_mesh(rect: Rect) -> egui::Mesh {
    let mut mesh = egui::Mesh::default();
    for step in 0..=GRADIENT_STEPS {
        let t = step as f32 / GRADIENT_STEPS as f32;
        let y = rect.bottom() - t * rect.height();
        let color = colormap::color_at(t);
        mesh.colored_vertex(Pos2::new(rect.left(), y), color);
        mesh.colored_vertex(Pos2::new(rect.right(), y), color);
        if step > 0 {
            let base = 2 * step as u32;
            mesh.add_triangle(base - 2, base - 1, base);
            mesh.add_triangle(base - 1, base + 1, base);
        }
    }
    mesh
}

/// `value` with enough decimals to tell ticks `span / (TICK_COUNT - 1)` apart.
fn format_value(value: f32, span: f32) -> String {
    let step = span.abs() / (TICK_COUNT - 1) as f32;
    let decimals = if step > 0.0 {
        (1.0 - step.log10().floor()).clamp(0.0, 6.0) as usize
    } else {
        2
    };
    format!("{value:.decimals$}")
}

#[cfg(test)]
mod tests {
    use super::format_value;

    #[test]
    fn tick_values_have_enough_decimals_to_differ() {
        assert_eq!(format_value(0.25, 1.0), "0.25");
        assert_eq!(format_value(0.0, 1.0), "0.00");
        assert_eq!(format_value(0.0375, 0.05), "0.038");
        assert_eq!(format_value(50.0, 200.0), "50");
    }
}
