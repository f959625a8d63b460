//! Keeps a [`Deformer`] in step with the document and turns the document's pose into the shape
//! on screen.
//!
//! The document is the truth; the deformer is derived from its rest state (mesh and rest
//! points). After an edit, [`Solver::sync`] brings the deformer up to date: an interior point
//! inserted at rest is done in place (the core only splits the cells around it, well within a
//! frame); anything else (a hull change, a deletion, a bake, an undo) goes to a worker thread.
//! A result is used only while it still matches the document; one that arrives for a state
//! that has changed meanwhile is never shown, only reused as the starting point of the next job.
//!
//! The deformer, the hierarchy and the shape on screen number the vertices breadth-first
//! ([`VertexOrder`]), not as the file does: every per-frame pass then reads neighbours from
//! nearby memory. What leaves the solver for the document or a file is in file order.
//!
//! While a single point moves (a drag), eq. 2 runs as a [`PointDrag`]: the other points' share
//! is summed once, and each frame adds the moving point's column; the normals, linear in the
//! moving point, are summed with it ([`cagefree_core::normals::LinearNormals`]). A press on a
//! point readies the drag ([`Solver::prepare_drag`]); otherwise the first moving frame of a
//! gesture (a drag, a typed number) does. When the gesture ends, the pose is redrawn with the full sums in their fixed
//! order, so a pose always ends up drawn the same way however it was reached.

use std::sync::Arc;

use cagefree_core::bvh::Bvh;
use cagefree_core::normals::VertexNormals;
use cagefree_core::packed_normal::{PACKED_Z, PackedNormal};
use cagefree_core::point_drag::PointDrag;
use cagefree_core::ray::Ray;
use cagefree_core::vertex_order::VertexOrder;
use cagefree_core::{CageError, Deformer, HandleMode, Mesh, PointKind};
use glam::{DVec3, Vec3};

use super::background::{Poll, Task, Waker};
use super::document::Document;

/// A deformer for one rest state, with the ray-casting hierarchy over its mesh.
#[derive(Debug)]
pub struct Solved {
    /// The document's mesh, in file order.
    pub mesh: Arc<Mesh>,
    pub rest: Vec<DVec3>,
    /// How the deformer, the hierarchy and `triangles` number the vertices of `mesh`.
    pub order: Arc<VertexOrder>,
    /// The triangles of `mesh` on the vertex numbers of `order` (shared with the shape).
    pub triangles: Arc<Vec<[u32; 3]>>,
    pub deformer: Deformer,
    pub bvh: Bvh,
    /// The normals' patches over `triangles`, made with the rest so that the first frame of a
    /// new mesh need not; the shape takes them.
    normals: Option<VertexNormals>,
}

impl Solved {
    pub fn matches(&self, document: &Document) -> bool {
        Arc::ptr_eq(&self.mesh, &document.mesh)
            && self.rest.len() == document.points.len()
            && self
                .rest
                .iter()
                .zip(&document.points)
                .all(|(a, b)| *a == b.rest)
    }

    /// Builds everything from scratch.
    pub fn build(mesh: Arc<Mesh>, rest: Vec<DVec3>) -> Result<Self, CageError> {
        let order = VertexOrder::breadth_first(&mesh.triangles, mesh.vertex_count());
        let local = order.mesh(&mesh);
        let deformer = Deformer::new(&local.positions, &rest)?;
        // The patches grow on one thread, so the hierarchy fills the second core meanwhile. The
        // deformer runs alone first: it uses both cores, and its timings are shown.
        let (bvh, normals) = rayon::join(
            || Bvh::build(&local.positions, &local.triangles),
            || VertexNormals::new(&local.triangles, local.positions.len()),
        );
        Ok(Self {
            mesh,
            rest,
            order: Arc::new(order),
            triangles: Arc::new(local.triangles),
            deformer,
            bvh,
            normals: Some(normals),
        })
    }
}

/// A failed solve hands its starting point back, so the state before the edit stays usable.
pub type SolveFailure = (CageError, Option<Box<Solved>>);

/// Brings `base` (solved for some other state, or nothing) to the rest state `mesh` + `rest`,
/// incrementally where the difference is one appended or one removed point.
fn solve(base: Option<Solved>, mesh: Arc<Mesh>, rest: Vec<DVec3>) -> Result<Solved, SolveFailure> {
    let Some(mut base) = base else {
        return Solved::build(mesh, rest).map_err(|e| (e, None));
    };
    if !Arc::ptr_eq(&base.mesh, &mesh) {
        if base.mesh.triangles != mesh.triangles {
            return Solved::build(mesh, rest).map_err(|e| (e, Some(Box::new(base))));
        }
        // A bake: same triangles, new rest positions. The order and its triangles still fit,
        // and the hierarchy only needs new boxes.
        let positions = base.order.apply(&mesh.positions);
        return match Deformer::new(&positions, &rest) {
            Ok(deformer) => {
                base.bvh.refit(&positions, &base.triangles);
                Ok(Solved {
                    mesh,
                    rest,
                    order: base.order,
                    triangles: base.triangles,
                    deformer,
                    bvh: base.bvh,
                    normals: base.normals,
                })
            }
            Err(e) => Err((e, Some(Box::new(base)))),
        };
    }
    let edit = if rest.len() == base.rest.len() + 1 && rest[..base.rest.len()] == base.rest[..] {
        base.deformer.insert_point(rest[base.rest.len()])
    } else if let Some(index) = removed_index(&base.rest, &rest) {
        base.deformer.remove_point(index)
    } else {
        Deformer::new(base.deformer.rest_vertices(), &rest).map(|deformer| {
            base.deformer = deformer;
            cagefree_core::Change {
                hull_changed: true,
                cells: Default::default(),
                vertices: cagefree_core::ChangedVertices::All,
            }
        })
    };
    match edit {
        Ok(_) => {
            base.rest = rest;
            Ok(base)
        }
        Err(e) => Err((e, Some(Box::new(base)))),
    }
}

/// The index whose removal turns `before` into `after`, if that is all that changed.
fn removed_index(before: &[DVec3], after: &[DVec3]) -> Option<usize> {
    if before.len() != after.len() + 1 {
        return None;
    }
    let index = before
        .iter()
        .zip(after)
        .position(|(a, b)| a != b)
        .unwrap_or(after.len());
    (before[index + 1..] == after[index..]).then_some(index)
}

/// Eq. 2 in `f32` and the normals for the pose `key`, into `positions` (which hold the `shown`
/// pose's) and `normals`. A pose that differs from the `shown` one in a single effective point
/// continues (or starts) a drag of it; any other, or no `shown` pose, ends the drag
/// (`drag_serial` becomes `None`). Returns whether the drag drew the frame.
fn pose_shape(
    deformer: &Deformer,
    (key, shown): (&PoseKey, Option<&PoseKey>),
    (drag, drag_serial): (&mut PointDrag, &mut Option<u64>),
    vertex_normals: &mut VertexNormals,
    (positions, normals): (&mut [Vec3], &mut [PackedNormal]),
) -> Result<bool, CageError> {
    let effective = deformer.effective_points(&key.deformed, key.mode)?;
    let mut dragged =
        *drag_serial == Some(key.solve_serial) && drag.deform_into(&effective, positions);
    if !dragged {
        *drag_serial = None;
        let before = shown
            .filter(|shown| shown.solve_serial == key.solve_serial)
            .and_then(|shown| deformer.effective_points(&shown.deformed, shown.mode).ok());
        if let Some(before) = before
            && let Some(point) = single_moved_point(&before, &effective)
        {
            let coordinates = deformer.coordinates();
            drag.start(coordinates, vertex_normals, &before, positions, point)?;
            dragged = drag.deform_into(&effective, positions);
            if dragged {
                *drag_serial = Some(key.solve_serial);
            }
        }
    }
    if dragged {
        drag.normals_into(&effective, vertex_normals, normals);
    } else {
        deformer.coordinates().deform_into(&effective, positions);
        vertex_normals.compute(positions, normals);
    }
    Ok(dragged)
}

/// The one index at which `before` and `after` differ, if exactly one does.
fn single_moved_point(before: &[DVec3], after: &[DVec3]) -> Option<usize> {
    if before.len() != after.len() {
        return None;
    }
    let mut moved = (0..after.len()).filter(|&i| before[i] != after[i]);
    match (moved.next(), moved.next()) {
        (Some(point), None) => Some(point),
        _ => None,
    }
}

/// What the shape on screen was computed from, to skip eq. 2 when nothing moved.
#[derive(Clone, Debug, PartialEq)]
struct PoseKey {
    solve_serial: u64,
    deformed: Vec<DVec3>,
    mode: HandleMode,
}

/// The deformed mesh as drawn: f32 positions and normals, with counters the viewport compares
/// to know what to upload. Vertices are in the solver's order (see the module documentation).
#[derive(Debug, Default)]
pub struct Shape {
    pub positions: Vec<Vec3>,
    pub normals: Vec<PackedNormal>,
    pub triangles: Arc<Vec<[u32; 3]>>,
    /// Bumped when the triangles (and so the vertex count) change: upload the whole mesh.
    pub topology_revision: u64,
    /// Bumped whenever positions change: upload the vertices.
    pub vertices_revision: u64,
    /// The rest mesh the topology was taken from.
    mesh: Option<Arc<Mesh>>,
    order: Option<Arc<VertexOrder>>,
    vertex_normals: VertexNormals,
}

impl Shape {
    /// How the shape numbers the vertices of the rest mesh (`None` before the first shape).
    pub fn vertex_order(&self) -> Option<&VertexOrder> {
        self.order.as_deref()
    }

    /// The positions drawn, in the file's vertex order.
    pub fn positions_in_file_order(&self) -> Vec<Vec3> {
        match &self.order {
            Some(order) => order.restore(&self.positions),
            None => self.positions.clone(),
        }
    }
}

#[derive(Debug)]
struct Job {
    task: Task<Result<Solved, SolveFailure>>,
    mesh: Arc<Mesh>,
    rest: Vec<DVec3>,
}

/// What [`Solver::sync`] found.
#[derive(Debug)]
pub enum SyncStatus {
    /// The shape on screen is the document's.
    Ready,
    /// Waiting for a worker.
    Busy,
    /// The document's rest state cannot be solved; the caller should go back to the last good
    /// state. Says why.
    Failed(String),
}

#[derive(Debug, Default)]
pub struct Solver {
    solved: Option<Solved>,
    /// Counts installed solves, so the pose key notices a new deformer.
    solve_serial: u64,
    job: Option<Job>,
    shape: Shape,
    shown: Option<PoseKey>,
    /// Positions the hierarchy was last refitted to, and the vertices revision they came from.
    picking_positions: Vec<DVec3>,
    picking_revision: Option<u64>,
    /// The rest state a worker last failed to solve, so it is not retried every frame.
    failed: Option<(Arc<Mesh>, Vec<DVec3>)>,
    /// The last drag (positions and normals), and the solve it was started on while it is
    /// valid.
    drag: PointDrag,
    drag_serial: Option<u64>,
    /// Whether the drag drew the shown shape (which a gesture's end then redraws).
    drag_drew: bool,
    /// Whether a gesture is under way, so a single moving point may start a drag.
    in_gesture: bool,
    /// Milliseconds of CPU work in the last shape update (eq. 2 and normals, or readying a
    /// drag).
    pub last_pose_ms: f64,
}

impl Solver {
    /// The deformer, if it is the one for `document`.
    pub fn current(&self, document: &Document) -> Option<&Deformer> {
        self.solved_for(document).map(|s| &s.deformer)
    }

    fn solved_for(&self, document: &Document) -> Option<&Solved> {
        self.solved.as_ref().filter(|s| s.matches(document))
    }

    /// Changes whenever a different deformer is installed, e.g. to refresh a heatmap.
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

    /// Replaces everything with a solve made elsewhere (a freshly opened file).
    pub fn install(&mut self, solved: Solved) {
        self.solved = Some(solved);
        self.solve_serial += 1;
    }

    /// Brings the deformer and the shape up to date with `document`, starting a worker if
    /// needed; `wait` blocks until any worker is done (tests, scripts).
    pub fn sync(&mut self, document: &Document, waker: &Waker, wait: bool) -> SyncStatus {
        loop {
            if let Some(failure) = self.collect(document, wait) {
                return SyncStatus::Failed(failure);
            }
            if self.current(document).is_some() {
                self.update_shape(document);
                return SyncStatus::Ready;
            }
            if self.job.is_some() {
                return SyncStatus::Busy;
            }
            if self.failed.as_ref().is_some_and(|(mesh, rest)| {
                Arc::ptr_eq(mesh, &document.mesh) && *rest == document.rest_points()
            }) {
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
    fn collect(&mut self, document: &Document, wait: bool) -> Option<String> {
        let job = self.job.as_ref()?;
        let result = match if wait {
            job.task.wait()
        } else {
            job.task.poll()
        } {
            Poll::Pending => return None,
            Poll::Done(result) => result.map_err(|(error, base)| (error.to_string(), base)),
            Poll::Lost => Err((
                "the coordinate computation crashed (a bug: please report it with the scene)"
                    .to_owned(),
                None,
            )),
        };
        let job = self.job.take()?;
        let for_current_state =
            Arc::ptr_eq(&job.mesh, &document.mesh) && job.rest == document.rest_points();
        if result.is_err() {
            self.failed = Some((Arc::clone(&job.mesh), job.rest.clone()));
        }
        let (solved, error) = match result {
            Ok(solved) => (Some(solved), None),
            Err((error, base)) => (base.map(|b| *b), Some(error)),
        };
        // A stale result never replaces a deformer that is already right for the document.
        if let Some(solved) = solved
            && self.current(document).is_none()
        {
            self.install(solved);
        }
        error.filter(|_| for_current_state)
    }

    /// Solves in place when that is quick, otherwise starts a worker. Returns an error only for
    /// an in-place solve.
    fn start(&mut self, document: &Document, waker: &Waker) -> Option<String> {
        let rest = document.rest_points();
        if let Some(solved) = &mut self.solved
            && Arc::ptr_eq(&solved.mesh, &document.mesh)
            && rest.len() == solved.rest.len() + 1
            && rest[..solved.rest.len()] == solved.rest[..]
            && solved
                .deformer
                .hull()
                .strictly_contains(solved.deformer.points(), rest[solved.rest.len()])
        {
            return match solved.deformer.insert_point(rest[solved.rest.len()]) {
                Ok(_) => {
                    solved.rest = rest;
                    self.solve_serial += 1;
                    None
                }
                Err(error) => Some(error.to_string()),
            };
        }
        let base = self.solved.take();
        let mesh = Arc::clone(&document.mesh);
        let label = if base.as_ref().is_some_and(|b| Arc::ptr_eq(&b.mesh, &mesh)) {
            "Updating coordinates".to_owned()
        } else {
            format!("Coordinates of {} vertices", mesh.vertex_count())
        };
        let job_mesh = Arc::clone(&mesh);
        let job_rest = rest.clone();
        self.job = Some(Job {
            task: Task::spawn(label, waker, move || solve(base, job_mesh, job_rest)),
            mesh,
            rest,
        });
        None
    }

    /// What the shape for `document`'s pose would be computed from.
    fn pose_key(&self, document: &Document) -> PoseKey {
        PoseKey {
            solve_serial: self.solve_serial,
            deformed: document.deformed_points(),
            mode: document.mode,
        }
    }

    /// Eq. 2 and normals for the document's pose, skipped when nothing moved.
    fn update_shape(&mut self, document: &Document) {
        let key = self.pose_key(document);
        if self.shown.as_ref() == Some(&key) {
            return;
        }
        let Some(solved) = self.solved.as_mut() else {
            return;
        };
        let start = std::time::Instant::now();
        let shape = &mut self.shape;
        // Topology is compared once per new mesh (a bake keeps it), not every frame.
        if !shape
            .mesh
            .as_ref()
            .is_some_and(|mesh| Arc::ptr_eq(mesh, &solved.mesh))
        {
            let vertex_count = solved.mesh.vertex_count();
            if shape.triangles != solved.triangles || shape.positions.len() != vertex_count {
                shape.triangles = Arc::clone(&solved.triangles);
                shape.vertex_normals = solved
                    .normals
                    .take()
                    .unwrap_or_else(|| VertexNormals::new(&solved.triangles, vertex_count));
                shape.positions = vec![Vec3::ZERO; vertex_count];
                shape.normals = vec![PACKED_Z; vertex_count];
                shape.topology_revision += 1;
            }
            shape.mesh = Some(Arc::clone(&solved.mesh));
            shape.order = Some(Arc::clone(&solved.order));
        }
        // The points match the deformer (checked by `current`), so this cannot fail.
        let dragging = self.in_gesture.then_some(self.shown.as_ref()).flatten();
        if let Ok(dragged) = pose_shape(
            &solved.deformer,
            (&key, dragging),
            (&mut self.drag, &mut self.drag_serial),
            &mut shape.vertex_normals,
            (&mut shape.positions, &mut shape.normals),
        ) {
            self.drag_drew = dragged;
            shape.vertices_revision += 1;
            self.shown = Some(key);
        }
        self.last_pose_ms = start.elapsed().as_secs_f64() * 1e3;
    }

    /// Starts the drag of `point` before it moves (the button went down on it), so that the
    /// first moving frame too adds one column and makes its normals without visiting the
    /// triangles. Does nothing unless the shape shows the document's pose, or where moving
    /// `point` moves other effective points (a hull point with interpolating handles).
    pub fn prepare_drag(&mut self, document: &Document, point: usize) {
        let Some(solved) = self.solved.as_ref().filter(|s| s.matches(document)) else {
            return;
        };
        let key = self.pose_key(document);
        let prepared = self.drag_serial == Some(self.solve_serial) && self.drag.point() == point;
        let moves_others = key.mode == HandleMode::Interpolating
            && point < key.deformed.len()
            && solved.deformer.point_kind(point) == PointKind::Hull;
        if self.shown.as_ref() != Some(&key) || prepared || moves_others {
            return;
        }
        let Ok(effective) = solved.deformer.effective_points(&key.deformed, key.mode) else {
            return;
        };
        let start = std::time::Instant::now();
        let coordinates = solved.deformer.coordinates();
        let shape = &self.shape;
        if self
            .drag
            .start(
                coordinates,
                &shape.vertex_normals,
                &effective,
                &shape.positions,
                point,
            )
            .is_ok()
        {
            self.drag_serial = Some(self.solve_serial);
        }
        // The work of this frame for the shape, though nothing moved yet.
        self.last_pose_ms = start.elapsed().as_secs_f64() * 1e3;
    }

    /// Says whether a gesture is under way. When one ends, a shape drawn by a drag is redrawn
    /// with the full sum of eq. 2 (in its fixed order) at the next update.
    pub fn set_in_gesture(&mut self, in_gesture: bool) {
        self.in_gesture = in_gesture;
        if !in_gesture && std::mem::take(&mut self.drag_drew) {
            self.drag_serial = None;
            self.shown = None;
        }
    }

    /// Eq. 2 in full precision for the document's pose, in file order: the mesh a bake or an
    /// export gets.
    pub fn deformed_vertices(&self, document: &Document) -> Option<Vec<DVec3>> {
        let solved = self.solved_for(document)?;
        let deformed = solved
            .deformer
            .deform(&document.deformed_points(), document.mode)
            .ok()?;
        Some(solved.order.restore(&deformed))
    }

    /// Each vertex's coordinate for control point `point`, in file order (for exports).
    pub fn column_in_file_order(&self, document: &Document, point: usize) -> Option<Vec<f64>> {
        let solved = self.solved_for(document)?;
        (point < solved.rest.len()).then(|| {
            solved
                .order
                .restore(&solved.deformer.coordinates().column(point))
        })
    }

    /// Every hit of `ray` with the shape on screen, nearest first. Refits the hierarchy to the
    /// current shape first if it moved since the last pick.
    pub fn hits(&mut self, document: &Document, ray: &Ray) -> Vec<cagefree_core::ray::Hit> {
        let Some(solved) = self.solved.as_mut().filter(|s| s.matches(document)) else {
            return Vec::new();
        };
        if self.picking_revision != Some(self.shape.vertices_revision) {
            self.picking_positions.clear();
            self.picking_positions
                .extend(self.shape.positions.iter().map(|p| p.as_dvec3()));
            solved.bvh.refit(&self.picking_positions, &solved.triangles);
            self.picking_revision = Some(self.shape.vertices_revision);
        }
        solved
            .bvh
            .hits(&self.picking_positions, &solved.triangles, ray)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn removed_index_finds_the_one_missing_point() {
        let points: Vec<DVec3> = (0..5).map(|i| DVec3::splat(i as f64)).collect();
        for index in 0..5 {
            let mut after = points.clone();
            after.remove(index);
            assert_eq!(removed_index(&points, &after), Some(index));
        }
        let mut moved = points.clone();
        moved.remove(1);
        moved[2] = DVec3::splat(9.0);
        assert_eq!(removed_index(&points, &moved), None);
        assert_eq!(removed_index(&points, &points), None);
    }
}
