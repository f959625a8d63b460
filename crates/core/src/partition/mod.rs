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

use crate::block::{BlockPoints, BlockRow};
use crate::hull::ConvexHull;
use crate::predicates::orient3d;
use crate::tetrahedron::{TetFrame, clamp_to_simplex, quality, volume};
use crate::validation_error::ValidationError;
use glam::DVec3;
use std::collections::HashSet;

/// Marks a cell face on the hull boundary.
pub const NO_NEIGHBOR: u32 = u32::MAX;

/// How far apart [`Partition::validate`] lets the cells' volume and the hull's be, relative to
/// the hull's: the rounding of a few hundred cell volumes, each a sum of a few products.
const VOLUME_TOLERANCE_RELATIVE: f64 = 1e-9;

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

/// A new cell with less than this fraction of the volume of the cell it is cut from is a sliver.
/// For the paper's split that is a point within 1% of its cell's height from a face (or two
/// faces: an edge): across the sliver a coordinate then ramps from 0 to 1 a hundred times more
/// steeply than across the cell it split, which looks like a tear once the point is dragged. The
/// ratio is free of units and of the cell's own shape, so a scene whose cells are all thin
/// (a flat box) keeps the paper's cells for points away from their faces.
pub const SLIVER_VOLUME_RATIO: f64 = 0.01;

/// Below this [`quality`] `cagefree info` and the editor warn about a cell: a coordinate ramps
/// across it about a thousand times more steeply than across a regular cell of its size.
pub const POOR_QUALITY: f64 = 1e-3;

/// A candidate insertion: the cells it removes and the cells that replace them.
#[derive(Clone, Debug)]
struct Split {
    /// Ascending cell ids.
    cavity: Vec<u32>,
    cells: Vec<[u32; 4]>,
    /// The lowest [`quality`] of the new cells.
    worst_quality: f64,
    /// Whether a new cell has less than [`SLIVER_VOLUME_RATIO`] of the volume of its cavity cell.
    has_sliver: bool,
}

impl Split {
    /// The order of [`Partition::best_split`]: without a sliver before with one; then, without,
    /// fewer cells first; then the better worst cell.
    fn is_better_than(&self, other: &Split) -> bool {
        match (self.has_sliver, other.has_sliver) {
            (false, true) => true,
            (true, false) => false,
            (false, false) if self.cells.len() != other.cells.len() => {
                self.cells.len() < other.cells.len()
            }
            _ => self.worst_quality > other.worst_quality,
        }
    }

    fn is_valid(&self, points: &[DVec3]) -> bool {
        self.cells.iter().all(|cell| {
            let [a, b, c, d] = cell.map(|v| points[v as usize]);
            orient3d(a, b, c, d) > 0.0
        })
    }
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
        unique_edges(self.cells().flat_map(|(_, c)| {
            [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)].map(|(i, j)| [c[i], c[j]])
        }))
    }

    /// Inserts interior point `index`: the cells that contain it are replaced by the cone from
    /// it to their boundary (Algorithm 2; on a face or an edge, every cell around it), unless
    /// that makes a sliver, in which case [`Partition::best_split`] decides.
    pub fn insert(&mut self, points: &[DVec3], hull: &ConvexHull, index: u32) -> CellChange {
        let split = if self.is_hull() {
            Split {
                cavity: Vec::new(),
                cells: hull
                    .triangles
                    .iter()
                    .map(|&[a, b, c]| [a, b, c, index])
                    .collect(),
                worst_quality: 0.0,
                has_sliver: false,
            }
        } else {
            self.best_split(points, index)
        };
        self.replace(points, split)
    }

    /// The split that inserts point `index`: the paper's (the cells containing the point, coned
    /// from it) unless it makes a sliver ([`SLIVER_VOLUME_RATIO`]). Then the splits of the cells
    /// around the point are tried too: a cell with its neighbour across a face (2 cells into 6)
    /// and the ring around an interior edge (n into 2n). A split is valid when the exact
    /// predicate finds every new cell positively oriented: the new cells then tile the region
    /// the old ones did, so the partition stays a conforming tiling of the hull. Of the valid
    /// splits without a sliver, the smallest wins (the least departure from the paper: a point
    /// near a face is split as on that face, near an edge as on that edge), the best worst cell
    /// ([`quality`]) among equals; when each has a sliver, the best worst cell, the paper's on
    /// ties.
    fn best_split(&self, points: &[DVec3], index: u32) -> Split {
        let p = points[index as usize];
        let containing: Vec<u32> = self
            .cells_containing(points, p)
            .into_iter()
            .map(|(id, _)| id)
            .collect();
        let paper = self.split(points, index, containing);
        if !paper.has_sliver {
            return paper;
        }
        let around = paper.cavity.clone();
        let mut tried = vec![paper.cavity.clone()];
        let mut best = paper;
        for &cell in &around {
            for mut cavity in self.cavities_around(cell) {
                cavity.sort_unstable();
                if tried.contains(&cavity) {
                    continue;
                }
                tried.push(cavity.clone());
                let split = self.split(points, index, cavity);
                if split.is_better_than(&best) && split.is_valid(points) {
                    best = split;
                }
            }
        }
        best
    }

    /// The cavities a split around `cell` may replace: the cell alone, with each neighbour
    /// across a face, and the ring of cells around each of its edges that is closed (an edge
    /// inside the hull; the ring around a hull edge would put the point on the boundary).
    fn cavities_around(&self, cell: u32) -> Vec<Vec<u32>> {
        let corners = self.cells[cell as usize].unwrap_or_default();
        let mut cavities = vec![vec![cell]];
        cavities.extend(
            self.neighbors[cell as usize]
                .into_iter()
                .filter(|&n| n != NO_NEIGHBOR)
                .map(|n| vec![cell, n]),
        );
        for (i, j) in [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)] {
            cavities.extend(self.ring_around(cell, [corners[i], corners[j]]));
        }
        cavities
    }

    /// The cells around edge `edge` of cell `start`, walking across the faces that contain the
    /// edge; `None` when the walk meets the hull boundary.
    fn ring_around(&self, start: u32, edge: [u32; 2]) -> Option<Vec<u32>> {
        let mut ring = vec![start];
        let (mut previous, mut current) = (NO_NEIGHBOR, start);
        while ring.len() <= self.cells.len() {
            let corners = self.cells[current as usize]?;
            let links = self.neighbors[current as usize];
            let mut across = (0..4)
                .filter(|&k| !edge.contains(&corners[k]))
                .map(|k| links[k]);
            let (first, second) = (across.next()?, across.next()?);
            let next = if first == previous { second } else { first };
            if next == NO_NEIGHBOR {
                return None;
            }
            if next == start {
                return Some(ring);
            }
            ring.push(next);
            (previous, current) = (current, next);
        }
        None
    }

    /// The cone from point `index` to the boundary of `cavity` (cells ascending): each face of
    /// a cavity cell whose neighbour is outside the cavity gets a new cell, that cell with the
    /// corner opposite the face replaced by the point, so keeping its orientation.
    fn split(&self, points: &[DVec3], index: u32, cavity: Vec<u32>) -> Split {
        let corners_of = |cell: [u32; 4]| cell.map(|v| points[v as usize]);
        let mut cells = Vec::new();
        let (mut worst_quality, mut has_sliver) = (f64::INFINITY, false);
        for &id in &cavity {
            let corners = self.cells[id as usize].unwrap_or_default();
            let parent_volume = volume(corners_of(corners));
            for (k, neighbor) in self.neighbors[id as usize].into_iter().enumerate() {
                if !cavity.contains(&neighbor) {
                    let mut cell = corners;
                    cell[k] = index;
                    worst_quality = worst_quality.min(quality(corners_of(cell)));
                    has_sliver |= volume(corners_of(cell)) < SLIVER_VOLUME_RATIO * parent_volume;
                    cells.push(cell);
                }
            }
        }
        Split {
            cavity,
            cells,
            worst_quality,
            has_sliver,
        }
    }

    /// Replaces the cavity of `split` by its new cells, reusing the cavity's slots.
    fn replace(&mut self, points: &[DVec3], split: Split) -> CellChange {
        let mut change = CellChange {
            removed: split.cavity,
            added: Vec::new(),
        };
        // The faces around the cavity, seen from outside it, before its slots are reused.
        let mut faces = self.faces_around(&change.removed);
        for &id in &change.removed {
            self.cells[id as usize] = None;
        }
        let mut free = change.removed.clone();
        for cell in split.cells {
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

    /// The lowest [`quality`] of the cells of `points` (normalized), `None` while partition 1
    /// is the hull itself.
    pub fn worst_quality(&self, points: &[DVec3]) -> Option<f64> {
        self.cells()
            .map(|(_, cell)| quality(cell.map(|v| points[v as usize])))
            .min_by(f64::total_cmp)
    }

    /// Checks the partition against `points` (normalized) and `hull`, as spade validates its
    /// triangulations: every cell positively oriented (exact predicate), neighbour links
    /// symmetric and through a shared face, every face without a neighbour a hull triangle
    /// (and every hull triangle such a face), every interior point a corner, and the cells'
    /// volumes summing to the hull's to rounding. Together these make the cells a conforming
    /// tiling of the hull: no overlap, no gap, no vertex inside another cell's face. Debug
    /// builds run it after every edit.
    pub fn validate(&self, points: &[DVec3], hull: &ConvexHull) -> Result<(), ValidationError> {
        if self.is_hull() {
            return Ok(());
        }
        let mut hull_faces: HashSet<u128> = hull
            .triangles
            .iter()
            .map(|t| Self::face_key([t[0], t[1], t[2], t[0]], 3))
            .collect();
        let hull_triangles = hull_faces.len();
        let mut boundary_faces = 0;
        let mut corners = vec![false; points.len()];
        for (id, cell) in self.cells() {
            if let Some(&point) = cell.iter().find(|&&v| v as usize >= points.len()) {
                return Err(ValidationError::NoSuchCorner { point });
            }
            for &v in &cell {
                corners[v as usize] = true;
            }
            let [a, b, c, d] = cell.map(|v| points[v as usize]);
            if orient3d(a, b, c, d) <= 0.0 {
                return Err(ValidationError::CellNotPositive { cell: id });
            }
            for (k, neighbor) in self.neighbors[id as usize].into_iter().enumerate() {
                let key = Self::face_key(cell, k);
                if neighbor == NO_NEIGHBOR {
                    if !hull_faces.remove(&key) {
                        return Err(ValidationError::FaceNotShared {
                            cell: id,
                            corner: k,
                        });
                    }
                    boundary_faces += 1;
                    continue;
                }
                let links_back = self.cell(neighbor).is_some_and(|other| {
                    (0..4).any(|j| {
                        self.neighbors[neighbor as usize][j] == id
                            && Self::face_key(other, j) == key
                    })
                });
                if !links_back {
                    return Err(ValidationError::NeighborNotSymmetric {
                        cell: id,
                        corner: k,
                    });
                }
            }
        }
        if boundary_faces != hull_triangles || !hull_faces.is_empty() {
            return Err(ValidationError::BoundaryIsNotTheHull {
                cell_faces: boundary_faces,
                hull_triangles,
            });
        }
        if let Some(point) = hull
            .interior_points()
            .into_iter()
            .find(|&i| !corners[i as usize])
        {
            return Err(ValidationError::InteriorPointMissing { point });
        }
        let (cells, hull_volume) = (self.volume(points), hull.normalized_volume(points));
        if (cells - hull_volume).abs() > VOLUME_TOLERANCE_RELATIVE * hull_volume {
            return Err(ValidationError::VolumeMismatch {
                cells,
                hull: hull_volume,
            });
        }
        Ok(())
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A jittered box with interior points, and its partition 1 (the frame is the identity).
    fn scene(seed: u64, interior: usize) -> (Vec<DVec3>, ConvexHull, Partition) {
        let mut rng = fastrand::Rng::with_seed(seed);
        let mut random = |r: f64| DVec3::new(rng.f64(), rng.f64(), rng.f64()) * 2.0 * r - r;
        let mut points: Vec<DVec3> = (0..8)
            .map(|i| {
                let c = DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64);
                (c - 0.5) * 2.0 + random(0.1)
            })
            .collect();
        points.extend((0..interior).map(|_| random(0.6)));
        let hull = ConvexHull::new(&points).unwrap();
        let partition = Partition::build(&points, &hull, &hull.interior_points());
        (points, hull, partition)
    }

    #[test]
    fn validate_accepts_built_partitions_and_names_what_a_broken_one_breaks() {
        for seed in 0..20 {
            let (points, hull, partition) = scene(seed, 1 + seed as usize % 7);
            assert_eq!(partition.validate(&points, &hull), Ok(()), "seed {seed}");
        }
        let (points, hull, partition) = scene(1, 4);
        let id = partition.any_cell().unwrap_or_default();

        let mut inverted = partition.clone();
        if let Some(cell) = &mut inverted.cells[id as usize] {
            cell.swap(0, 1);
        }
        assert!(matches!(
            inverted.validate(&points, &hull),
            Err(ValidationError::CellNotPositive { cell }) if cell == id
        ));

        let inner = (0..4)
            .find(|&k| partition.neighbors[id as usize][k] != NO_NEIGHBOR)
            .unwrap_or_default();
        let mut one_way = partition.clone();
        let neighbor = one_way.neighbors[id as usize][inner];
        if let Some(back) = one_way.neighbors[neighbor as usize]
            .iter_mut()
            .find(|n| **n == id)
        {
            *back = NO_NEIGHBOR;
        }
        assert!(one_way.validate(&points, &hull).is_err());

        let mut cut = partition.clone();
        cut.neighbors[id as usize][inner] = NO_NEIGHBOR;
        assert!(matches!(
            cut.validate(&points, &hull),
            Err(ValidationError::FaceNotShared { cell, corner }) if cell == id && corner == inner
        ));

        // A cell removed leaves a hole: its faces have no twin across them.
        let mut holed = partition.clone();
        holed.cells[id as usize] = None;
        assert!(holed.validate(&points, &hull).is_err());

        // The partition of fewer interior points misses one.
        let mut fewer = hull.interior_points();
        let last = fewer.pop().unwrap_or_default();
        let partial = Partition::build(&points, &hull, &fewer);
        assert_eq!(
            partial.validate(&points, &hull),
            Err(ValidationError::InteriorPointMissing { point: last })
        );
    }
}
