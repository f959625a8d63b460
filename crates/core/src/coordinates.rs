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

use crate::huge_pages::filled_vec;
use crate::mvc::HullMvc;
use crate::mvc_batch::{BLOCK, BatchScratch, BlockPoints, BlockRow};
use crate::partition::Partition;
use glam::{DVec3, Vec3};
use multiversion::multiversion;
use rayon::prelude::*;

/// Marks a vertex whose coordinates come from the hull alone.
pub const NO_CELL: u32 = u32::MAX;

/// Vertices per parallel work item: large enough to amortise scheduling, small enough to balance
/// and for a chunk's weights to stay in cache between the passes over it. A multiple of [`BLOCK`].
const CHUNK: usize = 2048;

/// Coordinates of all mesh vertices w.r.t. all control points.
///
/// Weights are stored in blocks of [`BLOCK`] vertices, one row of the block's weights per
/// column, so that the SIMD kernels read and write whole registers.
#[derive(Clone, Debug, Default)]
pub struct Coordinates {
    point_count: usize,
    /// Control-point index of each hull weight column.
    hull_columns: Vec<u32>,
    /// Per block, `hull_columns.len()` rows of mean value coordinates.
    hull_weights: Vec<BlockRow<f64>>,
    /// Partition-1 cell of each vertex, or [`NO_CELL`].
    cells: Vec<u32>,
    /// The corners (control-point indices) of each partition-1 cell slot, so that a vertex
    /// stores its cell id only: eq. 2 runs every frame and reads 12 bytes less per vertex.
    cell_corners: Vec<[u32; 4]>,
    /// Barycentric weights in the vertex's cell.
    cell_weights: Vec<[f64; 4]>,
    outside: Vec<bool>,
    /// The weights again for eq. 2 in `f32` (the per-frame GPU path), so that its kernel reads
    /// half the bytes: per block, `hull_columns.len() + 4` rows, the hull weights already
    /// scaled by ½ (or 1 without a cell), then the cell weights scaled by ½ (0 without a cell).
    render_weights: Vec<BlockRow<f32>>,
}

/// The mutable state of [`CHUNK`] consecutive vertices, one parallel work item.
struct ChunkMut<'a> {
    cells: &'a mut [u32],
    cell_weights: &'a mut [[f64; 4]],
    outside: &'a mut [bool],
    hull_weights: &'a mut [BlockRow<f64>],
    render_weights: &'a mut [BlockRow<f32>],
}

impl Coordinates {
    /// Computes the coordinates of `vertices` from scratch, in parallel.
    pub fn compute(
        vertices: &[DVec3],
        points: &[DVec3],
        hull: &HullMvc,
        partition: &Partition,
    ) -> Self {
        let (n, h) = (vertices.len(), hull.columns().len());
        let blocks = n.div_ceil(BLOCK);
        let mut coordinates = Self {
            point_count: points.len(),
            hull_columns: hull.columns().to_vec(),
            hull_weights: filled_vec(blocks * h, BlockRow::splat(0.0)),
            cells: filled_vec(n, NO_CELL),
            cell_corners: Vec::new(),
            cell_weights: filled_vec(n, [0.0; 4]),
            outside: filled_vec(n, false),
            render_weights: filled_vec(blocks * (h + 4), BlockRow::splat(0.0)),
        };
        coordinates.cell_corners = cell_corners(partition);
        let start = partition.any_cell();
        coordinates
            .chunks_mut()
            .into_par_iter()
            .zip(vertices.par_chunks(CHUNK))
            .for_each_init(BatchScratch::default, |scratch, (mut chunk, xs)| {
                for ((rows, outside), xs) in chunk
                    .hull_weights
                    .chunks_mut(h.max(1))
                    .zip(chunk.outside.chunks_mut(BLOCK))
                    .zip(xs.chunks(BLOCK))
                {
                    let bits = hull.weights_block(&block_points(xs), xs.len(), scratch, rows);
                    for (l, o) in outside.iter_mut().enumerate() {
                        *o = bits >> l & 1 == 1;
                    }
                }
                chunk.relocate(h, xs, partition, start, |_| true, true);
            });
        coordinates
    }

    /// Recomputes the cell part of the vertices for which `stale(cell)` holds (given their
    /// current cell, or [`NO_CELL`]), after partition 1 changed. The hull part is kept.
    pub fn relocate(
        &mut self,
        vertices: &[DVec3],
        partition: &Partition,
        stale: impl Fn(u32) -> bool + Sync,
    ) {
        self.cell_corners = cell_corners(partition);
        let start = partition.any_cell();
        let h = self.hull_columns.len();
        self.chunks_mut()
            .into_par_iter()
            .zip(vertices.par_chunks(CHUNK))
            .for_each(|(mut chunk, xs)| chunk.relocate(h, xs, partition, start, &stale, false));
    }

    /// The state split into [`CHUNK`]s of vertices.
    fn chunks_mut(&mut self) -> Vec<ChunkMut<'_>> {
        let h = self.hull_columns.len();
        let blocks = CHUNK / BLOCK;
        self.cells
            .chunks_mut(CHUNK)
            .zip(self.cell_weights.chunks_mut(CHUNK))
            .zip(self.outside.chunks_mut(CHUNK))
            .zip(self.hull_weights.chunks_mut(blocks * h.max(1)))
            .zip(self.render_weights.chunks_mut(blocks * (h + 4)))
            .map(
                |((((cells, cell_weights), outside), hull_weights), render_weights)| ChunkMut {
                    cells,
                    cell_weights,
                    outside,
                    hull_weights,
                    render_weights,
                },
            )
            .collect()
    }

    /// Renumbers control points after point `removed` was deleted (it must not be referenced).
    pub fn forget_point(&mut self, removed: u32) {
        let shift = |i: &mut u32| {
            if *i > removed {
                *i -= 1;
            }
        };
        self.hull_columns.iter_mut().for_each(shift);
        self.cell_corners
            .iter_mut()
            .for_each(|c| c.iter_mut().for_each(shift));
        self.point_count -= 1;
    }

    /// Notes that a control point was appended (it has no weight until vertices are relocated).
    pub fn add_point(&mut self) {
        self.point_count += 1;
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

    pub fn is_outside(&self, vertex: usize) -> bool {
        self.outside[vertex]
    }

    /// Partition-1 cell of each vertex ([`NO_CELL`] where the hull alone gives the coordinates).
    pub fn cells(&self) -> &[u32] {
        &self.cells
    }

    fn hull_scale(&self, vertex: usize) -> f64 {
        if self.cells[vertex] == NO_CELL {
            1.0
        } else {
            0.5
        }
    }

    /// The corners of cell `cell` (any valid point for [`NO_CELL`], whose weights are 0).
    fn corners_of(&self, cell: u32) -> [u32; 4] {
        self.cell_corners
            .get(cell as usize)
            .copied()
            .unwrap_or([0; 4])
    }

    /// The hull weights of `vertex`, one per hull column.
    fn hull_row(&self, vertex: usize) -> impl Iterator<Item = f64> + '_ {
        let h = self.hull_columns.len();
        let block = vertex / BLOCK * h;
        self.hull_weights[block..block + h]
            .iter()
            .map(move |row| row[vertex % BLOCK])
    }

    /// The full row of vertex `vertex`: one weight per control point, in control-point order.
    pub fn row(&self, vertex: usize, row: &mut [f64]) {
        row.fill(0.0);
        let scale = self.hull_scale(vertex);
        for (&column, w) in self.hull_columns.iter().zip(self.hull_row(vertex)) {
            row[column as usize] += scale * w;
        }
        if self.cells[vertex] != NO_CELL {
            for (&point, &w) in self
                .corners_of(self.cells[vertex])
                .iter()
                .zip(&self.cell_weights[vertex])
            {
                row[point as usize] += 0.5 * w;
            }
        }
    }

    /// The dense N x M matrix, row-major (rows = vertices, columns = control points).
    pub fn to_dense(&self) -> Vec<f64> {
        let m = self.point_count;
        let mut dense = vec![0.0; self.vertex_count() * m];
        dense
            .par_chunks_mut(m.max(1))
            .enumerate()
            .for_each(|(v, row)| self.row(v, row));
        dense
    }

    /// The coordinate of every vertex w.r.t. control point `point` (a heatmap).
    pub fn column(&self, point: usize) -> Vec<f64> {
        let hull_column = self.hull_columns.iter().position(|&c| c as usize == point);
        (0..self.vertex_count())
            .into_par_iter()
            .map(|v| {
                let hull = hull_column
                    .and_then(|k| self.hull_row(v).nth(k))
                    .map_or(0.0, |w| self.hull_scale(v) * w);
                let cell: f64 = if self.cells[v] == NO_CELL {
                    0.0
                } else {
                    self.corners_of(self.cells[v])
                        .iter()
                        .zip(&self.cell_weights[v])
                        .filter(|(p, _)| **p as usize == point)
                        .map(|(_, w)| 0.5 * w)
                        .sum()
                };
                hull + cell
            })
            .collect()
    }

    /// Eq. 2: `p' = Σ q'_i α_i(p)` for every vertex, in parallel.
    pub fn deform_into<P: FromDVec3>(&self, deformed_points: &[DVec3], out: &mut [P]) {
        P::deform(self, deformed_points, out);
    }

    /// Eq. 2 in `f64`, rounded to `P` at the end.
    fn deform_exactly<P: FromDVec3>(&self, deformed_points: &[DVec3], out: &mut [P]) {
        let hull_points: Vec<DVec3> = self
            .hull_columns
            .iter()
            .map(|&c| deformed_points[c as usize])
            .collect();
        out.par_chunks_mut(CHUNK)
            .enumerate()
            .for_each(|(chunk, out)| {
                let first = chunk * CHUNK;
                for (i, o) in out.iter_mut().enumerate() {
                    let v = first + i;
                    let hull: DVec3 = hull_points
                        .iter()
                        .zip(self.hull_row(v))
                        .map(|(&q, w)| q * w)
                        .sum();
                    let cell: DVec3 = self
                        .corners_of(self.cells[v])
                        .iter()
                        .zip(&self.cell_weights[v])
                        .map(|(&c, &w)| deformed_points[c as usize] * w)
                        .sum();
                    *o = P::from_dvec3(hull * self.hull_scale(v) + cell * 0.5);
                }
            });
    }

    /// Eq. 2 in `f32` from [`Coordinates::render_weights`].
    fn deform_f32(&self, deformed_points: &[DVec3], out: &mut [Vec3]) {
        let h = self.hull_columns.len();
        let points: Vec<Vec3> = deformed_points.iter().map(|p| p.as_vec3()).collect();
        let hull_points: Vec<Vec3> = self
            .hull_columns
            .iter()
            .map(|&c| points[c as usize])
            .collect();
        out.par_chunks_mut(CHUNK)
            .zip(self.render_weights.par_chunks(CHUNK / BLOCK * (h + 4)))
            .zip(self.cells.par_chunks(CHUNK))
            .for_each(|((out, rows), cells)| {
                for ((out, rows), cells) in out
                    .chunks_mut(BLOCK)
                    .zip(rows.chunks(h + 4))
                    .zip(cells.chunks(BLOCK))
                {
                    deform_block(rows, cells, &self.cell_corners, &hull_points, &points, out);
                }
            });
    }

    /// Heap bytes held by the coordinates.
    pub fn memory_bytes(&self) -> usize {
        self.hull_columns.capacity() * 4
            + self.hull_weights.capacity() * 8 * BLOCK
            + self.cells.capacity() * 4
            + self.cell_corners.capacity() * 16
            + self.cell_weights.capacity() * 32
            + self.outside.capacity()
            + self.render_weights.capacity() * 4 * BLOCK
    }
}

/// The corners of every cell slot of `partition` (zeros for free slots).
fn cell_corners(partition: &Partition) -> Vec<[u32; 4]> {
    (0..partition.slot_count() as u32)
        .map(|id| partition.cell(id).unwrap_or([0; 4]))
        .collect()
}

/// Up to [`BLOCK`] points as rows of x, y and z, padded with copies of the first.
fn block_points(xs: &[DVec3]) -> BlockPoints {
    let mut rows = [BlockRow::splat(0.0); 3];
    let [x, y, z] = &mut rows;
    let lanes = x.iter_mut().zip(y.iter_mut()).zip(z.iter_mut());
    for (l, ((x, y), z)) in lanes.enumerate() {
        let p = xs.get(l).or(xs.first()).copied().unwrap_or_default();
        (*x, *y, *z) = (p.x, p.y, p.z);
    }
    rows
}

impl ChunkMut<'_> {
    /// The cell part of the chunk's vertices (`xs`) for which `stale(cell)` holds, walking from
    /// the previous vertex's cell (file order is spatially coherent), then the
    /// [`Coordinates::render_weights`] of the blocks that changed. Where a vertex gained or lost
    /// its cell its hull rows are scaled by ½ or 2 in place (exact in `f32`, and cheaper than
    /// reading the `f64` weights again); `fresh`: nothing is written yet, so all rows are.
    fn relocate(
        &mut self,
        h: usize,
        xs: &[DVec3],
        partition: &Partition,
        start: Option<u32>,
        stale: impl Fn(u32) -> bool,
        fresh: bool,
    ) {
        const { assert!(CHUNK / BLOCK <= 64) };
        let mut previous = start;
        let mut changed = if fresh { u64::MAX } else { 0 };
        let mut rescaled = 0;
        let mut factors = [1.0f32; CHUNK];
        for (i, &x) in xs.iter().enumerate() {
            let old = self.cells[i];
            if !stale(old) {
                continue;
            }
            match previous {
                Some(from) if !self.outside[i] => {
                    let found = partition.locate(x, from);
                    previous = Some(found.cell);
                    self.cells[i] = found.cell;
                    self.cell_weights[i] = found.weights;
                }
                _ => {
                    self.cells[i] = NO_CELL;
                    self.cell_weights[i] = [0.0; 4];
                }
            }
            let block = 1 << (i / BLOCK);
            changed |= block;
            if (old == NO_CELL) != (self.cells[i] == NO_CELL) {
                rescaled |= block;
                factors[i] = if old == NO_CELL { 0.5 } else { 2.0 };
            }
        }
        if changed != 0 {
            self.fill_render_weights(h, changed, rescaled, fresh, &factors);
        }
    }

    /// Writes the cell rows of the blocks in the `changed` bit set and the hull rows of all
    /// blocks (`fresh`) or scales those of the blocks in `rescaled` by the vertices' `factors`.
    fn fill_render_weights(
        &mut self,
        h: usize,
        changed: u64,
        rescaled: u64,
        fresh: bool,
        factors: &[f32; CHUNK],
    ) {
        let blocks = self
            .render_weights
            .chunks_mut(h + 4)
            .zip(self.hull_weights.chunks(h.max(1)))
            .zip(
                self.cells
                    .chunks(BLOCK)
                    .zip(self.cell_weights.chunks(BLOCK)),
            )
            .zip(factors.chunks(BLOCK));
        for (b, (((render, hull), (cells, cell_weights)), factors)) in blocks.enumerate() {
            if changed >> b & 1 == 0 {
                continue;
            }
            let mut hull_scale = [1.0; BLOCK];
            let mut cell_scale = [0.0; BLOCK];
            for (l, &cell) in cells.iter().enumerate() {
                if cell != NO_CELL {
                    (hull_scale[l], cell_scale[l]) = (0.5, 0.5);
                }
            }
            let (hull_rows, cell_rows) = render.split_at_mut(h);
            if fresh {
                for (render, hull) in hull_rows.iter_mut().zip(hull) {
                    for l in 0..BLOCK {
                        render[l] = (hull[l] * hull_scale[l]) as f32;
                    }
                }
            } else if rescaled >> b & 1 == 1 {
                for render in hull_rows.iter_mut() {
                    for (w, &f) in render.iter_mut().zip(factors) {
                        *w *= f;
                    }
                }
            }
            for (c, render) in cell_rows.iter_mut().enumerate() {
                for (l, w) in cell_weights.iter().enumerate() {
                    render[l] = (w[c] * cell_scale[l]) as f32;
                }
            }
        }
    }
}

/// Eq. 2 for one block of up to [`BLOCK`] vertices: the hull rows across the block's lanes, then
/// the cell corners vertex by vertex.
#[multiversion(targets("x86_64+avx512f+avx512vl+avx2+fma", "x86_64+avx2+fma"))]
fn deform_block(
    rows: &[BlockRow<f32>],
    cells: &[u32],
    cell_corners: &[[u32; 4]],
    hull_points: &[Vec3],
    points: &[Vec3],
    out: &mut [Vec3],
) {
    let (hull_rows, cell_rows) = rows.split_at(hull_points.len());
    let mut sum = [[0.0f32; BLOCK]; 3];
    for (row, q) in hull_rows.iter().zip(hull_points) {
        for l in 0..BLOCK {
            sum[0][l] += row[l] * q.x;
            sum[1][l] += row[l] * q.y;
            sum[2][l] += row[l] * q.z;
        }
    }
    for (l, (o, &cell)) in out.iter_mut().zip(cells).enumerate() {
        let corners = cell_corners.get(cell as usize).unwrap_or(&[0; 4]);
        let mut p = Vec3::new(sum[0][l], sum[1][l], sum[2][l]);
        for (row, &c) in cell_rows.iter().zip(corners) {
            p += points[c as usize] * row[l];
        }
        *o = p;
    }
}

/// Output precision of a deformation: `f64` for files and analysis, `f32` for the GPU.
pub trait FromDVec3: Send + Sized {
    fn from_dvec3(p: DVec3) -> Self;

    /// Eq. 2 into `out` (computed in `f64` unless the type has a faster path).
    fn deform(coordinates: &Coordinates, deformed_points: &[DVec3], out: &mut [Self]) {
        coordinates.deform_exactly(deformed_points, out);
    }
}

impl FromDVec3 for DVec3 {
    fn from_dvec3(p: DVec3) -> Self {
        p
    }
}

impl FromDVec3 for Vec3 {
    fn from_dvec3(p: DVec3) -> Self {
        p.as_vec3()
    }

    /// In `f32` from weights rounded to `f32`: the GPU draws in `f32`, and this runs every frame.
    fn deform(coordinates: &Coordinates, deformed_points: &[DVec3], out: &mut [Self]) {
        coordinates.deform_f32(deformed_points, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hull::ConvexHull;

    fn assert_f32_path_matches(coordinates: &Coordinates, targets: &[DVec3]) {
        let mut exact = vec![DVec3::ZERO; coordinates.vertex_count()];
        let mut fast = vec![Vec3::ZERO; coordinates.vertex_count()];
        coordinates.deform_into(targets, &mut exact);
        coordinates.deform_into(targets, &mut fast);
        for (v, (e, f)) in exact.iter().zip(&fast).enumerate() {
            assert!(
                e.distance(f.as_dvec3()) < 1e-5 * e.length().max(1.0),
                "vertex {v}: {e} vs {f}"
            );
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
            // Not a multiple of the block size, some vertices outside the hull.
            let vertices: Vec<DVec3> = (0..CHUNK + 37).map(|_| random() * 2.2 - 1.1).collect();
            let mut coordinates = Coordinates::compute(&vertices, &points, &mvc, &partition);
            assert!(coordinates.outside_count() > 0);
            let targets: Vec<DVec3> = points.iter().map(|&p| p * 1.5 + random() * 0.3).collect();
            assert_f32_path_matches(&coordinates, &targets);

            points.push(DVec3::new(0.05, -0.02, 0.03));
            hull.is_vertex.push(false);
            let change = partition.insert(&points, &hull, points.len() as u32 - 1);
            coordinates.add_point();
            coordinates.relocate(&vertices, &partition, |cell| {
                cell == NO_CELL && first_interior || change.removed.contains(&cell)
            });
            let mut targets = targets;
            targets.push(DVec3::new(0.3, 0.1, -0.2));
            assert_f32_path_matches(&coordinates, &targets);

            // Back to no interior point (as after deleting them): every cell is lost.
            let hull_only = Partition::build(&points, &hull, &[]);
            coordinates.relocate(&vertices, &hull_only, |_| true);
            assert!(coordinates.cells().iter().all(|&c| c == NO_CELL));
            assert_f32_path_matches(&coordinates, &targets);
        }
    }
}
