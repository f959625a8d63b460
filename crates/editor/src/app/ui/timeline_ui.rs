//! The timeline strip under the view: the current time (scrubbed by dragging the strip), the
//! keys (click selects, drag moves, Delete key button), play/pause with a loop, I for a key at
//! the current time, and the pose library.

use std::time::Instant;

use egui::{Color32, DragValue, PointerButton, Pos2, Sense, Stroke, pos2, vec2};

use super::pose_library_ui::pose_library_ui;
use crate::app::model::editor::Editor;
use crate::app::model::keyframes::{with_key_deleted, with_key_moved, with_key_set};
use crate::app::model::pose_library::PoseLibrary;

/// The strip shows at least this many seconds.
const MIN_SPAN_S: f64 = 2.0;
/// How close to a key's diamond, in points, a press takes the key.
const KEY_GRAB_PT: f32 = 6.0;

#[derive(Debug, Default)]
pub struct Timeline {
    pub time_s: f64,
    pub playing: bool,
    /// The key selected on the strip.
    pub selected_key: Option<usize>,
    /// A key being dragged, and where it would land.
    moving_key: Option<(usize, f64)>,
    last_tick: Option<Instant>,
    pub library: PoseLibrary,
}

impl Timeline {
    /// The loop: from 0 to the last key (at least [`MIN_SPAN_S`]).
    fn end_s(editor: &Editor) -> f64 {
        editor
            .document()
            .animation
            .as_ref()
            .map_or(MIN_SPAN_S, |a| a.time_range_s().1.max(MIN_SPAN_S))
    }

    /// Goes to `time_s` and shows the animation's pose there (not an edit: no undo step).
    pub fn go_to(&mut self, editor: &mut Editor, time_s: f64) {
        self.time_s = time_s.clamp(0.0, Self::end_s(editor));
        if let Some(animation) = &editor.document().animation {
            let pose = animation.sample(self.time_s);
            editor.show_pose(&pose);
        }
    }

    /// I: a key of the current pose at the current time, replacing one there.
    pub fn set_key(&mut self, editor: &mut Editor) {
        match with_key_set(editor.document(), self.time_s) {
            Ok(next) => {
                let label = format!("Set key at {:.2} s", self.time_s);
                editor.edit(label, next);
                self.selected_key = editor.document().animation.as_ref().and_then(|a| {
                    a.keys()
                        .iter()
                        .position(|k| (k.time_s - self.time_s).abs() < 1e-9)
                });
            }
            Err(error) => editor.fail(format!("The key was not set: {error}")),
        }
    }

    pub fn delete_key(&mut self, editor: &mut Editor) {
        let Some(key) = self.selected_key else {
            editor.notify("Select a key on the timeline first");
            return;
        };
        match with_key_deleted(editor.document(), key) {
            Ok(next) => {
                editor.edit(format!("Delete key {key}"), next);
                self.selected_key = None;
            }
            Err(error) => editor.fail(format!("The key was not deleted: {error}")),
        }
    }

    pub fn move_key(&mut self, editor: &mut Editor, key: usize, time_s: f64) {
        match with_key_moved(editor.document(), key, time_s.max(0.0)) {
            Ok(next) => {
                editor.edit(format!("Move key {key} to {time_s:.2} s"), next);
                self.selected_key = editor.document().animation.as_ref().and_then(|a| {
                    a.keys()
                        .iter()
                        .position(|k| (k.time_s - time_s.max(0.0)).abs() < 1e-9)
                });
            }
            Err(error) => editor.fail(format!("The key was not moved: {error}")),
        }
    }

    pub fn toggle_playing(&mut self) {
        self.playing ^= true;
        self.last_tick = None;
    }

    /// Advances a playing animation by the time since the last frame, looping.
    pub fn tick(&mut self, ctx: &egui::Context, editor: &mut Editor) {
        if !self.playing {
            return;
        }
        let now = Instant::now();
        let elapsed = self
            .last_tick
            .map_or(0.0, |last| now.duration_since(last).as_secs_f64());
        self.last_tick = Some(now);
        let end = Self::end_s(editor);
        let time = (self.time_s + elapsed).rem_euclid(end);
        self.go_to(editor, time);
        ctx.request_repaint();
    }
}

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
