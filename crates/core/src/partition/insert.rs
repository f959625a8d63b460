//! Inserting an interior point into partition 1: Algorithm 2 (the cells containing the point,
//! coned from it), and where that would make a sliver, the smallest valid face or edge split
//! around the point without one.

use super::{CellChange, NO_NEIGHBOR, Partition};
use crate::hull::ConvexHull;
use crate::predicates::orient3d;
use crate::tetrahedron::{TetFrame, quality, volume};
use glam::DVec3;

/// A new cell with less than this fraction of the volume of the cell it is cut from is a sliver.
/// For the paper's split that is a point within 1% of its cell's height from a face (or two
/// faces: an edge): across the sliver a coordinate then ramps from 0 to 1 a hundred times more
/// steeply than across the cell it split, which looks like a tear once the point is dragged. The
/// ratio is free of units and of the cell's own shape, so a scene whose cells are all thin
/// (a flat box) keeps the paper's cells for points away from their faces.
pub const SLIVER_VOLUME_RATIO: f64 = 0.01;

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

impl Partition {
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
}
