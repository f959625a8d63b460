//! G, R and S: typed and mouse-driven, along axes and planes, each one undo step, and Esc or a
//! right click putting everything back exactly.

use cagefree_editor::app::EditorApp;
use egui::{Key, Modifiers, PointerButton, vec2};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;
use glam::DVec3;

use super::super::assert_shape_is_eq2;
use super::{
    click, click_with, harness, keys, lone_marker, mean, select, selected, typed_transform,
};

#[test]
fn grab_rotate_and_scale_with_axes_and_typed_numbers_land_exactly_one_undo_step_each() {
    let mut harness = harness();
    let interior = 8;
    let other = lone_marker(&harness, interior);
    select(&mut harness, &[interior, other]);
    let moving = selected(&harness);
    let start = harness.state().editor().document().clone();
    let positions = |h: &Harness<'_, EditorApp>| h.state().editor().document().deformed_points();

    // G X 0.25 Enter.
    typed_transform(&mut harness, &[Key::G, Key::X], "0.25");
    let grabbed = harness.state().editor().document().clone();
    for (i, (before, after)) in start
        .control_points
        .iter()
        .zip(&grabbed.control_points)
        .enumerate()
    {
        let expected = if moving.contains(&i) {
            before.deformed + DVec3::new(0.25, 0.0, 0.0)
        } else {
            before.deformed
        };
        assert_eq!(after.deformed, expected, "point {i}");
        assert_eq!(after.rest, before.rest);
    }
    assert_eq!(
        harness.state().editor().history().undo_label(),
        Some("Move 2 points")
    );
    assert_shape_is_eq2(harness.state());

    // R Z 90 Enter: a quarter turn about +Z through the median point, exactly.
    let pivot = mean(
        &moving
            .iter()
            .map(|&i| positions(&harness)[i])
            .collect::<Vec<_>>(),
    );
    typed_transform(&mut harness, &[Key::R, Key::Z], "90");
    let rotated = harness.state().editor().document().clone();
    for &i in &moving {
        let w = grabbed.control_points[i].deformed - pivot;
        assert_eq!(
            rotated.control_points[i].deformed,
            pivot + DVec3::new(-w.y, w.x, w.z),
            "point {i}"
        );
    }
    assert_eq!(
        harness.state().editor().history().undo_label(),
        Some("Rotate 2 points")
    );

    // S Shift+Z 2 Enter: doubled in X and Y, Z kept.
    let pivot = mean(
        &moving
            .iter()
            .map(|&i| positions(&harness)[i])
            .collect::<Vec<_>>(),
    );
    harness.key_press(Key::S);
    harness.step();
    harness.key_press_modifiers(Modifiers::SHIFT, Key::Z);
    harness.step();
    keys(&mut harness, &[Key::Num2, Key::Enter]);
    let scaled = harness.state().editor().document().clone();
    for &i in &moving {
        let w = rotated.control_points[i].deformed - pivot;
        assert_eq!(
            scaled.control_points[i].deformed,
            pivot + DVec3::new(2.0 * w.x, 2.0 * w.y, w.z),
            "point {i}"
        );
    }
    assert_shape_is_eq2(harness.state());

    // The axis pressed twice is free again: G X X 0.5 moves along X (the first field).
    typed_transform(&mut harness, &[Key::G, Key::Y, Key::Y], "0.5");
    let freed = harness.state().editor().document().clone();
    for &i in &moving {
        assert_eq!(
            freed.control_points[i].deformed,
            scaled.control_points[i].deformed + DVec3::new(0.5, 0.0, 0.0)
        );
    }

    // Each transform is one undo step, back to the exact start.
    for expected in [&scaled, &rotated, &grabbed, &start] {
        harness.key_press_modifiers(Modifiers::COMMAND, Key::Z);
        harness.run_steps(2);
        assert_eq!(harness.state().editor().document(), expected);
    }
    assert!(!harness.state().editor().has_unsaved_changes());
}

#[test]
fn mouse_driven_transforms_follow_the_axis_through_the_drag_and_esc_or_right_click_restore_exactly()
{
    let mut harness = harness();
    let interior = 8;
    let other = lone_marker(&harness, interior);
    select(&mut harness, &[interior, other]);
    let moving = selected(&harness);
    let start = harness.state().editor().document().clone();
    let start_shape = harness
        .state()
        .editor()
        .solver()
        .shape()
        .positions()
        .to_vec();
    let centre = harness.state().viewport().rect().center();

    // G Z and the mouse: only Z changes, every frame through the drag of the moving points.
    harness.hover_at(centre);
    harness.step();
    keys(&mut harness, &[Key::G, Key::Z]);
    for step in 1..=4 {
        harness.hover_at(centre + vec2(10.0, -12.0) * step as f32);
        harness.step();
        assert!(
            harness.state().editor().solver().shape().drawn_by_drag(),
            "frame {step} was drawn by the engine's drag"
        );
        assert_shape_is_eq2(harness.state());
    }
    let during = harness.state().editor().document().clone();
    for &i in &moving {
        let (before, now) = (
            start.control_points[i].deformed,
            during.control_points[i].deformed,
        );
        assert_eq!(
            (now.x, now.y),
            (before.x, before.y),
            "point {i} stays on its Z line"
        );
        assert_ne!(now.z, before.z, "point {i} moved along Z");
    }
    keys(&mut harness, &[Key::Escape]);
    assert_eq!(*harness.state().editor().document(), start);
    assert_eq!(
        selected(&harness),
        moving,
        "Esc ends the transform, not the selection"
    );
    harness.run_steps(2);
    assert_eq!(
        harness.state().editor().solver().shape().positions(),
        start_shape.as_slice(),
        "the mesh is back exactly"
    );
    assert_eq!(harness.state().editor().history().undo_label(), None);

    // R with the mouse, cancelled by a right click (which opens no menu).
    keys(&mut harness, &[Key::R]);
    harness.hover_at(centre + vec2(80.0, 40.0));
    harness.step();
    assert_ne!(*harness.state().editor().document(), start);
    click_with(
        &mut harness,
        centre + vec2(80.0, 40.0),
        PointerButton::Secondary,
        Modifiers::NONE,
    );
    assert_eq!(*harness.state().editor().document(), start);
    assert!(
        harness.query_by_label("Reset all points").is_none(),
        "no context menu"
    );

    // S confirmed by a left click: one undo step, and the click inserts nothing.
    harness.hover_at(centre + vec2(40.0, 0.0));
    harness.step();
    keys(&mut harness, &[Key::S]);
    harness.hover_at(centre + vec2(80.0, 0.0));
    harness.step();
    click(&mut harness, centre + vec2(80.0, 0.0), Modifiers::NONE);
    let scaled = harness.state().editor().document().clone();
    assert_eq!(scaled.control_points.len(), start.control_points.len());
    assert_ne!(scaled, start);
    assert_eq!(
        harness.state().editor().history().undo_label(),
        Some("Scale 2 points")
    );
    assert_shape_is_eq2(harness.state());
    harness.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    harness.run_steps(2);
    assert_eq!(*harness.state().editor().document(), start);

    // Alt+G puts the selection back at rest (A first: every point).
    keys(
        &mut harness,
        &[Key::G, Key::X, Key::Num1, Key::Enter, Key::A],
    );
    harness.key_press_modifiers(Modifiers::ALT, Key::G);
    harness.run_steps(2);
    assert!(!harness.state().editor().document().is_deformed());
}
