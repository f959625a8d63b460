//! The editor without a window: the document, its history, the deformer that follows it, the
//! selection, files being opened, and the one place errors end up. The UI and the tests drive
//! the same methods.
//!
//! The parts: this module holds the editor's state, its polling of background work and its
//! history steps; `point_edits` the edits of the control points, each committed as one undo
//! step; `scene_file` opening files and writing scene files.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use anyhow::Context as _;
use cagefree_core::posing::PosedMesh;
use cagefree_core::posing::{Hit, Ray};
use cagefree_core::{ControlPoint, Mesh};
use glam::DVec3;

use super::background::{Poll, Task, Waker};
use super::document::{Document, MeshOrigin};
use super::history::{History, StateId};
use super::pose_tools::PoseTools;
use super::selection::Selection;
use super::solver::{Solver, SyncStatus, build_engine};

mod point_edits;
mod scene_file;

/// A document read and solved off the UI thread.
#[derive(Debug)]
struct Loaded {
    document: Document,
    engine: PosedMesh,
    scene_path: Option<PathBuf>,
}

#[derive(Debug)]
struct Loading {
    task: Task<anyhow::Result<Loaded>>,
    /// Only the newest open request is applied.
    generation: u64,
}

/// An open whose first frame is not drawn yet: its notice waits to say how long the whole open
/// took, up to the first frame the mesh can be dragged in.
#[derive(Debug)]
struct Opened {
    name: String,
    started: Instant,
}

/// An edit spread over many frames (a drag, typing a number): one undo step for all of it.
#[derive(Debug)]
struct Gesture {
    label: String,
    before: Document,
}

#[derive(Debug)]
pub struct Editor {
    document: Document,
    history: History,
    solver: Solver,
    selection: Selection,
    tools: PoseTools,
    gesture: Option<Gesture>,
    loading: Option<Loading>,
    load_generation: u64,
    saved_state: StateId,
    scene_path: Option<PathBuf>,
    error: Option<String>,
    /// The last thing done worth confirming ("Saved …", "Opened … in 0.8 s").
    notice: Option<String>,
    opened: Option<Opened>,
    waker: Waker,
    /// Block on workers instead of polling (tests, scripted use): every call leaves the editor
    /// settled.
    blocking: bool,
}

impl Editor {
    /// The embedded teapot with 8 surrounding points and one interior point.
    pub fn with_default_scene(waker: Waker, blocking: bool) -> anyhow::Result<Self> {
        let mesh = Arc::new(crate::default_model::teapot());
        let mut document = Document::with_surrounding_points(
            Arc::clone(&mesh),
            MeshOrigin::Unsaved {
                name: crate::default_model::TEAPOT_NAME.to_owned(),
            },
        );
        let (lo, hi) = mesh
            .bounds()
            .context("the embedded teapot has no vertices")?;
        // Inside the spout's end of the body, so that it has a visible influence.
        let interior = lo + (hi - lo) * DVec3::new(0.62, 0.55, 0.5);
        document
            .control_points
            .push(ControlPoint::at_rest(interior));
        let engine = build_engine(&document.scene)?;
        let mut solver = Solver::default();
        solver.install(engine);
        let mut editor = Self {
            document,
            history: History::default(),
            solver,
            selection: Selection::default(),
            tools: PoseTools::default(),
            gesture: None,
            loading: None,
            load_generation: 0,
            saved_state: 0,
            scene_path: None,
            error: None,
            notice: None,
            opened: None,
            waker,
            blocking,
        };
        editor.saved_state = editor.history.current_id();
        editor.poll();
        Ok(editor)
    }

    pub fn document(&self) -> &Document {
        &self.document
    }

    pub fn solver(&self) -> &Solver {
        &self.solver
    }

    /// The active point (the last clicked), which the heatmap and the numeric fields show.
    pub fn selection(&self) -> Option<usize> {
        self.selection.active()
    }

    /// Every selected point, which the posing tools act on.
    pub fn selected(&self) -> &Selection {
        &self.selection
    }

    pub fn tools(&self) -> &PoseTools {
        &self.tools
    }

    pub fn tools_mut(&mut self) -> &mut PoseTools {
        &mut self.tools
    }

    /// Points `points` may move next (the button went down on one, a transform starts):
    /// readies the engine's drag of them.
    pub fn prepare_drag(&mut self, points: &[usize]) {
        self.solver.prepare_drag(&self.document, points);
    }

    /// Selects just `selection` (or nothing).
    pub fn select(&mut self, selection: Option<usize>) {
        self.set_selection(selection.map_or_else(Selection::default, Selection::only));
    }

    pub fn set_selection(&mut self, mut selection: Selection) {
        selection.clamp(self.document.control_points.len());
        self.selection = selection;
    }

    pub fn history(&self) -> &History {
        &self.history
    }

    pub fn scene_path(&self) -> Option<&Path> {
        self.scene_path.as_deref()
    }

    /// Whether closing now would lose edits.
    pub fn has_unsaved_changes(&self) -> bool {
        self.history.current_id() != self.saved_state
    }

    /// The last error, shown until dismissed.
    pub fn error(&self) -> Option<&str> {
        self.error.as_deref()
    }

    pub fn dismiss_error(&mut self) {
        self.error = None;
    }

    pub fn notice(&self) -> Option<&str> {
        self.notice.as_deref()
    }

    pub fn notify(&mut self, message: impl Into<String>) {
        self.notice = Some(message.into());
    }

    /// Reports a failure; the state stays what it was before the failed action.
    pub fn fail(&mut self, message: impl Into<String>) {
        self.error = Some(message.into());
    }

    /// What runs in the background, if anything, and for how long.
    pub fn progress(&self) -> Option<(String, std::time::Duration)> {
        if let Some(loading) = &self.loading {
            return Some((loading.task.label.clone(), loading.task.elapsed()));
        }
        self.solver
            .busy_label()
            .map(|(label, elapsed)| (label.to_owned(), elapsed))
    }

    /// At the start of a frame: applies background work (an open, a solve) if any is under
    /// way, so that the panels drawn before the viewport show its result. Nothing otherwise:
    /// the frame's one [`Self::poll`] comes after the viewport's input (a drag frame polls
    /// once).
    pub fn poll_background(&mut self) {
        if self.loading.is_some() || self.solver.busy_label().is_some() {
            self.poll();
        }
    }

    /// Once per frame, after the viewport's input: applies finished background work and brings
    /// the shape up to date.
    pub fn poll(&mut self) {
        self.poll_loading();
        self.tools.mirror.update(&self.document.mesh);
        self.solver.set_in_gesture(self.is_in_gesture());
        if let SyncStatus::Failed(error) =
            self.solver.sync(&self.document, &self.waker, self.blocking)
        {
            let message = error.to_string();
            // The document cannot carry a deformation (its rest state, or its pose under its
            // handles): drop the edit that made it; the shape on screen is still the one before.
            let label = self.history.revert(&mut self.document);
            self.clamp_selection();
            self.fail(match label {
                Some(label) => format!("{label} was undone: {message}"),
                None => message,
            });
            self.solver.sync(&self.document, &self.waker, self.blocking);
        }
    }

    /// Called when a frame's work is done, the shape uploaded: completes the notice of an open
    /// whose mesh this frame showed. Returns whether there is a new notice to show.
    pub fn frame_done(&mut self) -> bool {
        if self.solver.engine(&self.document).is_none() {
            return false;
        }
        let Some(opened) = self.opened.take() else {
            return false;
        };
        self.notify(format!(
            "Opened {}: {} vertices, ready to deform in {:.0} ms",
            opened.name,
            self.document.mesh.vertex_count(),
            opened.started.elapsed().as_secs_f64() * 1e3
        ));
        true
    }

    fn poll_loading(&mut self) {
        let Some(loading) = &self.loading else {
            return;
        };
        let result = match if self.blocking {
            loading.task.wait()
        } else {
            loading.task.poll()
        } {
            Poll::Pending => return,
            Poll::Done(result) => result,
            Poll::Lost => Err(anyhow::anyhow!(
                "reading the file crashed (a bug: please report it with the file)"
            )),
        };
        let label = loading.task.label.clone();
        let started = loading.task.started();
        let generation = loading.generation;
        self.loading = None;
        if generation != self.load_generation {
            return;
        }
        match result {
            Ok(loaded) => {
                self.end_gesture();
                let name = loaded.document.mesh_origin.name();
                let before = std::mem::replace(&mut self.document, loaded.document);
                // Reopening what is already open changes nothing worth an undo step.
                if before != self.document {
                    self.history.record(format!("Open {name}"), before);
                }
                self.solver.install(loaded.engine);
                self.scene_path = loaded.scene_path;
                self.saved_state = self.history.current_id();
                self.selection = Selection::default();
                self.opened = Some(Opened { name, started });
            }
            Err(error) => self.fail(format!("{label} failed: {error:#}")),
        }
    }

    /// Commits `next` as one undoable edit.
    fn commit(&mut self, label: String, next: Document) {
        self.end_gesture();
        if next == self.document {
            return;
        }
        let before = std::mem::replace(&mut self.document, next);
        self.history.record(label, before);
        self.clamp_selection();
        self.poll();
    }

    /// Commits `next` (an edit built outside, e.g. of the keys) as one undo step.
    pub fn edit(&mut self, label: impl Into<String>, next: Document) {
        self.commit(label.into(), next);
    }

    /// Shows the points at `targets` (a time of the animation): like a frame change in
    /// Blender, not an edit, so no undo step. Ignored unless there is one target per point.
    pub fn show_pose(&mut self, targets: &[DVec3]) {
        if targets.len() != self.document.control_points.len() || self.gesture.is_some() {
            return;
        }
        for (point, &target) in self.document.control_points.iter_mut().zip(targets) {
            point.deformed = target;
        }
        self.poll();
    }

    pub fn undo(&mut self) {
        self.end_gesture();
        if self.history.undo(&mut self.document).is_some() {
            self.clamp_selection();
            self.poll();
        }
    }

    pub fn redo(&mut self) {
        self.end_gesture();
        if self.history.redo(&mut self.document).is_some() {
            self.clamp_selection();
            self.poll();
        }
    }

    fn clamp_selection(&mut self) {
        self.selection.clamp(self.document.control_points.len());
    }

    /// Every hit of `ray` with the shape on screen, nearest first.
    pub fn hits(&mut self, ray: &Ray) -> Vec<Hit> {
        self.solver.hits(&self.document, ray)
    }

    /// The shape on screen in full precision (eq. 2 of the current pose), e.g. for export.
    pub fn deformed_mesh(&self) -> Option<Mesh> {
        self.solver
            .engine(&self.document)?
            .deformed_mesh(&self.document.deformed_points(), self.document.handles)
            .ok()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cagefree_core::{CoordinateMode, HandleMode};

    #[test]
    fn a_pose_its_handles_cannot_solve_is_undone_with_an_error_and_the_shape_kept() {
        let mut editor = Editor::with_default_scene(None, true).unwrap();
        editor.set_coordinates(CoordinateMode::SMOOTH);
        // A second interior point 1e-7 diagonals from the first (coinciding only below 1e-9):
        // their smooth coordinates are all but equal, a singular system for interpolating
        // handles (condition ~1e12), though the paper's handles pose it.
        let first = editor.document().control_points[8].rest;
        let (lo, hi) = editor.document().mesh.bounds().unwrap();
        editor.insert_point(first + DVec3::new(1.0, 0.3, 0.2).normalize() * 1e-7 * lo.distance(hi));
        assert_eq!(editor.error(), None);
        let shown = editor.solver().shape().positions().to_vec();
        assert_eq!(shown.len(), editor.document().mesh.vertex_count());

        editor.set_mode(HandleMode::Interpolating);
        let error = editor.error().expect("the failed pose is reported");
        assert!(
            error.starts_with(
                "Handles: interpolating was undone: interpolating handles cannot be solved"
            ),
            "{error}"
        );
        assert_eq!(editor.document().handles, HandleMode::Paper);
        assert_eq!(editor.history().undo_label(), Some("Insert point 9"));
        assert_eq!(editor.history().redo_label(), None);
        assert_eq!(editor.solver().shape().positions(), &shown[..]);
        // The edit before it still poses.
        editor.dismiss_error();
        editor.poll();
        assert_eq!(editor.error(), None);
    }
}
