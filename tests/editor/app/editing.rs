//! The real editor app driven through egui_kittest like a user: click the mesh to insert a
//! point, drag it and check the mesh moved as eq. 2 says, delete it, undo and redo.

use cagefree_core::posing::{BuildOptions, PosedMesh};
use cagefree_editor::app::{insertion_point, ray_through};
use egui::{Key, Modifiers, PointerButton, Vec2, vec2};
use egui_kittest::kittest::Queryable as _;
use glam::DVec3;

use super::input::{button, click};
use super::{assert_shape_is_eq2, eq2, harness};

#[test]
fn click_inserts_drag_deforms_delete_and_undo_redo_restore_exact_states() {
    let mut harness = harness();
    harness.run_steps(3);
    let start = harness.state().editor().document().clone();
    assert_eq!(
        start.control_points.len(),
        9,
        "the teapot starts with 8 surrounding points and 1 inside"
    );

    // Click the middle of the view, where the framed teapot is.
    let rect = harness.state().viewport().rect();
    let target = rect.center() + vec2(-30.0, 20.0);
    let expected_point = {
        let app = harness.state_mut();
        let camera = app.viewport().camera;
        let size = glam::Vec2::new(rect.width(), rect.height());
        let pointer = glam::Vec2::new(target.x - rect.min.x, target.y - rect.min.y);
        let ray = ray_through(&camera, size, pointer);
        let hits = app.editor_mut().hits(&ray);
        insertion_point(&hits, &ray, false, 1e-9).expect("the ray through the view hits the teapot")
    };
    click(&mut harness, target, Modifiers::NONE);
    let inserted = harness.state().editor().document().clone();
    assert_eq!(
        inserted.control_points.len(),
        10,
        "{:?}",
        harness.state().editor().error()
    );
    let new_point = inserted.control_points[9];
    assert!(
        new_point.rest.distance(expected_point) < 1e-4,
        "inserted at the surface hit"
    );
    assert_eq!(harness.state().editor().selection(), Some(9));

    // Drag the new point 40 points right and 25 up, in several frames.
    let grab = harness
        .state()
        .viewport()
        .screen_position(new_point.deformed.as_vec3())
        .unwrap();
    harness.hover_at(grab);
    harness.step();
    button(&mut harness, grab, PointerButton::Primary, true);
    for step in 1..=5 {
        harness.hover_at(grab + Vec2::new(8.0, -5.0) * step as f32);
        harness.step();
        // The mesh follows in the same frame, not on release.
        assert_shape_is_eq2(harness.state());
    }
    button(
        &mut harness,
        grab + vec2(40.0, -25.0),
        PointerButton::Primary,
        false,
    );
    harness.run_steps(2);
    let dragged = harness.state().editor().document().clone();
    let moved = dragged.control_points[9];
    assert_eq!(moved.rest, new_point.rest);
    assert!(
        moved.deformed.distance(new_point.deformed) > 1e-3,
        "the point moved"
    );
    let landed = harness
        .state()
        .viewport()
        .screen_position(moved.deformed.as_vec3())
        .unwrap();
    assert!(
        (landed - (grab + vec2(40.0, -25.0))).length() < 1.5,
        "it stays under the cursor"
    );
    assert_shape_is_eq2(harness.state());
    let shape = harness
        .state()
        .editor()
        .solver()
        .shape()
        .positions_in_file_order();
    let rest_shape = eq2(&inserted);
    let moved_vertices = shape
        .iter()
        .zip(&rest_shape)
        .filter(|(a, b)| a.as_dvec3().distance(**b) > 1e-4)
        .count();
    assert!(moved_vertices > 0, "vertices near the point moved");

    // Delete it with the Delete key.
    harness.key_press(Key::Delete);
    harness.run_steps(2);
    let deleted = harness.state().editor().document().clone();
    assert_eq!(deleted.control_points.len(), 9);

    // Undo three times: delete, drag (one step), insert; each exact.
    harness.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    harness.run_steps(2);
    assert_eq!(*harness.state().editor().document(), dragged);
    assert_shape_is_eq2(harness.state());
    harness.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    harness.run_steps(2);
    assert_eq!(*harness.state().editor().document(), inserted);
    harness.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    harness.run_steps(2);
    assert_eq!(*harness.state().editor().document(), start);
    assert!(!harness.state().editor().has_unsaved_changes());

    // Redo with both shortcuts.
    harness.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
    harness.run_steps(2);
    assert_eq!(*harness.state().editor().document(), inserted);
    harness.key_press_modifiers(Modifiers::COMMAND, Key::Y);
    harness.run_steps(2);
    assert_eq!(*harness.state().editor().document(), dragged);
    assert_shape_is_eq2(harness.state());
    assert!(harness.state().editor().has_unsaved_changes());
}

#[test]
fn shift_click_inserts_inside_the_model() {
    let mut harness = harness();
    harness.run_steps(3);
    let rect = harness.state().viewport().rect();
    let target = rect.center() + vec2(-30.0, 20.0);
    click(&mut harness, target, Modifiers::SHIFT);
    let document = harness.state().editor().document().clone();
    assert_eq!(document.control_points.len(), 10);
    let inside = document.control_points[9].rest;
    // Between the first two hits: the ray enters the model before this point and leaves after.
    let app = harness.state_mut();
    let camera = app.viewport().camera;
    let eye = camera.eye().as_dvec3();
    let ray = cagefree_core::posing::Ray::new(eye, inside - eye);
    let hits = app.editor_mut().hits(&ray);
    assert!(hits.iter().any(|h| h.t < 1.0) && hits.iter().any(|h| h.t > 1.0));
}

#[test]
fn side_panel_lists_points_and_table_1_and_switches_handles() {
    let mut harness = harness();
    harness.run_steps(3);
    harness.get_by_label("Model points");
    harness.get_by_label("Convexes");
    harness.get_by_label("interpolating").click();
    harness.run_steps(2);
    assert_eq!(
        harness.state().editor().document().handles,
        cagefree_core::HandleMode::Interpolating
    );
    harness.key_press(Key::F1);
    harness.run_steps(2);
    harness.get_by_label("Undo");
}

#[test]
fn side_panel_buttons_delete_reorder_and_refuse_a_flat_hull() {
    let mut harness = harness();
    harness.run_steps(3);
    let start = harness.state().editor().document().clone();
    // Moving point 8 up the partition order keeps the set of points. Its row is below the
    // panel's fold (the panel scrolls), where a pointer click cannot reach: clicked through
    // accessibility, as a screen reader would.
    harness
        .get_all_by_label("Up")
        .last()
        .unwrap()
        .click_accesskit();
    harness.run_steps(2);
    let reordered = harness.state().editor().document().clone();
    assert_eq!(reordered.control_points[7], start.control_points[8]);
    assert_eq!(reordered.control_points[8], start.control_points[7]);
    // Delete the first row until only 4 points are left; the next delete is refused.
    for expected in (4..9).rev() {
        harness.get_all_by_label("Delete").next().unwrap().click();
        harness.run_steps(2);
        assert_eq!(
            harness.state().editor().document().control_points.len(),
            expected
        );
    }
    harness.get_all_by_label("Delete").next().unwrap().click();
    harness.run_steps(2);
    assert_eq!(harness.state().editor().document().control_points.len(), 4);
    let error = harness.state().editor().error().unwrap().to_owned();
    assert!(error.contains("at least 4 points"), "{error}");
    harness.get_by_label(&format!("Error: {error}"));
}

#[test]
fn the_coordinate_switch_rebuilds_in_smooth_mode_undoably_and_the_shape_follows() {
    use cagefree_core::CoordinateMode;
    let mut harness = harness();
    harness.run_steps(3);
    // A pose, so that the two modes draw different shapes.
    let point = harness.state().editor().document().control_points.len() - 1;
    let lifted =
        harness.state().editor().document().control_points[point].rest + DVec3::new(0.0, 4.0, 0.0);
    harness.state_mut().editor_mut().set_deformed(point, lifted);
    harness.state_mut().editor_mut().end_gesture();
    harness.run_steps(2);
    let paper_shape = harness
        .state()
        .editor()
        .solver()
        .shape()
        .positions_in_file_order();
    harness.get_by_label("smooth").click();
    harness.run_steps(3);
    let editor = harness.state().editor();
    assert_eq!(editor.document().coordinates, CoordinateMode::SMOOTH);
    let engine = editor.solver().engine(editor.document()).unwrap();
    assert_eq!(engine.coordinate_mode(), CoordinateMode::SMOOTH);
    // The shape on screen is eq. 2 of the smooth coordinates, not the paper's.
    let document = editor.document();
    let expected = PosedMesh::for_scene(&document.scene, &BuildOptions::default())
        .unwrap()
        .deformed_vertices(&document.deformed_points(), document.handles)
        .unwrap();
    let shown = editor.solver().shape().positions_in_file_order();
    for (shown, expected) in shown.iter().zip(&expected) {
        assert!(
            shown.as_dvec3().distance(*expected) < 1e-5,
            "{shown} vs {expected}"
        );
    }
    assert!(shown != paper_shape, "the smooth mode draws another shape");
    // The slider is there in the smooth mode; the switch is one undo step.
    assert!(harness.get_all_by_label("locality γ").next().is_some());
    harness.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    harness.run_steps(3);
    let editor = harness.state().editor();
    assert_eq!(editor.document().coordinates, CoordinateMode::Paper);
    assert_eq!(
        editor.solver().shape().positions_in_file_order(),
        paper_shape
    );
}
