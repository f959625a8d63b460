//! The posing engine: a mesh, its control points and a pose turned into the positions and
//! normals on screen, written once for the editor, the command line, the bench and the tests.
//!
//! - [`PosedMesh`] (`posed_mesh`) owns what is derived from the rest state (vertex order,
//!   coordinates, normals' patches, drag, picking) and its operations: build, [`Edit`], pose,
//!   pick, read back in file order. Built from a [`Scene`](crate::Scene) with
//!   [`PosedMesh::for_scene`], in the scene's coordinate mode.
//! - `shapes`: whole shapes in file order ([`AnimationShapes`]), what an animation export writes.
//! - [`Edit`] (`edit`): the edits of a rest state, found between two states, and what each
//!   changed ([`Edited`]).
//! - [`Frame`] (`frame`): the caller's positions and normals, and which pose they show.
//! - `drag`: eq. 2 while a few points move (the frame drawn before plus their columns times
//!   their displacements), with the normals' polynomial sums.
//! - `picking`: rays against the shape a frame shows.

mod drag;
mod edit;
mod frame;
mod picking;
mod posed_mesh;
mod shapes;

pub use crate::deformer::{PointKind, Timings};
pub use crate::normals::vertex_normals;
pub use crate::packed_normal::{PACKED_Z, PackedNormal, unpack_normal};
pub use crate::partition::POOR_QUALITY as POOR_CELL_QUALITY;
pub use crate::ray::{Hit, PARALLEL_COSINE, Ray};
pub use crate::rigid::{ArapSolver, RigidError};
pub use crate::vertex_order::VertexOrder;
pub use drag::MAX_DRAG_POINTS;
pub use edit::{Edit, Edited};
pub use frame::Frame;
pub use posed_mesh::{BuildOptions, Drawn, Posed, PosedMesh, Summation};
pub use shapes::{AnimationShapes, KeyShape, Shape};

#[cfg(test)]
mod tests;
