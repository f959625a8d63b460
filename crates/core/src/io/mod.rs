//! Mesh file formats. Kept apart from the math modules: nothing in the geometry depends on them.
//!
//! Every reader keeps the file's vertices in the file's order and count (no welding), so row `i`
//! of the coordinate matrix is vertex `i` of the file. STL, which shares no vertices between
//! triangles, is the exception: it is welded on exact positions, in first-occurrence order.
//! Every mesh read or written passes the same checks (`validate_mesh`), so no reader returns an
//! empty mesh, a NaN or a dangling index.
//!
//! Files are streamed, not read whole, and only regular files are opened. Each reader stops where
//! the format says the data ends (the counts of PLY, OFF and binary STL, a GLB's length, the end
//! of a glTF's JSON, a buffer's `byteLength`) and ignores what follows; OBJ and ascii STL, which
//! have no counts, are read to the end, and a NUL byte in them is refused as binary data. No
//! count in a header reserves more memory than the file's size can hold.

mod error;
mod format;
mod gltf;
mod input_file;
mod lines;
mod obj;
mod off;
mod ply;
mod scene;
mod scene_animation;
mod stl;
mod validate;

use std::io::{self, BufRead, BufReader, Write};
use std::path::{Path, PathBuf};

pub use crate::atomic_file::{remove_unfinished, write_atomically};
pub use error::{MeshIoError, Place};
pub use format::MeshFormat;
pub use scene::{SCENE_VERSION, SceneError, SceneRead, read_scene, write_scene};

use crate::Mesh;
use crate::posing::AnimationShapes;
use input_file::{OpenError, open_regular_file};
use validate::{validate_f32_range, validate_mesh};

/// Reads a mesh file, choosing the format by the (case-insensitive) extension. A `.gltf` file's
/// external buffers are looked up in its folder.
pub fn read_mesh(path: &Path) -> Result<Mesh, MeshIoError> {
    read_mesh_and_inputs(path).map(|(mesh, _)| mesh)
}

/// Reads a mesh file like [`read_mesh`], and lists every file the mesh is made of: `path`
/// itself, then for glTF the buffer and image files its URIs name. A command that writes
/// refuses an output path among them, so that it never overwrites what it reads.
///
/// Only regular files are read (a FIFO, a device or a folder is refused), and each reader stops
/// where the format says the data ends, so memory follows the mesh, not the file.
pub fn read_mesh_and_inputs(path: &Path) -> Result<(Mesh, Vec<PathBuf>), MeshIoError> {
    let format = MeshFormat::from_path(path)?;
    let (file, file_bytes) = open_regular_file(path).map_err(open_failed(path))?;
    let mut reader = BufReader::with_capacity(1 << 16, file);
    let (mesh, mut inputs) = read_validated(&mut reader, file_bytes, format, path, path.parent())?;
    inputs.insert(0, path.to_owned());
    Ok((mesh, inputs))
}

/// Reads a mesh from memory; `name` is what error messages call it. A `.gltf` document read this
/// way must embed its buffers (data URIs), since there is no folder to look in.
pub fn read_mesh_bytes(bytes: &[u8], format: MeshFormat, name: &str) -> Result<Mesh, MeshIoError> {
    let mut reader = io::Cursor::new(bytes);
    read_validated(
        &mut reader,
        bytes.len() as u64,
        format,
        Path::new(name),
        None,
    )
    .map(|(mesh, _)| mesh)
}

/// Parses `input` (of `input_bytes` bytes in all) and validates the mesh; also returns the
/// external files a glTF document names.
fn read_validated(
    input: &mut dyn BufRead,
    input_bytes: u64,
    format: MeshFormat,
    file: &Path,
    folder: Option<&Path>,
) -> Result<(Mesh, Vec<PathBuf>), MeshIoError> {
    let (mesh, external_files) = match format {
        MeshFormat::Obj => (obj::read(input, file)?, Vec::new()),
        MeshFormat::Ply => (ply::read(input, input_bytes, file)?, Vec::new()),
        MeshFormat::Gltf | MeshFormat::Glb => gltf::read(input, input_bytes, format, file, folder)?,
        MeshFormat::Stl => (stl::read(input, input_bytes, file)?, Vec::new()),
        MeshFormat::Off => (off::read(input, input_bytes, file)?, Vec::new()),
    };
    validate_mesh(&mesh, file)?;
    Ok((mesh, external_files))
}

/// Wraps a failure to open the mesh file (or a glTF buffer file) at `path`.
fn open_failed(path: &Path) -> impl Fn(OpenError) -> MeshIoError + '_ {
    move |error| match error {
        OpenError::Io(source) => MeshIoError::Read {
            file: path.to_owned(),
            source,
        },
        OpenError::NotAFile(kind) => MeshIoError::NotAFile {
            file: path.to_owned(),
            kind,
        },
    }
}

/// Writes a mesh file, choosing the format by the (case-insensitive) extension: OBJ, binary PLY,
/// glTF (data embedded), GLB, binary STL or OFF. `vertex_colors` (one sRGB colour per vertex)
/// needs PLY, glTF or GLB.
///
/// Nothing is written when the mesh fails the checks, among them a coordinate beyond the range
/// of the `f32`s that glTF and STL store. The file is written to a temporary file in the same
/// folder and then renamed over `path`, so a crash, a full disk or an interrupt never leaves half
/// a file behind.
pub fn write_mesh(
    path: &Path,
    mesh: &Mesh,
    vertex_colors: Option<&[[u8; 3]]>,
) -> Result<(), MeshIoError> {
    let format = MeshFormat::from_path(path)?;
    let file = path;
    if let Some(colors) = vertex_colors {
        if !format.holds_vertex_colors() {
            return Err(MeshIoError::ColorsUnsupported {
                file: file.to_owned(),
                format,
            });
        }
        if colors.len() != mesh.vertex_count() {
            return Err(MeshIoError::ColorCountMismatch {
                file: file.to_owned(),
                colors: colors.len(),
                vertices: mesh.vertex_count(),
            });
        }
    }
    validate_mesh(mesh, file)?;
    validate_f32_range(mesh, format, file)?;
    match format {
        MeshFormat::Obj => write_file(path, |out| obj::write(out, mesh, file)),
        MeshFormat::Ply => write_file(path, |out| ply::write(out, mesh, vertex_colors, file)),
        MeshFormat::Gltf | MeshFormat::Glb => write_file(path, |out| {
            gltf::write(out, mesh, vertex_colors, format, file)
        }),
        MeshFormat::Stl => write_file(path, |out| stl::write(out, mesh, file)),
        MeshFormat::Off => write_file(path, |out| off::write(out, mesh, file)),
    }
}

/// Writes an animation as one GLB: the `rest` mesh with its normals, one morph target per key
/// with the key's shape, and an animation that blends them linearly at the key times (see
/// `gltf/animation.rs`); `shapes` from [`PosedMesh::animation_shapes`](crate::PosedMesh::animation_shapes).
/// Written atomically, as [`write_mesh`] writes.
pub fn write_shape_animation(
    path: &Path,
    rest: &Mesh,
    shapes: &AnimationShapes,
) -> Result<(), MeshIoError> {
    validate_mesh(rest, path)?;
    validate_f32_range(rest, MeshFormat::Glb, path)?;
    write_file(path, |out| gltf::write_animation(out, rest, shapes, path))
}

/// Runs a format writer inside [`write_atomically`], whose own failures (temporary file, sync,
/// rename) are I/O errors while the writer's are already [`MeshIoError`]s.
fn write_file(
    path: &Path,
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
        Failure::Io(error) => write_failed(path)(error),
        Failure::Mesh(error) => error,
    })
}

/// Wraps an I/O error of writing `file`.
fn write_failed(file: &Path) -> impl Fn(io::Error) -> MeshIoError + '_ {
    move |source| MeshIoError::Write {
        file: file.to_owned(),
        source,
    }
}
