//! A seeded random sequence of thousands of editor actions (insert, delete, drag, undo, redo,
//! reorder, reset, mode switch, open) against a model of the undo history: the editor never
//! panics, keeps the core's invariants, and undo/redo give back exact states.

use cagefree_core::HandleMode;
use cagefree_core::posing::{BuildOptions, PosedMesh};
use cagefree_editor::app::{Document, Editor};
use glam::DVec3;

use super::octahedron_file;

/// The editor's undo depth; the model forgets as much.
const UNDO_DEPTH: usize = 200;

fn random_point_in(rng: &mut fastrand::Rng, document: &Document, spread: f64) -> DVec3 {
    let (lo, hi) = document.mesh.bounds().unwrap();
    let centre = 0.5 * (lo + hi);
    let t = DVec3::new(rng.f64(), rng.f64(), rng.f64()) - 0.5;
    centre + t * (hi - lo) * spread
}

/// The core invariants, checked against a deformer built from scratch for the document.
fn check_invariants(editor: &Editor, full: bool) {
    let document = editor.document();
    let engine = editor
        .solver()
        .engine(document)
        .expect("a settled editor has the engine of its document");
    assert_eq!(engine.points(), document.rest_points().as_slice());
    assert_eq!(engine.mesh().positions, document.mesh.positions);
    let shape = editor.solver().shape().positions_in_file_order();
    assert_eq!(shape.len(), document.mesh.vertex_count());
    if !full {
        return;
    }
    let fresh = PosedMesh::for_scene(&document.scene, &BuildOptions::default()).unwrap();
    assert_eq!(fresh.interior_count(), engine.interior_count());
    assert_eq!(fresh.convex_count(), engine.convex_count());
    let expected = fresh
        .deformed_vertices(&document.deformed_points(), document.handles)
        .unwrap();
    let (lo, hi) = document.mesh.bounds().unwrap();
    let scale = lo.distance(hi)
        + document
            .control_points
            .iter()
            .map(|p| p.deformed.distance(p.rest))
            .sum::<f64>();
    for (shown, expected) in shape.iter().zip(&expected) {
        assert!(
            shown.as_dvec3().distance(*expected) <= 1e-5 * scale,
            "the shape on screen is eq. 2 of the document: {shown} vs {expected}"
        );
    }
    let rows = engine.dense_coordinates_in_file_order();
    for (vertex, row) in rows
        .chunks(document.control_points.len())
        .enumerate()
        .step_by(37)
    {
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
    let (_folder, octahedron_path) = octahedron_file();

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
                if editor.document().control_points.len() == before.control_points.len() + 1 {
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
                if !before.control_points.is_empty() {
                    editor.delete_point(rng.usize(0..before.control_points.len()));
                }
                model.edited(before, editor.document());
            }
            30..=49 => {
                counts[2] += 1;
                let index = rng.usize(0..before.control_points.len());
                let size = before
                    .mesh
                    .bounds()
                    .map(|(lo, hi)| lo.distance(hi))
                    .unwrap();
                // A drag is many frames but one undo step.
                for _ in 0..rng.usize(1..5) {
                    let current = editor.document().control_points[index].deformed;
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
                let mode = if before.handles == HandleMode::Paper {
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
                    editor.reset_point(rng.usize(0..before.control_points.len()));
                }
                model.edited(before, editor.document());
            }
            90..=96 => {
                counts[7] += 1;
                let count = before.control_points.len();
                editor.reorder_point(rng.usize(0..count), rng.usize(0..count));
                model.edited(before, editor.document());
            }
            _ => {
                counts[8] += 1;
                editor.open(octahedron_path.clone());
                assert_eq!(editor.document().mesh.vertex_count(), 6);
                assert_eq!(
                    editor.document().control_points.len(),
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
}
