//! A user's input to the editor through egui_kittest: clicks and drags with modifiers held, and
//! key presses, each followed by the frames that handle them.

use cagefree_editor::app::EditorApp;
use egui::{Event, Key, Modifiers, PointerButton, Pos2};
use egui_kittest::Harness;

/// Presses or releases `button` at `pos`, then runs a frame.
pub fn button(
    harness: &mut Harness<'_, EditorApp>,
    pos: Pos2,
    button: PointerButton,
    pressed: bool,
) {
    harness.event(Event::PointerButton {
        pos,
        button,
        pressed,
        modifiers: Modifiers::NONE,
    });
    harness.step();
}

/// A click with `modifiers` held down for all of it.
pub fn click_with(
    harness: &mut Harness<'_, EditorApp>,
    pos: Pos2,
    which: PointerButton,
    modifiers: Modifiers,
) {
    harness.event(Event::ModifiersChanged(modifiers));
    harness.hover_at(pos);
    harness.step();
    button(harness, pos, which, true);
    button(harness, pos, which, false);
    harness.event(Event::ModifiersChanged(Modifiers::NONE));
    harness.run_steps(2);
}

pub fn click(harness: &mut Harness<'_, EditorApp>, pos: Pos2, modifiers: Modifiers) {
    click_with(harness, pos, PointerButton::Primary, modifiers);
}

/// A left drag from `from` to `to` in a few frames, `modifiers` held.
pub fn drag(harness: &mut Harness<'_, EditorApp>, from: Pos2, to: Pos2, modifiers: Modifiers) {
    harness.event(Event::ModifiersChanged(modifiers));
    harness.hover_at(from);
    harness.step();
    button(harness, from, PointerButton::Primary, true);
    for step in 1..=4 {
        harness.hover_at(from + (to - from) * (step as f32 / 4.0));
        harness.step();
    }
    button(harness, to, PointerButton::Primary, false);
    harness.event(Event::ModifiersChanged(Modifiers::NONE));
    harness.run_steps(2);
}

pub fn keys(harness: &mut Harness<'_, EditorApp>, keys: &[Key]) {
    for &key in keys {
        harness.key_press(key);
        harness.step();
    }
    harness.run_steps(2);
}

/// A modal transform with a typed amount, as a user types `G X 0.25 Enter`: the `command`
/// keys, then the keys of `amount` (digits, `.` and `-`), then Enter.
pub fn typed_transform(harness: &mut Harness<'_, EditorApp>, command: &[Key], amount: &str) {
    let typed = amount
        .chars()
        .map(|c| Key::from_name(&c.to_string()).expect("an amount is digits, '.' and '-'"));
    let sequence: Vec<Key> = command
        .iter()
        .copied()
        .chain(typed)
        .chain([Key::Enter])
        .collect();
    keys(harness, &sequence);
}
