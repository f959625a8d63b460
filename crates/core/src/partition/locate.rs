//! Finding the cell of partition 1 that contains a point: a walk across faces towards it, and
//! the barycentric weights it gets there.

use super::{CellLocation, NO_NEIGHBOR, Partition};
use crate::block::{BlockPoints, BlockRow};
use crate::tetrahedron::clamp_to_simplex;
use glam::DVec3;

/// Barycentric weights down to this (negative) value still count as inside while walking.
const WALK_TOLERANCE: f64 = 1e-12;

/// Barycentric weights as stored: clamped onto the cell where rounding left one negative, as is
/// where the vertex is strictly inside (most vertices, so this skips the division).
fn settle(weights: [f64; 4]) -> [f64; 4] {
    if weights.iter().all(|&w| w >= 0.0) {
        weights
    } else {
        clamp_to_simplex(weights)
    }
}
impl Partition {
    /// Any live cell, to start walks from.
    pub fn any_cell(&self) -> Option<u32> {
        self.cells().next().map(|(id, _)| id)
    }

    /// Finds the cell containing `x` by walking from cell `start` towards `x` (mesh vertices in
    /// file order are spatially coherent, so walks are short). Requires a non-hull partition.
    pub fn locate(&self, x: DVec3, start: u32) -> CellLocation {
        let mut current = match self.cell(start) {
            Some(_) => start,
            None => self.any_cell().unwrap_or(0),
        };
        for _ in 0..self.cells.len() + 4 {
            let weights = self.frames[current as usize].barycentric(x);
            let (mut k, mut lowest) = (0, weights[0]);
            for (i, &w) in weights.iter().enumerate().skip(1) {
                if w < lowest {
                    (k, lowest) = (i, w);
                }
            }
            if lowest >= -WALK_TOLERANCE {
                return CellLocation {
                    cell: current,
                    weights: settle(weights),
                    inside: true,
                };
            }
            let next = self.neighbors[current as usize][k];
            if next == NO_NEIGHBOR {
                return CellLocation {
                    cell: current,
                    weights: settle(weights),
                    inside: false,
                };
            }
            current = next;
        }
        self.locate_exhaustively(x)
    }

    /// The barycentric weights of a block of points in cell `cell`, bit for bit those of
    /// [`Partition::locate`] for the points strictly inside it.
    pub fn barycentric_block(&self, cell: u32, xs: &BlockPoints) -> [BlockRow<f64>; 4] {
        self.frames[cell as usize].barycentric_block(xs)
    }

    /// The weights [`Partition::locate`] gives `x` in cell `cell`, recomputed.
    pub fn weights_in(&self, cell: u32, x: DVec3) -> [f64; 4] {
        settle(self.frames[cell as usize].barycentric(x))
    }

    /// Fallback for a walk that rounding sent in circles: the cell `x` is least outside of.
    fn locate_exhaustively(&self, x: DVec3) -> CellLocation {
        let (cell, weights, lowest) = self
            .cells()
            .map(|(id, _)| {
                let w = self.frames[id as usize].barycentric(x);
                (id, w, w.iter().copied().fold(f64::INFINITY, f64::min))
            })
            .max_by(|a, b| a.2.total_cmp(&b.2))
            .unwrap_or((0, [0.25; 4], 0.0));
        CellLocation {
            cell,
            weights: settle(weights),
            inside: lowest >= -WALK_TOLERANCE,
        }
    }
}
