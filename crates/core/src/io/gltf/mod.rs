//! glTF 2.0, as `.gltf` (JSON, buffers as data URIs or files in its folder) or `.glb`, in and
//! out.
//!
//! Reads every triangle primitive (triangles, strips, fans) of every mesh in the default scene
//! (the first scene when none is marked default), with node transforms applied. The vertices are
//! the concatenation of the primitives' vertices in depth-first node order.
//!
//! The gltf crate parses and validates the JSON and the GLB container; accessor data is read
//! with checked arithmetic because the crate's own accessor iterators assume a valid file (they
//! subtract 1 from `count` and trust offsets) and would panic on a corrupt one.
//!
//! The parts: `read` parses the document or container, loads its buffers and walks the scene's
//! nodes; `primitives` reads each primitive's triangles from its accessors, with that checked
//! arithmetic; `write` writes a mesh as one document, with a builder of documents with one
//! binary buffer; `animation` writes a keyed animation as morph targets with that builder.

mod animation;
mod primitives;
mod read;
mod write;

pub(super) use animation::write as write_animation;
pub(super) use read::read;
pub(super) use write::write;

/// The first bytes of a GLB container.
const GLB_MAGIC: &[u8; 4] = b"glTF";
/// A GLB container's header: magic, version, total length.
const GLB_HEADER_BYTES: usize = 12;
