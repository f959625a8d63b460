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
//! [`crate::mvc_batch::single_precision_error_bound`] of the `f64` weights). The `f64` weights (files, analysis, tests) are recomputed on
//! demand by the `f64` kernels: storing them tripled the memory written by a build, which on big
//! meshes cost more time than computing them.

use crate::error::ContractError;
use crate::huge_pages::{Spare, filled_chunks, filled_vec_from};
use crate::mvc::HullMvc;
use crate::mvc_batch::{BLOCK, BatchScratch, BlockPoints, BlockRow, lanes, used_lanes};
use crate::partition::Partition;
use glam::{BVec4A, DVec3, DVec4, Vec3, Vec4};
use multiversion::multiversion;
use rayon::prelude::*;
use std::sync::Arc;

/// Marks a vertex whose coordinates come from the hull alone.
pub const NO_CELL: u32 = u32::MAX;

/// Vertices per parallel work item: large enough to amortise scheduling, small enough to balance
/// and for a chunk's weights to stay in cache between the passes over it. A multiple of [`BLOCK`].
const CHUNK: usize = 2048;

/// Coordinates of all mesh vertices w.r.t. all control points.
#[derive(Clone, Debug, Default)]
pub struct Coordinates {
    /// The rest positions, shared with the [`crate::Deformer`], for the `f64` weights.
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
}

/// The buffers of the last coordinates dropped, for the next ones computed: the editor replaces
/// its coordinates on every edit that changes the hull.
static SPARE_CELLS: Spare<u32> = Spare::new();
static SPARE_OUTSIDE: Spare<bool> = Spare::new();
static SPARE_RENDER_WEIGHTS: Spare<BlockRow<f32>> = Spare::new();

impl Drop for Coordinates {
    fn drop(&mut self) {
        SPARE_CELLS.keep(std::mem::take(&mut self.cells));
        SPARE_OUTSIDE.keep(std::mem::take(&mut self.outside));
        SPARE_RENDER_WEIGHTS.keep(std::mem::take(&mut self.render_weights));
    }
}

/// The mutable state of [`CHUNK`] consecutive vertices, one parallel work item.
struct ChunkMut<'a> {
    cells: &'a mut [u32],
    outside: &'a mut [bool],
    render_weights: &'a mut [BlockRow<f32>],
}

impl Coordinates {
    /// Computes the coordinates of `vertices` from scratch, in parallel.
    pub fn compute(
        vertices: Arc<[DVec3]>,
        points: &[DVec3],
        hull: &HullMvc,
        partition: &Partition,
    ) -> Self {
        let (n, h) = (vertices.len(), hull.columns().len());
        let mut coordinates = Self {
            vertices,
            point_count: points.len(),
            hull: hull.clone(),
            partition: Partition::default(),
            cells: filled_vec_from(&SPARE_CELLS, n, NO_CELL),
            cell_corners: Vec::new(),
            outside: filled_vec_from(&SPARE_OUTSIDE, n, false),
            render_weights: Vec::new(),
        };
        let seeds = coordinates.adopt(partition, &[]);
        let vertices = Arc::clone(&coordinates.vertices);
        let chunks = coordinates
            .cells
            .par_chunks_mut(CHUNK)
            .zip(coordinates.outside.par_chunks_mut(CHUNK))
            .zip(vertices.par_chunks(CHUNK));
        coordinates.render_weights = filled_chunks(
            &SPARE_RENDER_WEIGHTS,
            n.div_ceil(BLOCK) * (h + 4),
            CHUNK / BLOCK * (h + 4),
            BlockRow::splat(0.0),
            chunks,
            BatchScratch::default,
            |scratch, render_weights, ((cells, outside), xs)| {
                let mut chunk = ChunkMut {
                    cells,
                    outside,
                    render_weights,
                };
                let mut recent = RecentCells::new(&seeds);
                // Each block gets its cells right after its hull weights, from the same
                // transposed points.
                for (b, xs) in xs.chunks(BLOCK).enumerate() {
                    let points = block_points(xs);
                    let render = &mut chunk.render_weights[b * (h + 4)..][..h];
                    let bits = hull.weights_block_f32(&points, xs.len(), scratch, render);
                    let outside = &mut chunk.outside[b * BLOCK..][..xs.len()];
                    for (l, o) in outside.iter_mut().enumerate() {
                        *o = bits >> l & 1 == 1;
                    }
                    let all = used_lanes(xs.len());
                    let lanes = StaleLanes {
                        stale: all,
                        inside: all & !bits,
                    };
                    chunk.relocate_block(h, b, lanes, &points, partition, &mut recent);
                }
            },
        );
        coordinates
    }

    /// Takes `partition` as the current partition 1 and returns the cells to try vertices in
    /// first: `new_cells`, or any cell.
    fn adopt(&mut self, partition: &Partition, new_cells: &[u32]) -> Vec<u32> {
        self.partition = partition.clone();
        self.cell_corners = (0..partition.slot_count() as u32)
            .map(|id| partition.cell(id).unwrap_or([0; 4]))
            .collect();
        match new_cells {
            [] => partition.any_cell().into_iter().collect(),
            cells => cells.to_vec(),
        }
    }

    /// Recomputes the cell part of the vertices for which `stale(cell)` holds (given their
    /// current cell, or [`NO_CELL`]) after partition 1 changed to `partition` by adding the cells
    /// `new_cells`, which stale vertices are tried in first. The hull part is kept. Returns the
    /// vertices whose coordinates changed (the stale ones inside the hull), ascending.
    pub fn relocate(
        &mut self,
        partition: &Partition,
        new_cells: &[u32],
        stale: impl Fn(u32) -> bool + Sync,
    ) -> Vec<u32> {
        self.relocate_listing(partition, new_cells, stale, true)
    }

    /// [`Coordinates::relocate`] of every vertex, for a partition built anew.
    pub fn relocate_all(&mut self, partition: &Partition) {
        self.relocate_listing(partition, &[], |_| true, false);
    }

    fn relocate_listing(
        &mut self,
        partition: &Partition,
        new_cells: &[u32],
        stale: impl Fn(u32) -> bool + Sync,
        list_changed: bool,
    ) -> Vec<u32> {
        let seeds = self.adopt(partition, new_cells);
        let h = self.hull.columns().len();
        let vertices = Arc::clone(&self.vertices);
        let changed: Vec<Vec<u32>> = self
            .chunks_mut()
            .into_par_iter()
            .zip(vertices.par_chunks(CHUNK))
            .enumerate()
            .map(|(c, (mut chunk, xs))| {
                let mut changed = Vec::new();
                let list = list_changed.then_some((c * CHUNK, &mut changed));
                chunk.relocate(h, xs, partition, &seeds, &stale, list);
                changed
            })
            .collect();
        changed.concat()
    }

    /// The state split into [`CHUNK`]s of vertices.
    fn chunks_mut(&mut self) -> Vec<ChunkMut<'_>> {
        let rows = CHUNK / BLOCK * (self.hull.columns().len() + 4);
        self.cells
            .chunks_mut(CHUNK)
            .zip(self.outside.chunks_mut(CHUNK))
            .zip(self.render_weights.chunks_mut(rows))
            .map(|((cells, outside), render_weights)| ChunkMut {
                cells,
                outside,
                render_weights,
            })
            .collect()
    }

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

    pub fn is_outside(&self, vertex: usize) -> bool {
        self.outside[vertex]
    }

    /// Partition-1 cell of each vertex ([`NO_CELL`] where the hull alone gives the coordinates).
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
    pub fn column(&self, point: usize) -> Vec<f64> {
        let mut column = Vec::new();
        self.column_f32_into(point, &mut column);
        column.into_par_iter().map(f64::from).collect()
    }

    /// [`Self::column`] as eq. 2 sums it, in `f32`, into `column` (replacing its contents, reusing
    /// its memory).
    pub fn column_f32_into(&self, point: usize, column: &mut Vec<f32>) {
        let h = self.hull.columns().len();
        let hull_row = self
            .hull
            .columns()
            .iter()
            .position(|&c| c as usize == point);
        column.resize(self.vertex_count(), 0.0);
        column
            .par_chunks_mut(BLOCK)
            .zip(self.render_weights.par_chunks(h + 4))
            .zip(self.cells.par_chunks(BLOCK))
            .with_min_len(64)
            .for_each(|((column, rows), cells)| {
                match hull_row {
                    Some(k) => column.copy_from_slice(&rows[k][..column.len()]),
                    None => column.fill(0.0),
                }
                // Once per distinct cell of the block (two or three), as eq. 2 does: which of
                // its corners is `point`, if any, then that row for the lanes in the cell.
                let mut pending = used_lanes(cells.len());
                while pending != 0 {
                    let cell = cells[pending.trailing_zeros() as usize];
                    let corner = self
                        .corners_of(cell)
                        .iter()
                        .position(|&c| c as usize == point);
                    for (l, w) in column.iter_mut().enumerate() {
                        if cells[l] == cell {
                            pending &= !(1 << l);
                            if let Some(corner) = corner {
                                *w += rows[h + corner][l];
                            }
                        }
                    }
                }
            });
    }

    /// Eq. 2: `p' = Σ q'_i α_i(p)` for every vertex, in parallel. Checks both lengths before
    /// writing anything, so a refused call leaves `out` as it was.
    pub fn deform_into<P: FromDVec3>(
        &self,
        deformed_points: &[DVec3],
        out: &mut [P],
    ) -> Result<(), ContractError> {
        ContractError::check_length(
            "deformed control points (one per control point)",
            self.point_count,
            deformed_points.len(),
        )?;
        ContractError::check_length(
            "deformed positions (one per mesh vertex)",
            self.vertex_count(),
            out.len(),
        )?;
        P::deform(self, deformed_points, out);
        Ok(())
    }

    /// Heap bytes held by the coordinates (not counting the shared rest positions).
    pub fn memory_bytes(&self) -> usize {
        self.cells.capacity() * 4
            + self.cell_corners.capacity() * 16
            + self.outside.capacity()
            + self.render_weights.capacity() * 4 * BLOCK
    }
}

/// One vertex's `f64` weights: the hull's mean value coordinates (lane `lane` of `hull_rows`) and
/// the barycentric weights in its cell (0 without one), both before eq. 6 halves them.
struct ExactTerms<'a> {
    coordinates: &'a Coordinates,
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

/// Up to [`BLOCK`] points as rows of x, y and z, padded with copies of the first.
pub(crate) fn block_points(xs: &[DVec3]) -> BlockPoints {
    let xs = &xs[..xs.len().min(BLOCK)];
    let mut rows = match xs.first() {
        Some(first) if xs.len() < BLOCK => [first.x, first.y, first.z].map(BlockRow::splat),
        _ => [BlockRow::splat(0.0); 3],
    };
    for (l, p) in xs.iter().enumerate() {
        (rows[0][l], rows[1][l], rows[2][l]) = (p.x, p.y, p.z);
    }
    rows
}

/// Recently used cells remembered for the next blocks (at least; all new cells of an edit are).
const RECENT_CELLS: usize = 4;

/// Of those, how many a block is tried in (all lanes at once) before its other vertices walk: a
/// try costs about as much as walking a few vertices one cell.
const BLOCK_TRIES: usize = 2;

impl ChunkMut<'_> {
    /// The cell part of the chunk's vertices (`xs`) for which `stale(cell)` holds; with
    /// `changed`, `(index of the chunk's first vertex, list)`, each one inside the hull is listed.
    /// Each block of vertices is tried, all lanes at once, in the recently used cells, starting
    /// with `seeds` (file order is spatially coherent, and vertices of a split cell are in the new
    /// cells); a vertex in none of them walks from the most recent one.
    fn relocate(
        &mut self,
        h: usize,
        xs: &[DVec3],
        partition: &Partition,
        seeds: &[u32],
        stale: impl Fn(u32) -> bool,
        mut changed: Option<(usize, &mut Vec<u32>)>,
    ) {
        let mut recent = RecentCells::new(seeds);
        for (b, block) in xs.chunks(BLOCK).enumerate() {
            let first = b * BLOCK;
            let mut block_lanes = StaleLanes {
                stale: 0,
                inside: 0,
            };
            for l in 0..block.len() {
                if stale(self.cells[first + l]) {
                    block_lanes.stale |= 1 << l;
                    if !self.outside[first + l] {
                        block_lanes.inside |= 1 << l;
                    }
                }
            }
            if block_lanes.stale == 0 {
                continue;
            }
            let points = block_points(block);
            self.relocate_block(h, b, block_lanes, &points, partition, &mut recent);
            if let Some((start, list)) = &mut changed {
                list.extend(lanes(block_lanes.inside).map(|l| (*start + first + l) as u32));
            }
        }
    }

    /// The cell part of the `lanes` of block `b`, whose vertices are `points`.
    fn relocate_block(
        &mut self,
        h: usize,
        b: usize,
        lanes: StaleLanes,
        points: &BlockPoints,
        partition: &Partition,
        recent: &mut RecentCells,
    ) {
        let mut found = BlockLocation {
            cells: [NO_CELL; BLOCK],
            weights: [BlockRow::splat(0.0); 4],
        };
        if !recent.cells.is_empty() && lanes.inside != 0 {
            locate_block(partition, points, lanes.inside, recent, &mut found);
        }
        let first = b * BLOCK;
        let count = BLOCK.min(self.cells.len() - first);
        let cells = &mut self.cells[first..first + count];
        let rows = &mut self.render_weights[b * (h + 4)..][..h + 4];
        store_block(lanes.stale, &found, cells, rows);
    }
}

/// The lanes of a block whose cell part is recomputed, and those of them inside the hull.
#[derive(Clone, Copy, Debug)]
struct StaleLanes {
    stale: u32,
    inside: u32,
}

/// Recently used cells, most recent first, which the next blocks of a chunk are tried in.
struct RecentCells {
    cells: Vec<u32>,
    /// At least [`RECENT_CELLS`]; all new cells of an edit (its seeds) fit.
    capacity: usize,
}

impl RecentCells {
    fn new(seeds: &[u32]) -> Self {
        Self {
            cells: seeds.to_vec(),
            capacity: seeds.len().max(RECENT_CELLS),
        }
    }
}

/// The cells found for one block and the barycentric weights in them, lane by lane
/// ([`NO_CELL`] and 0 where none was looked for).
struct BlockLocation {
    cells: [u32; BLOCK],
    weights: [BlockRow<f64>; 4],
}

/// Lanes that must still be pending after a walk for the cell it found to be tried on them all
/// at once. A try computes all lanes of the block, so one lane is left to walk; 2 and 3 measured
/// alike on bunny-sub2.
const LANES_FOR_A_TRY: u32 = 2;

/// The cell and weights of each lane of `block` in `lanes` into `found`: first tried in each of
/// the `recent` cells (bit for bit the weights [`Partition::locate`] gives a point strictly
/// inside), the rest by walks. After each walk, the cell it found is tried on the lanes still
/// pending: a block whose vertices lie in several cells (subdivision meshes list theirs out of
/// spatial order) then walks about once per cell instead of once per vertex. Cells that took a
/// lane move to the front of `recent`, which keeps at most its capacity of them.
fn locate_block(
    partition: &Partition,
    points: &BlockPoints,
    lanes_to_find: u32,
    recent: &mut RecentCells,
    found: &mut BlockLocation,
) {
    let RecentCells {
        cells: recent,
        capacity,
    } = recent;
    let mut pending = lanes_to_find;
    let mut tried = 0;
    while pending != 0 && tried < recent.len().min(BLOCK_TRIES) {
        if take_lanes_inside(partition, recent[tried], points, &mut pending, found) {
            recent[..=tried].rotate_right(1);
        }
        tried += 1;
    }
    while pending != 0 {
        let l = pending.trailing_zeros() as usize;
        pending &= !(1 << l);
        let x = DVec3::new(points[0][l], points[1][l], points[2][l]);
        let location = partition.locate(x, recent[0]);
        found.cells[l] = location.cell;
        for (to, w) in found.weights.iter_mut().zip(location.weights) {
            to[l] = w;
        }
        match recent.iter().position(|&c| c == location.cell) {
            Some(at) => recent[..=at].rotate_right(1),
            None => {
                recent.insert(0, location.cell);
                recent.truncate(*capacity);
            }
        }
        if pending.count_ones() >= LANES_FOR_A_TRY {
            take_lanes_inside(partition, location.cell, points, &mut pending, found);
        }
    }
}

/// Tries `cell` on all lanes of `pending` at once and moves those inside it into `found`;
/// returns whether there were any. The lanes are tested on whole registers, and a block that
/// lies wholly in the cell, the usual case, takes its weights in one copy.
#[multiversion(targets("x86_64+avx512f+avx512vl+avx2+fma", "x86_64+avx2+fma"))]
fn take_lanes_inside(
    partition: &Partition,
    cell: u32,
    points: &BlockPoints,
    pending: &mut u32,
    found: &mut BlockLocation,
) -> bool {
    let w = partition.barycentric_block(cell, points);
    let mut inside = [false; BLOCK];
    for (l, inside) in inside.iter_mut().enumerate() {
        *inside = w.iter().all(|row| row[l] >= 0.0);
    }
    let inside = inside
        .iter()
        .enumerate()
        .fold(0, |bits, (l, &inside)| bits | u32::from(inside) << l);
    let taken = inside & *pending;
    if taken == u32::MAX {
        found.cells = [cell; BLOCK];
        found.weights = w;
    } else {
        for l in lanes(taken) {
            found.cells[l] = cell;
            for (to, from) in found.weights.iter_mut().zip(&w) {
                to[l] = from[l];
            }
        }
    }
    *pending &= !taken;
    taken != 0
}

/// Stores `found` into the lanes `stale` of a block: its `cells` and its rows (hull rows, then
/// the four cell rows). Where a vertex gains or loses its cell, its hull weights are scaled by ½
/// or 2 (exact in `f32`); whole rows at once, the other lanes multiplied by 1.
#[multiversion(targets("x86_64+avx512f+avx512vl+avx2+fma", "x86_64+avx2+fma"))]
fn store_block(stale: u32, found: &BlockLocation, cells: &mut [u32], rows: &mut [BlockRow<f32>]) {
    let (hull_rows, cell_rows) = rows.split_at_mut(rows.len() - 4);
    let is_stale = |l: usize| stale >> l & 1 == 1;
    // The whole block, as when the coordinates are computed: every lane replaced.
    let whole = stale == u32::MAX;
    let factor_for = |old: u32, new: u32| match (old == NO_CELL, new == NO_CELL) {
        (true, false) => 0.5,
        (false, true) => 2.0,
        _ => 1.0,
    };
    let mut factor = [1.0f32; BLOCK];
    let lanes = cells.iter_mut().zip(&mut factor).zip(&found.cells);
    for (l, ((cell, factor), &found)) in lanes.enumerate() {
        // `whole ||` changes no result (every lane is stale then), but it lets the compiler
        // compile a separate, vectorised loop for whole blocks; without it this loop stays
        // scalar (seen in the disassembly).
        let new = if whole || is_stale(l) { found } else { *cell };
        *factor = factor_for(*cell, new);
        *cell = new;
    }
    // Four lanes per register, explicitly, whole blocks too: plain loops over the lanes of each
    // row became gathers and scatters across the rows (seen in the AVX-512 disassembly even for
    // whole blocks), or masked stores, which cost several times more (measured).
    let quads = |bits: u32| (0..BLOCK / 4).map(move |q| bits >> (4 * q));
    for (row, weights) in cell_rows.iter_mut().zip(&found.weights) {
        let lanes = row.chunks_exact_mut(4).zip(weights.chunks_exact(4));
        for ((row, weights), bits) in lanes.zip(quads(stale)) {
            let stale = BVec4A::new(bits & 1 != 0, bits & 2 != 0, bits & 4 != 0, bits & 8 != 0);
            let new = DVec4::from_slice(weights).as_vec4() * 0.5;
            Vec4::select(stale, new, Vec4::from_slice(row)).write_to_slice(row);
        }
    }
    if factor.iter().any(|&f| f != 1.0) {
        for row in hull_rows {
            for (w, f) in row.chunks_exact_mut(4).zip(factor.chunks_exact(4)) {
                (Vec4::from_slice(w) * Vec4::from_slice(f)).write_to_slice(w);
            }
        }
    }
}

/// Eq. 2 for one block in `f32`: `Σ w q'` over the hull rows, then over the four cell rows.
/// Products and sums stay unfused and in one order on every path and CPU, so a frame is bit for
/// bit the same everywhere (golden images compare them).
#[multiversion(targets("x86_64+avx512f+avx512vl+avx2+fma", "x86_64+avx2+fma"))]
fn deform_block(
    rows: &[BlockRow<f32>],
    cells: &[u32],
    cell_points: &[[Vec3; 4]],
    hull_points: &[Vec3],
    out: &mut [Vec3],
) {
    let (hull_rows, cell_rows) = rows.split_at(hull_points.len());
    let mut sum = [[0.0f32; BLOCK]; 3];
    add_rows(hull_rows, hull_points, &mut sum);
    // One pass over the four cell rows per cell in the block (mesh vertices in file order are
    // spatially coherent: two or three cells per block), its lanes selected by a 0/1 factor.
    let mut lane_cells = [cells[0]; BLOCK];
    lane_cells[..cells.len()].copy_from_slice(cells);
    let mut pending = u32::MAX;
    while pending != 0 {
        let cell = lane_cells[pending.trailing_zeros() as usize];
        let mut in_cell = [0.0f32; BLOCK];
        for (l, (factor, &lane_cell)) in in_cell.iter_mut().zip(&lane_cells).enumerate() {
            if lane_cell == cell {
                *factor = 1.0;
                pending &= !(1 << l);
            }
        }
        let corners = cell_points.get(cell as usize).unwrap_or(&[Vec3::ZERO; 4]);
        for (row, q) in cell_rows.iter().zip(corners) {
            for l in 0..BLOCK {
                let w = row[l] * in_cell[l];
                sum[0][l] += w * q.x;
                sum[1][l] += w * q.y;
                sum[2][l] += w * q.z;
            }
        }
    }
    store_sum(&sum, out);
}

/// Eq. 2 for one block of dense rows in `f32` (one row per point, the smooth mode's storage):
/// the hull rows' sum of [`deform_block`] over every point, in the same unfused order.
#[multiversion(targets("x86_64+avx512f+avx512vl+avx2+fma", "x86_64+avx2+fma"))]
pub(crate) fn deform_dense_block(rows: &[BlockRow<f32>], points: &[Vec3], out: &mut [Vec3]) {
    let mut sum = [[0.0f32; BLOCK]; 3];
    add_rows(rows, points, &mut sum);
    store_sum(&sum, out);
}

/// `sum += Σ row q` lane by lane, inlined into each target's copy of its caller.
#[inline(always)]
fn add_rows(rows: &[BlockRow<f32>], points: &[Vec3], sum: &mut [[f32; BLOCK]; 3]) {
    for (row, q) in rows.iter().zip(points) {
        for l in 0..BLOCK {
            sum[0][l] += row[l] * q.x;
            sum[1][l] += row[l] * q.y;
            sum[2][l] += row[l] * q.z;
        }
    }
}

#[inline(always)]
fn store_sum(sum: &[[f32; BLOCK]; 3], out: &mut [Vec3]) {
    for (l, o) in out.iter_mut().enumerate() {
        *o = Vec3::new(sum[0][l], sum[1][l], sum[2][l]);
    }
}

/// Stored weights that eq. 2 sums, in `f64` (recomputed) or in `f32` (as stored, every frame):
/// the paper's [`Coordinates`] and the smooth mode's [`crate::smooth::SmoothMesh`].
pub trait StoredWeights {
    /// Eq. 2 in `f64`, rounded to `P` at the end.
    fn deform_exactly<P: FromDVec3>(&self, deformed_points: &[DVec3], out: &mut [P]);
    /// Eq. 2 in `f32` from the stored weights.
    fn deform_f32(&self, deformed_points: &[DVec3], out: &mut [Vec3]);
}

impl StoredWeights for Coordinates {
    /// Eq. 2 in `f64`, rounded to `P` at the end.
    fn deform_exactly<P: FromDVec3>(&self, deformed_points: &[DVec3], out: &mut [P]) {
        self.exact_rows(out, 1, |terms, out| {
            let mut p = DVec3::ZERO;
            terms.for_each(|point, w| p += deformed_points[point] * w);
            out[0] = P::from_dvec3(p);
        });
    }

    /// Eq. 2 in `f32` from [`Coordinates::render_weights`].
    fn deform_f32(&self, deformed_points: &[DVec3], out: &mut [Vec3]) {
        let h = self.hull.columns().len();
        let hull_points: Vec<Vec3> = self
            .hull
            .columns()
            .iter()
            .map(|&c| deformed_points[c as usize].as_vec3())
            .collect();
        // The deformed corners of every cell slot, gathered once per frame rather than per vertex.
        let cell_points: Vec<[Vec3; 4]> = self
            .cell_corners
            .iter()
            .map(|corners| corners.map(|c| deformed_points[c as usize].as_vec3()))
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
                    deform_block(rows, cells, &cell_points, &hull_points, out);
                }
            });
    }
}

/// Output precision of a deformation: `f64` for files and analysis, `f32` for the GPU.
pub trait FromDVec3: Send + Sized {
    fn from_dvec3(p: DVec3) -> Self;

    /// Eq. 2 into `out` (computed in `f64` unless the type has a faster path).
    fn deform<W: StoredWeights>(coordinates: &W, deformed_points: &[DVec3], out: &mut [Self]) {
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
    fn deform<W: StoredWeights>(coordinates: &W, deformed_points: &[DVec3], out: &mut [Self]) {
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
        coordinates.deform_into(targets, &mut exact).unwrap();
        coordinates.deform_into(targets, &mut fast).unwrap();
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
            let mut coordinates = Coordinates::compute(vertices.into(), &points, &mvc, &partition);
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
