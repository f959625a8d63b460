//! The smooth mode's coordinates: eq. 6 with the partition-1 term replaced by local maximum
//! entropy over all control points.
//!
//! `α(p) = ½ mvc_hull(p) + ½ lme(p̂) + ½ (mvc_hull(p) − mvc_hull(p̂))`, `p̂` the point of the hull
//! nearest to `p`. Inside the hull `p̂ = p` and this is `½ mvc_hull + ½ lme`, C∞ there. Outside,
//! the last term keeps unity and linear precision (`Σ α q = ½ p + ½ p̂ + ½ (p − p̂) = p`), and
//! since `p̂ → p` as `p` reaches the hull, `α` is continuous across it, also on faces of
//! four or more coplanar points (a box's sides), where `lme` (the face's own coordinates) and
//! `mvc_hull` (the triangles' barycentric ones) differ. Outside, weights can be negative, as in
//! the paper's mode.

use crate::block::block_points;
use crate::block::{BLOCK, BlockPoints, BlockRow, lanes, used_lanes};
use crate::hull::ConvexHull;
use crate::morton::{MORTON_BITS_PER_AXIS, morton_code};
use crate::mvc::{HullMvc, MvcScratch};
use crate::mvc_batch::BatchScratch;
use crate::smooth::error::SmoothError;
use crate::smooth::handles::SmoothHandles;
use crate::smooth::lme::{LmeScratch, LocalMaxEntropy};
use crate::smooth::lme_batch::{Kernel, LmeBatchScratch};
use glam::DVec3;
use rayon::prelude::*;

/// Points per parallel work item, a multiple of [`BLOCK`] (as for the paper's coordinates):
/// each item's solves start afresh, so the results do not depend on which thread took it.
pub(crate) const CHUNK: usize = 2048;

/// A weight as stored: `f64` for files and analysis, `f32` for eq. 2. The types differ only in
/// the hull's block kernel (the `f32` one is within 2.5e-7 of the `f64` weights) and in the
/// scratch rows it writes; the rest is computed in `f64`.
pub(crate) trait Weight: Copy + Default + Send + Sync {
    fn from_f64(value: f64) -> Self;
    fn to_f64(self) -> f64;
    /// The hull's mean value coordinates of a block, in this type.
    fn hull_block(
        hull: &HullMvc,
        xs: &BlockPoints,
        count: usize,
        scratch: &mut BatchScratch,
        rows: &mut [BlockRow<Self>],
    ) -> u32;
    /// The rows of `scratch` that [`Weight::hull_block`] writes.
    fn hull_rows(scratch: &mut SmoothScratch) -> &mut Vec<BlockRow<Self>>;
}

impl Weight for f64 {
    fn from_f64(value: f64) -> Self {
        value
    }
    fn to_f64(self) -> f64 {
        self
    }
    fn hull_block(
        hull: &HullMvc,
        xs: &BlockPoints,
        count: usize,
        scratch: &mut BatchScratch,
        rows: &mut [BlockRow<Self>],
    ) -> u32 {
        hull.weights_block(xs, count, scratch, rows)
    }
    fn hull_rows(scratch: &mut SmoothScratch) -> &mut Vec<BlockRow<Self>> {
        &mut scratch.hull_rows
    }
}

impl Weight for f32 {
    fn from_f64(value: f64) -> Self {
        value as f32
    }
    fn to_f64(self) -> f64 {
        f64::from(self)
    }
    fn hull_block(
        hull: &HullMvc,
        xs: &BlockPoints,
        count: usize,
        scratch: &mut BatchScratch,
        rows: &mut [BlockRow<Self>],
    ) -> u32 {
        hull.weights_block_f32(xs, count, scratch, rows)
    }
    fn hull_rows(scratch: &mut SmoothScratch) -> &mut Vec<BlockRow<Self>> {
        &mut scratch.hull_rows_single
    }
}

/// Per-thread buffers of [`SmoothPointCoordinates`].
#[derive(Clone, Debug, Default)]
pub struct SmoothScratch {
    /// A chunk's points in the order they are solved, as Morton keys (code, index), and a
    /// buffer to sort them in.
    order: Vec<u64>,
    sorted: Vec<u64>,
    lme: LmeScratch,
    mvc: MvcScratch,
    hull: Vec<f64>,
    hull_nearest: Vec<f64>,
    alpha: Vec<f64>,
    mvc_batch: BatchScratch,
    lme_batch: LmeBatchScratch,
    hull_rows: Vec<BlockRow<f64>>,
    hull_rows_single: Vec<BlockRow<f32>>,
    lme_rows: Vec<BlockRow<f64>>,
}

impl SmoothScratch {
    /// Starts the next block's solves afresh (see [`LmeBatchScratch::restart`]).
    pub fn restart(&mut self) {
        self.lme_batch.restart();
    }
}

/// The control points prepared for evaluating their smooth coordinates at many points.
#[derive(Clone, Debug)]
pub struct SmoothPointCoordinates {
    hull: HullMvc,
    lme: LocalMaxEntropy,
}

impl SmoothPointCoordinates {
    /// The coordinates for `points` (whose hull is `hull`) at locality `locality` (γ).
    pub fn new(points: &[DVec3], hull: &ConvexHull, locality: f64) -> Result<Self, SmoothError> {
        Ok(Self {
            hull: HullMvc::new(hull, points),
            lme: LocalMaxEntropy::new(points, hull, locality)?,
        })
    }

    pub fn point_count(&self) -> usize {
        self.lme.node_count()
    }

    #[cfg(test)]
    pub fn lme(&self) -> &LocalMaxEntropy {
        &self.lme
    }

    #[cfg(test)]
    pub fn hull_mvc(&self) -> &HullMvc {
        &self.hull
    }

    /// `α(x)`, one weight per control point, into `alpha`.
    pub fn weights(&self, x: DVec3, scratch: &mut SmoothScratch, alpha: &mut [f64]) {
        let nearest = self.lme.nearest_point(x);
        self.lme.weights_in_hull(nearest, &mut scratch.lme, alpha);
        for w in alpha.iter_mut() {
            *w *= 0.5;
        }
        let columns = self.hull.columns();
        scratch.hull.resize(columns.len(), 0.0);
        self.hull.weights(x, &mut scratch.mvc, &mut scratch.hull);
        if nearest == x {
            for (&c, &w) in columns.iter().zip(&scratch.hull) {
                alpha[c as usize] += 0.5 * w;
            }
        } else {
            scratch.hull_nearest.resize(columns.len(), 0.0);
            self.hull
                .weights(nearest, &mut scratch.mvc, &mut scratch.hull_nearest);
            let terms = scratch.hull.iter().zip(&scratch.hull_nearest);
            for (&c, (&w, &at_nearest)) in columns.iter().zip(terms) {
                alpha[c as usize] += w - 0.5 * at_nearest;
            }
        }
    }

    /// `α` of the first `count` points of `xs` into `rows` (one row of [`BLOCK`] per control
    /// point, in `f64` or `f32`), the `lme` half on `kernel` where it certifies it (none: the
    /// scalar path throughout); returns a bit per point outside the hull.
    pub(crate) fn weights_block_using<T: Weight>(
        &self,
        kernel: Option<Kernel>,
        xs: &BlockPoints,
        count: usize,
        scratch: &mut SmoothScratch,
        rows: &mut [BlockRow<T>],
    ) -> u32 {
        let mut hull_rows = std::mem::take(T::hull_rows(scratch));
        hull_rows.resize(self.hull.columns().len(), BlockRow::splat(T::default()));
        let outside = T::hull_block(
            &self.hull,
            xs,
            count,
            &mut scratch.mvc_batch,
            &mut hull_rows,
        );
        self.combine(kernel, xs, count, outside, &hull_rows, scratch, rows);
        *T::hull_rows(scratch) = hull_rows;
        outside
    }

    /// `½ hull + ½ lme` into `rows` from the hull's rows, with the kernel's `lme` where it
    /// certifies it and the scalar path elsewhere (outside the hull, next to it, and the lanes
    /// the kernel leaves).
    #[allow(clippy::too_many_arguments)]
    fn combine<T: Weight>(
        &self,
        kernel: Option<Kernel>,
        xs: &BlockPoints,
        count: usize,
        outside: u32,
        hull_rows: &[BlockRow<T>],
        scratch: &mut SmoothScratch,
        rows: &mut [BlockRow<T>],
    ) {
        let used = used_lanes(count);
        let mut lme_rows = std::mem::take(&mut scratch.lme_rows);
        lme_rows.resize(self.point_count(), BlockRow::splat(0.0));
        let left = self.lme.kernel_lanes(
            kernel,
            xs,
            used & !outside,
            &mut scratch.lme_batch,
            &mut lme_rows,
        );
        for (row, lme) in rows.iter_mut().zip(&lme_rows) {
            for (w, &lme) in row.iter_mut().zip(lme.iter()) {
                *w = T::from_f64(0.5 * lme);
            }
        }
        for (&c, hull) in self.hull.columns().iter().zip(hull_rows) {
            let (row, lme) = (&mut rows[c as usize], &lme_rows[c as usize]);
            for ((w, &lme), &hull) in row.iter_mut().zip(lme.iter()).zip(hull.iter()) {
                *w = T::from_f64(0.5 * lme + 0.5 * hull.to_f64());
            }
        }
        scratch.lme_rows = lme_rows;
        let mut alpha = std::mem::take(&mut scratch.alpha);
        alpha.resize(self.point_count(), 0.0);
        for l in lanes((left | outside) & used) {
            let x = DVec3::new(xs[0][l], xs[1][l], xs[2][l]);
            self.weights(x, scratch, &mut alpha);
            for (row, &w) in rows.iter_mut().zip(&alpha) {
                row[l] = T::from_f64(w);
            }
        }
        scratch.alpha = alpha;
    }

    /// `α` of every point of `xs`, as a dense row-major matrix (a row of one weight per control
    /// point per point), in parallel.
    pub fn weights_of(&self, xs: &[DVec3]) -> Vec<f64> {
        let m = self.point_count();
        let mut dense = vec![0.0; xs.len() * m];
        self.fill_rows(xs, &mut dense, m, |rows, lane, out| {
            for (w, row) in out.iter_mut().zip(rows) {
                *w = row[lane];
            }
        });
        dense
    }

    /// `fill(rows, lane, outputs)` for every point of `xs`, `per_point` outputs each, in
    /// parallel: `rows[i][lane]` is the point's `α_i` in `f64`.
    pub(crate) fn fill_rows<T: Send>(
        &self,
        xs: &[DVec3],
        out: &mut [T],
        per_point: usize,
        fill: impl Fn(&[BlockRow<f64>], usize, &mut [T]) + Sync,
    ) {
        let m = self.point_count();
        out.par_chunks_mut(CHUNK * per_point)
            .zip(xs.par_chunks(CHUNK))
            .for_each_init(
                || (SmoothScratch::default(), Vec::new(), Vec::new()),
                |(scratch, blocks, outside), (out, xs)| {
                    blocks.resize(xs.len().div_ceil(BLOCK) * m, BlockRow::splat(0.0));
                    outside.resize(xs.len(), false);
                    self.chunk_weights(xs, scratch, blocks, outside);
                    for (v, out) in out.chunks_mut(per_point).enumerate() {
                        fill(&blocks[v / BLOCK * m..][..m], v % BLOCK, out);
                    }
                },
            );
    }

    /// `α` of the points `xs` (at most [`CHUNK`]) into `rows` (per block of [`BLOCK`] points,
    /// one row per control point) and `outside` (a flag per point). The points are solved in
    /// the order of their Morton codes, so that each block is a compact patch and each solve
    /// starts from a nearby one's (see the kernel): in file order a mesh's consecutive vertices
    /// are often far apart (on bunny-sub2 in the bench's order a tenth of them more than 1% of
    /// the diagonal), and in Morton order the kernel took a fifth fewer Newton steps.
    pub(crate) fn chunk_weights<T: Weight>(
        &self,
        xs: &[DVec3],
        scratch: &mut SmoothScratch,
        rows: &mut [BlockRow<T>],
        outside: &mut [bool],
    ) {
        let m = self.point_count();
        let (lo, diagonal) = (self.lme.lowest_corner(), self.lme.diagonal());
        let cells_per_unit = DVec3::splat(f64::from(1u32 << MORTON_BITS_PER_AXIS) / diagonal);
        let mut order = std::mem::take(&mut scratch.order);
        order.clear();
        order.extend(
            xs.iter()
                .enumerate()
                .map(|(i, &x)| u64::from(morton_code(x, lo, cells_per_unit)) << 32 | i as u64),
        );
        radix_sort_codes(&mut order, &mut scratch.sorted);
        let mut solved = vec![BlockRow::splat(T::default()); m];
        let mut points = [DVec3::ZERO; BLOCK];
        let kernel = scratch.lme_batch.kernel();
        scratch.restart();
        for block in order.chunks(BLOCK) {
            for (p, &key) in points.iter_mut().zip(block) {
                *p = xs[key as u32 as usize];
            }
            let xs_block = block_points(&points[..block.len()]);
            let out =
                self.weights_block_using(kernel, &xs_block, block.len(), scratch, &mut solved);
            for (lane, &key) in block.iter().enumerate() {
                let v = key as u32 as usize;
                let (to, at) = (&mut rows[v / BLOCK * m..][..m], v % BLOCK);
                for (to, from) in to.iter_mut().zip(&solved) {
                    to[at] = from[lane];
                }
                outside[v] = out >> lane & 1 == 1;
            }
        }
        scratch.order = order;
    }

    /// The interpolating handles of the interior points `interior` (control-point indices),
    /// from their coordinates at their rest positions.
    pub fn interpolating_handles(&self, interior: &[u32]) -> Result<SmoothHandles, SmoothError> {
        let m = self.point_count();
        let mut scratch = SmoothScratch::default();
        let mut at_interior = vec![0.0; interior.len() * m];
        for (row, &k) in at_interior.chunks_mut(m).zip(interior) {
            self.weights(self.lme.nodes[k as usize], &mut scratch, row);
        }
        SmoothHandles::solve(interior, &at_interior, m)
    }
}

/// Sorts `keys` by the top 21 bits of their high halves, a Morton code of
/// [`MORTON_BITS_PER_AXIS`] bits per axis (of which the top 7 per axis order a chunk's points
/// well enough), in three passes of a least-significant-digit radix sort through `buffer`
/// (stable: equal codes keep their points' order).
fn radix_sort_codes(keys: &mut Vec<u64>, buffer: &mut Vec<u64>) {
    const DIGIT: u32 = 7;
    const IGNORED: u32 = 3 * (MORTON_BITS_PER_AXIS - DIGIT);
    buffer.clear();
    buffer.resize(keys.len(), 0);
    for pass in 0..3 {
        let shift = 32 + IGNORED + pass * DIGIT;
        let digit = |key: u64| (key >> shift) as usize & ((1 << DIGIT) - 1);
        let mut starts = [0usize; 1 << DIGIT];
        for &key in keys.iter() {
            starts[digit(key)] += 1;
        }
        let mut total = 0;
        for start in starts.iter_mut() {
            (*start, total) = (total, total + *start);
        }
        for &key in keys.iter() {
            let slot = &mut starts[digit(key)];
            buffer[*slot] = key;
            *slot += 1;
        }
        std::mem::swap(keys, buffer);
    }
}
