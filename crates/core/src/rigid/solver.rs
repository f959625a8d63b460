//! [`ArapSolver`]: as-rigid-as-possible positions for a mesh, some of whose vertices are held.
//!
//! The energy `Σ_i Σ_j w_ij |(x_i − x_j) − R_i (p_i − p_j)|²` (rest positions `p`, posed `x`,
//! one rotation `R_i` per vertex) is lowered by alternating two exact minimisations: the local
//! step fits each `R_i` to its one-ring, the global step solves for the free vertices with the
//! rotations fixed, `L x = b`. `L`, the cotangent Laplacian of the free vertices, depends only on
//! the rest mesh and on which vertices are held, so it is factored once (sparse Cholesky) and
//! each global step is two triangular solves for three right-hand sides. Every step lowers the
//! energy or keeps it.
//!
//! A free vertex is also tied to where it started, with a weight of [`ANCHOR`] of its row: a
//! part of the mesh connected to no held vertex would otherwise float (`L` singular there), and
//! the tie is too weak to matter elsewhere. When every held vertex moves by one rigid motion and
//! the start is that motion of the rest shape, the start is the exact minimum: the solver gives
//! it back.

use faer::linalg::solvers::Solve;
use faer::sparse::linalg::LltError;
use faer::sparse::{SparseColMat, Triplet};
use faer::{Mat, Side};
use glam::{DMat3, DQuat, DVec3};
use rayon::prelude::*;

use super::edge_weights::EdgeWeights;
use super::rotation::nearest_rotation;

/// The weight of a free vertex's tie to its start, relative to its row of the Laplacian.
const ANCHOR: f64 = 1e-6;

/// Marks a held vertex in [`ArapSolver::row_of`].
const HELD: u32 = u32::MAX;

#[derive(Debug, thiserror::Error)]
pub enum RigidError {
    #[error(
        "the rigid solve got {given} positions for a mesh of {vertices} vertices (a bug in the caller, please report it)"
    )]
    VertexCount { given: usize, vertices: usize },
    #[error(
        "the rigid mode cannot factor this mesh's system ({0:?}): it has degenerate triangles or vertices far outside the rest of it; repair the mesh (merge duplicate vertices, remove zero-area triangles)"
    )]
    Factorization(LltError),
}

/// As-rigid-as-possible solves on one rest mesh, with one set of held vertices: what is built
/// once per set of handle regions. Each [`ArapSolver::solve`] then takes the held vertices'
/// targets and a starting shape.
#[derive(Debug)]
pub struct ArapSolver {
    rest: Vec<DVec3>,
    weights: EdgeWeights,
    /// Each vertex's row in the system, or [`HELD`].
    row_of: Vec<u32>,
    /// The vertex of each row.
    vertex_of_row: Vec<u32>,
    /// Each free vertex's weight of its tie to its start.
    anchor: Vec<f64>,
    factor: faer::sparse::linalg::solvers::Llt<usize, f64>,
    /// Each vertex's rotation from the last solve, where the next one starts fitting.
    rotations: Vec<DQuat>,
}

impl ArapSolver {
    /// Factors the system of the mesh `rest` + `triangles` (which index `rest`) in which the
    /// vertices with `held[i]` stay where each solve puts them.
    pub fn new(rest: &[DVec3], triangles: &[[u32; 3]], held: &[bool]) -> Result<Self, RigidError> {
        if held.len() != rest.len() {
            return Err(RigidError::VertexCount {
                given: held.len(),
                vertices: rest.len(),
            });
        }
        let weights = EdgeWeights::cotangent(rest, triangles);
        let mut row_of = vec![HELD; rest.len()];
        let mut vertex_of_row = Vec::new();
        for (vertex, _) in held.iter().enumerate().filter(|&(_, &held)| !held) {
            row_of[vertex] = vertex_of_row.len() as u32;
            vertex_of_row.push(vertex as u32);
        }
        let mut triplets = Vec::new();
        let mut anchor = Vec::with_capacity(vertex_of_row.len());
        for (row, &vertex) in vertex_of_row.iter().enumerate() {
            let neighbors = weights.of(vertex as usize);
            let diagonal: f64 = neighbors.iter().map(|&(_, w)| w).sum();
            // A vertex on no edge gets a row of its own, tied to its start alone.
            let tie = if diagonal > 0.0 {
                ANCHOR * diagonal
            } else {
                1.0
            };
            anchor.push(tie);
            triplets.push(Triplet::new(row, row, diagonal + tie));
            for &(j, w) in neighbors {
                let column = row_of[j as usize];
                if column != HELD {
                    triplets.push(Triplet::new(row, column as usize, -w));
                }
            }
        }
        let n = vertex_of_row.len();
        let matrix = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &triplets)
            .expect("one entry per row and neighbour, each index below the size");
        let factor = matrix
            .sp_cholesky(Side::Lower)
            .map_err(RigidError::Factorization)?;
        Ok(Self {
            rest: rest.to_vec(),
            weights,
            row_of,
            vertex_of_row,
            anchor,
            factor,
            rotations: vec![DQuat::IDENTITY; rest.len()],
        })
    }

    pub fn vertex_count(&self) -> usize {
        self.rest.len()
    }

    /// `iterations` local and global steps from `positions` (one per vertex: the held ones at
    /// their targets, the free ones where the solve starts, e.g. eq. 2), into `positions`.
    pub fn solve(&mut self, positions: &mut [DVec3], iterations: usize) -> Result<(), RigidError> {
        if positions.len() != self.rest.len() {
            return Err(RigidError::VertexCount {
                given: positions.len(),
                vertices: self.rest.len(),
            });
        }
        let start: Vec<DVec3> = self
            .vertex_of_row
            .iter()
            .map(|&v| positions[v as usize])
            .collect();
        let mut rhs = Mat::<f64>::zeros(self.vertex_of_row.len(), 3);
        for _ in 0..iterations {
            self.fit_rotations(positions);
            self.fill_rhs(positions, &start, &mut rhs);
            self.factor.solve_in_place(rhs.as_mut());
            for (row, &vertex) in self.vertex_of_row.iter().enumerate() {
                positions[vertex as usize] =
                    DVec3::new(rhs[(row, 0)], rhs[(row, 1)], rhs[(row, 2)]);
            }
        }
        Ok(())
    }

    /// The local step: each vertex's rotation, fitted to how its one-ring moved.
    fn fit_rotations(&mut self, positions: &[DVec3]) {
        let (rest, weights) = (&self.rest, &self.weights);
        self.rotations
            .par_iter_mut()
            .enumerate()
            .for_each(|(i, rotation)| {
                let mut covariance = DMat3::ZERO;
                for &(j, w) in weights.of(i) {
                    let before = rest[i] - rest[j as usize];
                    let after = positions[i] - positions[j as usize];
                    covariance +=
                        DMat3::from_cols(after * before.x, after * before.y, after * before.z) * w;
                }
                *rotation = nearest_rotation(&covariance, *rotation);
            });
    }

    /// The global step's right-hand side for the rotations fitted: each free vertex's share of
    /// its edges rotated, its held neighbours, and its tie to `start`.
    fn fill_rhs(&self, positions: &[DVec3], start: &[DVec3], rhs: &mut Mat<f64>) {
        for (row, &vertex) in self.vertex_of_row.iter().enumerate() {
            let i = vertex as usize;
            let mut b = self.anchor[row] * start[row];
            for &(j, w) in self.weights.of(i) {
                let j = j as usize;
                let turned = 0.5
                    * (self.rotations[i] * (self.rest[i] - self.rest[j])
                        + self.rotations[j] * (self.rest[i] - self.rest[j]));
                b += w * turned;
                if self.row_of[j] == HELD {
                    b += w * positions[j];
                }
            }
            rhs[(row, 0)] = b.x;
            rhs[(row, 1)] = b.y;
            rhs[(row, 2)] = b.z;
        }
    }

    /// The as-rigid-as-possible energy of `positions` for the rotations of the last solve.
    #[cfg(test)]
    pub(super) fn energy(&mut self, positions: &[DVec3]) -> f64 {
        self.fit_rotations(positions);
        (0..self.rest.len())
            .map(|i| {
                self.weights
                    .of(i)
                    .iter()
                    .map(|&(j, w)| {
                        let j = j as usize;
                        let target = self.rotations[i] * (self.rest[i] - self.rest[j]);
                        w * ((positions[i] - positions[j]) - target).length_squared()
                    })
                    .sum::<f64>()
            })
            .sum()
    }
}
