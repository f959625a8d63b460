//! Keeps a posing engine ([`PosedMesh`]) in step with the document and shows the document's pose.
//!
//! The document is the truth; the engine is derived from its rest state (mesh and rest points).
//! After an edit, [`Solver::sync`] finds the edit from the engine's state to the document's
//! ([`Edit::between`]): one the engine does within a frame (an interior point inserted at rest)
//! is done in place; anything else (a hull change, a deletion, a bake, an undo) goes to a worker
//! thread, with the engine. A result is used only while it still matches the document; one that
//! arrives for a state that has changed meanwhile is never shown, only reused as the starting
//! point of the next job.
//!
//! During a gesture (a drag, a typed number) the pose is drawn incrementally, by the engine's
//! drag where few points move; a press on a point readies that drag ([`Solver::prepare_drag`]).
//! Outside a gesture it is drawn with the full sums in their fixed order, so the frame after a
//! gesture ends is drawn the same way however the pose was reached.

use std::sync::Arc;

use cagefree_core::posing::{
    BuildOptions, Drawn, Edit, Frame, Hit, PackedNormal, PosedMesh, Ray, Summation, VertexOrder,
};

use cagefree_core::{CoordinateMode, DeformationError, Mesh, Scene};
use glam::{DVec3, Vec3};

use super::background::{Poll, Task, Waker};
use super::document::Document;

/// The engine for a scene's rest state, built from scratch (opening a file, another
/// coordinate mode).
pub fn build_engine(scene: &Scene) -> Result<PosedMesh, DeformationError> {
    let options = BuildOptions {
        // The first click on a freshly opened mesh should not wait for the hierarchy.
        picking_ahead: true,
        ..BuildOptions::default()
    };
    PosedMesh::for_scene(scene, &options)
}

/// A failed solve hands its starting point back, so the state before the edit stays usable.
pub type SolveFailure = (DeformationError, Option<Box<PosedMesh>>);

/// Brings `base` (the engine of some other state, or nothing) to the rest state `mesh` + `rest`
/// in coordinate mode `coordinates` (an engine of another mode is built afresh).
fn solve(
    base: Option<PosedMesh>,
    mesh: Arc<Mesh>,
    rest: &[DVec3],
    coordinates: CoordinateMode,
) -> Result<PosedMesh, SolveFailure> {
    let Some(mut engine) = base.filter(|base| base.coordinate_mode() == coordinates) else {
        let scene = Scene {
            coordinates,
            ..Scene::new(mesh, rest)
        };
        return build_engine(&scene).map_err(|e| (e, None));
    };
    let Some(edit) = Edit::between((engine.mesh(), engine.points()), (&mesh, rest)) else {
        return Ok(engine);
    };
    match engine.apply(edit) {
        Ok(_) => Ok(engine),
        Err(e) => Err((e, Some(Box::new(engine)))),
    }
}

/// The deformed mesh as drawn, with counters the viewport compares to know what to upload.
/// Vertices are in the engine's order (see [`PosedMesh`]).
#[derive(Debug, Default)]
pub struct Shape {
    frame: Frame,
    pub triangles: Arc<Vec<[u32; 3]>>,
    /// Bumped when the triangles (and so the vertex count) change: upload the whole mesh.
    pub topology_revision: u64,
    /// The rest mesh the topology was taken from.
    mesh: Option<Arc<Mesh>>,
    order: Option<Arc<VertexOrder>>,
}

impl Shape {
    pub fn positions(&self) -> &[Vec3] {
        self.frame.positions()
    }

    pub fn normals(&self) -> &[PackedNormal] {
        self.frame.normals()
    }

    /// Whether the engine's drag of the moving points drew the last frame (not the full sum).
    pub fn drawn_by_drag(&self) -> bool {
        self.frame.drawn_by_drag()
    }

    /// Changes whenever positions change: upload the vertices.
    pub fn vertices_revision(&self) -> u64 {
        self.frame.serial()
    }

    /// How the shape numbers the vertices of the rest mesh (`None` before the first shape).
    pub fn vertex_order(&self) -> Option<&VertexOrder> {
        self.order.as_deref()
    }

    /// The positions drawn, in the file's vertex order.
    pub fn positions_in_file_order(&self) -> Vec<Vec3> {
        match &self.order {
            Some(order) => order.restore(self.positions()),
            None => self.positions().to_vec(),
        }
    }
}

#[derive(Debug)]
struct Job {
    task: Task<Result<PosedMesh, SolveFailure>>,
    mesh: Arc<Mesh>,
    rest: Vec<DVec3>,
    coordinates: CoordinateMode,
}

/// What [`Solver::sync`] found.
#[derive(Debug)]
pub enum SyncStatus {
    /// The shape on screen is the document's.
    Ready,
    /// Waiting for a worker.
    Busy,
    /// The document's rest state cannot be solved, or its pose cannot be drawn (interpolating
    /// handles in smooth mode on a singular system); the shape on screen stays the last good
    /// one, and the caller should go back to the last good state. Says why.
    Failed(SolveError),
}

/// Why a document has no engine or no shape.
#[derive(Debug, thiserror::Error)]
pub enum SolveError {
    #[error(transparent)]
    Cage(#[from] DeformationError),
    #[error("the coordinate computation crashed (a bug: please report it with the scene)")]
    Crashed,
}

#[derive(Debug, Default)]
pub struct Solver {
    engine: Option<PosedMesh>,
    /// Counts installed and edited engines, e.g. to refresh a heatmap.
    solve_serial: u64,
    job: Option<Job>,
    shape: Shape,
    /// The rest state a worker last failed to solve, so it is not retried every frame.
    failed: Option<(Arc<Mesh>, Vec<DVec3>, CoordinateMode)>,
    /// Whether a gesture is under way, so that its frames may be drawn by a drag.
    in_gesture: bool,
    /// Milliseconds of CPU work in the last shape update (eq. 2 and normals, or readying a
    /// drag).
    pub last_pose_ms: f64,
}

impl Solver {
    /// The engine, if it is the one for `document`.
    pub fn engine(&self, document: &Document) -> Option<&PosedMesh> {
        self.engine
            .as_ref()
            .filter(|engine| is_for(engine, document))
    }

    /// Changes whenever a different engine state is installed, e.g. to refresh a heatmap.
    pub fn solve_serial(&self) -> u64 {
        self.solve_serial
    }

    pub fn shape(&self) -> &Shape {
        &self.shape
    }

    pub fn busy_label(&self) -> Option<(&str, std::time::Duration)> {
        self.job
            .as_ref()
            .map(|job| (job.task.label.as_str(), job.task.elapsed()))
    }

    /// Replaces the engine with one made elsewhere (a freshly opened file).
    pub fn install(&mut self, engine: PosedMesh) {
        self.engine = Some(engine);
        self.solve_serial += 1;
    }

    /// Brings the engine and the shape up to date with `document`, starting a worker if
    /// needed; `wait` blocks until any worker is done (tests, scripts).
    pub fn sync(&mut self, document: &Document, waker: &Waker, wait: bool) -> SyncStatus {
        loop {
            if let Some(failure) = self.collect(document, wait) {
                return SyncStatus::Failed(failure);
            }
            if self.engine(document).is_some() {
                return match self.update_shape(document) {
                    Ok(()) => SyncStatus::Ready,
                    Err(error) => SyncStatus::Failed(error.into()),
                };
            }
            if self.job.is_some() {
                return SyncStatus::Busy;
            }
            if self
                .failed
                .as_ref()
                .is_some_and(|(mesh, rest, coordinates)| {
                    Arc::ptr_eq(mesh, &document.mesh)
                        && document.has_rest_points(rest)
                        && *coordinates == document.coordinates
                })
            {
                return SyncStatus::Busy;
            }
            if let Some(failure) = self.start(document, waker) {
                return SyncStatus::Failed(failure);
            }
            if !wait && self.job.is_some() {
                return SyncStatus::Busy;
            }
        }
    }

    /// Takes a finished worker's result. Returns its error if it was for the current state.
    fn collect(&mut self, document: &Document, wait: bool) -> Option<SolveError> {
        let job = self.job.as_ref()?;
        let result = match if wait {
            job.task.wait()
        } else {
            job.task.poll()
        } {
            Poll::Pending => return None,
            Poll::Done(result) => result.map_err(|(error, base)| (SolveError::Cage(error), base)),
            Poll::Lost => Err((SolveError::Crashed, None)),
        };
        let job = self.job.take()?;
        let for_current_state = Arc::ptr_eq(&job.mesh, &document.mesh)
            && document.has_rest_points(&job.rest)
            && job.coordinates == document.coordinates;
        if result.is_err() {
            self.failed = Some((Arc::clone(&job.mesh), job.rest.clone(), job.coordinates));
        }
        let (engine, error) = match result {
            Ok(engine) => (Some(engine), None),
            Err((error, base)) => (base.map(|b| *b), Some(error)),
        };
        // A stale result never replaces an engine that is already right for the document.
        if let Some(engine) = engine
            && self.engine(document).is_none()
        {
            self.install(engine);
        }
        error.filter(|_| for_current_state)
    }

    /// Edits in place when that is quick, otherwise starts a worker. Returns an error only for
    /// an in-place edit.
    fn start(&mut self, document: &Document, waker: &Waker) -> Option<SolveError> {
        let rest = document.rest_points();
        if let Some(engine) = &mut self.engine
            && engine.coordinate_mode() == document.coordinates
            && let Some(edit) =
                Edit::between((engine.mesh(), engine.points()), (&document.mesh, &rest))
            && engine.edits_locally(&edit)
        {
            return match engine.apply(edit) {
                Ok(_) => {
                    self.solve_serial += 1;
                    None
                }
                Err(error) => Some(error.into()),
            };
        }
        let base = self.engine.take();
        let mesh = Arc::clone(&document.mesh);
        let label = if base.as_ref().is_some_and(|b| Arc::ptr_eq(b.mesh(), &mesh)) {
            "Updating coordinates".to_owned()
        } else {
            format!("Coordinates of {} vertices", mesh.vertex_count())
        };
        let job_mesh = Arc::clone(&mesh);
        let job_rest = rest.clone();
        let coordinates = document.coordinates;
        self.job = Some(Job {
            task: Task::spawn(label, waker, move || {
                solve(base, job_mesh, &job_rest, coordinates)
            }),
            mesh,
            rest,
            coordinates,
        });
        None
    }

    /// Eq. 2 and normals for the document's pose, skipped when the shape shows it already. On an
    /// error the shape is left as it was.
    fn update_shape(&mut self, document: &Document) -> Result<(), DeformationError> {
        let summation = if self.in_gesture {
            Summation::Incremental
        } else {
            Summation::Full
        };
        let Some(engine) = self.engine.as_mut() else {
            return Ok(());
        };
        let shape = &mut self.shape;
        let shown_vertices = shape.positions().len();
        let start = std::time::Instant::now();
        // The points match the engine (checked by `engine`), so this fails only for interpolating
        // handles in smooth mode on a singular system (`SmoothError::SingularHandles`), which
        // leaves the frame as it was.
        let posed = engine.pose(
            &document.deformed_points(),
            document.handles,
            summation,
            &mut shape.frame,
        )?;
        if posed.drawn != Drawn::Unchanged {
            self.last_pose_ms = start.elapsed().as_secs_f64() * 1e3;
        }
        // Topology is compared once per new mesh (a bake keeps it), not every frame, and taken
        // only with a frame of it, so that the triangles always index the positions.
        if !shape
            .mesh
            .as_ref()
            .is_some_and(|mesh| Arc::ptr_eq(mesh, engine.mesh()))
        {
            let triangles = engine.triangles();
            if !Arc::ptr_eq(&shape.triangles, triangles)
                && (shape.triangles != *triangles || shown_vertices != engine.vertex_count())
            {
                shape.topology_revision += 1;
            }
            shape.triangles = Arc::clone(triangles);
            shape.mesh = Some(Arc::clone(engine.mesh()));
            shape.order = Some(Arc::clone(engine.order()));
        }
        Ok(())
    }

    /// Readies the drag of `points` before they move (the button went down on it), so that the
    /// first moving frame too adds only the moving columns and makes its normals without
    /// visiting the triangles. Does nothing unless the shape shows the document's engine.
    pub fn prepare_drag(&mut self, document: &Document, points: &[usize]) {
        let Some(engine) = self.engine.as_mut().filter(|e| is_for(e, document)) else {
            return;
        };
        let start = std::time::Instant::now();
        if engine.prepare_drag(points, document.handles, &self.shape.frame) {
            // The work of this frame for the shape, though nothing moved yet.
            self.last_pose_ms = start.elapsed().as_secs_f64() * 1e3;
        }
    }

    /// Says whether a gesture is under way. When one ends, a shape drawn by a drag is redrawn
    /// with the full sum of eq. 2 (in its fixed order) at the next update.
    pub fn set_in_gesture(&mut self, in_gesture: bool) {
        self.in_gesture = in_gesture;
    }

    /// Eq. 2 in full precision for the document's pose, in file order: the mesh a bake or an
    /// export gets.
    pub fn deformed_vertices(&self, document: &Document) -> Option<Vec<DVec3>> {
        self.engine(document)?
            .deformed_vertices(&document.deformed_points(), document.handles)
            .ok()
    }

    /// Each vertex's coordinate for control point `point`, in file order (for exports).
    pub fn column_in_file_order(&self, document: &Document, point: usize) -> Option<Vec<f64>> {
        self.engine(document)?.column_in_file_order(point).ok()
    }

    /// Every hit of `ray` with the shape on screen, nearest first.
    pub fn hits(&mut self, document: &Document, ray: &Ray) -> Vec<Hit> {
        match self.engine.as_mut().filter(|e| is_for(e, document)) {
            Some(engine) => engine.pick(&self.shape.frame, ray),
            None => Vec::new(),
        }
    }
}

/// Whether `engine` is for `document`'s rest state, in its coordinate mode.
fn is_for(engine: &PosedMesh, document: &Document) -> bool {
    engine.is_for_scene(&document.scene)
}
