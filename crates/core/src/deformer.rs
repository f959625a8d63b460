//! The whole pipeline of the paper for one mesh and one set of control points, with incremental
//! edits: hull (partition 0), partition 1, coordinates, and eq. 2.
//!
//! In the smooth mode ([`CoordinateMode::Smooth`]) the hull and partition 1 are kept the same
//! way (the view draws them, and they cost little), but the coordinates read neither cells nor
//! insertion order: every edit of the points recomputes them all ([`SmoothMeshCoordinates`]).

use crate::coordinates::CoordinateMode;
use crate::coordinates::HandleMode;
use crate::coordinates::mesh::{CoordinateBuffers, MeshCoordinates};
use crate::coordinates::paper::{NO_CELL, OutputPrecision, PaperMeshCoordinates};
use crate::error::{ContractError, DeformationError};
use crate::first_where::first_where;
use crate::hull::{ConvexHull, validate_points};
use crate::mvc::{HullMvc, MvcScratch};
use crate::normalized_frame::bounds;
use crate::partition::{CellChange, Partition, unique_edges};
use crate::smooth::SmoothMeshCoordinates;
#[cfg(test)]
use crate::smooth::SmoothScratch;
use glam::DVec3;
use rayon::prelude::*;
use std::sync::Arc;
use std::time::Instant;

/// Kind of a control point, which decides what it influences.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PointKind {
    /// A vertex of the hull (a corner, or a point on its boundary).
    Hull,
    /// Strictly inside the hull: a vertex of partition 1 only.
    Interior,
}

/// Which mesh vertices an edit changed the coordinates of.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ChangedVertices {
    All,
    /// Indices, ascending.
    Some(Vec<u32>),
}

/// What an edit changed, so callers recompute (and re-upload) only that.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Change {
    /// The hull changed: every cell and every vertex changed, and the partition was rebuilt.
    pub hull_changed: bool,
    /// Partition-1 cells removed and added (for a rebuild: all old cells, all new cells).
    pub cells: CellChange,
    pub vertices: ChangedVertices,
}

/// Wall-clock cost of the last build or edit, the paper's Table 1 columns.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Timings {
    /// Hull and partitions.
    pub connectivity_ms: f64,
    /// Coordinates of the mesh vertices.
    pub gbc_ms: f64,
}

/// Control points, their nested partitions and the coordinates of a mesh.
///
/// Positions in and out are in the user's units. The hull, partition 1 and the coordinates are
/// computed in the hull's [`crate::normalized_frame::NormalizedFrame`], so that no result
/// depends on those units.
#[derive(Clone, Debug)]
pub struct Deformer {
    points: Vec<DVec3>,
    /// `points` in the hull's frame.
    normalized_points: Vec<DVec3>,
    /// The mesh at rest, in user units (the coordinates hold it in the frame).
    rest_vertices: Arc<[DVec3]>,
    hull: ConvexHull,
    hull_mvc: HullMvc,
    partition: Partition,
    coordinates: MeshCoordinates,
    /// Where the coordinates are computed into and give their memory back to.
    buffers: CoordinateBuffers,
    /// Hull weights of each interior point's rest position, for the paper mode's interpolating
    /// handles: `(point, weights per hull column)` (the smooth mode keeps its own).
    interior_hull_weights: Vec<(u32, Vec<f64>)>,
    timings: Timings,
}

/// Mesh vertices farther than this many diagonals of the control points' bounding box from its
/// centre are refused. Out there a vertex has the hull's mean value coordinates alone, which
/// grow with the distance and lose digits to cancellation: at 1e3 diagonals they reproduce
/// the vertex to 1e-5 of the box (measured on a cube), at 1e4 only to a fifth of it, at 1e16
/// they are no longer finite.
pub const FARTHEST_VERTEX_DIAGONALS: f64 = 1e3;

/// The mesh at rest in the hull's frame (the same buffer when the frame is the identity), or the
/// first vertex too far from the control `points` for finite coordinates.
fn normalized_vertices(
    rest_vertices: &Arc<[DVec3]>,
    hull: &ConvexHull,
    points: &[DVec3],
    normalized_points: &[DVec3],
) -> Result<Arc<[DVec3]>, DeformationError> {
    let frame = hull.frame();
    let normalized: Arc<[DVec3]> = if frame.is_identity() {
        Arc::clone(rest_vertices)
    } else {
        rest_vertices
            .par_iter()
            .map(|&v| frame.normalized_from_user(v))
            .collect::<Vec<_>>()
            .into()
    };
    let (centre, diagonal) = centre_and_diagonal(normalized_points);
    let limit = diagonal * FARTHEST_VERTEX_DIAGONALS;
    // Also refuses a vertex whose frame coordinates overflowed (its square is infinite).
    let too_far = |v: &DVec3| {
        let squared = (*v - centre).length_squared();
        squared.is_nan() || squared > limit * limit
    };
    if let Some(index) = first_where(&normalized, too_far) {
        let (centre, diagonal) = centre_and_diagonal(points);
        return Err(DeformationError::VertexTooFar {
            index,
            distance: length(rest_vertices[index] - centre),
            limit: diagonal * FARTHEST_VERTEX_DIAGONALS,
        });
    }
    Ok(normalized)
}

/// The centre and the diagonal of the bounding box of `points`.
fn centre_and_diagonal(points: &[DVec3]) -> (DVec3, f64) {
    let (lo, hi) = bounds(points).unwrap_or_default();
    (lo * 0.5 + hi * 0.5, length(hi * 0.5 - lo * 0.5) * 2.0)
}

/// The length of `v`, without overflowing where its square would.
fn length(v: DVec3) -> f64 {
    let largest = v.abs().max_element();
    if largest > 0.0 && largest.is_finite() {
        largest * (v / largest).length()
    } else {
        largest
    }
}

fn elapsed_ms(start: Instant) -> f64 {
    start.elapsed().as_secs_f64() * 1e3
}

impl Deformer {
    /// Builds everything for `rest_vertices` (mesh vertices in file order) and `points`
    /// (control points in insertion order).
    pub fn new(rest_vertices: &[DVec3], points: &[DVec3]) -> Result<Self, DeformationError> {
        Self::with_mode(rest_vertices, points, CoordinateMode::Paper)
    }

    /// [`Self::new`] in coordinate mode `mode`.
    pub fn with_mode(
        rest_vertices: &[DVec3],
        points: &[DVec3],
        mode: CoordinateMode,
    ) -> Result<Self, DeformationError> {
        Self::with_mode_and_buffers(rest_vertices, points, mode, &Default::default())
    }

    /// [`Self::with_mode`] computing the coordinates into the memory `buffers` keeps, and
    /// giving them back there when recomputed or dropped: for callers that build again and
    /// again.
    pub fn with_mode_and_buffers(
        rest_vertices: &[DVec3],
        points: &[DVec3],
        mode: CoordinateMode,
        buffers: &CoordinateBuffers,
    ) -> Result<Self, DeformationError> {
        if let Some(index) = rest_vertices.iter().position(|p| !p.is_finite()) {
            return Err(DeformationError::NonFiniteVertex { index });
        }
        let rest_vertices = rest_vertices.into();
        let start = Instant::now();
        let hull = ConvexHull::new(points)?;
        Self::assemble(rest_vertices, points.to_vec(), hull, start, mode, buffers)
    }

    /// Everything after the hull: fails only for a mesh vertex too far from the points.
    fn assemble(
        rest_vertices: Arc<[DVec3]>,
        points: Vec<DVec3>,
        hull: ConvexHull,
        start: Instant,
        mode: CoordinateMode,
        buffers: &CoordinateBuffers,
    ) -> Result<Self, DeformationError> {
        let normalized_points = hull.normalized(&points);
        let normalized_vertices =
            normalized_vertices(&rest_vertices, &hull, &points, &normalized_points)?;
        let partition = Partition::build(&normalized_points, &hull, &hull.interior_points());
        let hull_mvc = HullMvc::new(&hull, &normalized_points);
        let connectivity_ms = elapsed_ms(start);
        let start = Instant::now();
        let coordinates = match mode {
            CoordinateMode::Paper => MeshCoordinates::Paper(PaperMeshCoordinates::compute(
                normalized_vertices,
                &normalized_points,
                &hull_mvc,
                &partition,
                buffers.paper(),
            )),
            CoordinateMode::Smooth { locality } => {
                MeshCoordinates::Smooth(SmoothMeshCoordinates::compute(
                    normalized_vertices,
                    &normalized_points,
                    &hull,
                    locality,
                    buffers.smooth(),
                )?)
            }
        };
        let gbc_ms = elapsed_ms(start);
        let mut deformer = Self {
            points,
            normalized_points,
            rest_vertices,
            hull,
            hull_mvc,
            partition,
            coordinates,
            buffers: buffers.clone(),
            interior_hull_weights: Vec::new(),
            timings: Timings {
                connectivity_ms,
                gbc_ms,
            },
        };
        deformer.refresh_interior_hull_weights();
        deformer.debug_validate();
        Ok(deformer)
    }

    /// Debug builds check the hull and partition 1 after every edit; a failure is a bug.
    fn debug_validate(&self) {
        if cfg!(debug_assertions) {
            let checked = self
                .hull
                .validate_normalized(&self.normalized_points)
                .and_then(|()| self.partition.validate(&self.normalized_points, &self.hull));
            if let Err(error) = checked {
                panic!("invalid partitions after an edit: {error}");
            }
        }
    }

    /// The memory the coordinates are computed into, for another engine of the same mesh.
    pub fn buffers(&self) -> &CoordinateBuffers {
        &self.buffers
    }

    /// The coordinate mode the deformer was built in.
    pub fn mode(&self) -> CoordinateMode {
        self.coordinates.mode()
    }

    fn refresh_interior_hull_weights(&mut self) {
        if self.coordinates.paper().is_none() {
            self.interior_hull_weights.clear();
            return;
        }
        let mut scratch = MvcScratch::default();
        let h = self.hull_mvc.columns().len();
        self.interior_hull_weights = (0..self.points.len() as u32)
            .filter(|&i| self.point_kind(i as usize) == PointKind::Interior)
            .map(|i| {
                let mut w = vec![0.0; h];
                self.hull_mvc
                    .weights(self.normalized_points[i as usize], &mut scratch, &mut w);
                (i, w)
            })
            .collect();
    }

    /// Rebuilds everything for new `points`; invalid points leave `self` as it was.
    fn rebuild(&mut self, points: Vec<DVec3>) -> Result<Change, DeformationError> {
        let start = Instant::now();
        let hull = ConvexHull::new(&points)?;
        let removed = self.partition.cell_ids();
        let rest_vertices = Arc::clone(&self.rest_vertices);
        let buffers = self.buffers.clone();
        *self = Self::assemble(rest_vertices, points, hull, start, self.mode(), &buffers)?;
        Ok(Change {
            hull_changed: true,
            cells: CellChange {
                removed,
                added: self.partition.cell_ids(),
            },
            vertices: ChangedVertices::All,
        })
    }

    /// Moves control point `index` to a new rest position (a numeric edit): rebuilds all.
    pub fn move_point(&mut self, index: usize, rest: DVec3) -> Result<Change, DeformationError> {
        ContractError::check_point(index, self.points.len())?;
        let mut points = self.points.clone();
        points[index] = rest;
        self.rebuild(points)
    }

    /// Appends a control point. Strictly inside the hull, only the cells containing it are
    /// split and, in the paper's mode, only their vertices recomputed (in the smooth mode every
    /// vertex is: each weight depends on every point); elsewhere the hull changes and all is
    /// rebuilt. The new state is built aside, so that an error keeps `self`.
    pub fn insert_point(&mut self, p: DVec3) -> Result<Change, DeformationError> {
        let mut points = self.points.clone();
        points.push(p);
        // A rebuild validates the points as it builds the hull; a point that is not finite is
        // never strictly inside.
        if !self.hull.strictly_contains(&self.points, p) {
            return self.rebuild(points);
        }
        validate_points(&points)?;
        let start = Instant::now();
        let index = self.points.len() as u32;
        // Inside the hull, so inside the points' bounding box: the frame stays.
        let mut normalized_points = self.normalized_points.clone();
        normalized_points.push(self.hull.frame().normalized_from_user(p));
        let mut hull = self.hull.clone();
        hull.is_vertex.push(false);
        let was_hull = self.partition.is_hull();
        let mut partition = self.partition.clone();
        let cells = partition.insert(&normalized_points, &hull, index);
        let connectivity_ms = elapsed_ms(start);
        let start = Instant::now();
        let vertices = match &mut self.coordinates {
            MeshCoordinates::Paper(coordinates) => {
                // A vertex is stale if its cell was split; when partition 1 was the hull
                // itself, every vertex inside the hull is (it had no cell).
                let mut split = vec![false; partition.slot_count()];
                for &id in &cells.removed {
                    split[id as usize] = true;
                }
                let stale = |cell: u32| {
                    if cell == NO_CELL {
                        was_hull
                    } else {
                        split[cell as usize]
                    }
                };
                coordinates.add_point();
                ChangedVertices::Some(coordinates.relocate(&partition, &cells.added, stale))
            }
            MeshCoordinates::Smooth(smooth) => {
                *smooth = smooth.recomputed(&normalized_points, &hull, self.buffers.smooth())?;
                ChangedVertices::All
            }
        };
        (self.points, self.normalized_points) = (points, normalized_points);
        (self.hull, self.partition) = (hull, partition);
        Ok(self.finish_partition_edit(connectivity_ms, start, cells, vertices))
    }

    /// What every edit that keeps the hull ends with: the interpolating-handle weights, the
    /// timings and the change set.
    fn finish_partition_edit(
        &mut self,
        connectivity_ms: f64,
        gbc_start: Instant,
        cells: CellChange,
        vertices: ChangedVertices,
    ) -> Change {
        self.refresh_interior_hull_weights();
        self.debug_validate();
        self.timings = Timings {
            connectivity_ms,
            gbc_ms: elapsed_ms(gbc_start),
        };
        Change {
            hull_changed: false,
            cells,
            vertices,
        }
    }

    /// Deletes control point `index`; later points shift down by one. Deleting an interior
    /// point rebuilds partition 1 (later insertions depended on it) but keeps the hull weights
    /// in the paper's mode (the smooth mode recomputes every vertex); deleting a hull point
    /// rebuilds everything.
    pub fn remove_point(&mut self, index: usize) -> Result<Change, DeformationError> {
        ContractError::check_point(index, self.points.len())?;
        let mut points = self.points.clone();
        points.remove(index);
        if self.point_kind(index) == PointKind::Hull {
            return self.rebuild(points);
        }
        validate_points(&points)?;
        let start = Instant::now();
        let removed = index as u32;
        let renumber = |v: u32| if v > removed { v - 1 } else { v };
        // An interior point is inside the points' bounding box: the frame stays.
        let mut normalized_points = self.normalized_points.clone();
        normalized_points.remove(index);
        let mut hull = self.hull.clone();
        hull.is_vertex.remove(index);
        for t in &mut hull.triangles {
            *t = t.map(renumber);
        }
        let hull_mvc = HullMvc::new(&hull, &normalized_points);
        let partition = Partition::build(&normalized_points, &hull, &hull.interior_points());
        let connectivity_ms = elapsed_ms(start);
        let start = Instant::now();
        match &mut self.coordinates {
            MeshCoordinates::Paper(coordinates) => {
                coordinates.forget_point(removed, &hull_mvc);
                coordinates.relocate_all(&partition);
            }
            MeshCoordinates::Smooth(smooth) => {
                *smooth = smooth.recomputed(&normalized_points, &hull, self.buffers.smooth())?;
            }
        }
        let cells = CellChange {
            removed: self.partition.cell_ids(),
            added: partition.cell_ids(),
        };
        (self.points, self.normalized_points) = (points, normalized_points);
        (self.hull, self.hull_mvc, self.partition) = (hull, hull_mvc, partition);
        Ok(self.finish_partition_edit(connectivity_ms, start, cells, ChangedVertices::All))
    }

    pub fn points(&self) -> &[DVec3] {
        &self.points
    }

    pub fn rest_vertices(&self) -> &[DVec3] {
        &self.rest_vertices
    }

    pub fn point_kind(&self, index: usize) -> PointKind {
        if self.hull.is_vertex[index] {
            PointKind::Hull
        } else {
            PointKind::Interior
        }
    }

    pub fn interior_count(&self) -> usize {
        self.hull.is_vertex.iter().filter(|&&v| !v).count()
    }

    pub fn hull(&self) -> &ConvexHull {
        &self.hull
    }

    /// Hull triangles as control-point indices, counter-clockwise from outside.
    pub fn hull_triangles(&self) -> &[[u32; 3]] {
        &self.hull.triangles
    }

    /// Partition 1, whose cells are in the hull's frame: locate points of
    /// [`Deformer::normalized_points`].
    pub fn partition(&self) -> &Partition {
        &self.partition
    }

    /// The control points in the hull's frame, the one every geometric computation runs in.
    #[cfg(test)]
    pub fn normalized_points(&self) -> &[DVec3] {
        &self.normalized_points
    }

    /// The lowest shape quality of partition 1's cells ([`crate::tetrahedron::quality`]: 1 for
    /// a regular tetrahedron, 0 for a flat one), `None` while partition 1 is the hull. Below
    /// [`crate::partition::POOR_QUALITY`] a coordinate ramps steeply across that cell.
    pub fn worst_cell_quality(&self) -> Option<f64> {
        self.partition.worst_quality(&self.normalized_points)
    }

    /// Edges of partition 1's cells (the hull's edges when it has none), for drawing.
    pub fn partition_edges(&self) -> Vec<[u32; 2]> {
        if self.partition.is_hull() {
            unique_edges(
                self.hull
                    .triangles
                    .iter()
                    .flat_map(|&[a, b, c]| [[a, b], [b, c], [c, a]]),
            )
        } else {
            self.partition.edges()
        }
    }

    /// Convexes in both partitions (Table 1's column): the hull plus partition 1's cells.
    pub fn convex_count(&self) -> usize {
        1 + self.partition.convex_count()
    }

    pub fn coordinates(&self) -> &MeshCoordinates {
        &self.coordinates
    }

    /// The coordinates of an arbitrary point `x` (one per control point), as a mesh vertex at
    /// `x` would get them.
    #[cfg(test)]
    pub fn coordinates_at(&self, x: DVec3) -> Vec<f64> {
        let x = self.hull.frame().normalized_from_user(x);
        let mut row = vec![0.0; self.points.len()];
        match &self.coordinates {
            MeshCoordinates::Paper(_) => {
                let single = PaperMeshCoordinates::compute(
                    Arc::new([x]),
                    &self.normalized_points,
                    &self.hull_mvc,
                    &self.partition,
                    &Arc::default(),
                );
                single.row(0, &mut row);
            }
            MeshCoordinates::Smooth(smooth) => {
                let scratch = &mut SmoothScratch::default();
                smooth.coordinates().weights(x, scratch, &mut row);
            }
        }
        row
    }

    pub fn outside_count(&self) -> usize {
        self.coordinates.outside_count()
    }

    pub fn timings(&self) -> Timings {
        self.timings
    }

    /// The control-point positions eq. 2 uses for dragged `targets` under `mode`.
    pub fn effective_points(
        &self,
        targets: &[DVec3],
        mode: HandleMode,
    ) -> Result<Vec<DVec3>, DeformationError> {
        ContractError::check_length(
            "deformed control points (one per control point, in insertion order)",
            self.points.len(),
            targets.len(),
        )?;
        if let (MeshCoordinates::Smooth(smooth), HandleMode::Interpolating) =
            (&self.coordinates, mode)
        {
            return Ok(smooth.handles()?.effective_points(targets));
        }
        let mut effective = targets.to_vec();
        if mode == HandleMode::Interpolating {
            let columns = self.hull_mvc.columns();
            for (point, weights) in &self.interior_hull_weights {
                let hull_image: DVec3 = columns
                    .iter()
                    .zip(weights)
                    .map(|(&c, &w)| targets[c as usize] * w)
                    .sum();
                effective[*point as usize] = 2.0 * targets[*point as usize] - hull_image;
            }
        }
        Ok(effective)
    }

    /// Eq. 2 for every mesh vertex, with the control points dragged to `targets`.
    pub fn deform_into<P: OutputPrecision>(
        &self,
        targets: &[DVec3],
        mode: HandleMode,
        out: &mut [P],
    ) -> Result<(), DeformationError> {
        let effective = self.effective_points(targets, mode)?;
        Ok(self.coordinates.deform_into(&effective, out)?)
    }

    /// Eq. 2, allocating the result; refused where a position overflows `f64` (targets near
    /// the limits of `f64`, extrapolated outside the hull).
    pub fn deform(
        &self,
        targets: &[DVec3],
        mode: HandleMode,
    ) -> Result<Vec<DVec3>, DeformationError> {
        let mut out = vec![DVec3::ZERO; self.coordinates.vertex_count()];
        self.deform_into(targets, mode, &mut out)?;
        match first_where(&out, |p| !p.is_finite()) {
            Some(vertex) => Err(DeformationError::PoseOverflow { vertex }),
            None => Ok(out),
        }
    }
}
