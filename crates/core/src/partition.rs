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
            for (id, signs) in self.cells_containing(points, p) {
                change.removed.push(id);
                let cell = self.cells[id as usize].unwrap_or_default();
                for (k, sign) in signs.into_iter().enumerate() {
                    if sign > 0.0 {
                        let mut split = cell;
                        split[k] = index;
                        new_cells.push(split);
                    }
                }
            }
        }
        // The faces around the cavity, seen from outside it, before its slots are reused.
        let mut faces = self.faces_around(&change.removed);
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
        self.link(&mut faces, &change.added);
        change
    }

    /// Exact orientations of `p` against the four faces of cell `id`: all non-negative when the
    /// closed cell contains `p`, zero for the faces `p` lies on.
    fn face_signs(&self, points: &[DVec3], id: u32, p: DVec3) -> [f64; 4] {
        let corners = self.cells[id as usize]
            .unwrap_or_default()
            .map(|v| points[v as usize]);
        std::array::from_fn(|k| {
            let mut t = corners;
            t[k] = p;
            orient3d(t[0], t[1], t[2], t[3])
        })
    }

    /// The cells whose closed tetrahedron contains `p` (strictly inside the hull, not a corner)
    /// with their [`Partition::face_signs`], ascending by id. They are one cell, the two sharing
    /// a face or the ring around an edge, so they are face neighbors of each other: a walk finds
    /// one and a search through neighbors finds the rest. All cells are scanned only when
    /// rounding made the walk end next to `p` rather than on it.
    fn cells_containing(&self, points: &[DVec3], p: DVec3) -> Vec<(u32, [f64; 4])> {
        let contains = |signs: &[f64; 4]| signs.iter().all(|&s| s >= 0.0);
        let start = self.locate(p, self.any_cell().unwrap_or(0)).cell;
        let start_signs = self.face_signs(points, start, p);
        if !contains(&start_signs) {
            return self
                .cells()
                .map(|(id, _)| (id, self.face_signs(points, id, p)))
                .filter(|(_, signs)| contains(signs))
                .collect();
        }
        let mut found = vec![(start, start_signs)];
        let mut next = 0;
        while let Some(&(id, signs)) = found.get(next) {
            next += 1;
            for (sign, neighbor) in signs.into_iter().zip(self.neighbors[id as usize]) {
                // Only across a face `p` lies on can a neighbor contain it too.
                if sign != 0.0 || neighbor == NO_NEIGHBOR {
                    continue;
                }
                if found.iter().any(|&(seen, _)| seen == neighbor) {
                    continue;
                }
                let neighbor_signs = self.face_signs(points, neighbor, p);
                if contains(&neighbor_signs) {
                    found.push((neighbor, neighbor_signs));
                }
            }
        }
        found.sort_unstable_by_key(|&(id, _)| id);
        found
    }

    /// The face opposite corner `k` of `cell`, as a key equal for both cells sharing it.
    fn face_key(cell: [u32; 4], k: usize) -> u128 {
        let mut face = [1, 2, 3].map(|offset| cell[(k + offset) % 4]);
        face.sort_unstable();
        face.iter().fold(0, |key, &v| key << 32 | u128::from(v))
    }

    /// `(face key, cell, corner)` for every face through which a cell outside `cavity` touches
    /// one inside it; those links are cut until [`Partition::link`] remakes them.
    fn faces_around(&mut self, cavity: &[u32]) -> Vec<(u128, u32, usize)> {
        let mut faces = Vec::new();
        for &id in cavity {
            for k in 0..4 {
                let outside = self.neighbors[id as usize][k];
                if outside == NO_NEIGHBOR || cavity.contains(&outside) {
                    continue;
                }
                let links = &mut self.neighbors[outside as usize];
                if let Some(back) = links.iter().position(|&n| n == id) {
                    links[back] = NO_NEIGHBOR;
                    let cell = self.cells[id as usize].unwrap_or_default();
                    faces.push((Self::face_key(cell, k), outside, back));
                }
            }
        }
        faces
    }

    /// Links the new cells `added` with each other and with the cells around them (`faces`,
    /// from [`Partition::faces_around`]): a face is sorted next to its twin. Faces without one
    /// are on the hull boundary.
    fn link(&mut self, faces: &mut Vec<(u128, u32, usize)>, added: &[u32]) {
        self.neighbors.resize(self.cells.len(), [NO_NEIGHBOR; 4]);
        for &id in added {
            let cell = self.cells[id as usize].unwrap_or_default();
            for k in 0..4 {
                faces.push((Self::face_key(cell, k), id, k));
            }
            self.neighbors[id as usize] = [NO_NEIGHBOR; 4];
        }
        faces.sort_unstable_by_key(|&(key, _, _)| key);
        for pair in faces.windows(2) {
            let [(key, id, k), (other_key, other, other_k)] = [pair[0], pair[1]];
            if key == other_key {
                self.neighbors[id as usize][k] = other;
                self.neighbors[other as usize][other_k] = id;
            }
        }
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
