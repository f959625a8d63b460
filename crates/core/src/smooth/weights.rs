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
use crate::coordinates::paper::deform_dense_block;
use crate::smooth::coordinates::{CHUNK, SmoothPointCoordinates, SmoothScratch};
use glam::{DVec3, Vec3};
use rayon::prelude::*;
use std::sync::Arc;

/// The memory of dropped [`SmoothWeightRows`], for the next ones computed into: every edit of the
/// points recomputes them all, so an engine's next weights write memory the process has already
/// touched. Owned by whoever computes weights again and again (through
/// [`crate::coordinates::mesh::CoordinateBuffers`], beside the paper mode's pools), shared
/// through an `Arc`.
#[derive(Debug, Default)]
pub struct SmoothWeightBuffers {
    rows: BufferPool<BlockRow<f32>>,
    outside: BufferPool<bool>,
}

/// The stored smooth coordinates of a mesh.
#[derive(Clone, Debug, Default)]
pub struct SmoothWeightRows {
    point_count: usize,
    vertex_count: usize,
    outside: Vec<bool>,
    rows: Vec<BlockRow<f32>>,
    /// Where the buffers go when these weights are dropped, for the next ones computed.
    buffers: Arc<SmoothWeightBuffers>,
}

impl SmoothWeightRows {
    /// The coordinates of `vertices`, in parallel, into the memory `buffers` keeps (where the
    /// weights give it back when dropped).
    pub fn compute(
        vertices: &[DVec3],
        coordinates: &SmoothPointCoordinates,
        buffers: &Arc<SmoothWeightBuffers>,
    ) -> Self {
        let (n, m) = (vertices.len(), coordinates.point_count());
        let mut outside = filled_vec_from(&buffers.outside, n, false);
        let items = outside
            .par_chunks_mut(CHUNK)
            .zip(vertices.par_chunks(CHUNK));
        let rows = filled_chunks(
            &buffers.rows,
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
            buffers: Arc::clone(buffers),
        }
    }

    pub fn point_count(&self) -> usize {
        self.point_count
    }

    /// Number of vertices outside the hull of the control points.
    pub fn outside_count(&self) -> usize {
        self.outside.iter().filter(|&&o| o).count()
    }

    /// `α_point` of every vertex (a heatmap, or what a drag of the point adds up).
    #[cfg(test)]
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
    #[cfg(test)]
    pub fn is_outside(&self, vertex: usize) -> bool {
        self.outside[vertex]
    }

    /// The weights of vertex `vertex`, one per control point.
    #[cfg(test)]
    pub fn row(&self, vertex: usize) -> Vec<f32> {
        let block = &self.rows[vertex / BLOCK * self.point_count..][..self.point_count];
        block.iter().map(|row| row[vertex % BLOCK]).collect()
    }

    /// Heap bytes held.
    pub fn memory_bytes(&self) -> usize {
        self.rows.capacity() * size_of::<BlockRow<f32>>() + self.outside.capacity()
    }
}

impl Drop for SmoothWeightRows {
    fn drop(&mut self) {
        self.buffers.rows.keep(std::mem::take(&mut self.rows));
        self.buffers.outside.keep(std::mem::take(&mut self.outside));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hull::ConvexHull;
    use crate::smooth::DEFAULT_LOCALITY;

    #[test]
    fn weights_reuse_the_memory_their_owners_pool_kept_and_no_other() {
        let mut points: Vec<DVec3> = (0..8)
            .map(|i| DVec3::new((i & 1) as f64, (i >> 1 & 1) as f64, (i >> 2 & 1) as f64))
            .collect();
        points.push(DVec3::new(0.4, 0.5, 0.6));
        let hull = ConvexHull::new(&points).unwrap();
        let coordinates = SmoothPointCoordinates::new(&points, &hull, DEFAULT_LOCALITY).unwrap();
        let vertices: Vec<DVec3> = (0..3000)
            .map(|v| DVec3::new(v as f64 / 3000.0, 0.3, 0.7))
            .collect();
        let (ours, theirs) = (Arc::default(), Arc::default());
        let first = SmoothWeightRows::compute(&vertices, &coordinates, &ours);
        let memory = (first.rows.as_ptr(), first.outside.as_ptr());
        let column = first.column(8);
        drop(first);
        // `ours` holds the first weights' memory, so other weights cannot be given it.
        let other = SmoothWeightRows::compute(&vertices, &coordinates, &theirs);
        assert_ne!(other.rows.as_ptr(), memory.0);
        let again = SmoothWeightRows::compute(&vertices, &coordinates, &ours);
        assert_eq!((again.rows.as_ptr(), again.outside.as_ptr()), memory);
        assert_eq!(again.column(8), column);
        assert_eq!(other.column(8), column);
    }
}
