//! A seeded random sequence of thousands of editor actions (insert, delete, drag, undo, redo,
//! reorder, reset, mode switch, open) against a model of the undo history: the editor never
//! panics, keeps the core's invariants, and undo/redo give back exact states.

#![allow(
    clippy::unwrap_used,
    reason = "test helpers: a panic is the test failing"
)]

use cagefree_core::io::write_mesh;
use cagefree_core::normals::vertex_normals;
use cagefree_core::packed_normal::unpack_normal;
use cagefree_core::{Deformer, HandleMode, Mesh};
use cagefree_editor::app::{Document, Editor};
use glam::DVec3;
use std::path::PathBuf;

/// The editor's undo depth; the model forgets as much.
const UNDO_DEPTH: usize = 200;

/// A small closed mesh (an octahedron, subdivided once) to open alongside the teapot.
fn octahedron() -> Mesh {
    let positions = vec![
        DVec3::X,
        DVec3::NEG_X,
        DVec3::Y,
        DVec3::NEG_Y,
        DVec3::Z,
        DVec3::NEG_Z,
    ];
    let triangles = vec![
        [0, 2, 4],
        [2, 1, 4],
        [1, 3, 4],
        [3, 0, 4],
        [2, 0, 5],
        [1, 2, 5],
        [3, 1, 5],
        [0, 3, 5],
    ];
    Mesh {
        positions,
        triangles,
    }
}

/// The octahedron written as `octahedron.obj` into a fresh folder named after `test` (one per
/// test, so that tests running in parallel never share it); returns the folder and the file.
fn octahedron_file(test: &str) -> (PathBuf, PathBuf) {
    let folder = std::env::temp_dir().join(format!("cagefree-{test}-{}", std::process::id()));
    std::fs::create_dir_all(&folder).unwrap();
    let path = folder.join("octahedron.obj");
    write_mesh(&path, &octahedron(), None).unwrap();
    (folder, path)
}

fn random_point_in(rng: &mut fastrand::Rng, document: &Document, spread: f64) -> DVec3 {
    let (lo, hi) = document.mesh.bounds().unwrap();
    let centre = 0.5 * (lo + hi);
    let t = DVec3::new(rng.f64(), rng.f64(), rng.f64()) - 0.5;
    centre + t * (hi - lo) * spread
}

/// The core invariants, checked against a deformer built from scratch for the document.
fn check_invariants(editor: &Editor, full: bool) {
    let document = editor.document();
    let deformer = editor
        .solver()
        .engine(document)
        .expect("a settled editor has the engine of its document")
        .deformer();
    assert_eq!(deformer.points(), document.rest_points().as_slice());
    let order = editor.solver().shape().vertex_order().unwrap();
    assert_eq!(
        order.restore(deformer.rest_vertices()),
        document.mesh.positions
    );
    let shape = editor.solver().shape().positions_in_file_order();
    assert_eq!(shape.len(), document.mesh.vertex_count());
    if !full {
        return;
    }
    let fresh = Deformer::new(&document.mesh.positions, &document.rest_points()).unwrap();
    assert_eq!(fresh.interior_count(), deformer.interior_count());
    assert_eq!(fresh.convex_count(), deformer.convex_count());
    let expected = fresh
        .deform(&document.deformed_points(), document.mode)
        .unwrap();
    let (lo, hi) = document.mesh.bounds().unwrap();
    let scale = lo.distance(hi)
        + document
            .points
            .iter()
            .map(|p| p.deformed.distance(p.rest))
            .sum::<f64>();
    for (shown, expected) in shape.iter().zip(&expected) {
        assert!(
            shown.as_dvec3().distance(*expected) <= 1e-5 * scale,
            "the shape on screen is eq. 2 of the document: {shown} vs {expected}"
        );
    }
    let mut row = vec![0.0; document.points.len()];
    for vertex in (0..document.mesh.vertex_count()).step_by(37) {
        deformer.coordinates().row(vertex, &mut row);
        let sum: f64 = row.iter().sum();
        assert!(
            (sum - 1.0).abs() < 1e-9,
            "partition of unity at vertex {vertex}: {sum}"
        );
    }
}

/// The history the editor should have, kept by the test.
#[derive(Default)]
struct HistoryModel {
    undo: Vec<Document>,
    redo: Vec<Document>,
}

impl HistoryModel {
    fn edited(&mut self, before: Document, after: &Document) {
        if before != *after {
            self.undo.push(before);
            if self.undo.len() > UNDO_DEPTH {
                self.undo.remove(0);
            }
            self.redo.clear();
        }
    }
}

#[test]
fn random_actions_keep_invariants_and_undo_is_exact() {
    let (folder, octahedron_path) = octahedron_file("app-model");

    let mut editor = Editor::with_default_scene(None, true).unwrap();
    let mut model = HistoryModel::default();
    let mut rng = fastrand::Rng::with_seed(2013);
    let mut counts = [0usize; 9];
    for step in 0..2500 {
        let before = editor.document().clone();
        let shape_before = editor.solver().shape().positions_in_file_order();
        let action = rng.usize(0..100);
        match action {
            0..=19 => {
                counts[0] += 1;
                let position = random_point_in(&mut rng, &before, 1.4);
                editor.insert_point(position);
                // Inserting bakes the pose: the shape does not jump.
                if editor.document().points.len() == before.points.len() + 1 {
                    let (lo, hi) = before.mesh.bounds().unwrap();
                    let tolerance = 1e-4 * lo.distance(hi);
                    let after = editor.solver().shape().positions_in_file_order();
                    if after.len() == shape_before.len() {
                        for (a, b) in after.iter().zip(&shape_before) {
                            assert!(a.distance(*b) as f64 <= tolerance, "step {step}: jump");
                        }
                    }
                }
                model.edited(before, editor.document());
            }
            20..=29 => {
                counts[1] += 1;
                if !before.points.is_empty() {
                    editor.delete_point(rng.usize(0..before.points.len()));
                }
                model.edited(before, editor.document());
            }
            30..=49 => {
                counts[2] += 1;
                let index = rng.usize(0..before.points.len());
                let size = before
                    .mesh
                    .bounds()
                    .map(|(lo, hi)| lo.distance(hi))
                    .unwrap();
                // A drag is many frames but one undo step.
                for _ in 0..rng.usize(1..5) {
                    let current = editor.document().points[index].deformed;
                    let offset = DVec3::new(rng.f64(), rng.f64(), rng.f64()) - 0.5;
                    editor.set_deformed(index, current + offset * 0.2 * size);
                    editor.poll();
                }
                editor.end_gesture();
                model.edited(before, editor.document());
            }
            50..=64 => {
                counts[3] += 1;
                editor.undo();
                match model.undo.pop() {
                    Some(expected) => {
                        assert_eq!(*editor.document(), expected, "step {step}: undo is exact");
                        model.redo.push(before);
                    }
                    None => assert_eq!(*editor.document(), before),
                }
            }
            65..=74 => {
                counts[4] += 1;
                editor.redo();
                match model.redo.pop() {
                    Some(expected) => {
                        assert_eq!(*editor.document(), expected, "step {step}: redo is exact");
                        model.undo.push(before);
                    }
                    None => assert_eq!(*editor.document(), before),
                }
            }
            75..=81 => {
                counts[5] += 1;
                let mode = if before.mode == HandleMode::Paper {
                    HandleMode::Interpolating
                } else {
                    HandleMode::Paper
                };
                editor.set_mode(mode);
                model.edited(before, editor.document());
            }
            82..=89 => {
                counts[6] += 1;
                if rng.bool() {
                    editor.reset_all();
                } else {
                    editor.reset_point(rng.usize(0..before.points.len()));
                }
                model.edited(before, editor.document());
            }
            90..=96 => {
                counts[7] += 1;
                let count = before.points.len();
                editor.reorder_point(rng.usize(0..count), rng.usize(0..count));
                model.edited(before, editor.document());
            }
            _ => {
                counts[8] += 1;
                editor.open(octahedron_path.clone());
                assert_eq!(editor.document().mesh.vertex_count(), 6);
                assert_eq!(
                    editor.document().points.len(),
                    8,
                    "a new mesh gets 8 points"
                );
                assert!(!editor.has_unsaved_changes());
                model.edited(before, editor.document());
            }
        }
        editor.dismiss_error();
        check_invariants(&editor, step % 25 == 0);
    }
    assert!(
        counts.iter().all(|&c| c > 20),
        "every action ran: {counts:?}"
    );
    std::fs::remove_dir_all(folder).unwrap();
}

#[test]
fn bad_edits_are_refused_with_a_message_and_change_nothing() {
    let mut editor = Editor::with_default_scene(None, true).unwrap();
    let before = editor.document().clone();
    // A point on top of an existing one.
    editor.insert_point(before.points[0].rest);
    assert!(
        editor.error().unwrap().contains("coincide"),
        "{:?}",
        editor.error()
    );
    assert_eq!(*editor.document(), before);
    editor.dismiss_error();
    // Deleting down to three points leaves no volume.
    for _ in 0..before.points.len() {
        editor.delete_point(0);
    }
    assert_eq!(editor.document().points.len(), 4);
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
    let corner = rest.points[7].rest;
    editor.set_deformed(7, corner + DVec3::new(0.3, 0.4, -0.2));
    editor.end_gesture();
    editor.poll();
    let posed = editor.document().clone();
    let shape = editor.solver().shape().positions_in_file_order();
    let (lo, hi) = rest.mesh.bounds().unwrap();
    editor.insert_point(0.5 * (lo + hi));
    let baked = editor.document();
    assert!(!baked.is_deformed(), "the pose became the rest pose");
    assert_eq!(baked.points[7].rest, posed.points[7].deformed);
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
        editor.document().points.len(),
        9,
        "all 8 corners are there already"
    );
    editor.delete_point(0);
    editor.delete_point(0);
    let deformer = editor
        .solver()
        .engine(editor.document())
        .unwrap()
        .deformer();
    assert!(
        deformer.outside_count() > 0,
        "two corners gone: vertices stick out"
    );
    editor.add_surrounding_points();
    assert_eq!(editor.error(), None);
    assert_eq!(editor.document().points.len(), 9);
    let deformer = editor
        .solver()
        .engine(editor.document())
        .unwrap()
        .deformer();
    assert_eq!(deformer.outside_count(), 0);
}

#[test]
fn an_open_is_announced_with_its_time_once_its_first_frame_is_done() {
    let (folder, path) = octahedron_file("app-open");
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
    std::fs::remove_dir_all(folder).unwrap();
}

/// Eq. 2 for the document's pose as the editor's full sum draws it, in the solver's order.
fn full_sum(editor: &Editor) -> Vec<glam::Vec3> {
    let document = editor.document();
    let deformer = editor.solver().engine(document).unwrap().deformer();
    let mut out = vec![glam::Vec3::ZERO; document.mesh.vertex_count()];
    deformer
        .deform_into(&document.deformed_points(), document.mode, &mut out)
        .unwrap();
    out
}

#[test]
fn a_drag_follows_eq2_and_its_last_frame_is_redrawn_with_the_full_sum() {
    let mut editor = Editor::with_default_scene(None, true).unwrap();
    let start = editor.document().points[0].deformed;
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
    let (folder, _) = octahedron_file("app-animation");
    let scene = animated_octahedron_scene(&folder);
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

    let saved = folder.join("saved.json");
    editor.save_scene(&saved).unwrap();
    let reloaded = cagefree_core::io::scene::Scene::load(&saved).unwrap();
    assert_eq!(reloaded.animation, posed.animation);
    for _ in 0..5 {
        editor.undo();
    }
    assert_eq!(*editor.document(), opened);
    std::fs::remove_dir_all(folder).unwrap();
}

#[cfg(unix)]
#[test]
fn saving_over_the_rest_mesh_is_refused_and_the_mesh_kept() {
    let (folder, path) = octahedron_file("app-save-over-mesh");
    let before = std::fs::read(&path).unwrap();
    let mut editor = Editor::with_default_scene(None, true).unwrap();
    editor.open(path.clone());
    let document = editor.document().clone();
    let link = folder.join("link.obj");
    std::os::unix::fs::symlink(&path, &link).unwrap();
    for target in [&path, &link] {
        let error = editor.save_scene(target).unwrap_err().to_string();
        assert!(error.contains("rest mesh"), "{error}");
    }
    assert_eq!(std::fs::read(&path).unwrap(), before);
    assert_eq!(*editor.document(), document);
    editor.save_scene(&folder.join("scene.json")).unwrap();
    std::fs::remove_dir_all(folder).unwrap();
}
