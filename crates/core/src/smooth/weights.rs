//! The smooth coordinates of every mesh vertex as eq. 2 reads them: dense, `f32`, blocked.
//!
//! Per block of [`BLOCK`] vertices, one row of the block's `α_i` per control point `i`, in
//! control-point order (hull points' rows hold `½ mvc + ½ lme`, interior points' `½ lme`). A
//! drag of point `k` reads row `k` of each block, 4 bytes a vertex, as the paper's mode reads
//! a hull point's row; the whole eq. 2 reads `m` rows (the paper's mode reads `h + 4` and a cell
//! id). Computed like the paper's coordinates: in parallel chunks, written first by the thread
//! that computes them, in huge pages.

use crate::block::{BLOCK, BlockRow};
use crate::buffer_pool::{BufferPool, filled_chunks, filled_vec_from};
use crate::coordinates::deform_dense_block;
use crate::smooth::coordinates::{CHUNK, SmoothCoordinates, SmoothScratch};
use glam::{DVec3, Vec3};
use rayon::prelude::*;

/// The buffers of the last weights dropped, for the next ones computed (as the paper's
/// coordinates keep theirs in a [`crate::coordinates::CoordinateBuffers`]: the editor replaces
/// its weights on every edit). Still process-wide statics here, not yet a pool the caller owns.
static SPARE_ROWS: BufferPool<BlockRow<f32>> = BufferPool::new();
static SPARE_OUTSIDE: BufferPool<bool> = BufferPool::new();

/// The stored smooth coordinates of a mesh.
#[derive(Clone, Debug, Default)]
pub struct SmoothWeights {
    point_count: usize,
    vertex_count: usize,
    outside: Vec<bool>,
    rows: Vec<BlockRow<f32>>,
}

impl SmoothWeights {
    /// The coordinates of `vertices`, in parallel.
    pub fn compute(vertices: &[DVec3], coordinates: &SmoothCoordinates) -> Self {
        let (n, m) = (vertices.len(), coordinates.point_count());
        let mut outside = filled_vec_from(&SPARE_OUTSIDE, n, false);
        let items = outside
            .par_chunks_mut(CHUNK)
            .zip(vertices.par_chunks(CHUNK));
        let rows = filled_chunks(
            &SPARE_ROWS,
            n.div_ceil(BLOCK) * m,
            CHUNK / BLOCK * m,
            BlockRow::splat(0.0),
            items,
            SmoothScratch::default,
            |scratch, rows, (outside, xs)| {
                coordinates.chunk_weights(xs, scratch, rows, outside);
            },
        );
        Self {
            point_count: m,
            vertex_count: n,
            outside,
            rows,
        }
    }

    pub fn vertex_count(&self) -> usize {
        self.vertex_count
    }

    pub fn point_count(&self) -> usize {
        self.point_count
    }

    /// Number of vertices outside the hull of the control points.
    pub fn outside_count(&self) -> usize {
        self.outside.iter().filter(|&&o| o).count()
    }

    /// `α_point` of every vertex (a heatmap, or what a drag of the point adds up).
    pub fn column(&self, point: usize) -> Vec<f32> {
        let mut column = Vec::new();
        self.column_into(point, &mut column);
        column
    }

    /// [`Self::column`] into `column` (replacing its contents, reusing its memory): row `point`
    /// of every block, as a drag of the paper's mode copies a hull point's row.
    pub fn column_into(&self, point: usize, column: &mut Vec<f32>) {
        column.resize(self.vertex_count, 0.0);
        column
            .par_chunks_mut(BLOCK)
            .zip(self.rows.par_chunks(self.point_count))
            .with_min_len(64)
            .for_each(|(column, block)| column.copy_from_slice(&block[point][..column.len()]));
    }

    /// Eq. 2 in `f32` for `deformed_points` (one per control point) into `out` (one per vertex).
    pub fn deform_f32(&self, deformed_points: &[DVec3], out: &mut [Vec3]) {
        let m = self.point_count;
        let points: Vec<Vec3> = deformed_points.iter().map(|p| p.as_vec3()).collect();
        out.par_chunks_mut(CHUNK)
            .zip(self.rows.par_chunks(CHUNK / BLOCK * m))
            .for_each(|(out, rows)| {
                for (out, rows) in out.chunks_mut(BLOCK).zip(rows.chunks(m)) {
                    deform_dense_block(rows, &points, out);
                }
            });
    }

    /// Whether vertex `vertex` lies outside the hull.
    pub fn is_outside(&self, vertex: usize) -> bool {
        self.outside[vertex]
    }

    /// The weights of vertex `vertex`, one per control point.
    pub fn row(&self, vertex: usize) -> Vec<f32> {
        let block = &self.rows[vertex / BLOCK * self.point_count..][..self.point_count];
        block.iter().map(|row| row[vertex % BLOCK]).collect()
    }

    /// Heap bytes held.
    pub fn memory_bytes(&self) -> usize {
        self.rows.capacity() * size_of::<BlockRow<f32>>() + self.outside.capacity()
    }
}

impl Drop for SmoothWeights {
    fn drop(&mut self) {
        SPARE_ROWS.keep(std::mem::take(&mut self.rows));
        SPARE_OUTSIDE.keep(std::mem::take(&mut self.outside));
    }
}
