//! The coordinates a posing engine computes and how dragged points drive them: the choices a
//! scene makes ([`CoordinateMode`], [`HandleMode`], the smooth mode's [`Locality`]).
//!
//! The coordinate types are named by what they cover, per mode:
//!
//! | | one point | a whole mesh |
//! |---|---|---|
//! | paper (eq. 6) | `HullMvc` + the point's cell | `PaperMeshCoordinates` (`paper`) |
//! | smooth (LME) | `SmoothPointCoordinates` | `SmoothMeshCoordinates` (`crate::smooth`) |
//! | either | | `MeshCoordinates` (`mesh`) |
//!
//! They are the engine's insides: a caller reads coordinates through
//! [`PosedMesh`](crate::posing::PosedMesh) (`dense_coordinates_in_file_order`,
//! `column_in_file_order`, `column_f32_into`).

mod handles;
pub(crate) mod mesh;
mod mode;
pub(crate) mod paper;

pub use crate::smooth::locality::MAX_LOCALITY;
pub use crate::smooth::{DEFAULT_LOCALITY, Locality, SmoothError};
pub use handles::HandleMode;
pub use mesh::CoordinateBuffers;
pub use mode::CoordinateMode;

/// The registers the hull's mean value coordinates are computed on, picked at run time for
/// this CPU (`AVX-512 f32`, `AVX2+FMA f32` or `scalar f64`): they set much of the speed of a
/// build, so figures from different machines are compared knowing it.
pub fn hull_kernel() -> &'static str {
    crate::mvc_batch::single_precision_kernel()
}
