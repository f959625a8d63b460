//! Computing the coordinates, and recomputing their cell part after partition 1 changes.

use super::kernels::store_block;
use super::locate::{BlockLocation, RecentCells, locate_block};
use super::{CHUNK, NO_CELL, PaperCoordinateBuffers, PaperMeshCoordinates};
use crate::block::{BLOCK, BlockPoints, BlockRow, block_points, lanes, used_lanes};
use crate::buffer_pool::{filled_chunks, filled_vec_from};
use crate::mvc::HullMvc;
use crate::mvc_batch::BatchScratch;
use crate::partition::Partition;
use glam::DVec3;
use rayon::prelude::*;
use std::sync::Arc;

/// The mutable state of [`CHUNK`] consecutive vertices, one parallel work item.
struct ChunkMut<'a> {
    cells: &'a mut [u32],
    outside: &'a mut [bool],
    render_weights: &'a mut [BlockRow<f32>],
}

impl PaperMeshCoordinates {
    /// Computes the coordinates of `vertices` from scratch, in parallel.
    pub fn compute(
        vertices: Arc<[DVec3]>,
        points: &[DVec3],
        hull: &HullMvc,
        partition: &Partition,
        buffers: &Arc<PaperCoordinateBuffers>,
    ) -> Self {
        let (n, h) = (vertices.len(), hull.columns().len());
        let mut coordinates = Self {
            vertices,
            point_count: points.len(),
            hull: hull.clone(),
            partition: Partition::default(),
            cells: filled_vec_from(&buffers.cells, n, NO_CELL),
            cell_corners: Vec::new(),
            outside: filled_vec_from(&buffers.outside, n, false),
            render_weights: Vec::new(),
            buffers: Arc::clone(buffers),
        };
        let seeds = coordinates.adopt(partition, &[]);
        let vertices = Arc::clone(&coordinates.vertices);
        let chunks = coordinates
            .cells
            .par_chunks_mut(CHUNK)
            .zip(coordinates.outside.par_chunks_mut(CHUNK))
            .zip(vertices.par_chunks(CHUNK));
        coordinates.render_weights = filled_chunks(
            &buffers.render_weights,
            n.div_ceil(BLOCK) * (h + 4),
            CHUNK / BLOCK * (h + 4),
            BlockRow::splat(0.0),
            chunks,
            BatchScratch::default,
            |scratch, render_weights, ((cells, outside), xs)| {
                let mut chunk = ChunkMut {
                    cells,
                    outside,
                    render_weights,
                };
                let mut recent = RecentCells::new(&seeds);
                // Each block gets its cells right after its hull weights, from the same
                // transposed points.
                for (b, xs) in xs.chunks(BLOCK).enumerate() {
                    let points = block_points(xs);
                    let render = &mut chunk.render_weights[b * (h + 4)..][..h];
                    let bits = hull.weights_block_f32(&points, xs.len(), scratch, render);
                    let outside = &mut chunk.outside[b * BLOCK..][..xs.len()];
                    for (l, o) in outside.iter_mut().enumerate() {
                        *o = bits >> l & 1 == 1;
                    }
                    let all = used_lanes(xs.len());
                    let lanes = StaleLanes {
                        stale: all,
                        inside: all & !bits,
                    };
                    chunk.relocate_block(h, b, lanes, &points, partition, &mut recent);
                }
            },
        );
        coordinates
    }

    /// Takes `partition` as the current partition 1 and returns the cells to try vertices in
    /// first: `new_cells`, or any cell.
    fn adopt(&mut self, partition: &Partition, new_cells: &[u32]) -> Vec<u32> {
        self.partition = partition.clone();
        self.cell_corners = (0..partition.slot_count() as u32)
            .map(|id| partition.cell(id).unwrap_or([0; 4]))
            .collect();
        match new_cells {
            [] => partition.any_cell().into_iter().collect(),
            cells => cells.to_vec(),
        }
    }

    /// Recomputes the cell part of the vertices for which `stale(cell)` holds (given their
    /// current cell, or [`NO_CELL`]) after partition 1 changed to `partition` by adding the cells
    /// `new_cells`, which stale vertices are tried in first. The hull part is kept. Returns the
    /// vertices whose coordinates changed (the stale ones inside the hull), ascending.
    pub fn relocate(
        &mut self,
        partition: &Partition,
        new_cells: &[u32],
        stale: impl Fn(u32) -> bool + Sync,
    ) -> Vec<u32> {
        self.relocate_listing(partition, new_cells, stale, true)
    }

    /// [`PaperMeshCoordinates::relocate`] of every vertex, for a partition built anew.
    pub fn relocate_all(&mut self, partition: &Partition) {
        self.relocate_listing(partition, &[], |_| true, false);
    }

    fn relocate_listing(
        &mut self,
        partition: &Partition,
        new_cells: &[u32],
        stale: impl Fn(u32) -> bool + Sync,
        list_changed: bool,
    ) -> Vec<u32> {
        let seeds = self.adopt(partition, new_cells);
        let h = self.hull.columns().len();
        let vertices = Arc::clone(&self.vertices);
        let changed: Vec<Vec<u32>> = self
            .chunks_mut()
            .into_par_iter()
            .zip(vertices.par_chunks(CHUNK))
            .enumerate()
            .map(|(c, (mut chunk, xs))| {
                let mut changed = Vec::new();
                let list = list_changed.then_some((c * CHUNK, &mut changed));
                chunk.relocate(h, xs, partition, &seeds, &stale, list);
                changed
            })
            .collect();
        changed.concat()
    }

    /// The state split into [`CHUNK`]s of vertices.
    fn chunks_mut(&mut self) -> Vec<ChunkMut<'_>> {
        let rows = CHUNK / BLOCK * (self.hull.columns().len() + 4);
        self.cells
            .chunks_mut(CHUNK)
            .zip(self.outside.chunks_mut(CHUNK))
            .zip(self.render_weights.chunks_mut(rows))
            .map(|((cells, outside), render_weights)| ChunkMut {
                cells,
                outside,
                render_weights,
            })
            .collect()
    }
}

impl ChunkMut<'_> {
    /// The cell part of the chunk's vertices (`xs`) for which `stale(cell)` holds; with
    /// `changed`, `(index of the chunk's first vertex, list)`, each one inside the hull is listed.
    /// Each block of vertices is tried, all lanes at once, in the recently used cells, starting
    /// with `seeds` (file order is spatially coherent, and vertices of a split cell are in the new
    /// cells); a vertex in none of them walks from the most recent one.
    fn relocate(
        &mut self,
        h: usize,
        xs: &[DVec3],
        partition: &Partition,
        seeds: &[u32],
        stale: impl Fn(u32) -> bool,
        mut changed: Option<(usize, &mut Vec<u32>)>,
    ) {
        let mut recent = RecentCells::new(seeds);
        for (b, block) in xs.chunks(BLOCK).enumerate() {
            let first = b * BLOCK;
            let mut block_lanes = StaleLanes {
                stale: 0,
                inside: 0,
            };
            for l in 0..block.len() {
                if stale(self.cells[first + l]) {
                    block_lanes.stale |= 1 << l;
                    if !self.outside[first + l] {
                        block_lanes.inside |= 1 << l;
                    }
                }
            }
            if block_lanes.stale == 0 {
                continue;
            }
            let points = block_points(block);
            self.relocate_block(h, b, block_lanes, &points, partition, &mut recent);
            if let Some((start, list)) = &mut changed {
                list.extend(lanes(block_lanes.inside).map(|l| (*start + first + l) as u32));
            }
        }
    }

    /// The cell part of the `lanes` of block `b`, whose vertices are `points`.
    fn relocate_block(
        &mut self,
        h: usize,
        b: usize,
        lanes: StaleLanes,
        points: &BlockPoints,
        partition: &Partition,
        recent: &mut RecentCells,
    ) {
        let mut found = BlockLocation {
            cells: [NO_CELL; BLOCK],
            weights: [BlockRow::splat(0.0); 4],
        };
        if !recent.cells.is_empty() && lanes.inside != 0 {
            locate_block(partition, points, lanes.inside, recent, &mut found);
        }
        let first = b * BLOCK;
        let count = BLOCK.min(self.cells.len() - first);
        let cells = &mut self.cells[first..first + count];
        let rows = &mut self.render_weights[b * (h + 4)..][..h + 4];
        store_block(lanes.stale, &found, cells, rows);
    }
}

/// The lanes of a block whose cell part is recomputed, and those of them inside the hull.
#[derive(Clone, Copy, Debug)]
struct StaleLanes {
    stale: u32,
    inside: u32,
}
