//! cagefree-core: the headless half of cagefree.
//!
//! Implements "Cage-free Spatial Deformations" (Cerveró, Vinacua, Brunet, GRAPP 2013): free
//! control points, two nested convex partitions of their hull, generalized barycentric
//! coordinates per mesh vertex (eq. 6) and the deformation `p' = Σ q'_i α_i(p)` (eq. 2).

#[cfg(target_arch = "x86_64")]
mod angle_over_sine;
pub mod animation;
pub mod atomic_file;
pub mod block;
mod buffer_pool;
pub mod bvh;
pub mod control_point_layouts;
pub mod coordinate_mode;
pub mod coordinates;
pub mod deformer;
pub mod error;
mod first_where;
pub mod handles;
pub mod hull;
mod incidence;
pub mod io;
#[cfg(target_arch = "x86_64")]
mod lanes;
pub mod mesh;
pub mod mesh_coordinates;
mod morton;
pub mod mvc;
pub mod mvc_batch;
pub mod normalized_frame;
pub mod normals;
pub mod packed_normal;
pub mod partition;
pub mod point_insertion;
pub mod posing;
pub mod predicates;
pub mod ray;
pub mod scene;
pub mod smooth;
#[cfg(test)]
mod tests;
pub mod tetrahedron;
pub mod validation_error;
pub mod vertex_order;

pub use animation::Animation;
pub use coordinate_mode::CoordinateMode;
pub use coordinates::Coordinates;
pub use deformer::{Change, ChangedVertices, Deformer, PointKind, Timings};
pub use error::{CageError, ContractError};
pub use handles::HandleMode;
pub use mesh::Mesh;
pub use mesh_coordinates::MeshCoordinates;
pub use posing::PosedMesh;
pub use scene::{ControlPoint, Scene};
