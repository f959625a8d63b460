//! Finding the partition-1 cell of each vertex of a block: tried in recently used cells, all
//! lanes at once, and walked to where that fails.

use crate::block::{BLOCK, BlockPoints, BlockRow, lanes};
use crate::partition::Partition;
use glam::DVec3;
use multiversion::multiversion;

/// Recently used cells remembered for the next blocks (at least; all new cells of an edit are).
const RECENT_CELLS: usize = 4;

/// Of those, how many a block is tried in (all lanes at once) before its other vertices walk: a
/// try costs about as much as walking a few vertices one cell.
const BLOCK_TRIES: usize = 2;

/// Recently used cells, most recent first, which the next blocks of a chunk are tried in.
pub(super) struct RecentCells {
    pub(super) cells: Vec<u32>,
    /// At least [`RECENT_CELLS`]; all new cells of an edit (its seeds) fit.
    capacity: usize,
}

impl RecentCells {
    pub(super) fn new(seeds: &[u32]) -> Self {
        Self {
            cells: seeds.to_vec(),
            capacity: seeds.len().max(RECENT_CELLS),
        }
    }
}

/// The cells found for one block and the barycentric weights in them, lane by lane
/// ([`super::NO_CELL`] and 0 where none was looked for).
pub(super) struct BlockLocation {
    pub(super) cells: [u32; BLOCK],
    pub(super) weights: [BlockRow<f64>; 4],
}

/// Lanes that must still be pending after a walk for the cell it found to be tried on them all
/// at once. A try computes all lanes of the block, so one lane is left to walk; 2 and 3 measured
/// alike on bunny-sub2 (`cell_location` in benches/kernels.rs).
const LANES_FOR_A_TRY: u32 = 2;

/// The cell and weights of each lane of `block` in `lanes` into `found`: first tried in each of
/// the `recent` cells (bit for bit the weights [`Partition::locate`] gives a point strictly
/// inside), the rest by walks. After each walk, the cell it found is tried on the lanes still
/// pending: a block whose vertices lie in several cells (subdivision meshes list theirs out of
/// spatial order) then walks about once per cell instead of once per vertex. Cells that took a
/// lane move to the front of `recent`, which keeps at most its capacity of them.
pub(super) fn locate_block(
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
///
/// Safe code that LLVM vectorises; `multiversion` compiles it per target and picks one at the
/// first call (why not the tokens of `lanes`: see `lanes/mod.rs`).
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
