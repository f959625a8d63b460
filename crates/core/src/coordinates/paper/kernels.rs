//! The `f32` loops over the weights eq. 2 draws with, run every frame or on every edit:
//! eq. 2 itself, a coordinate's column (heatmaps, drags), and storing located cells.

use super::locate::BlockLocation;
use super::{CHUNK, NO_CELL, PaperMeshCoordinates};
use crate::block::{BLOCK, BlockRow, used_lanes};
use glam::{BVec4A, DVec3, DVec4, Vec3, Vec4};
use multiversion::multiversion;
use rayon::prelude::*;

impl PaperMeshCoordinates {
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

    /// Eq. 2 in `f32` from [`PaperMeshCoordinates::render_weights`].
    pub(super) fn deform_f32(&self, deformed_points: &[DVec3], out: &mut [Vec3]) {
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

/// Stores `found` into the lanes `stale` of a block: its `cells` and its rows (hull rows, then
/// the four cell rows). Where a vertex gains or loses its cell, its hull weights are scaled by ½
/// or 2 (exact in `f32`); whole rows at once, the other lanes multiplied by 1.
///
/// Safe code that LLVM vectorises; `multiversion` compiles it per target and picks one at the
/// first call (why not the tokens of `lanes`: see `lanes/mod.rs`).
#[multiversion(targets("x86_64+avx512f+avx512vl+avx2+fma", "x86_64+avx2+fma"))]
pub(super) fn store_block(
    stale: u32,
    found: &BlockLocation,
    cells: &mut [u32],
    rows: &mut [BlockRow<f32>],
) {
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
        // scalar (seen in the disassembly; `cell_location` in benches/kernels.rs times it).
        let new = if whole || is_stale(l) { found } else { *cell };
        *factor = factor_for(*cell, new);
        *cell = new;
    }
    // Four lanes per register, explicitly, whole blocks too: plain loops over the lanes of each
    // row became gathers and scatters across the rows (seen in the AVX-512 disassembly even for
    // whole blocks), or masked stores, which cost several times more (measured:
    // `cell_location` in benches/kernels.rs).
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
///
/// Safe code that LLVM vectorises; `multiversion` compiles it per target and picks one at the
/// first call (why not the tokens of `lanes`: see `lanes/mod.rs`).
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
///
/// Safe code that LLVM vectorises; `multiversion` compiles it per target and picks one at the
/// first call (why not the tokens of `lanes`: see `lanes/mod.rs`).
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
