//! Partition 1: the hull refined by the interior control points, in the user's order
//! (Algorithms 1 and 2 of the paper).
//!
//! The first interior point cones the hull triangles into tetrahedra; every later point splits
//! each cell whose closed tetrahedron contains it by coning it to the cell faces it is not on.
//! That one rule covers a point inside a cell (1 cell into 4), on a face (both cells sharing it,
//! 2 into 6) and on an edge (every cell around it, n into 2n), so partition 1 stays conforming:
//! no hanging vertex, no zero-volume cell.
//!
//! Where the paper is silent: a point *near* a face or an edge would make a sliver cell, across
//! which its coordinate jumps from 0 to 1 (a tear once the point is dragged). When the paper's
//! split would make a sliver ([`SLIVER_VOLUME_RATIO`]), the point is inserted by the smallest
//! valid face or edge split around it without one, as if it were on that face or edge
//! ([`Partition::insert`]).
//!
//! The points given to a partition are in the hull's normalized frame
//! ([`ConvexHull::normalized`]), as are the points it locates.
//!
//! The parts: this module holds the cells and their neighbours; `insert` is Algorithm 2 with
//! the near-degenerate rule, `locate` the walk that finds a point's cell, and `validate` the
//! checks of a partition against its points and hull.

mod insert;
mod locate;
mod validate;

#[cfg(test)]
pub use insert::SLIVER_VOLUME_RATIO;

use crate::hull::ConvexHull;
use crate::tetrahedron::{TetFrame, quality};
use glam::DVec3;

/// Marks a cell face on the hull boundary.
pub const NO_NEIGHBOR: u32 = u32::MAX;

/// The tetrahedra of partition 1. Cell ids are slots that stay valid until that cell is split,
/// so callers can keep per-vertex cell ids across edits and recompute only what changed.
#[derive(Clone, Debug, Default)]
pub struct Partition {
    /// Positively oriented tetrahedra as control-point indices; `None` marks a free slot.
    cells: Vec<Option<[u32; 4]>>,
    frames: Vec<TetFrame>,
    /// `neighbors[c][k]`: the cell across the face opposite corner `k`, or [`NO_NEIGHBOR`].
    neighbors: Vec<[u32; 4]>,
}

/// Below this shape quality (`6√2 · volume / (longest edge)³`, 1 for a regular tetrahedron)
/// `cagefree info` and the editor warn about a cell: a coordinate ramps
/// across it about a thousand times more steeply than across a regular cell of its size.
pub const POOR_QUALITY: f64 = 1e-3;

/// Cells an edit removed and added.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct CellChange {
    pub removed: Vec<u32>,
    pub added: Vec<u32>,
}

/// Where a mesh vertex lies in partition 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CellLocation {
    pub cell: u32,
    /// Barycentric weights in that cell, clamped onto the cell.
    pub weights: [f64; 4],
    /// `false` when the walk left the hull: the vertex is outside (or on the boundary within
    /// rounding), and `cell` is the boundary cell it left through.
    pub inside: bool,
}

impl Partition {
    /// Partition 1 for `interior` points (indices into `points`, in insertion order), all strictly
    /// inside `hull`. Empty when there are none: partition 1 is then the hull itself.
    pub fn build(points: &[DVec3], hull: &ConvexHull, interior: &[u32]) -> Self {
        let mut partition = Self::default();
        for &index in interior {
            partition.insert(points, hull, index);
        }
        partition
    }

    /// Whether partition 1 is the hull itself (no interior point yet).
    pub fn is_hull(&self) -> bool {
        self.cells.iter().all(Option::is_none)
    }

    /// Number of convexes in partition 1 (the hull counts as one).
    pub fn convex_count(&self) -> usize {
        if self.is_hull() {
            1
        } else {
            self.cells.iter().flatten().count()
        }
    }

    /// Live cells with their ids.
    pub fn cells(&self) -> impl Iterator<Item = (u32, [u32; 4])> + '_ {
        self.cells
            .iter()
            .enumerate()
            .filter_map(|(id, c)| c.map(|c| (id as u32, c)))
    }

    /// Ids of the live cells, ascending.
    pub fn cell_ids(&self) -> Vec<u32> {
        self.cells().map(|(id, _)| id).collect()
    }

    /// One past the largest cell id ever used.
    pub fn slot_count(&self) -> usize {
        self.cells.len()
    }

    pub fn cell(&self, id: u32) -> Option<[u32; 4]> {
        self.cells.get(id as usize).copied().flatten()
    }

    #[cfg(test)]
    pub fn neighbors(&self, id: u32) -> [u32; 4] {
        self.neighbors[id as usize]
    }

    /// Unique edges of the cells, for drawing the partition.
    pub fn edges(&self) -> Vec<[u32; 2]> {
        unique_edges(self.cells().flat_map(|(_, c)| {
            [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)].map(|(i, j)| [c[i], c[j]])
        }))
    }

    /// The face opposite corner `k` of `cell`, as a key equal for both cells sharing it.
    fn face_key(cell: [u32; 4], k: usize) -> u128 {
        let mut face = [1, 2, 3].map(|offset| cell[(k + offset) % 4]);
        face.sort_unstable();
        face.iter().fold(0, |key, &v| key << 32 | u128::from(v))
    }

    /// The lowest [`quality`] of the cells of `points` (normalized), `None` while partition 1
    /// is the hull itself.
    pub fn worst_quality(&self, points: &[DVec3]) -> Option<f64> {
        self.cells()
            .map(|(_, cell)| quality(cell.map(|v| points[v as usize])))
            .min_by(f64::total_cmp)
    }
}

/// The distinct edges among `edges`, each with its smaller end first, in ascending order.
pub(crate) fn unique_edges(edges: impl IntoIterator<Item = [u32; 2]>) -> Vec<[u32; 2]> {
    let mut edges: Vec<[u32; 2]> = edges
        .into_iter()
        .map(|[a, b]| [a.min(b), a.max(b)])
        .collect();
    edges.sort_unstable();
    edges.dedup();
    edges
}
