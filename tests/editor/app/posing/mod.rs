//! The posing tools driven through egui_kittest like a user: selecting ([`selection`]), G/R/S
//! with axes, planes and typed numbers, Esc and right click putting everything back, one undo
//! step per transform ([`transforms`]), the mirror ([`mirror`]) and the timeline's keys and
//! their export ([`timeline`]).

mod mirror;
mod selection;
mod timeline;
mod transforms;

use cagefree_editor::app::EditorApp;
use egui::{Key, Modifiers, Pos2};
use egui_kittest::Harness;
use glam::DVec3;

pub use super::input::{click, click_with, drag, keys, typed_transform};

/// The editor after its first frames, the teapot framed in the view.
pub fn harness() -> Harness<'static, EditorApp> {
    let mut harness = super::harness();
    harness.run_steps(3);
    harness
}

pub fn screen_of(harness: &Harness<'_, EditorApp>, index: usize) -> Pos2 {
    let app = harness.state();
    let point = app.editor().document().control_points[index].deformed;
    app.viewport().screen_position(point.as_vec3()).unwrap()
}

pub fn selected(harness: &Harness<'_, EditorApp>) -> Vec<usize> {
    harness.state().editor().selected().points()
}

/// A point whose marker is inside the view and well apart from every other marker, so a click
/// on it is a click on it alone.
pub fn lone_marker(harness: &Harness<'_, EditorApp>, not: usize) -> usize {
    let count = harness.state().editor().document().control_points.len();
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
