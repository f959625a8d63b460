//! cagefree-core: the headless half of cagefree.
//!
//! Implements "Cage-free Spatial Deformations" (Cerveró, Vinacua, Brunet, GRAPP 2013): free
//! control points, two nested convex partitions of their hull, generalized barycentric
//! coordinates per mesh vertex (eq. 6) and the deformation `p' = Σ q'_i α_i(p)` (eq. 2).

pub mod io;
pub mod mesh;

pub use mesh::Mesh;
