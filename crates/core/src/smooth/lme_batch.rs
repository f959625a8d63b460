//! [`LocalMaxEntropy::weights`] for a block of [`BLOCK`] points: the SIMD kernel
//! ([`super::kernel`]) this CPU has, and the scalar path for the lanes it leaves.

use crate::block::{BlockPoints, BlockRow, Register};
#[cfg(test)]
use crate::block::{lanes, used_lanes};
#[cfg(target_arch = "x86_64")]
use crate::lanes::InstructionSet;
#[cfg(not(target_arch = "x86_64"))]
use crate::mvc_batch::InstructionSet;
#[cfg(all(test, target_arch = "x86_64"))]
use crate::smooth::kernel::kernels;
#[cfg(target_arch = "x86_64")]
use crate::smooth::kernel::weights_on;
#[cfg(test)]
use crate::smooth::lme::LmeScratch;
use crate::smooth::lme::LocalMaxEntropy;
#[cfg(test)]
use glam::DVec3;

/// Evaluations (Newton steps and line-search trials) after which the kernel leaves a lane to
/// the scalar path: most lanes take 3 to 6, those of large localities up to about 40, and the
/// kernel runs them faster than the scalar path would even while the group's other lanes
/// wait.
pub(crate) const KERNEL_EVALUATIONS: usize = 64;

/// `W |Δλ|` below which the kernel updates the last evaluation's exponentials by a polynomial
/// instead of evaluating them afresh.
pub(crate) const SHORT_STEP: f64 = 0.05;

/// The degree of that polynomial, `exp`'s Taylor polynomial: `SHORT_STEP⁹ / 9!` is below 6e-18.
pub(crate) const SHORT_DEGREE: usize = 8;

/// A bound on the L1 rounding the kernel's updates add to that of its last evaluation afresh
/// ([`crate::smooth::newton`]'s `evaluation_rounding`): each multiplies every exponential by a
/// factor within `(SHORT_DEGREE + 3) u`, there are at most [`KERNEL_EVALUATIONS`], and the
/// normalisation at most doubles a relative error.
#[cfg(test)]
pub const UPDATE_ROUNDING: f64 =
    2.0 * KERNEL_EVALUATIONS as f64 * (SHORT_DEGREE as f64 + 3.0) * (f64::EPSILON / 2.0);

/// The kernel's values per control point for one step, in memory (L1), and the `λ` each lane
/// starts from.
#[derive(Clone, Debug, Default)]
pub(crate) struct RegisterFile {
    /// `β |q_a − p|²`.
    pub squared: Vec<Register<f64>>,
    /// `f_a`, then `exp(f_a − max f)`.
    pub exponentials: Vec<Register<f64>>,
    pub start: Start,
    /// The weights of a block, its lanes in the kernel's order.
    pub permuted: Vec<BlockRow<f64>>,
}

/// Where a group of lanes starts its Newton iterations: from the solutions of another group
/// (0 where there are none), moved to first order.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Start {
    /// `λ` there.
    pub lambda: [BlockRow<f64>; 3],
    /// The points, relative to the nodes' centroid.
    pub point: [BlockRow<f64>; 3],
    /// `dλ/dp` there, a symmetric matrix as `[xx, yy, zz, xy, xz, yz]`.
    pub slope: [BlockRow<f64>; 6],
}

impl Default for Start {
    fn default() -> Self {
        Self {
            lambda: [BlockRow::splat(0.0); 3],
            point: [BlockRow::splat(0.0); 3],
            slope: [BlockRow::splat(0.0); 6],
        }
    }
}

/// A SIMD kernel, named by the instruction set it runs on (whose value proves this CPU has
/// it): it computes the lanes of `wanted` into `rows` (one per control point) and returns the
/// lanes it left to the scalar path.
pub(crate) type Kernel = InstructionSet;

/// Per-thread buffers of [`LocalMaxEntropy::weights_block`], the kernel they run (detected once,
/// when they are made, for every block they serve), and where the next block's solves start
/// (where the last block's ended: see [`LmeBatchScratch::restart`]).
#[derive(Clone, Debug)]
pub struct LmeBatchScratch {
    /// `None`: the scalar path.
    kernel: Option<Kernel>,
    #[cfg(test)]
    pub(crate) scalar: LmeScratch,
    #[cfg(test)]
    row: Vec<f64>,
    registers: RegisterFile,
}

impl Default for LmeBatchScratch {
    fn default() -> Self {
        Self {
            kernel: InstructionSet::detect(),
            #[cfg(test)]
            scalar: LmeScratch::default(),
            #[cfg(test)]
            row: Vec::new(),
            registers: RegisterFile::default(),
        }
    }
}

impl LmeBatchScratch {
    /// The kernel these buffers serve (`None`: the scalar path).
    pub(crate) fn kernel(&self) -> Option<Kernel> {
        self.kernel
    }

    /// Starts the next block's solves from `λ = 0`. The results differ by at most the
    /// certified bound whatever the start; restarting at fixed places (each parallel work
    /// item's first block) keeps them bit for bit the same from run to run.
    pub fn restart(&mut self) {
        self.registers.start = Start::default();
    }
}

/// The kernels this CPU runs, fastest first, with the names of their registers.
#[cfg(target_arch = "x86_64")]
#[cfg(test)]
pub(crate) fn every_kernel() -> impl Iterator<Item = (&'static str, Kernel)> {
    kernels()
}

#[cfg(not(target_arch = "x86_64"))]
pub(crate) fn every_kernel() -> impl Iterator<Item = (&'static str, Kernel)> {
    std::iter::empty()
}

impl LocalMaxEntropy {
    #[cfg(test)]
    pub(crate) fn weights_block_using(
        &self,
        kernel: Option<Kernel>,
        xs: &BlockPoints,
        count: usize,
        scratch: &mut LmeBatchScratch,
        rows: &mut [BlockRow<f64>],
    ) {
        let left = self.kernel_lanes(kernel, xs, used_lanes(count), scratch, rows);
        scratch.row.resize(self.node_count(), 0.0);
        for l in lanes(left) {
            let x = DVec3::new(xs[0][l], xs[1][l], xs[2][l]);
            self.weights(x, &mut scratch.scalar, &mut scratch.row);
            for (row, &w) in rows.iter_mut().zip(&scratch.row) {
                row[l] = w;
            }
        }
    }

    /// The lanes of `wanted` the kernel certifies, into `rows`; returns the others of `wanted`
    /// (all of them without a kernel).
    pub(crate) fn kernel_lanes(
        &self,
        kernel: Option<Kernel>,
        xs: &BlockPoints,
        wanted: u32,
        scratch: &mut LmeBatchScratch,
        rows: &mut [BlockRow<f64>],
    ) -> u32 {
        #[cfg(target_arch = "x86_64")]
        let left = kernel.map_or(wanted, |kernel| {
            weights_on(kernel, self, xs, wanted, &mut scratch.registers, rows)
        });
        #[cfg(not(target_arch = "x86_64"))]
        let left = kernel.map_or(wanted, |kernel| match kernel {});
        left
    }
}
