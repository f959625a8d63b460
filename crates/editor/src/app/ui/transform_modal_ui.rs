//! The keyboard and the pointer during G, R or S: every key goes to the transform under way
//! (taken from every other widget), the mouse sets its amount, a click or Enter confirms it,
//! a right click or Esc cancels it. The transform itself is `model::transform_modal`.

use egui::{Event, Key};
use glam::Vec2;

use crate::app::model::editor::Editor;
use crate::app::model::point_transform::{TransformKind, View};
use crate::app::model::transform_modal::{End, ModalKey, TransformModal};
use crate::app::model::viewport::Viewport;

/// Starts a transform of the selection, the mouse at `pointer_screen` (screen points; the
/// view's centre when the pointer is elsewhere).
pub fn start_transform(
    editor: &mut Editor,
    viewport: &mut Viewport,
    kind: TransformKind,
    pointer_screen: Option<egui::Pos2>,
) {
    let rect = viewport.rect();
    let pointer = pointer_screen
        .filter(|p| rect.contains(*p))
        .unwrap_or(rect.center());
    let at = Vec2::new(pointer.x - rect.min.x, pointer.y - rect.min.y);
    viewport.transform = TransformModal::start(editor, kind, at);
}

/// One frame of the transform under way: its keys (taken from every other widget), the
/// mouse, confirm or cancel.
pub fn transform_modal_ui(
    ui: &egui::Ui,
    response: &egui::Response,
    editor: &mut Editor,
    viewport: &mut Viewport,
) {
    let rect = viewport.rect();
    let view = View {
        camera: viewport.camera,
        size_pt: viewport.size_pt,
    };
    let Some(modal) = viewport.transform.as_mut() else {
        return;
    };
    let mut end = None;
    ui.input_mut(|input| {
        input.events.retain(|event| match event {
            Event::Key {
                key,
                pressed,
                modifiers,
                ..
            } => {
                if *pressed
                    && let Some(key) = modal_key(*key)
                    && let Some(ended) = modal.key(key, modifiers.shift)
                {
                    end = end.or(Some(ended));
                }
                false
            }
            Event::Text(_) => false,
            _ => true,
        });
    });
    if response.clicked() {
        end = end.or(Some(End::Confirm));
    }
    if response.secondary_clicked() {
        end = end.or(Some(End::Cancel));
    }
    if modal.ends_on_release && !ui.input(|i| i.pointer.primary_down()) {
        end = end.or(Some(End::Confirm));
    }
    if end == Some(End::Cancel) {
        viewport.transform = None;
        editor.cancel_gesture();
        return;
    }
    let pointer = ui
        .input(|i| i.pointer.latest_pos())
        .map(|p| Vec2::new(p.x - rect.min.x, p.y - rect.min.y))
        .unwrap_or(modal.start_pointer());
    let transform = modal.transform(&view, pointer);
    editor.set_targets(&modal.targets(&transform));
    editor.set_rotations(&modal.rotations(&transform));
    if end == Some(End::Confirm) {
        viewport.transform = None;
        editor.end_gesture();
    }
}

/// The transform's own keys; it ignores the others.
fn modal_key(key: Key) -> Option<ModalKey> {
    Some(match key {
        Key::Enter => ModalKey::Enter,
        Key::Escape => ModalKey::Escape,
        Key::X => ModalKey::X,
        Key::Y => ModalKey::Y,
        Key::Z => ModalKey::Z,
        Key::G => ModalKey::G,
        Key::R => ModalKey::R,
        Key::S => ModalKey::S,
        Key::Minus => ModalKey::Minus,
        Key::Period => ModalKey::Period,
        Key::Comma => ModalKey::Comma,
        Key::Backspace => ModalKey::Backspace,
        _ => ModalKey::Digit(digit_of(key)?),
    })
}

fn digit_of(key: Key) -> Option<u8> {
    const DIGITS: [Key; 10] = [
        Key::Num0,
        Key::Num1,
        Key::Num2,
        Key::Num3,
        Key::Num4,
        Key::Num5,
        Key::Num6,
        Key::Num7,
        Key::Num8,
        Key::Num9,
    ];
    let digit = DIGITS.iter().position(|&d| d == key)?;
    u8::try_from(digit).ok()
}
