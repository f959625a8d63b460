//! The timeline: keys set, scrubbed, moved and deleted, and File > Export animation.

use cagefree_editor::app::EditorApp;
use egui::{Event, Key, Modifiers, Pos2, vec2};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;
use glam::DVec3;

use super::super::{assert_shape_is_eq2, eq2};
use super::{click, drag, harness, keys, select, typed_transform};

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
    typed_transform(&mut harness, &[Key::G, Key::Y], "0.1");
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
    typed_transform(&mut harness, &[Key::G, Key::Y], "0.2");
    keys(&mut harness, &[Key::I]);
    assert_eq!(key_times(&harness), [0.0, 1.0]);
    let key_1 = harness.state().editor().document().clone();

    let folder = tempfile::tempdir().unwrap();
    let path = folder.path().join("walk.glb");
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
}
