//! Single edits on the editor's model, through its API: refused edits change nothing, inserting
//! bakes the pose, the missing-corners fix, the open notice, a drag's fast path against the full
//! sum, animation keys through edits and save, and saving over the rest mesh.

use cagefree_core::posing::vertex_normals;
use cagefree_core::posing::{Frame, Summation, unpack_normal};
use cagefree_editor::app::Editor;
use glam::DVec3;
use std::path::PathBuf;

use super::octahedron_file;

#[test]
fn bad_edits_are_refused_with_a_message_and_change_nothing() {
    let mut editor = Editor::with_default_scene(None, true).unwrap();
    let before = editor.document().clone();
    // A point on top of an existing one.
    editor.insert_point(before.control_points[0].rest);
    assert!(
        editor.error().unwrap().contains("coincide"),
        "{:?}",
        editor.error()
    );
    assert_eq!(*editor.document(), before);
    editor.dismiss_error();
    // Deleting down to three points leaves no volume.
    for _ in 0..before.control_points.len() {
        editor.delete_point(0);
    }
    assert_eq!(editor.document().control_points.len(), 4);
    assert!(editor.error().is_some());
    // Opening a file that is not there keeps the document.
    let document = editor.document().clone();
    editor.open("/nonexistent/model.ply".into());
    assert!(editor.error().unwrap().contains("nonexistent"));
    assert_eq!(*editor.document(), document);
}

#[test]
fn inserting_while_deformed_bakes_the_pose_and_undo_restores_it() {
    let mut editor = Editor::with_default_scene(None, true).unwrap();
    let rest = editor.document().clone();
    let corner = rest.control_points[7].rest;
    editor.set_deformed(7, corner + DVec3::new(0.3, 0.4, -0.2));
    editor.end_gesture();
    editor.poll();
    let posed = editor.document().clone();
    let shape = editor.solver().shape().positions_in_file_order();
    let (lo, hi) = rest.mesh.bounds().unwrap();
    editor.insert_point(0.5 * (lo + hi));
    let baked = editor.document();
    assert!(!baked.is_deformed(), "the pose became the rest pose");
    assert_eq!(
        baked.control_points[7].rest,
        posed.control_points[7].deformed
    );
    for (a, b) in editor
        .solver()
        .shape()
        .positions_in_file_order()
        .iter()
        .zip(&shape)
    {
        assert!(a.distance(*b) < 1e-5, "no jump: {a} vs {b}");
    }
    editor.undo();
    assert_eq!(*editor.document(), posed);
    editor.undo();
    assert_eq!(*editor.document(), rest);
}

#[test]
fn the_outside_vertices_fix_adds_only_the_missing_corners() {
    let mut editor = Editor::with_default_scene(None, true).unwrap();
    editor.add_surrounding_points();
    assert_eq!(
        editor.document().control_points.len(),
        9,
        "all 8 corners are there already"
    );
    editor.delete_point(0);
    editor.delete_point(0);
    let engine = editor.solver().engine(editor.document()).unwrap();
    assert!(
        engine.outside_count() > 0,
        "two corners gone: vertices stick out"
    );
    editor.add_surrounding_points();
    assert_eq!(editor.error(), None);
    assert_eq!(editor.document().control_points.len(), 9);
    let engine = editor.solver().engine(editor.document()).unwrap();
    assert_eq!(engine.outside_count(), 0);
}

#[test]
fn an_open_is_announced_with_its_time_once_its_first_frame_is_done() {
    let (_folder, path) = octahedron_file();
    let mut editor = Editor::with_default_scene(None, true).unwrap();
    editor.open(path);
    assert_eq!(editor.document().mesh.vertex_count(), 6, "the file is open");
    assert_eq!(editor.notice(), None, "the time waits for the first frame");
    assert!(editor.frame_done());
    let notice = editor.notice().unwrap();
    assert!(
        notice.starts_with("Opened octahedron.obj: 6 vertices, ready to deform in "),
        "{notice}"
    );
    assert!(!editor.frame_done(), "announced once");
}

/// Eq. 2 for the document's pose as the editor's full sum draws it, in the solver's order.
fn full_sum(editor: &Editor) -> Vec<glam::Vec3> {
    let document = editor.document();
    let mut engine = editor.solver().engine(document).unwrap().clone();
    let mut frame = Frame::default();
    engine
        .pose(
            &document.deformed_points(),
            document.handles,
            Summation::Full,
            &mut frame,
        )
        .unwrap();
    frame.positions().to_vec()
}

#[test]
fn a_drag_follows_eq2_and_its_last_frame_is_redrawn_with_the_full_sum() {
    let mut editor = Editor::with_default_scene(None, true).unwrap();
    let start = editor.document().control_points[0].deformed;
    // The button goes down on the point: the drag is readied, nothing is redrawn yet.
    editor.prepare_drag(&[0]);
    editor.poll();
    assert_eq!(editor.solver().shape().positions(), full_sum(&editor));
    let mut summed_otherwise = false;
    for step in 1..=5 {
        editor.set_deformed(0, start + DVec3::new(0.05, 0.02, -0.03) * f64::from(step));
        editor.poll();
        let full = full_sum(&editor);
        let drawn = editor.solver().shape().positions();
        for (drawn, full) in drawn.iter().zip(&full) {
            assert!(
                (*drawn - *full).abs().max_element() < 1e-5,
                "{drawn} vs {full}"
            );
        }
        summed_otherwise |= drawn != full.as_slice();
        // The drag's normals are those of the positions drawn (to packing precision).
        let shape = editor.solver().shape();
        let expected = vertex_normals(shape.positions(), &shape.triangles);
        for (got, want) in shape.normals().iter().zip(&expected) {
            let (got, want) = (unpack_normal(*got), unpack_normal(*want));
            assert!((got - want).length() < 1e-3, "normal {got} vs {want}");
        }
    }
    assert!(
        summed_otherwise,
        "the drag adds one column to a fixed sum, which rounds differently somewhere"
    );
    editor.end_gesture();
    editor.poll();
    assert_eq!(
        editor.solver().shape().positions(),
        full_sum(&editor),
        "after the gesture, the pose is drawn exactly as from scratch"
    );
}

/// The octahedron's scene: 8 points around it and two keys that move corners 0 and 7.
fn animated_octahedron_scene(folder: &std::path::Path) -> PathBuf {
    let corners: Vec<[f64; 3]> = (0..8)
        .map(|i| [0, 1, 2].map(|axis| if i >> axis & 1 == 1 { 1.5 } else { -1.5 }))
        .collect();
    let mut moved = corners.clone();
    moved[0] = [-2.0, -1.5, -1.8];
    moved[7] = [1.5, 2.2, 1.5];
    let scene = serde_json::json!({
        "version": 1,
        "mesh": "octahedron.obj",
        "control_points": corners.iter().map(|c| serde_json::json!({"rest": c})).collect::<Vec<_>>(),
        "animation": {"keys": [
            {"time": 0.0, "deformed": corners},
            {"time": 1.0, "deformed": moved},
        ]},
    });
    let path = folder.join("animated.json");
    std::fs::write(&path, scene.to_string()).unwrap();
    path
}

fn key_lengths(editor: &Editor) -> Vec<usize> {
    let animation = editor.document().animation.as_ref().unwrap();
    animation
        .keys()
        .iter()
        .map(|key| key.targets.len())
        .collect()
}

#[test]
fn an_animated_scene_keeps_its_keys_through_edits_undo_and_save() {
    let (folder, _) = octahedron_file();
    let scene = animated_octahedron_scene(folder.path());
    let mut editor = Editor::with_default_scene(None, true).unwrap();
    editor.open(scene.clone());
    assert_eq!(editor.error(), None);
    let opened = editor.document().clone();
    assert_eq!(key_lengths(&editor), [8, 8]);

    // At rest, structural edits reach every key: the new point is keyed where the key's pose
    // carries it (its rest position in the rest key), the deleted and moved ones follow.
    let inside = DVec3::new(0.1, 0.2, -0.05);
    editor.insert_point(inside);
    editor.insert_point(DVec3::new(-0.3, 0.1, 0.2));
    assert_eq!(key_lengths(&editor), [10, 10]);
    let keys = editor.document().animation.as_ref().unwrap().keys();
    assert!(keys[0].targets[8].distance(inside) < 1e-12);
    assert!(keys[1].targets[8].distance(inside) > 1e-3, "key 1 moves it");
    editor.reorder_point(9, 8);
    let keys = editor.document().animation.as_ref().unwrap().keys();
    assert!(keys[0].targets[9].distance(inside) < 1e-12);
    editor.delete_point(9);
    assert_eq!(key_lengths(&editor), [9, 9]);
    assert_eq!(editor.error(), None);

    // Posed, an edit would bake the rest shape under every key: refused, nothing changed.
    editor.set_deformed(3, DVec3::new(1.6, 1.7, -1.5));
    editor.end_gesture();
    let posed = editor.document().clone();
    editor.insert_point(DVec3::ZERO);
    editor.delete_point(0);
    assert!(
        editor.error().unwrap().contains("animation"),
        "{:?}",
        editor.error()
    );
    assert_eq!(*editor.document(), posed);
    editor.dismiss_error();

    let saved = folder.path().join("saved.json");
    editor.save_scene(&saved).unwrap();
    let reloaded = cagefree_core::io::read_scene(&saved).unwrap().scene;
    assert_eq!(reloaded.animation, posed.animation);
    for _ in 0..5 {
        editor.undo();
    }
    assert_eq!(*editor.document(), opened);
}

#[cfg(unix)]
#[test]
fn saving_over_the_rest_mesh_is_refused_and_the_mesh_kept() {
    let (folder, path) = octahedron_file();
    let before = std::fs::read(&path).unwrap();
    let mut editor = Editor::with_default_scene(None, true).unwrap();
    editor.open(path.clone());
    let document = editor.document().clone();
    let link = folder.path().join("link.obj");
    std::os::unix::fs::symlink(&path, &link).unwrap();
    for target in [&path, &link] {
        let error = editor.save_scene(target).unwrap_err().to_string();
        assert!(error.contains("rest mesh"), "{error}");
    }
    assert_eq!(std::fs::read(&path).unwrap(), before);
    assert_eq!(*editor.document(), document);
    editor
        .save_scene(&folder.path().join("scene.json"))
        .unwrap();
}
