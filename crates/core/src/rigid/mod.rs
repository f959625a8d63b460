//! As-rigid-as-possible surface deformation (Sorkine and Alexa, "As-Rigid-As-Possible Surface
//! Modeling", 2007): the mesh's vertices move so that every vertex's one-ring turns as one
//! rotation, as far as the vertices held in place allow. What eq. 2 cannot do: a rotated part
//! carries the surface around it rotated, instead of translated part of the way.
//!
//! - `edge_weights`: the cotangent weights of the edges, floored so the system stays positive
//!   definite on meshes with obtuse triangles.
//! - `rotation`: the rotation nearest a 3x3 matrix, warm-started from the last one.
//! - `solver`: [`ArapSolver`], the system factored once per set of held vertices (sparse
//!   Cholesky, `faer`), then local and global steps.

mod edge_weights;
mod rotation;
mod solver;

pub use solver::{ArapSolver, RigidError};

#[cfg(test)]
mod tests;
