//! The posing tools driven through egui_kittest like a user: selecting (click, Shift+click, box,
//! all, none, invert, the side panel's rows), G/R/S with axes, planes and typed numbers, Esc and
//! right click putting everything back, one undo step per transform, and the mirror.

#![allow(
    clippy::unwrap_used,
    reason = "test helpers: a panic is the test failing"
)]

use cagefree_core::Deformer;
use cagefree_editor::app::{AppOptions, Document, EditorApp};
use egui::accesskit::Toggled;
use egui::{Event, Key, Modifiers, PointerButton, Pos2, Rect, vec2};
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use glam::DVec3;

fn harness() -> Harness<'static, EditorApp> {
    let mut harness = Harness::builder()
        .with_size(vec2(1100.0, 760.0))
        .build_eframe(|cc| EditorApp::new(cc, None, AppOptions::for_tests()).unwrap());
    harness.run_steps(3);
    harness
}

fn button(harness: &mut Harness<'_, EditorApp>, pos: Pos2, button: PointerButton, pressed: bool) {
    harness.event(Event::PointerButton {
        pos,
        button,
        pressed,
        modifiers: Modifiers::NONE,
    });
    harness.step();
}

/// A click with `modifiers` held down for all of it.
fn click_with(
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

fn click(harness: &mut Harness<'_, EditorApp>, pos: Pos2, modifiers: Modifiers) {
    click_with(harness, pos, PointerButton::Primary, modifiers);
}

/// A left drag from `from` to `to` in a few frames, `modifiers` held.
fn drag(harness: &mut Harness<'_, EditorApp>, from: Pos2, to: Pos2, modifiers: Modifiers) {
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

fn keys(harness: &mut Harness<'_, EditorApp>, keys: &[Key]) {
    for &key in keys {
        harness.key_press(key);
        harness.step();
    }
    harness.run_steps(2);
}

fn screen_of(harness: &Harness<'_, EditorApp>, index: usize) -> Pos2 {
    let app = harness.state();
    let point = app.editor().document().points[index].deformed;
    app.viewport().screen_position(point.as_vec3()).unwrap()
}

fn selected(harness: &Harness<'_, EditorApp>) -> Vec<usize> {
    harness.state().editor().selected().points()
}

/// A point whose marker is inside the view and well apart from every other marker, so a click
/// on it is a click on it alone.
fn lone_marker(harness: &Harness<'_, EditorApp>, not: usize) -> usize {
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

/// The text of a row of the side panel's points list.
fn row(index: usize, kind: &str) -> String {
    format!("{index:>2}  {kind:<8}  ")
}

fn row_toggled(harness: &Harness<'_, EditorApp>, label: &str) -> Option<Toggled> {
    harness.get_by_label(label).accesskit_node().toggled()
}

fn eq2(document: &Document) -> Vec<DVec3> {
    Deformer::new(&document.mesh.positions, &document.rest_points())
        .unwrap()
        .deform(&document.deformed_points(), document.mode)
        .unwrap()
}

fn assert_shape_is_eq2(app: &EditorApp) {
    let expected = eq2(app.editor().document());
    let shown = app.editor().solver().shape().positions_in_file_order();
    assert_eq!(shown.len(), expected.len());
    for (shown, expected) in shown.iter().zip(&expected) {
        assert!(
            shown.as_dvec3().distance(*expected) < 1e-5,
            "{shown} vs {expected}"
        );
    }
}

fn mean(points: &[DVec3]) -> DVec3 {
    points.iter().sum::<DVec3>() / points.len() as f64
}

#[test]
fn click_shift_click_box_all_none_invert_and_the_side_panel_follow() {
    let mut harness = harness();
    let count = harness.state().editor().document().points.len();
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
        harness.state().editor().document().points.len(),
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
        harness.state().editor().document().points.len(),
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

/// Selects `points` by clicking the first and Shift+clicking the others.
fn select(harness: &mut Harness<'_, EditorApp>, points: &[usize]) {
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
    keys(
        &mut harness,
        &[
            Key::G,
            Key::X,
            Key::Num0,
            Key::Period,
            Key::Num2,
            Key::Num5,
            Key::Enter,
        ],
    );
    let grabbed = harness.state().editor().document().clone();
    for (i, (before, after)) in start.points.iter().zip(&grabbed.points).enumerate() {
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
    keys(
        &mut harness,
        &[Key::R, Key::Z, Key::Num9, Key::Num0, Key::Enter],
    );
    let rotated = harness.state().editor().document().clone();
    for &i in &moving {
        let w = grabbed.points[i].deformed - pivot;
        assert_eq!(
            rotated.points[i].deformed,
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
        let w = rotated.points[i].deformed - pivot;
        assert_eq!(
            scaled.points[i].deformed,
            pivot + DVec3::new(2.0 * w.x, 2.0 * w.y, w.z),
            "point {i}"
        );
    }
    assert_shape_is_eq2(harness.state());

    // The axis pressed twice is free again: G X X 0.5 moves along X (the first field).
    keys(
        &mut harness,
        &[
            Key::G,
            Key::Y,
            Key::Y,
            Key::Num0,
            Key::Period,
            Key::Num5,
            Key::Enter,
        ],
    );
    let freed = harness.state().editor().document().clone();
    for &i in &moving {
        assert_eq!(
            freed.points[i].deformed,
            scaled.points[i].deformed + DVec3::new(0.5, 0.0, 0.0)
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
        let (before, now) = (start.points[i].deformed, during.points[i].deformed);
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
    assert_eq!(scaled.points.len(), start.points.len());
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

#[test]
fn the_mirror_inserts_pairs_and_moves_partners_by_the_mirrored_transform() {
    let mut harness = harness();
    harness.get_by_label("Mirror").click();
    harness.run_steps(2);
    // The teapot's 8 corners pair across the X plane; the interior point has no partner.
    harness.get_by_label("1 point has no mirror partner (drawn magenta)");

    let count = harness.state().editor().document().points.len();
    let rect = harness.state().viewport().rect();
    click(
        &mut harness,
        rect.center() + vec2(-30.0, 20.0),
        Modifiers::NONE,
    );
    let inserted = harness.state().editor().document().clone();
    assert_eq!(
        inserted.points.len(),
        count + 2,
        "{:?}",
        harness.state().editor().error()
    );
    let (lo, hi) = inserted.mesh.bounds().unwrap();
    let centre_x = 0.5 * (lo.x + hi.x);
    let (a, b) = (inserted.points[count].rest, inserted.points[count + 1].rest);
    assert_eq!(b, DVec3::new(2.0 * centre_x - a.x, a.y, a.z));
    assert_eq!(
        harness.state().editor().history().undo_label(),
        Some(format!("Insert points {count} and its mirror {}", count + 1).as_str())
    );
    harness.get_by_label("1 point has no mirror partner (drawn magenta)");

    // G X 0.1 on the new point alone: its partner moves -0.1 in X, the same in Y and Z.
    select(&mut harness, &[count]);
    keys(
        &mut harness,
        &[
            Key::G,
            Key::X,
            Key::Num0,
            Key::Period,
            Key::Num1,
            Key::Enter,
        ],
    );
    let moved = harness.state().editor().document().clone();
    let diagonal = lo.distance(hi);
    assert_eq!(moved.points[count].deformed, a + DVec3::new(0.1, 0.0, 0.0));
    let partner = moved.points[count + 1].deformed;
    assert!(
        partner.distance(b - DVec3::new(0.1, 0.0, 0.0)) < 1e-12 * diagonal,
        "{partner} vs {}",
        b - DVec3::new(0.1, 0.0, 0.0)
    );
    // R Y 90 about the 3D cursor: the partner turns the mirrored way, staying the mirror image.
    let cursor = DVec3::new(lo.x + 0.2 * (hi.x - lo.x), 0.5 * (lo.y + hi.y), lo.z);
    {
        let tools = harness.state_mut().editor_mut().tools_mut();
        tools.cursor = cursor;
        tools.pivot = cagefree_editor::app::Pivot::Cursor;
    }
    keys(
        &mut harness,
        &[Key::R, Key::Y, Key::Num9, Key::Num0, Key::Enter],
    );
    let turned = harness.state().editor().document().clone();
    let w = moved.points[count].deformed - cursor;
    // +90 about Y takes Z to X and X to -Z.
    assert_eq!(
        turned.points[count].deformed,
        cursor + DVec3::new(w.z, w.y, -w.x)
    );
    let image = turned.points[count].deformed;
    let mirrored = DVec3::new(2.0 * centre_x - image.x, image.y, image.z);
    assert!(
        turned.points[count + 1].deformed.distance(mirrored) < 1e-12 * diagonal,
        "{} vs {mirrored}",
        turned.points[count + 1].deformed
    );
    assert_shape_is_eq2(harness.state());
    harness.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    harness.run_steps(2);
    harness.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    harness.run_steps(2);
    assert_eq!(*harness.state().editor().document(), inserted);
}

/// Where time `time_s` is on the timeline strip, which shows 0 to `end_s` seconds.
fn on_strip(harness: &Harness<'_, EditorApp>, time_s: f64, end_s: f64) -> Pos2 {
    let strip = harness.get_by_label("Timeline").rect();
    let inner = strip.shrink2(vec2(10.0, 4.0));
    Pos2::new(
        inner.left() + (time_s / end_s) as f32 * inner.width(),
        strip.center().y,
    )
}

fn key_times(harness: &Harness<'_, EditorApp>) -> Vec<f64> {
    harness
        .state()
        .editor()
        .document()
        .animation
        .as_ref()
        .map_or_else(Vec::new, |a| a.keys().iter().map(|k| k.time_s).collect())
}

#[test]
fn keys_are_set_scrubbed_moved_and_deleted_on_the_timeline() {
    let mut harness = harness();
    let interior = 8;
    select(&mut harness, &[interior]);
    keys(
        &mut harness,
        &[
            Key::G,
            Key::Y,
            Key::Num0,
            Key::Period,
            Key::Num1,
            Key::Enter,
        ],
    );
    let posed = harness.state().editor().document().deformed_points();
    keys(&mut harness, &[Key::I]);
    assert_eq!(key_times(&harness), [0.0]);
    let animation = harness
        .state()
        .editor()
        .document()
        .animation
        .clone()
        .unwrap();
    assert_eq!(animation.keys()[0].targets, posed);
    assert_eq!(
        harness.state().editor().history().undo_label(),
        Some("Set key at 0.00 s")
    );

    // At 1 s, the rest pose (A, Alt+G), keyed.
    harness.state_mut().go_to_time(1.0);
    keys(&mut harness, &[Key::A]);
    harness.key_press_modifiers(Modifiers::ALT, Key::G);
    harness.run_steps(2);
    keys(&mut harness, &[Key::I]);
    assert_eq!(key_times(&harness), [0.0, 1.0]);
    harness.get_by_label("2 keys");
    let rest = harness.state().editor().document().rest_points();

    // I again at 1 s replaces that key.
    keys(&mut harness, &[Key::I]);
    assert_eq!(key_times(&harness), [0.0, 1.0]);

    // Scrubbing shows the pose between the keys, linearly, without an undo step.
    let label = harness
        .state()
        .editor()
        .history()
        .undo_label()
        .map(str::to_owned);
    let halfway = on_strip(&harness, 0.5, 2.0);
    click(&mut harness, halfway, Modifiers::NONE);
    let time = harness.state().timeline().time_s;
    assert!((time - 0.5).abs() < 0.01, "{time}");
    let expected: Vec<DVec3> = posed
        .iter()
        .zip(&rest)
        .map(|(&a, &b)| a.lerp(b, time))
        .collect();
    assert_eq!(
        harness.state().editor().document().deformed_points(),
        expected
    );
    assert_shape_is_eq2(harness.state());
    assert_eq!(
        harness
            .state()
            .editor()
            .history()
            .undo_label()
            .map(str::to_owned),
        label
    );

    // Drag the key at 1 s to 1.5 s.
    let from = on_strip(&harness, 1.0, 2.0);
    let to = on_strip(&harness, 1.5, 2.0);
    drag(&mut harness, from, to, Modifiers::NONE);
    let times = key_times(&harness);
    assert_eq!(times.len(), 2);
    assert!((times[1] - 1.5).abs() < 0.01, "{times:?}");
    assert_eq!(
        harness
            .state()
            .editor()
            .document()
            .animation
            .as_ref()
            .unwrap()
            .keys()[1]
            .targets,
        rest
    );

    // Select the first key and delete it; undo brings it back.
    let first = on_strip(&harness, 0.0, 2.0);
    click(&mut harness, first, Modifiers::NONE);
    harness.get_by_label("Delete key").click();
    harness.run_steps(2);
    assert_eq!(key_times(&harness).len(), 1);
    harness.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    harness.run_steps(2);
    assert_eq!(key_times(&harness), [0.0, times[1]]);
}

#[test]
fn file_export_animation_writes_one_morph_target_per_key_at_the_key_times() {
    let mut harness = harness();
    keys(&mut harness, &[Key::I]);
    harness.state_mut().go_to_time(1.0);
    select(&mut harness, &[8]);
    keys(
        &mut harness,
        &[
            Key::G,
            Key::Y,
            Key::Num0,
            Key::Period,
            Key::Num2,
            Key::Enter,
        ],
    );
    keys(&mut harness, &[Key::I]);
    assert_eq!(key_times(&harness), [0.0, 1.0]);
    let key_1 = harness.state().editor().document().clone();

    let folder = std::env::temp_dir().join(format!("cagefree-app-posing-{}", std::process::id()));
    std::fs::create_dir_all(&folder).unwrap();
    let path = folder.join("walk.glb");
    harness.get_by_label("File").click();
    harness.run_steps(2);
    harness
        .get_by_label("Export the animation (glTF morph targets)")
        .click();
    harness.run_steps(2);
    // No desktop portal here: the path is typed into the focused field.
    harness.key_press_modifiers(Modifiers::COMMAND, Key::A);
    harness.step();
    harness.event(Event::Text(path.display().to_string()));
    harness.step();
    harness.get_by_label("OK").click();
    harness.run_steps(2);
    assert_eq!(harness.state().editor().error(), None);

    let gltf = gltf::Gltf::open(&path).unwrap();
    let blob = gltf.blob.clone().unwrap();
    let document = gltf.document;
    let primitive = document
        .meshes()
        .next()
        .unwrap()
        .primitives()
        .next()
        .unwrap();
    let reader = primitive.reader(|_| Some(&blob[..]));
    let rest: Vec<[f32; 3]> = reader.read_positions().unwrap().collect();
    let targets: Vec<Vec<[f32; 3]>> = reader
        .read_morph_targets()
        .map(|(positions, _, _)| positions.unwrap().collect())
        .collect();
    assert_eq!(targets.len(), 2, "one morph target per key");
    let times: Vec<f32> = document
        .animations()
        .next()
        .unwrap()
        .channels()
        .next()
        .unwrap()
        .reader(|_| Some(&blob[..]))
        .read_inputs()
        .unwrap()
        .collect();
    assert_eq!(times, [0.0, 1.0]);
    // Key 1's shape (rest + its target) is eq. 2 of the pose keyed at 1 s.
    let expected = eq2(&key_1);
    let (lo, hi) = key_1.mesh.bounds().unwrap();
    for ((rest, offset), expected) in rest.iter().zip(&targets[1]).zip(&expected) {
        let shape = glam::Vec3::from(*rest) + glam::Vec3::from(*offset);
        assert!(shape.as_dvec3().distance(*expected) < 1e-5 * lo.distance(hi));
    }
    std::fs::remove_dir_all(&folder).unwrap();
}
