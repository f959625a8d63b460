//! The timeline strip under the view: the current time (scrubbed by dragging the strip), the
//! keys (click selects, drag moves, Delete key button), play/pause with a loop, I for a key at
//! the current time, and the pose library. Its state is `model::timeline`.

use egui::{Color32, DragValue, PointerButton, Pos2, Sense, Stroke, pos2, vec2};

use super::pose_library_ui::pose_library_ui;
use crate::app::model::editor::Editor;
use crate::app::model::timeline::Timeline;

/// How close to a key's diamond, in points, a press takes the key.
const KEY_GRAB_PT: f32 = 6.0;

pub fn timeline_ui(ui: &mut egui::Ui, editor: &mut Editor, timeline: &mut Timeline) {
    ui.horizontal(|ui| {
        let play = if timeline.playing { "Pause" } else { "Play" };
        if ui
            .button(play)
            .on_hover_text("Space; loops over the keys")
            .clicked()
        {
            timeline.toggle_playing();
        }
        let mut time = timeline.time_s;
        if ui
            .add(
                DragValue::new(&mut time)
                    .speed(0.01)
                    .range(0.0..=f64::MAX)
                    .suffix(" s"),
            )
            .changed()
        {
            timeline.go_to(editor, time);
        }
        if ui.button("Set key (I)").clicked() {
            timeline.set_key(editor);
        }
        if ui
            .add_enabled(
                timeline.selected_key.is_some(),
                egui::Button::new("Delete key"),
            )
            .clicked()
        {
            timeline.delete_key(editor);
        }
        let count = editor
            .document()
            .animation
            .as_ref()
            .map_or(0, |a| a.keys().len());
        ui.weak(format!("{count} keys"));
        ui.separator();
        pose_library_ui(ui, editor, &mut timeline.library);
    });
    strip_ui(ui, editor, timeline);
}

/// The strip: a time axis with the keys as diamonds and the current time as a line.
fn strip_ui(ui: &mut egui::Ui, editor: &mut Editor, timeline: &mut Timeline) {
    let (rect, response) =
        ui.allocate_exact_size(vec2(ui.available_width(), 34.0), Sense::click_and_drag());
    response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Slider, true, "Timeline"));
    let end = Timeline::end_s(editor);
    let inner = rect.shrink2(vec2(10.0, 4.0));
    let x_of = |t: f64| inner.left() + (t / end) as f32 * inner.width();
    let t_of = |x: f32| f64::from((x - inner.left()) / inner.width().max(1.0)) * end;
    let key_times: Vec<f64> = editor
        .document()
        .animation
        .as_ref()
        .map_or_else(Vec::new, |a| a.keys().iter().map(|k| k.time_s).collect());
    let key_under = |at: Pos2| {
        key_times.iter().position(|&t| {
            (x_of(t) - at.x).abs() <= KEY_GRAB_PT && (rect.center().y - at.y).abs() <= 12.0
        })
    };
    let press = ui.input(|i| i.pointer.press_origin());
    if response.drag_started_by(PointerButton::Primary)
        && let Some(key) = press.and_then(key_under)
    {
        timeline.moving_key = Some((key, key_times[key]));
        timeline.selected_key = Some(key);
    }
    let pointer = response.interact_pointer_pos();
    match (timeline.moving_key, pointer) {
        (Some((key, _)), Some(at)) if response.dragged() => {
            timeline.moving_key = Some((key, t_of(at.x).clamp(0.0, end)));
        }
        (Some((key, time)), _) => {
            timeline.moving_key = None;
            if (time - key_times[key]).abs() >= 1e-9 {
                timeline.move_key(editor, key, time);
            }
        }
        (None, Some(at)) if response.clicked() => match key_under(at) {
            Some(key) => timeline.selected_key = Some(key),
            None => timeline.go_to(editor, t_of(at.x)),
        },
        (None, Some(at)) if response.dragged() => timeline.go_to(editor, t_of(at.x)),
        _ => {}
    }

    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 3.0, ui.visuals().extreme_bg_color);
    let tick_stroke = Stroke::new(1.0, ui.visuals().weak_text_color());
    let whole_seconds = end.floor() as usize;
    for second in 0..=whole_seconds {
        let x = x_of(second as f64);
        painter.line_segment(
            [pos2(x, rect.bottom() - 8.0), pos2(x, rect.bottom())],
            tick_stroke,
        );
        painter.text(
            pos2(x + 2.0, rect.top() + 1.0),
            egui::Align2::LEFT_TOP,
            format!("{second}"),
            egui::FontId::proportional(9.0),
            ui.visuals().weak_text_color(),
        );
    }
    for (key, &time) in key_times.iter().enumerate() {
        let time = match timeline.moving_key {
            Some((moving, landing)) if moving == key => landing,
            _ => time,
        };
        let centre = pos2(x_of(time), rect.center().y);
        let fill = if timeline.selected_key == Some(key) {
            Color32::from_rgb(255, 200, 40)
        } else {
            Color32::from_gray(200)
        };
        let diamond = [
            vec2(0.0, -6.0),
            vec2(6.0, 0.0),
            vec2(0.0, 6.0),
            vec2(-6.0, 0.0),
        ]
        .map(|offset| centre + offset);
        painter.add(egui::Shape::convex_polygon(
            diamond.to_vec(),
            fill,
            Stroke::new(1.0, Color32::BLACK),
        ));
    }
    let now = x_of(timeline.time_s);
    painter.line_segment(
        [pos2(now, rect.top()), pos2(now, rect.bottom())],
        Stroke::new(2.0, Color32::from_rgb(80, 150, 255)),
    );
}
