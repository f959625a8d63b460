//! Selecting: click, Shift+click, box, all, none, invert, and the side panel's rows following.

use cagefree_editor::app::EditorApp;
use egui::accesskit::Toggled;
use egui::{Key, Modifiers, Rect, vec2};
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};

use super::{click, drag, harness, keys, lone_marker, screen_of, selected};

/// The text of a row of the side panel's points list.
fn row(index: usize, kind: &str) -> String {
    format!("{index:>2}  {kind:<8}  ")
}

fn row_toggled(harness: &Harness<'_, EditorApp>, label: &str) -> Option<Toggled> {
    harness.get_by_label(label).accesskit_node().toggled()
}

#[test]
fn click_shift_click_box_all_none_invert_and_the_side_panel_follow() {
    let mut harness = harness();
    let count = harness.state().editor().document().control_points.len();
    let interior = 8;
    let at = screen_of(&harness, interior);
    click(&mut harness, at, Modifiers::NONE);
    assert_eq!(selected(&harness), [interior]);
    assert_eq!(harness.state().editor().selection(), Some(interior));
    assert_eq!(
        row_toggled(&harness, &row(interior, "interior")),
        Some(Toggled::True)
    );

    let other = lone_marker(&harness, interior);
    let other_at = screen_of(&harness, other);
    click(&mut harness, other_at, Modifiers::SHIFT);
    let mut both = vec![other, interior];
    both.sort_unstable();
    assert_eq!(selected(&harness), both);
    assert_eq!(
        harness.state().editor().selection(),
        Some(other),
        "the last clicked is active"
    );
    assert_eq!(
        harness.state().editor().document().control_points.len(),
        count,
        "Shift+click on a point selects, it does not insert"
    );
    click(&mut harness, other_at, Modifiers::SHIFT);
    assert_eq!(
        selected(&harness),
        [interior],
        "Shift+click again takes it away"
    );

    harness.key_press_modifiers(Modifiers::COMMAND, Key::I);
    harness.run_steps(2);
    let inverted: Vec<usize> = (0..count).filter(|&i| i != interior).collect();
    assert_eq!(selected(&harness), inverted);
    assert_eq!(
        row_toggled(&harness, &row(interior, "interior")),
        Some(Toggled::False)
    );

    keys(&mut harness, &[Key::A]);
    assert_eq!(selected(&harness), (0..count).collect::<Vec<_>>());
    harness.key_press_modifiers(Modifiers::ALT, Key::A);
    harness.run_steps(2);
    assert!(selected(&harness).is_empty());

    // B, then a box around one marker.
    let at = screen_of(&harness, interior);
    keys(&mut harness, &[Key::B]);
    drag(
        &mut harness,
        at - vec2(12.0, 12.0),
        at + vec2(12.0, 12.0),
        Modifiers::NONE,
    );
    assert_eq!(selected(&harness), [interior]);
    assert_eq!(
        harness.state().editor().document().control_points.len(),
        count,
        "a box select inserts nothing"
    );

    // Ctrl+drag from empty space over the whole view: every marker on screen, replacing.
    let view = harness.state().viewport().rect();
    let whole = Rect::from_min_max(view.min + vec2(4.0, 4.0), view.max - vec2(4.0, 4.0));
    let on_screen: Vec<usize> = (0..count)
        .filter(|&i| whole.contains(screen_of(&harness, i)))
        .collect();
    assert!(on_screen.len() >= 2, "{on_screen:?}");
    let camera = harness.state().viewport().camera;
    drag(&mut harness, whole.min, whole.max, Modifiers::COMMAND);
    assert_eq!(selected(&harness), on_screen);
    assert_eq!(
        harness.state().viewport().camera,
        camera,
        "a box select does not orbit"
    );

    // The side panel's rows select too: a click one point, Shift+click adds. The interior
    // point's row is below the panel's fold (the panel scrolls), where a pointer click cannot
    // reach: clicked through accessibility.
    harness
        .get_by_label(&row(interior, "interior"))
        .click_accesskit();
    harness.run_steps(2);
    assert_eq!(selected(&harness), [interior]);
    harness
        .get_by_label(&row(0, "hull"))
        .click_modifiers(Modifiers::SHIFT);
    harness.run_steps(2);
    assert_eq!(selected(&harness), [0, interior]);
    harness.get_by_label("2 of 9 points selected");
}
