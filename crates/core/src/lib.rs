//! cagefree-core: the headless half of cagefree.
//!
//! Implements "Cage-free Spatial Deformations" (Cerveró, Vinacua, Brunet, GRAPP 2013): free
//! control points, two nested convex partitions of their hull, generalized barycentric
//! coordinates per mesh vertex (eq. 6) and the deformation `p' = Σ q'_i α_i(p)` (eq. 2).
//!
//! Load a mesh, place points, pose it, save it:
//!
//! ```
//! use std::path::Path;
//! use std::sync::Arc;
//!
//! use cagefree_core::io::{read_mesh, write_mesh};
//! use cagefree_core::{BuildOptions, PosedMesh, Scene};
//! use glam::DVec3;
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let teapot = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/teapot.obj");
//! let mesh = read_mesh(&teapot)?;
//! // Eight points around the mesh (its hull, partition 0), and one inside that splits it.
//! let mut scene = Scene::with_surrounding_points(Arc::new(mesh));
//! let (lo, hi) = scene.mesh.bounds().expect("the teapot has vertices");
//! scene.push_point((lo + hi) / 2.0)?;
//! // The partitions and every vertex's coordinates (eq. 6), computed once per rest state.
//! let engine = PosedMesh::for_scene(&scene, &BuildOptions::default())?;
//! // Drag the interior point up; eq. 2 carries the mesh along.
//! scene.control_points[8].deformed += DVec3::Y * 0.2 * (hi - lo).y;
//! let posed = engine.deformed_mesh(&scene.deformed_points(), scene.handles)?;
//! assert_eq!(posed.vertex_count(), scene.mesh.vertex_count());
//! write_mesh(&std::env::temp_dir().join("cagefree-posed-teapot.obj"), &posed, None)?;
//! # Ok(())
//! # }
//! ```
//!
//! The modules, in the order a caller meets them: [`mesh`] (a triangle mesh), [`io`] (mesh
//! and scene files), [`scene`] (the data a user edits: a mesh, control points, modes, keys),
//! [`posing`] (the engine that poses a scene, frame by frame), [`coordinates`] (the choices
//! of coordinates and handles) and [`error`] (why points cannot carry a deformation).

#[cfg(target_arch = "x86_64")]
mod angle_over_sine;
mod animation;
mod atomic_file;
mod block;
mod buffer_pool;
mod bvh;
mod control_point_layouts;
pub mod coordinates;
mod deformer;
pub mod error;
mod first_where;
mod hull;
mod incidence;
pub mod io;
#[cfg(target_arch = "x86_64")]
mod lanes;
pub mod mesh;
mod morton;
mod mvc;
mod mvc_batch;
mod normalized_frame;
mod normals;
mod packed_normal;
mod partition;
mod point_insertion;
pub mod posing;
mod predicates;
mod ray;
mod rigid;
pub mod scene;
mod smooth;
mod tetrahedron;
mod validation_error;
mod vertex_order;

#[cfg(test)]
mod tests;
/// The engine's insides under short names, for the crate's own tests.
#[cfg(test)]
use deformer::{ChangedVertices, Deformer, PointKind};

pub use coordinates::{CoordinateMode, HandleMode, Locality};
pub use error::{ContractError, DeformationError};
pub use mesh::Mesh;
pub use posing::{BuildOptions, Frame, PosedMesh};
pub use scene::{Animation, ControlPoint, PoseKey, Scene};

/// The crate's insides, for its kernel benchmarks (`benches/kernels.rs`, built with
/// `--features internals`): not part of the API, and changed without notice.
#[cfg(feature = "internals")]
#[doc(hidden)]
pub mod internals {
    pub use crate::block::{BLOCK, BlockPoints, BlockRow};
    pub use crate::control_point_layouts::benchmark_points;
    pub use crate::coordinates::paper::PaperMeshCoordinates;
    pub use crate::deformer::Deformer;
    pub use crate::hull::ConvexHull;
    pub use crate::mvc::HullMvc;
    pub use crate::mvc_batch::{BatchScratch, single_precision_kernel};
}
