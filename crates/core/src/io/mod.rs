//! Mesh file formats. Kept apart from the math modules: nothing in the geometry depends on them.
//!
//! Every reader keeps the file's vertices in the file's order and count (no welding), so row `i`
//! of the coordinate matrix is vertex `i` of the file. STL, which shares no vertices between
//! triangles, is the exception: it is welded on exact positions, in first-occurrence order.
//! Every mesh read or written passes the same checks (`validate_mesh`), so no reader returns an
//! empty mesh, a NaN or a dangling index.

mod error;
mod format;
mod gltf;
mod gltf_animation;
mod obj;
mod off;
mod ply;
pub mod scene;
mod scene_animation;
mod stl;
mod validate;

use std::io::{self, Write};
use std::path::Path;

pub use error::MeshIoError;
pub use format::MeshFormat;

use crate::Mesh;
use crate::animation::KeyShape;
use crate::atomic_file::write_atomically;
use validate::validate_mesh;

/// Reads a mesh file, choosing the format by the (case-insensitive) extension. A `.gltf` file's
/// external buffers are looked up next to it.
pub fn read_mesh(path: &Path) -> Result<Mesh, MeshIoError> {
    let format = MeshFormat::from_path(path)?;
    let file = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|source| MeshIoError::Read {
        file: file.clone(),
        source,
    })?;
    read_validated(&bytes, format, &file, path.parent())
}

/// Reads a mesh from memory; `name` is what error messages call it. A `.gltf` document read this
/// way must embed its buffers (data URIs), since there is no folder to look in.
pub fn read_mesh_bytes(bytes: &[u8], format: MeshFormat, name: &str) -> Result<Mesh, MeshIoError> {
    read_validated(bytes, format, name, None)
}

fn read_validated(
    bytes: &[u8],
    format: MeshFormat,
    file: &str,
    folder: Option<&Path>,
) -> Result<Mesh, MeshIoError> {
    let mesh = match format {
        MeshFormat::Obj => obj::read(bytes, file)?,
        MeshFormat::Ply => ply::read(bytes, file)?,
        MeshFormat::Gltf | MeshFormat::Glb => gltf::read(bytes, format, file, folder)?,
        MeshFormat::Stl => stl::read(bytes, file)?,
        MeshFormat::Off => off::read(bytes, file)?,
    };
    validate_mesh(&mesh, file)?;
    Ok(mesh)
}

/// Writes a mesh file, choosing the format by the (case-insensitive) extension: OBJ, binary PLY,
/// GLB or binary STL. `vertex_colors` (one sRGB colour per vertex) needs PLY or GLB.
///
/// The file is written to a temporary file in the same folder and then renamed over `path`, so
/// a crash or a full disk never leaves half a file behind.
pub fn write_mesh(
    path: &Path,
    mesh: &Mesh,
    vertex_colors: Option<&[[u8; 3]]>,
) -> Result<(), MeshIoError> {
    let format = MeshFormat::from_path(path)?;
    let file = path.display().to_string();
    if let Some(colors) = vertex_colors {
        if !format.holds_vertex_colors() {
            return Err(MeshIoError::ColorsUnsupported { file, format });
        }
        if colors.len() != mesh.vertex_count() {
            return Err(MeshIoError::ColorCountMismatch {
                file,
                colors: colors.len(),
                vertices: mesh.vertex_count(),
            });
        }
    }
    validate_mesh(mesh, &file)?;
    match format {
        MeshFormat::Obj => write_file(path, &file, |out| obj::write(out, mesh, &file)),
        MeshFormat::Ply => write_file(path, &file, |out| {
            ply::write(out, mesh, vertex_colors, &file)
        }),
        MeshFormat::Glb => write_file(path, &file, |out| {
            gltf::write_glb(out, mesh, vertex_colors, &file)
        }),
        MeshFormat::Stl => write_file(path, &file, |out| stl::write(out, mesh, &file)),
        MeshFormat::Gltf | MeshFormat::Off => Err(MeshIoError::WriteUnsupported { file, format }),
    }
}

/// Writes an animation as one GLB: the `rest` mesh, one morph target per key with the key's
/// shape, and an animation that blends them linearly at the key times (see
/// [`gltf_animation`]). Written atomically, as [`write_mesh`] writes.
pub fn write_shape_animation(
    path: &Path,
    rest: &Mesh,
    keys: &[KeyShape],
) -> Result<(), MeshIoError> {
    let file = path.display().to_string();
    validate_mesh(rest, &file)?;
    write_file(path, &file, |out| {
        gltf_animation::write(out, rest, keys, &file)
    })
}

/// Runs a format writer inside [`write_atomically`], whose own failures (temporary file, sync,
/// rename) are I/O errors while the writer's are already [`MeshIoError`]s.
fn write_file(
    path: &Path,
    file: &str,
    write: impl FnOnce(&mut dyn Write) -> Result<(), MeshIoError>,
) -> Result<(), MeshIoError> {
    enum Failure {
        Io(io::Error),
        Mesh(MeshIoError),
    }
    impl From<io::Error> for Failure {
        fn from(error: io::Error) -> Self {
            Self::Io(error)
        }
    }
    write_atomically(path, |out| write(out).map_err(Failure::Mesh)).map_err(|failure| match failure
    {
        Failure::Io(error) => write_failed(file)(error),
        Failure::Mesh(error) => error,
    })
}

/// Wraps an I/O error of writing `file`.
fn write_failed(file: &str) -> impl Fn(io::Error) -> MeshIoError + '_ {
    move |source| MeshIoError::Write {
        file: file.to_owned(),
        source,
    }
}
