//! The generalized barycentric coordinates of every mesh vertex (eq. 4-6), stored sparsely.
//!
//! `α(p) = ½ mvc_hull(p) + ½ bary_cell(p)`: a dense row of hull weights (one per hull vertex)
//! plus four weights in the partition-1 cell containing `p`. Where partition 1 is the hull itself
//! (no interior point) both halves are the hull's mean value coordinates.
//!
//! Vertices outside the hull have no cell: their coordinates are the hull's mean value
//! coordinates alone. That extension is continuous, because on a hull triangle both halves of
//! eq. 6 equal that triangle's barycentric coordinates, and it keeps partition of unity and
//! linear precision (the weights can be negative out there).
//!
//! What is stored is what eq. 2 reads every frame: the weights in `f32`, the cell of each vertex.
//! The hull part is computed in `f32` where the CPU can ([`HullMvc::weights_block_f32`], within
//! `single_precision_error_bound` (`mvc_batch.rs`) of the `f64` weights). The `f64` weights
//! (files, analysis, tests) are recomputed on demand by the `f64` kernels: storing them tripled
//! the memory written by a build, which on big meshes cost more time than computing them.
//!
//! The parts: [`build`] computes the coordinates and recomputes the cell part after an edit,
//! [`locate`] finds the partition-1 cells of blocks of vertices, [`kernels`] holds the `f32`
//! loops eq. 2 and the drag read every frame, [`exact`] the `f64` weights recomputed on demand,
//! and [`precision`] picks between the two by the type of the output.

mod build;
mod exact;
mod kernels;
mod locate;
mod precision;

pub(crate) use kernels::deform_dense_block;
pub use precision::{OutputPrecision, StoredWeights};

use crate::block::{BLOCK, BlockRow};
use crate::buffer_pool::BufferPool;
use crate::mvc::HullMvc;
use crate::partition::Partition;
use glam::DVec3;
use rayon::prelude::*;
use std::sync::Arc;

/// Marks a vertex whose coordinates come from the hull alone.
pub const NO_CELL: u32 = u32::MAX;

/// Vertices per parallel work item: large enough to amortise scheduling, small enough to balance
/// and for a chunk's weights to stay in cache between the passes over it. A multiple of [`BLOCK`].
const CHUNK: usize = 2048;

/// Coordinates of all mesh vertices w.r.t. all control points.
#[derive(Clone, Debug, Default)]
pub struct PaperMeshCoordinates {
    /// The rest positions, shared with the [`crate::deformer::Deformer`], for the `f64` weights.
    vertices: Arc<[DVec3]>,
    point_count: usize,
    hull: HullMvc,
    partition: Partition,
    /// Partition-1 cell of each vertex, or [`NO_CELL`].
    cells: Vec<u32>,
    /// The corners (control-point indices) of each partition-1 cell slot, so that a vertex
    /// stores its cell id only.
    cell_corners: Vec<[u32; 4]>,
    outside: Vec<bool>,
    /// Per block of [`BLOCK`] vertices, one row of the block's weights per hull column (scaled
    /// by ½, or 1 without a cell), then four rows of cell weights (scaled by ½, 0 without a
    /// cell): eq. 2 in `f32` reads whole registers of them.
    render_weights: Vec<BlockRow<f32>>,
    /// Where the buffers go when these coordinates are dropped, for the next ones computed.
    buffers: Arc<PaperCoordinateBuffers>,
}

/// The memory of dropped [`PaperMeshCoordinates`], for the next ones computed into. Owned by whoever
/// computes coordinates again and again (a [`crate::deformer::Deformer`] on every edit that changes the
/// hull, the bench building a mesh's coordinates run after run) and shared through an `Arc`:
/// a rebuild then writes memory the process has already touched.
#[derive(Debug, Default)]
pub struct PaperCoordinateBuffers {
    cells: BufferPool<u32>,
    outside: BufferPool<bool>,
    render_weights: BufferPool<BlockRow<f32>>,
}

impl Drop for PaperMeshCoordinates {
    fn drop(&mut self) {
        let buffers = &self.buffers;
        buffers.cells.keep(std::mem::take(&mut self.cells));
        buffers.outside.keep(std::mem::take(&mut self.outside));
        buffers
            .render_weights
            .keep(std::mem::take(&mut self.render_weights));
    }
}

impl PaperMeshCoordinates {
    /// Renumbers control points after point `removed` was deleted (it must not be referenced):
    /// `hull` and `partition` are the renumbered ones.
    pub fn forget_point(&mut self, removed: u32, hull: &HullMvc) {
        let shift = |i: &mut u32| {
            if *i > removed {
                *i -= 1;
            }
        };
        self.hull = hull.clone();
        self.cell_corners
            .iter_mut()
            .for_each(|c| c.iter_mut().for_each(shift));
        self.point_count -= 1;
    }

    /// Notes that a control point was appended (it has no weight until vertices are relocated).
    pub fn add_point(&mut self) {
        self.point_count += 1;
    }

    /// The rest positions the coordinates are of.
    pub fn vertices(&self) -> &Arc<[DVec3]> {
        &self.vertices
    }

    pub fn vertex_count(&self) -> usize {
        self.cells.len()
    }

    pub fn point_count(&self) -> usize {
        self.point_count
    }

    /// Number of mesh vertices outside the hull of the control points.
    pub fn outside_count(&self) -> usize {
        self.outside.par_iter().filter(|&&o| o).count()
    }

    #[cfg(test)]
    pub fn is_outside(&self, vertex: usize) -> bool {
        self.outside[vertex]
    }

    /// Partition-1 cell of each vertex ([`NO_CELL`] where the hull alone gives the coordinates).
    #[cfg(test)]
    pub fn cells(&self) -> &[u32] {
        &self.cells
    }

    /// The corners of cell `cell` (any valid point for [`NO_CELL`], whose weights are 0).
    fn corners_of(&self, cell: u32) -> [u32; 4] {
        self.cell_corners
            .get(cell as usize)
            .copied()
            .unwrap_or([0; 4])
    }

    /// Heap bytes held by the coordinates (not counting the shared rest positions).
    pub fn memory_bytes(&self) -> usize {
        self.cells.capacity() * 4
            + self.cell_corners.capacity() * 16
            + self.outside.capacity()
            + self.render_weights.capacity() * 4 * BLOCK
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hull::ConvexHull;
    use glam::Vec3;

    fn assert_f32_path_matches(coordinates: &PaperMeshCoordinates, targets: &[DVec3]) {
        let mut exact = vec![DVec3::ZERO; coordinates.vertex_count()];
        let mut fast = vec![Vec3::ZERO; coordinates.vertex_count()];
        DVec3::deform(coordinates, targets, &mut exact);
        Vec3::deform(coordinates, targets, &mut fast);
        for (v, (e, f)) in exact.iter().zip(&fast).enumerate() {
            assert!(
                e.distance(f.as_dvec3()) < 1e-5 * e.length().max(1.0),
                "vertex {v}: {e} vs {f}"
            );
        }
        // The columns (heatmaps, drags) are read off the same `f32` weights.
        let m = coordinates.point_count();
        let dense = coordinates.to_dense();
        for point in 0..m {
            for (v, alpha) in coordinates.column(point).iter().enumerate() {
                let expected = dense[v * m + point];
                assert!(
                    (alpha - expected).abs() < 1e-6,
                    "vertex {v}, point {point}: {alpha} vs {expected}"
                );
            }
        }
    }

    #[test]
    fn f32_deformation_matches_f64_inside_outside_and_after_relocating() {
        // Without an interior point the first insertion rescales every hull weight.
        for first_interior in [false, true] {
            let mut rng = fastrand::Rng::with_seed(5);
            let mut random = || DVec3::new(rng.f64(), rng.f64(), rng.f64());
            let mut points: Vec<DVec3> = (0..10).map(|_| random() * 2.0 - 1.0).collect();
            points.push(DVec3::splat(0.01));
            if first_interior {
                let hull = ConvexHull::new(&points).unwrap();
                points = (0..points.len())
                    .filter(|&i| hull.is_vertex[i])
                    .map(|i| points[i])
                    .collect();
            }
            let mut hull = ConvexHull::new(&points).unwrap();
            let mut partition = Partition::build(&points, &hull, &hull.interior_points());
            assert_eq!(partition.is_hull(), first_interior);
            let mvc = HullMvc::new(&hull, &points);
            // First three blocks in a cluster, each wholly in one cell; then random vertices,
            // not a multiple of the block size, some outside the hull.
            let cluster = DVec3::new(0.2, 0.1, -0.1);
            let vertices: Vec<DVec3> = (0..3 * BLOCK + CHUNK + 37)
                .map(|v| match v < 3 * BLOCK {
                    true => cluster + random() * 1e-3,
                    false => random() * 2.2 - 1.1,
                })
                .collect();
            let buffers = Arc::default();
            let mut coordinates =
                PaperMeshCoordinates::compute(vertices.into(), &points, &mvc, &partition, &buffers);
            assert!(coordinates.outside_count() > 0);
            let targets: Vec<DVec3> = points.iter().map(|&p| p * 1.5 + random() * 0.3).collect();
            assert_f32_path_matches(&coordinates, &targets);

            points.push(DVec3::new(0.05, -0.02, 0.03));
            hull.is_vertex.push(false);
            let change = partition.insert(&points, &hull, points.len() as u32 - 1);
            coordinates.add_point();
            coordinates.relocate(&partition, &change.added, |cell| {
                cell == NO_CELL && first_interior || change.removed.contains(&cell)
            });
            let mut targets = targets;
            targets.push(DVec3::new(0.3, 0.1, -0.2));
            assert_f32_path_matches(&coordinates, &targets);

            // Back to no interior point (as after deleting them): every cell is lost.
            let hull_only = Partition::build(&points, &hull, &[]);
            coordinates.relocate_all(&hull_only);
            assert!(coordinates.cells().iter().all(|&c| c == NO_CELL));
            assert_f32_path_matches(&coordinates, &targets);
        }
    }
}
