//! The mirror: inserting pairs, and partners moving by the mirrored transform.

use egui::{Key, Modifiers, vec2};
use egui_kittest::kittest::Queryable as _;
use glam::DVec3;

use super::super::assert_shape_is_eq2;
use super::{click, harness, select, typed_transform};

#[test]
fn the_mirror_inserts_pairs_and_moves_partners_by_the_mirrored_transform() {
    let mut harness = harness();
    harness.get_by_label("Mirror").click();
    harness.run_steps(2);
    // The teapot's 8 corners pair across the X plane; the interior point has no partner.
    harness.get_by_label("1 point has no mirror partner (drawn magenta)");

    let count = harness.state().editor().document().control_points.len();
    let rect = harness.state().viewport().rect();
    click(
        &mut harness,
        rect.center() + vec2(-30.0, 20.0),
        Modifiers::NONE,
    );
    let inserted = harness.state().editor().document().clone();
    assert_eq!(
        inserted.control_points.len(),
        count + 2,
        "{:?}",
        harness.state().editor().error()
    );
    let (lo, hi) = inserted.mesh.bounds().unwrap();
    let centre_x = 0.5 * (lo.x + hi.x);
    let (a, b) = (
        inserted.control_points[count].rest,
        inserted.control_points[count + 1].rest,
    );
    assert_eq!(b, DVec3::new(2.0 * centre_x - a.x, a.y, a.z));
    assert_eq!(
        harness.state().editor().history().undo_label(),
        Some(format!("Insert points {count} and its mirror {}", count + 1).as_str())
    );
    harness.get_by_label("1 point has no mirror partner (drawn magenta)");

    // G X 0.1 on the new point alone: its partner moves -0.1 in X, the same in Y and Z.
    select(&mut harness, &[count]);
    typed_transform(&mut harness, &[Key::G, Key::X], "0.1");
    let moved = harness.state().editor().document().clone();
    let diagonal = lo.distance(hi);
    assert_eq!(
        moved.control_points[count].deformed,
        a + DVec3::new(0.1, 0.0, 0.0)
    );
    let partner = moved.control_points[count + 1].deformed;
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
    typed_transform(&mut harness, &[Key::R, Key::Y], "90");
    let turned = harness.state().editor().document().clone();
    let w = moved.control_points[count].deformed - cursor;
    // +90 about Y takes Z to X and X to -Z.
    assert_eq!(
        turned.control_points[count].deformed,
        cursor + DVec3::new(w.z, w.y, -w.x)
    );
    let image = turned.control_points[count].deformed;
    let mirrored = DVec3::new(2.0 * centre_x - image.x, image.y, image.z);
    assert!(
        turned.control_points[count + 1].deformed.distance(mirrored) < 1e-12 * diagonal,
        "{} vs {mirrored}",
        turned.control_points[count + 1].deformed
    );
    assert_shape_is_eq2(harness.state());
    harness.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    harness.run_steps(2);
    harness.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    harness.run_steps(2);
    assert_eq!(*harness.state().editor().document(), inserted);
}
