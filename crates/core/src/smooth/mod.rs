//! Smooth mode (beyond the paper, issue 20): C∞ coordinates for free control points.
//!
//! The paper's coordinates are only C0 across the faces of partition 1. Here the partition-1
//! term of eq. 6 is replaced by the local maximum-entropy coordinates of Arroyo and Ortiz
//! (2006) over all control points:
//!
//! ```text
//! α(p)     = ½ mvc_hull(p) + ½ lme(p)                       (inside the hull)
//! lme_a(p) = exp(−β |p − q_a|² + λ*·(p − q_a)) / Z,  λ* = argmin_λ log Z,  β = γ / h̄²
//! ```
//!
//! positive, a partition of unity, linearly precise, C∞ inside the hull and independent of the
//! points' order (no partition at all). They need no partition, so they are built from the hull
//! and the points alone.
//!
//! - [`locality`]: `β` from `γ` and the points' spacing.
//! - [`newton`]: one point's dual problem, Newton's method with a line search, and the bound
//!   that certifies its result.
//! - [`hull_faces`]: the hull's planar facets, the smallest face near a point, the nearest
//!   point of the hull.
//! - [`lme`]: the coordinates at one point, the boundary's limits included.
//! - [`kernel`] and [`lme_batch`]: the SIMD kernel for blocks of points, and its dispatch.
//! - [`coordinates`]: `α`, and its extension outside the hull.
//! - [`weights`]: `α` of every mesh vertex, stored for eq. 2.
//! - [`handles`]: interpolating handles.
//! - [`mesh`]: all of it for one mesh, as the posing engine holds it.

pub mod coordinates;
pub mod error;
#[cfg(target_arch = "x86_64")]
mod exp;
pub mod handles;
mod hull_faces;
#[cfg(target_arch = "x86_64")]
mod kernel;
pub mod lme;
pub mod lme_batch;
pub mod locality;
pub mod mesh;
pub mod newton;
#[cfg(test)]
mod tests;
pub mod weights;

#[cfg(test)]
pub use coordinates::{SmoothPointCoordinates, SmoothScratch};
pub use error::SmoothError;
#[cfg(test)]
pub use lme::{LmeScratch, LocalMaxEntropy};
pub use locality::{DEFAULT_LOCALITY, Locality};
pub use mesh::SmoothMeshCoordinates;
#[cfg(test)]
pub use newton::Solution;
pub use weights::SmoothWeightBuffers;
#[cfg(test)]
pub use weights::SmoothWeightRows;
