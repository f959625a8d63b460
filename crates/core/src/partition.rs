//! Partition 1: the hull refined by the interior control points, in the user's order
//! (Algorithms 1 and 2 of the paper).
//!
//! The first interior point cones the hull triangles into tetrahedra; every later point splits
//! each cell whose closed tetrahedron contains it by coning it to the cell faces it is not on.
//! That one rule covers a point inside a cell (1 cell into 4), on a face (both cells sharing it,
//! 2 into 6) and on an edge (every cell around it, n into 2n), so partition 1 stays conforming:
//! no hanging vertex, no zero-volume cell.

use crate::hull::ConvexHull;
use crate::mvc_batch::{BlockPoints, BlockRow};
use crate::predicates::orient3d;
use crate::tetrahedron::{TetFrame, clamp_to_simplex};
use glam::DVec3;
use std::collections::HashMap;

/// Marks a cell face on the hull boundary.
pub const NO_NEIGHBOR: u32 = u32::MAX;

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

    pub fn neighbors(&self, id: u32) -> [u32; 4] {
        self.neighbors[id as usize]
    }

    /// Unique edges of the cells, for drawing the partition.
    pub fn edges(&self) -> Vec<[u32; 2]> {
        let mut edges: Vec<[u32; 2]> = self
            .cells()
            .flat_map(|(_, c)| {
                [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)]
                    .map(|(i, j)| [c[i].min(c[j]), c[i].max(c[j])])
            })
            .collect();
        edges.sort_unstable();
        edges.dedup();
        edges
    }

    /// Inserts interior point `index`, splitting every cell whose closed tetrahedron contains it.
    pub fn insert(&mut self, points: &[DVec3], hull: &ConvexHull, index: u32) -> CellChange {
        let p = points[index as usize];
        let mut change = CellChange::default();
        let mut new_cells = Vec::new();
        if self.is_hull() {
            new_cells.extend(hull.triangles.iter().map(|&[a, b, c]| [a, b, c, index]));
        } else {
            for (id, cell) in self.cells() {
                let signs: [f64; 4] = std::array::from_fn(|k| {
                    let mut t = cell.map(|v| points[v as usize]);
                    t[k] = p;
                    orient3d(t[0], t[1], t[2], t[3])
                });
                if signs.iter().all(|&s| s >= 0.0) {
                    change.removed.push(id);
                    for k in 0..4 {
                        if signs[k] > 0.0 {
                            let mut split = cell;
                            split[k] = index;
                            new_cells.push(split);
                        }
                    }
                }
            }
        }
        for &id in &change.removed {
            self.cells[id as usize] = None;
        }
        let mut free = change.removed.clone();
        for cell in new_cells {
            let frame = TetFrame::new(cell.map(|v| points[v as usize]));
            let id = match free.pop() {
                Some(id) => {
                    self.cells[id as usize] = Some(cell);
                    self.frames[id as usize] = frame;
                    id
                }
                None => {
                    self.cells.push(Some(cell));
                    self.frames.push(frame);
                    (self.cells.len() - 1) as u32
                }
            };
            change.added.push(id);
        }
        self.rebuild_neighbors();
        change
    }

    fn rebuild_neighbors(&mut self) {
        let mut neighbors = vec![[NO_NEIGHBOR; 4]; self.cells.len()];
        let mut open: HashMap<[u32; 3], (u32, usize)> = HashMap::new();
        for (id, cell) in self.cells() {
            for k in 0..4 {
                let mut face = [cell[(k + 1) % 4], cell[(k + 2) % 4], cell[(k + 3) % 4]];
                face.sort_unstable();
                if let Some((other, other_k)) = open.remove(&face) {
                    neighbors[id as usize][k] = other;
                    neighbors[other as usize][other_k] = id;
                } else {
                    open.insert(face, (id, k));
                }
            }
        }
        self.neighbors = neighbors;
    }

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

    /// Total volume of the cells (equals the hull volume for a conforming partition).
    pub fn volume(&self, points: &[DVec3]) -> f64 {
        self.cells()
            .map(|(_, c)| {
                let [a, b, c, d] = c.map(|v| points[v as usize]);
                orient3d(a, b, c, d) / 6.0
            })
            .sum()
    }
}
