//! The timeline's state: the current time, playing or not, the key selected or being moved on
//! the strip, and the pose library; setting, deleting and moving keys (each one undo step) and
//! going to a time. The strip itself is `ui::timeline_ui`.

use std::time::Instant;

use super::editor::Editor;
use super::keyframes::{with_key_deleted, with_key_moved, with_key_set};
use super::pose_library::PoseLibrary;

/// The strip shows at least this many seconds.
const MIN_SPAN_S: f64 = 2.0;

#[derive(Debug, Default)]
pub struct Timeline {
    pub time_s: f64,
    pub playing: bool,
    /// The key selected on the strip.
    pub selected_key: Option<usize>,
    /// A key being dragged, and where it would land.
    pub(crate) moving_key: Option<(usize, f64)>,
    last_tick: Option<Instant>,
    pub library: PoseLibrary,
}

impl Timeline {
    /// The loop: from 0 to the last key (at least [`MIN_SPAN_S`]).
    pub(crate) fn end_s(editor: &Editor) -> f64 {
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

    /// Advances a playing animation by the time since the last frame, looping. Returns whether
    /// it is playing, so that the window asks for the next frame.
    pub fn tick(&mut self, editor: &mut Editor) -> bool {
        if !self.playing {
            return false;
        }
        let now = Instant::now();
        let elapsed = self
            .last_tick
            .map_or(0.0, |last| now.duration_since(last).as_secs_f64());
        self.last_tick = Some(now);
        let end = Self::end_s(editor);
        let time = (self.time_s + elapsed).rem_euclid(end);
        self.go_to(editor, time);
        true
    }
}
