//! The editor without a window: the document, its history, the deformer that follows it, the
//! selection, files being opened, and the one place errors end up. The UI and the tests drive
//! the same methods.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use anyhow::Context as _;
use cagefree_core::hull::ConvexHull;
use cagefree_core::io::read_mesh;
use cagefree_core::io::scene::{ControlPoint, Scene};
use cagefree_core::posing::PosedMesh;
use cagefree_core::{CageError, CoordinateMode, HandleMode, Mesh};
use glam::DVec3;

use super::background::{Poll, Task, Waker};
use super::document::{Document, MeshOrigin};
use super::history::{History, StateId};
use super::mirror::Partner;
use super::pose_tools::PoseTools;
use super::selection::Selection;
use super::solver::{Solver, SyncStatus, build_engine};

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
        document.points.push(ControlPoint::at_rest(interior));
        let engine = build_engine(mesh, &document.rest_points(), document.coordinates)?;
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
        selection.clamp(self.document.points.len());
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

    /// Once per frame: applies finished background work and brings the shape up to date.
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

    /// Opens a mesh (with the 8 surrounding points) or a scene in the background. Unsaved work
    /// is the caller's to ask about; the current document stays until the new one is ready, and
    /// opening is undoable.
    pub fn open(&mut self, path: PathBuf) {
        self.load_generation += 1;
        let label = format!("Opening {}", path.display());
        let task = Task::spawn(label, &self.waker, move || load(&path));
        self.loading = Some(Loading {
            task,
            generation: self.load_generation,
        });
        self.poll();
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
        if targets.len() != self.document.points.len() || self.gesture.is_some() {
            return;
        }
        for (point, &target) in self.document.points.iter_mut().zip(targets) {
            point.deformed = target;
        }
        self.poll();
    }

    /// The document with its current pose made the rest pose, ready for a structural edit.
    fn baked(&mut self) -> Option<Document> {
        self.end_gesture();
        let mut document = self.document.clone();
        if document.is_deformed() {
            if document.animation.is_some() {
                self.fail(
                    "this scene has an animation: adding or removing points while it is posed would change the shape of every key, so put all points back at rest first (A, then Alt+G)",
                );
                return None;
            }
            let Some(vertices) = self.solver.deformed_vertices(&self.document) else {
                self.fail("the coordinates are still being computed: try again in a moment");
                return None;
            };
            document.bake(vertices);
        }
        Some(document)
    }

    /// Checks that `document`'s points can carry a deformation before committing it, so a bad
    /// edit is refused at once instead of undone later.
    fn check_points(&mut self, document: &Document) -> bool {
        match ConvexHull::new(&document.rest_points()) {
            Ok(_) => true,
            Err(error) => {
                self.fail(error.to_string());
                false
            }
        }
    }

    /// Appends a control point at `position` (on the current shape); it becomes the last in
    /// the partition order. If the mesh is deformed, the current shape becomes the rest shape.
    /// With the mirror on, its mirror image follows it (unless it lies on the plane), in the
    /// same undo step.
    pub fn insert_point(&mut self, position: DVec3) {
        let Some(mut next) = self.baked() else {
            return;
        };
        let mut positions = vec![position];
        if let Some(reflection) = self.tools.mirror.reflection()
            && !reflection.on_plane(position)
        {
            positions.push(reflection.reflect(position));
        }
        for &position in &positions {
            if let Err(error) = next.push_point(position) {
                self.fail(error.to_string());
                return;
            }
        }
        if self.check_points(&next) {
            let first = next.points.len() - positions.len();
            let label = match positions.len() {
                1 => format!("Insert point {first}"),
                _ => format!("Insert points {first} and its mirror {}", first + 1),
            };
            self.commit(label, next);
            self.selection = Selection::only(first);
        }
    }

    /// Deletes control point `index`; later points move down by one. Bakes like an insertion.
    pub fn delete_point(&mut self, index: usize) {
        if index >= self.document.points.len() {
            return;
        }
        let Some(mut next) = self.baked() else {
            return;
        };
        if let Err(error) = next.remove_point(index) {
            self.fail(CageError::from(error).to_string());
            return;
        }
        if self.check_points(&next) {
            self.commit(format!("Delete point {index}"), next);
            self.selection = Selection::default();
        }
    }

    /// Deletes every selected point in one undo step.
    pub fn delete_selected(&mut self) {
        let mut points = self.selection.points();
        if points.is_empty() {
            return;
        }
        let Some(mut next) = self.baked() else {
            return;
        };
        // From the last, so the indices still to delete stay put.
        points.reverse();
        for &index in &points {
            if let Err(error) = next.remove_point(index) {
                self.fail(error.to_string());
                return;
            }
        }
        if self.check_points(&next) {
            let label = format!(
                "Delete {}",
                super::transform_modal::describe_points(&points)
            );
            self.commit(label, next);
            self.selection = Selection::default();
        }
    }

    /// Moves control point `from` to position `to` of the insertion order (which rebuilds
    /// partition 1 in the new order). Bakes like an insertion.
    pub fn reorder_point(&mut self, from: usize, to: usize) {
        let count = self.document.points.len();
        if from >= count || to >= count || from == to {
            return;
        }
        let Some(mut next) = self.baked() else {
            return;
        };
        if let Err(error) = next.move_point(from, to) {
            self.fail(CageError::from(error).to_string());
            return;
        }
        self.commit(format!("Move point {from} to place {to}"), next);
        self.selection = Selection::only(to);
    }

    /// Drags point `index` to `deformed` (with the mirror on, its partner by the mirrored
    /// move). Successive calls form one undo step, closed by [`Self::end_gesture`]; the shape
    /// follows at the next [`Self::poll`].
    pub fn set_deformed(&mut self, index: usize, deformed: DVec3) {
        let Some(current) = self.document.points.get(index).map(|p| p.deformed) else {
            return;
        };
        if self.gesture.is_none() {
            self.begin_gesture(format!("Move point {index}"));
        }
        let mut targets = vec![(index, deformed)];
        if let Some(reflection) = self.tools.mirror.reflection()
            && let Partner::Point(partner) =
                reflection.partners(&self.document.rest_points())[index]
        {
            let moved = reflection.reflect(deformed) - reflection.reflect(current);
            targets.push((partner, self.document.points[partner].deformed + moved));
        }
        self.set_targets(&targets);
    }

    /// Starts an edit spread over frames (a transform), one undo step until
    /// [`Self::end_gesture`], or undone without a trace by [`Self::cancel_gesture`].
    pub fn begin_gesture(&mut self, label: impl Into<String>) {
        self.end_gesture();
        self.gesture = Some(Gesture {
            label: label.into(),
            before: self.document.clone(),
        });
    }

    /// Moves points of the gesture under way to new targets (non-finite ones are skipped).
    pub fn set_targets(&mut self, targets: &[(usize, DVec3)]) {
        if self.gesture.is_none() {
            return;
        }
        for &(index, deformed) in targets {
            if let Some(point) = self.document.points.get_mut(index)
                && deformed.is_finite()
            {
                point.deformed = deformed;
            }
        }
    }

    /// Drops the gesture under way: the document is exactly what it was before it.
    pub fn cancel_gesture(&mut self) {
        if let Some(gesture) = self.gesture.take() {
            self.document = gesture.before;
            self.poll();
        }
    }

    /// Closes a drag or numeric edit as one undo step (nothing if nothing changed).
    pub fn end_gesture(&mut self) {
        if let Some(gesture) = self.gesture.take()
            && gesture.before != self.document
        {
            self.history.record(gesture.label, gesture.before);
        }
    }

    pub fn is_in_gesture(&self) -> bool {
        self.gesture.is_some()
    }

    /// Puts point `index` back at its rest position.
    pub fn reset_point(&mut self, index: usize) {
        let mut next = self.document.clone();
        if let Some(point) = next.points.get_mut(index) {
            point.deformed = point.rest;
            self.commit(format!("Reset point {index}"), next);
        }
    }

    /// Puts the selected points back at rest (Alt+G, as Blender clears a location).
    pub fn reset_selected(&mut self) {
        let points = self.selection.points();
        let mut next = self.document.clone();
        for &index in &points {
            if let Some(point) = next.points.get_mut(index) {
                point.deformed = point.rest;
            }
        }
        let label = format!("Reset {}", super::transform_modal::describe_points(&points));
        self.commit(label, next);
    }

    /// Puts every point back at its rest position: the rest mesh again.
    pub fn reset_all(&mut self) {
        let mut next = self.document.clone();
        for point in &mut next.points {
            point.deformed = point.rest;
        }
        self.commit("Reset all points".to_owned(), next);
    }

    pub fn set_mode(&mut self, mode: HandleMode) {
        let mut next = self.document.clone();
        next.mode = mode;
        self.commit(format!("Handles: {}", mode.name()), next);
    }

    /// Switches the coordinate mode (or the smooth mode's locality): one undo step; the engine
    /// is rebuilt in the background.
    pub fn set_coordinates(&mut self, coordinates: CoordinateMode) {
        if coordinates == self.document.coordinates {
            return;
        }
        let mut next = self.document.clone();
        next.coordinates = coordinates;
        let label = match coordinates.locality() {
            None => "Coordinates: paper".to_owned(),
            Some(locality) => format!("Coordinates: smooth, locality {}", locality.get()),
        };
        self.commit(label, next);
    }

    /// The one-click fix for vertices outside the hull: adds the 8 points around the (current)
    /// mesh's bounding box, which enclose every vertex.
    pub fn add_surrounding_points(&mut self) {
        let Some(mut next) = self.baked() else {
            return;
        };
        // Corners already there (the usual start) are not added twice.
        let surrounding = next.surrounding_points();
        let diagonal = surrounding[0].rest.distance(surrounding[7].rest);
        let missing: Vec<ControlPoint> = surrounding
            .into_iter()
            .filter(|corner| {
                next.points
                    .iter()
                    .all(|p| p.rest.distance(corner.rest) > 1e-6 * diagonal)
            })
            .collect();
        if missing.is_empty() {
            self.notify("The 8 surrounding points are already there");
            return;
        }
        let label = format!("Add {} surrounding points", missing.len());
        for corner in missing {
            if let Err(error) = next.push_point(corner.rest) {
                self.fail(error.to_string());
                return;
            }
        }
        if self.check_points(&next) {
            self.commit(label, next);
        }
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
        self.selection.clamp(self.document.points.len());
    }

    /// Every hit of `ray` with the shape on screen, nearest first.
    pub fn hits(&mut self, ray: &cagefree_core::ray::Ray) -> Vec<cagefree_core::ray::Hit> {
        self.solver.hits(&self.document, ray)
    }

    /// The shape on screen in full precision (eq. 2 of the current pose), e.g. for export.
    pub fn deformed_mesh(&self) -> Option<Mesh> {
        Some(Mesh {
            positions: self.solver.deformed_vertices(&self.document)?,
            triangles: self.document.mesh.triangles.clone(),
        })
    }

    /// Refuses `path` when it is the file the rest mesh was read from (compared as files, so a
    /// link or another spelling of it too): a scene or an export written there would replace
    /// the mesh the scene needs.
    pub fn refuse_rest_mesh(&self, path: &Path) -> anyhow::Result<()> {
        if let MeshOrigin::File(mesh_path) = &self.document.mesh_origin
            && same_file::is_same_file(path, mesh_path).unwrap_or(false)
        {
            anyhow::bail!(
                "{} is the rest mesh of this scene; writing there would replace it, choose another file",
                path.display()
            );
        }
        Ok(())
    }

    /// Saves the scene to `path` (atomically). A rest mesh that is not exactly a file on disk
    /// (the embedded teapot, a baked shape) is written next to it as `<scene>.rest.ply`.
    pub fn save_scene(&mut self, path: &Path) -> anyhow::Result<()> {
        self.refuse_rest_mesh(path)?;
        self.end_gesture();
        let mesh_path = match &self.document.mesh_origin {
            MeshOrigin::File(mesh_path) => mesh_path.clone(),
            MeshOrigin::Unsaved { .. } => {
                let mesh_path = path.with_extension("rest.ply");
                cagefree_core::io::write_mesh(&mesh_path, &self.document.mesh, None)?;
                mesh_path
            }
        };
        let scene = Scene {
            mesh_path: mesh_path.clone(),
            handles: self.document.mode,
            coordinates: self.document.coordinates,
            control_points: self.document.points.clone(),
            animation: self.document.animation.clone(),
        };
        scene.save(path)?;
        // The rest mesh is now that file; not an edit, so no undo step.
        self.document.mesh_origin = MeshOrigin::File(mesh_path);
        self.scene_path = Some(path.to_owned());
        self.saved_state = self.history.current_id();
        Ok(())
    }
}

/// Reads a mesh (given the 8 surrounding points) or a scene and solves it: everything an open
/// needs, off the UI thread.
fn load(path: &Path) -> anyhow::Result<Loaded> {
    let (document, scene_path) = if is_scene(path) {
        let scene = Scene::load(path)?;
        let mesh = Arc::new(read_mesh(&scene.mesh_path)?);
        let document = Document {
            mesh,
            mesh_origin: MeshOrigin::File(scene.mesh_path),
            points: scene.control_points,
            mode: scene.handles,
            coordinates: scene.coordinates,
            animation: scene.animation,
        };
        (document, Some(path.to_owned()))
    } else {
        let mesh = Arc::new(read_mesh(path)?);
        let origin = MeshOrigin::File(path.to_owned());
        (Document::with_surrounding_points(mesh, origin), None)
    };
    let mesh = Arc::clone(&document.mesh);
    let engine = build_engine(mesh, &document.rest_points(), document.coordinates)?;
    Ok(Loaded {
        document,
        engine,
        scene_path,
    })
}

/// Scenes are JSON; everything else is taken for a mesh.
pub fn is_scene(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pose_its_handles_cannot_solve_is_undone_with_an_error_and_the_shape_kept() {
        let mut editor = Editor::with_default_scene(None, true).unwrap();
        editor.set_coordinates(CoordinateMode::SMOOTH);
        // A second interior point 1e-7 diagonals from the first (coinciding only below 1e-9):
        // their smooth coordinates are all but equal, a singular system for interpolating
        // handles (condition ~1e12), though the paper's handles pose it.
        let first = editor.document().points[8].rest;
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
        assert_eq!(editor.document().mode, HandleMode::Paper);
        assert_eq!(editor.history().undo_label(), Some("Insert point 9"));
        assert_eq!(editor.history().redo_label(), None);
        assert_eq!(editor.solver().shape().positions(), &shown[..]);
        // The edit before it still poses.
        editor.dismiss_error();
        editor.poll();
        assert_eq!(editor.error(), None);
    }
}
