//! The block layout shared by the SIMD kernels, the partitions and the coordinates: [`BLOCK`]
//! points at a time, each value of them in one aligned row ([`BlockRow`]), so that a register
//! loads one row of lanes.

use glam::DVec3;

/// Points per block: the unit of the blocked weight layouts of [`PaperMeshCoordinates`](crate::coordinates::paper::PaperMeshCoordinates), and the
/// kernel's step on AVX-512 (four registers per value: one left the kernel waiting on its
/// dependency chains; `hull_weights_*` in benches/kernels.rs times it). At most 32, the bits of
/// a lane mask.
pub const BLOCK: usize = 32;

/// One value per point of a block, aligned so that SIMD loads and stores of it never split a
/// cache line (which made the kernel a third slower). The kernels spill their registers into
/// rows of it too ([`Register`]).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(64))]
pub struct BlockRow<T>(pub [T; BLOCK]);

impl<T: Copy> BlockRow<T> {
    pub const fn splat(value: T) -> Self {
        Self([value; BLOCK])
    }
}

impl<T> std::ops::Deref for BlockRow<T> {
    type Target = [T; BLOCK];
    fn deref(&self) -> &[T; BLOCK] {
        &self.0
    }
}

impl<T> std::ops::DerefMut for BlockRow<T> {
    fn deref_mut(&mut self) -> &mut [T; BLOCK] {
        &mut self.0
    }
}

/// One spilled SIMD register of a kernel: a block's worth of lanes, in memory (L1).
pub type Register<T> = BlockRow<T>;

/// One block of points, as x, y and z rows.
pub type BlockPoints = [BlockRow<f64>; 3];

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

/// The lanes whose bit is set, ascending.
pub(crate) fn lanes(mut bits: u32) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        (bits != 0).then(|| {
            let l = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            l
        })
    })
}

/// A bit per lane of the first `count` points of a block.
pub(crate) fn used_lanes(count: usize) -> u32 {
    ((1u64 << count) - 1) as u32
}
