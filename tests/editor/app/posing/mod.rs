//! The posing tools driven through egui_kittest like a user: selecting ([`selection`]), G/R/S
//! with axes, planes and typed numbers, Esc and right click putting everything back, one undo
//! step per transform ([`transforms`]), the mirror ([`mirror`]) and the timeline's keys and
//! their export ([`timeline`]).

mod mirror;
mod selection;
mod timeline;
mod transforms;

use cagefree_editor::app::EditorApp;
use egui::{Event, Key, Modifiers, PointerButton, Pos2};
use egui_kittest::Harness;
use glam::DVec3;

/// The editor after its first frames, the teapot framed in the view.
pub fn harness() -> Harness<'static, EditorApp> {
    let mut harness = super::harness();
    harness.run_steps(3);
    harness
}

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

pub fn screen_of(harness: &Harness<'_, EditorApp>, index: usize) -> Pos2 {
    let app = harness.state();
    let point = app.editor().document().points[index].deformed;
    app.viewport().screen_position(point.as_vec3()).unwrap()
}

pub fn selected(harness: &Harness<'_, EditorApp>) -> Vec<usize> {
    harness.state().editor().selected().points()
}

/// A point whose marker is inside the view and well apart from every other marker, so a click
/// on it is a click on it alone.
pub fn lone_marker(harness: &Harness<'_, EditorApp>, not: usize) -> usize {
    let count = harness.state().editor().document().points.len();
    let view = harness.state().viewport().rect().shrink(20.0);
    (0..count)
        .filter(|&i| i != not)
        .find(|&i| {
            let at = screen_of(harness, i);
            view.contains(at)
                && (0..count)
                    .filter(|&j| j != i)
                    .all(|j| screen_of(harness, j).distance(at) > 25.0)
        })
        .expect("some marker stands alone")
}

/// Selects `points` by clicking the first and Shift+clicking the others.
pub fn select(harness: &mut Harness<'_, EditorApp>, points: &[usize]) {
    harness.key_press_modifiers(Modifiers::ALT, Key::A);
    harness.run_steps(2);
    for &index in points {
        let pos = screen_of(harness, index);
        click(harness, pos, Modifiers::SHIFT);
    }
    let mut sorted = points.to_vec();
    sorted.sort_unstable();
    assert_eq!(selected(harness), sorted);
}

pub fn mean(points: &[DVec3]) -> DVec3 {
    points.iter().sum::<DVec3>() / points.len() as f64
}
