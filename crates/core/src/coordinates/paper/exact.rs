//! The `f64` weights, recomputed on demand by the `f64` kernels (files, analysis, tests):
//! storing them tripled the memory a build writes.

use super::{NO_CELL, OutputPrecision, PaperMeshCoordinates};
use crate::block::{BLOCK, BlockRow, block_points};
use crate::mvc_batch::BatchScratch;
use glam::DVec3;
use rayon::prelude::*;

impl PaperMeshCoordinates {
    /// Calls `f` with the `f64` weights of every vertex of block `block`.
    fn exact_block(
        &self,
        block: usize,
        scratch: &mut BatchScratch,
        rows: &mut [BlockRow<f64>],
        mut f: impl FnMut(ExactTerms<'_>),
    ) {
        let first = block * BLOCK;
        let xs = &self.vertices[first..(first + BLOCK).min(self.vertices.len())];
        self.hull
            .weights_block(&block_points(xs), xs.len(), scratch, rows);
        for (lane, &x) in xs.iter().enumerate() {
            let vertex = first + lane;
            let cell = self.cells[vertex];
            f(ExactTerms {
                coordinates: self,
                vertex,
                hull_rows: rows,
                lane,
                cell_weights: if cell == NO_CELL {
                    [0.0; 4]
                } else {
                    self.partition.weights_in(cell, x)
                },
            });
        }
    }

    /// `fill(terms, outputs)` for every vertex, in parallel, `per_vertex` outputs each.
    fn exact_rows<T: Send>(
        &self,
        out: &mut [T],
        per_vertex: usize,
        fill: impl Fn(ExactTerms<'_>, &mut [T]) + Sync,
    ) {
        let h = self.hull.columns().len();
        out.par_chunks_mut(BLOCK * per_vertex.max(1))
            .enumerate()
            .for_each_init(
                || (BatchScratch::default(), vec![BlockRow::splat(0.0); h]),
                |(scratch, rows), (block, out)| {
                    self.exact_block(block, scratch, rows, |terms| {
                        let at = (terms.vertex - block * BLOCK) * per_vertex;
                        fill(terms, &mut out[at..at + per_vertex]);
                    });
                },
            );
    }

    /// The full row of vertex `vertex`: one weight per control point, in control-point order.
    #[cfg(test)]
    pub fn row(&self, vertex: usize, row: &mut [f64]) {
        row.fill(0.0);
        let mut rows = vec![BlockRow::splat(0.0); self.hull.columns().len()];
        let block = vertex / BLOCK;
        self.exact_block(block, &mut BatchScratch::default(), &mut rows, |terms| {
            if terms.vertex == vertex {
                terms.for_each(|point, w| row[point] += w);
            }
        });
    }

    /// The dense N x M matrix, row-major (rows = vertices, columns = control points).
    pub fn to_dense(&self) -> Vec<f64> {
        let m = self.point_count;
        let mut dense = vec![0.0; self.vertex_count() * m];
        self.exact_rows(&mut dense, m, |terms, row| {
            terms.for_each(|point, w| row[point] += w);
        });
        dense
    }

    /// The coordinate of every vertex w.r.t. control point `point` (a heatmap), from the
    /// `f32` weights eq. 2 draws with.
    #[cfg(test)]
    pub fn column(&self, point: usize) -> Vec<f64> {
        let mut column = Vec::new();
        self.column_f32_into(point, &mut column);
        column.into_par_iter().map(f64::from).collect()
    }

    /// Eq. 2 in `f64`, rounded to `P` at the end.
    pub(super) fn deform_exactly<P: OutputPrecision>(
        &self,
        deformed_points: &[DVec3],
        out: &mut [P],
    ) {
        self.exact_rows(out, 1, |terms, out| {
            let mut p = DVec3::ZERO;
            terms.for_each(|point, w| p += deformed_points[point] * w);
            out[0] = P::round(p);
        });
    }
}

/// One vertex's `f64` weights: the hull's mean value coordinates (lane `lane` of `hull_rows`) and
/// the barycentric weights in its cell (0 without one), both before eq. 6 halves them.
struct ExactTerms<'a> {
    coordinates: &'a PaperMeshCoordinates,
    vertex: usize,
    hull_rows: &'a [BlockRow<f64>],
    lane: usize,
    cell_weights: [f64; 4],
}

impl ExactTerms<'_> {
    /// Eq. 6: `add(point, weight)` per term (a point can come twice, hull and cell).
    fn for_each(&self, mut add: impl FnMut(usize, f64)) {
        let c = self.coordinates;
        let cell = c.cells[self.vertex];
        let hull_scale = if cell == NO_CELL { 1.0 } else { 0.5 };
        for (&column, row) in c.hull.columns().iter().zip(self.hull_rows) {
            add(column as usize, hull_scale * row[self.lane]);
        }
        for (&point, &w) in c.corners_of(cell).iter().zip(&self.cell_weights) {
            add(point as usize, 0.5 * w);
        }
    }
}
