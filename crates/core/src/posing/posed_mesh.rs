//! [`PosedMesh`]: a mesh with its control points, posed frame by frame.

use super::drag::{Drag, MAX_DRAG_POINTS};
use super::edit::{Edit, Edited};
use super::frame::{Frame, Shown, next_serial};
use super::picking::Picking;
use super::shapes::{AnimationShapes, KeyShape, Shape};
use crate::animation::Animation;
use crate::coordinates::{CoordinateBuffers, CoordinateMode, HandleMode};
use crate::deformer::Timings;
use crate::deformer::{Change, ChangedVertices, Deformer, PointKind};
use crate::error::{ContractError, DeformationError};
use crate::mesh::Mesh;
use crate::normals::VertexNormals;
use crate::packed_normal::{PACKED_Z, unpack_normal};
use crate::partition::CellChange;
use crate::ray::{Hit, Ray};
use crate::scene::Scene;
use crate::vertex_order::VertexOrder;
use glam::DVec3;
use glam::Vec3;
use rayon::prelude::*;
use std::sync::Arc;
use std::time::Instant;

/// How an engine is built, besides its scene.
#[derive(Clone, Debug, Default)]
pub struct BuildOptions {
    /// Build the picking hierarchy with the engine, so that the first ray does not wait for it
    /// (an editor); otherwise the first [`PosedMesh::pick`] builds it (one-off renders never do).
    pub picking_ahead: bool,
    /// Where the coordinates are computed into: the memory of engines dropped before, for
    /// callers that build again and again (the bench). Cloning shares the pools.
    pub buffers: CoordinateBuffers,
}

/// What an engine was built with, kept across its edits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct BuildParams {
    coordinates: CoordinateMode,
    picking_ahead: bool,
}

/// How a pose may be drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Summation {
    /// Eq. 2 summed in its fixed order: the same frame for a pose however it was reached (a
    /// still image, the frame after a gesture).
    Full,
    /// A drag may draw it where only a few points moved since the frame drawn last (the
    /// frames of a gesture).
    Incremental,
}

/// How [`PosedMesh::pose`] drew the frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Drawn {
    /// The frame already showed the pose.
    Unchanged,
    /// The full sum of eq. 2 and a pass of the normals over the triangles.
    FullSum,
    /// A drag of `moving` effective points, `started` on this frame.
    Drag { moving: usize, started: bool },
}

/// What a pose cost.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Posed {
    pub drawn: Drawn,
    /// Eq. 2 (or the drag's share of it).
    pub positions_ms: f64,
    pub normals_ms: f64,
}

impl Posed {
    const UNCHANGED: Self = Self {
        drawn: Drawn::Unchanged,
        positions_ms: 0.0,
        normals_ms: 0.0,
    };
}

/// A mesh, its control points and everything derived from them to pose it: the vertex order
/// the frames use, the coordinates, the normals' patches, the current drag and the picking
/// hierarchy. Built from a mesh in file order; frames are in its own vertex order (neighbours
/// close in memory, [`VertexOrder`]); what it hands back for files is in file order.
#[derive(Clone, Debug)]
pub struct PosedMesh {
    /// The rest mesh, in file order.
    mesh: Arc<Mesh>,
    params: BuildParams,
    order: Arc<VertexOrder>,
    /// The mesh's triangles (in their file order) on the engine's vertex numbers.
    triangles: Arc<Vec<[u32; 3]>>,
    /// On the rest positions in the engine's order.
    deformer: Deformer,
    patches: VertexNormals,
    drag: Drag,
    picking: Picking,
    /// Fresh after every edit, so that frames and drags of an older state are not taken for
    /// this one's.
    state: u64,
}

impl PosedMesh {
    /// Builds everything to pose `scene`'s rest state: its mesh (whose triangles index its
    /// vertices: mesh readers check) and its control points at rest, in its coordinate mode.
    /// The engine follows the scene's later edits through [`PosedMesh::apply`].
    pub fn for_scene(scene: &Scene, options: &BuildOptions) -> Result<Self, DeformationError> {
        let params = BuildParams {
            coordinates: scene.coordinates,
            picking_ahead: options.picking_ahead,
        };
        Self::build_with_buffers(
            Arc::clone(&scene.mesh),
            &scene.rest_points(),
            params,
            &options.buffers,
        )
    }

    fn build_with_buffers(
        mesh: Arc<Mesh>,
        points: &[DVec3],
        params: BuildParams,
        buffers: &CoordinateBuffers,
    ) -> Result<Self, DeformationError> {
        let order = VertexOrder::breadth_first(&mesh.triangles, mesh.vertex_count());
        let local = order.mesh(&mesh);
        // The deformer runs alone: it uses both cores. The patches grow on one thread, so the
        // hierarchy fills the second core meanwhile.
        let deformer = new_deformer(params.coordinates, &local.positions, points, buffers)?;
        let (picking, patches) = rayon::join(
            || {
                if params.picking_ahead {
                    Picking::built(&local.positions, &local.triangles)
                } else {
                    Picking::default()
                }
            },
            || VertexNormals::new(&local.triangles, local.positions.len()),
        );
        Ok(Self {
            mesh,
            params,
            order: Arc::new(order),
            triangles: Arc::new(local.triangles),
            deformer,
            patches,
            drag: Drag::default(),
            picking,
            state: next_serial(),
        })
    }

    /// Changes with every edit of the rest state (never repeats), so that what is derived
    /// from it, as the partitions on screen, is kept until it changes.
    pub fn rest_revision(&self) -> u64 {
        self.state
    }

    /// The coordinates the engine computes.
    pub fn coordinate_mode(&self) -> CoordinateMode {
        self.params.coordinates
    }

    /// Whether the engine is for `scene`'s rest state: its very mesh (not a copy), its points
    /// at rest and its coordinate mode.
    pub fn is_for_scene(&self, scene: &Scene) -> bool {
        self.params.coordinates == scene.coordinates
            && Arc::ptr_eq(&self.mesh, &scene.mesh)
            && scene.has_rest_points(self.points())
    }

    /// The rest mesh, in file order.
    pub fn mesh(&self) -> &Arc<Mesh> {
        &self.mesh
    }

    /// The control points at rest, in insertion order.
    pub fn points(&self) -> &[DVec3] {
        self.deformer.points()
    }

    /// Hull, partitions and coordinates, on the vertices in the engine's order: the insides,
    /// for the crate's own tests.
    #[cfg(test)]
    pub(crate) fn deformer(&self) -> &Deformer {
        &self.deformer
    }

    /// Whether control point `index` is a hull vertex or inside the hull.
    pub fn point_kind(&self, index: usize) -> PointKind {
        self.deformer.point_kind(index)
    }

    /// Control points inside the hull (those that split partition 1).
    pub fn interior_count(&self) -> usize {
        self.deformer.interior_count()
    }

    /// Convexes in both partitions (Table 1's column): the hull plus partition 1's cells.
    pub fn convex_count(&self) -> usize {
        self.deformer.convex_count()
    }

    /// Mesh vertices outside the hull, which get the hull's mean value coordinates alone.
    pub fn outside_count(&self) -> usize {
        self.deformer.outside_count()
    }

    /// The lowest shape quality of partition 1's cells (1 for a regular tetrahedron, 0 for a
    /// flat one), `None` while partition 1 is the hull. Below
    /// [`POOR_CELL_QUALITY`](super::POOR_CELL_QUALITY) a
    /// coordinate ramps steeply across that cell.
    pub fn worst_cell_quality(&self) -> Option<f64> {
        self.deformer.worst_cell_quality()
    }

    /// Hull triangles as control-point indices, counter-clockwise from outside, for drawing.
    pub fn hull_triangles(&self) -> &[[u32; 3]] {
        self.deformer.hull_triangles()
    }

    /// Edges of partition 1's cells (the hull's edges when it has none), for drawing.
    pub fn partition_edges(&self) -> Vec<[u32; 2]> {
        self.deformer.partition_edges()
    }

    /// What the last build of the hull, partitions and coordinates took.
    pub fn timings(&self) -> Timings {
        self.deformer.timings()
    }

    /// Bytes the stored coordinates take.
    pub fn coordinates_memory_bytes(&self) -> usize {
        self.deformer.coordinates().memory_bytes()
    }

    /// Each vertex's `f32` coordinate for control point `point`, in the frames' vertex order,
    /// into `column` (a heatmap, or a column a GPU keeps).
    pub fn column_f32_into(&self, point: usize, column: &mut Vec<f32>) {
        self.deformer.coordinates().column_f32_into(point, column);
    }

    /// How the frames number the vertices of the rest mesh.
    pub fn order(&self) -> &Arc<VertexOrder> {
        &self.order
    }

    /// The triangles on the frames' vertex numbers, in the file's triangle order.
    pub fn triangles(&self) -> &Arc<Vec<[u32; 3]>> {
        &self.triangles
    }

    pub fn vertex_count(&self) -> usize {
        self.mesh.vertex_count()
    }

    /// Whether `edit` is quick, well within a frame: in the paper's mode, an insertion strictly
    /// inside the hull only splits the cells around it. Other edits, and every edit in the smooth
    /// mode (which recomputes every vertex), may take long (a worker's job).
    pub fn edits_locally(&self, edit: &Edit) -> bool {
        match edit {
            Edit::Insert(p) => {
                self.params.coordinates == CoordinateMode::Paper
                    && self.deformer.hull().strictly_contains(self.points(), *p)
            }
            _ => false,
        }
    }

    /// Applies `edit`; on an error nothing changed.
    pub fn apply(&mut self, edit: Edit) -> Result<Edited, DeformationError> {
        let (mut rest_mesh, mut triangles) = (false, false);
        // A rebuilt deformer computes into the memory the current one gives back.
        let buffers = self.deformer.buffers().clone();
        let coordinates = match edit {
            Edit::Insert(p) => self.deformer.insert_point(p)?,
            Edit::Delete(point) => self.deformer.remove_point(point)?,
            Edit::MoveRest { point, to } => self.deformer.move_point(point, to)?,
            Edit::Points(points) => {
                let deformer = new_deformer(
                    self.params.coordinates,
                    self.deformer.rest_vertices(),
                    &points,
                    &buffers,
                )?;
                self.replace_deformer(deformer)
            }
            Edit::Bake { mesh, points } => {
                rest_mesh = true;
                if mesh.triangles == self.mesh.triangles
                    && mesh.vertex_count() == self.vertex_count()
                {
                    let positions = self.order.apply(&mesh.positions);
                    let deformer =
                        new_deformer(self.params.coordinates, &positions, &points, &buffers)?;
                    self.mesh = mesh;
                    self.picking.moved();
                    self.replace_deformer(deformer)
                } else {
                    triangles = true;
                    let removed = self.deformer.partition().cell_ids();
                    *self = Self::build_with_buffers(mesh, &points, self.params, &buffers)?;
                    rebuilt(removed, &self.deformer)
                }
            }
        };
        self.state = next_serial();
        self.drag.end();
        Ok(Edited {
            coordinates,
            rest_mesh,
            triangles,
        })
    }

    fn replace_deformer(&mut self, deformer: Deformer) -> Change {
        let removed = self.deformer.partition().cell_ids();
        self.deformer = deformer;
        rebuilt(removed, &self.deformer)
    }

    /// The effective points that move with target points `points` under `handles`, ascending:
    /// the same ones with the paper's handles; with interpolating handles a hull point also
    /// moves every interior point's effective position (its target's image through the hull
    /// weights, which are positive inside the hull), and in the smooth mode any point does
    /// (each interior point's effective position mixes every target, `smooth/handles.rs`).
    pub fn moving_effective_points(&self, points: &[usize], handles: HandleMode) -> Vec<usize> {
        let count = self.points().len();
        let kind = |i| self.deformer.point_kind(i);
        let smooth = self.params.coordinates != CoordinateMode::Paper;
        let moves_interior = handles == HandleMode::Interpolating
            && points
                .iter()
                .any(|&p| p < count && (smooth || kind(p) == PointKind::Hull));
        (0..count)
            .filter(|&i| points.contains(&i) || (moves_interior && kind(i) == PointKind::Interior))
            .collect()
    }

    /// Readies the drag of target points `points` under `handles` from the pose `frame` shows,
    /// before they move (the button went down on one), so that even the first moving frame
    /// takes the drag. Returns whether a drag is ready: not where the frame shows another
    /// state or pose, or too many effective points would move.
    pub fn prepare_drag(&mut self, points: &[usize], handles: HandleMode, frame: &Frame) -> bool {
        let moving = self.moving_effective_points(points, handles);
        let Some(shown) = frame.shows(self.state) else {
            return false;
        };
        if moving.is_empty() || moving.len() > MAX_DRAG_POINTS {
            return false;
        }
        if !self.drag.is(self.state, &moving, &shown.effective) {
            self.drag.start(
                self.state,
                (self.deformer.coordinates(), &self.patches),
                (&shown.effective, &frame.positions),
                &moving,
            );
        }
        true
    }

    /// Draws eq. 2 for the control points moved to `targets` under `handles`, and its normals,
    /// into `frame`. Nothing is drawn where the frame shows that pose already (drawn by the full
    /// sum, or by either for [`Summation::Incremental`]). Incrementally, a drag draws it when
    /// it differs from the drag's start in the drag's points alone, or a new drag starts from
    /// the frame when at most [`MAX_DRAG_POINTS`] effective points moved since it.
    pub fn pose(
        &mut self,
        targets: &[DVec3],
        handles: HandleMode,
        summation: Summation,
        frame: &mut Frame,
    ) -> Result<Posed, DeformationError> {
        let effective = self.deformer.effective_points(targets, handles)?;
        frame.fit(self.vertex_count());
        let state = self.state;
        let incremental = summation == Summation::Incremental;
        if let Some(shown) = frame.shows(state)
            && shown.effective == effective
            && (shown.full_sum || incremental)
        {
            return Ok(Posed::UNCHANGED);
        }
        let mut started = false;
        if incremental
            && !self.drag.draws(state, &effective)
            && let Some(shown) = frame.shows(state)
        {
            let moved: Vec<usize> = (0..effective.len())
                .filter(|&i| shown.effective[i] != effective[i])
                .collect();
            if moved.len() <= MAX_DRAG_POINTS {
                self.drag.start(
                    state,
                    (self.deformer.coordinates(), &self.patches),
                    (&shown.effective, &frame.positions),
                    &moved,
                );
                started = true;
            }
        }
        let posed = if incremental && self.drag.draws(state, &effective) {
            let (positions_ms, normals_ms) = self.drag.draw(
                &effective,
                &mut self.patches,
                (&mut frame.positions, &mut frame.normals),
            )?;
            Posed {
                drawn: Drawn::Drag {
                    moving: self.drag.moving(),
                    started,
                },
                positions_ms,
                normals_ms,
            }
        } else {
            let timer = Instant::now();
            self.deformer
                .coordinates()
                .deform_into(&effective, &mut frame.positions)?;
            let positions_ms = elapsed_ms(timer);
            let timer = Instant::now();
            self.patches.compute(&frame.positions, &mut frame.normals)?;
            Posed {
                drawn: Drawn::FullSum,
                positions_ms,
                normals_ms: elapsed_ms(timer),
            }
        };
        frame.drew(Shown {
            state,
            effective,
            full_sum: posed.drawn == Drawn::FullSum,
        });
        Ok(posed)
    }

    /// Every hit of `ray` with the shape `frame` shows, nearest first (none for a frame of
    /// another size). Refits the hierarchy first if the frame changed since the last ray.
    pub fn pick(&mut self, frame: &Frame, ray: &Ray) -> Vec<Hit> {
        if frame.positions.len() != self.vertex_count() {
            return Vec::new();
        }
        let positions = (&frame.positions[..], frame.serial());
        self.picking.hits(&self.triangles, positions, ray)
    }

    /// The rest mesh deformed by eq. 2 in full precision for `targets` under `handles`, in file
    /// order: what `cagefree deform` writes.
    pub fn deformed_mesh(
        &self,
        targets: &[DVec3],
        handles: HandleMode,
    ) -> Result<Mesh, DeformationError> {
        Ok(Mesh {
            positions: self.deformed_vertices(targets, handles)?,
            triangles: self.mesh.triangles.clone(),
        })
    }

    /// The rest shape and the shape at every key of `animation` under `handles`, with their
    /// unit normals, in file order: what an animation export writes. Eq. 2 by the `f32` kernel
    /// the editor draws with, normals as the editor shades them.
    pub fn animation_shapes(
        &self,
        animation: &Animation,
        handles: HandleMode,
    ) -> Result<AnimationShapes, DeformationError> {
        let count = self.vertex_count();
        // Patches of their own, so that an export does not disturb the frames' drag sums.
        let mut patches = VertexNormals::new(&self.triangles, count);
        let mut packed = vec![PACKED_Z; count];
        let mut shape = |positions: &[Vec3]| -> Result<Shape, DeformationError> {
            patches.compute(positions, &mut packed)?;
            let normals: Vec<Vec3> = packed.par_iter().map(|&n| unpack_normal(n)).collect();
            Ok(Shape {
                positions: self.order.restore(positions),
                normals: self.order.restore(&normals),
            })
        };
        let rest: Vec<Vec3> = self
            .deformer
            .rest_vertices()
            .par_iter()
            .map(|p| p.as_vec3())
            .collect();
        let rest = shape(&rest)?;
        let mut positions = vec![Vec3::ZERO; count];
        let mut keys = Vec::with_capacity(animation.keys().len());
        for key in animation.keys() {
            self.deformer
                .deform_into(&key.targets, handles, &mut positions)?;
            keys.push(KeyShape {
                time_s: key.time_s,
                shape: shape(&positions)?,
            });
        }
        Ok(AnimationShapes { rest, keys })
    }

    /// Eq. 2 in full precision for `targets` under `handles`, in file order: the mesh a bake or
    /// an export gets.
    pub fn deformed_vertices(
        &self,
        targets: &[DVec3],
        handles: HandleMode,
    ) -> Result<Vec<DVec3>, DeformationError> {
        Ok(self.order.restore(&self.deformer.deform(targets, handles)?))
    }

    /// Each vertex's coordinate for control point `point`, in file order (for exports).
    pub fn column_in_file_order(&self, point: usize) -> Result<Vec<f64>, ContractError> {
        ContractError::check_point(point, self.points().len())?;
        Ok(self
            .order
            .restore(&self.deformer.coordinates().column(point)))
    }

    /// The dense N x M matrix of coordinates, row-major, rows in file order (columns: control
    /// points in insertion order).
    pub fn dense_coordinates_in_file_order(&self) -> Vec<f64> {
        let dense = self.deformer.coordinates().to_dense();
        self.order.restore_rows(&dense, self.points().len())
    }

    /// `values`, one per vertex in the frames' order, in file order.
    pub fn in_file_order<T: Copy + Default>(&self, values: &[T]) -> Vec<T> {
        self.order.restore(values)
    }
}

/// The deformer of coordinate mode `mode`: the seam where modes plug in.
fn new_deformer(
    mode: CoordinateMode,
    rest_vertices: &[DVec3],
    points: &[DVec3],
    buffers: &CoordinateBuffers,
) -> Result<Deformer, DeformationError> {
    Deformer::with_mode_and_buffers(rest_vertices, points, mode, buffers)
}

/// The change of a rebuild that replaced cells `removed` by `deformer`'s.
fn rebuilt(removed: Vec<u32>, deformer: &Deformer) -> Change {
    Change {
        hull_changed: true,
        cells: CellChange {
            removed,
            added: deformer.partition().cell_ids(),
        },
        vertices: ChangedVertices::All,
    }
}

fn elapsed_ms(start: Instant) -> f64 {
    start.elapsed().as_secs_f64() * 1e3
}
