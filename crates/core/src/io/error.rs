//! The one error type of mesh reading and writing. Every variant names the file, what is wrong
//! and what the user can do about it, because these messages end up in the editor's status bar.

use std::fmt;
use std::io;
use std::path::PathBuf;

use super::MeshFormat;
use super::format::extension_list;

#[derive(Debug, thiserror::Error)]
pub enum MeshIoError {
    #[error(
        "{}: unknown mesh file extension {extension:?}; use one of {}",
        file.display(),
        extension_list(MeshFormat::ALL)
    )]
    UnknownExtension { file: PathBuf, extension: String },

    #[error(
        "cannot read {}: {source}; check that the file exists and is readable",
        file.display()
    )]
    Read {
        file: PathBuf,
        #[source]
        source: io::Error,
    },

    #[error("{} is {kind}, not a file; give the path of a mesh file", file.display())]
    NotAFile { file: PathBuf, kind: &'static str },

    #[error(
        "cannot write {}: {source}; check that the folder exists and is writable",
        file.display()
    )]
    Write {
        file: PathBuf,
        #[source]
        source: io::Error,
    },

    #[error(
        "{} is not a valid {format} file: {detail}; repair it or export it again",
        file.display()
    )]
    Malformed {
        file: PathBuf,
        format: MeshFormat,
        detail: String,
    },

    #[error(
        "{} is truncated: {detail}; the {format} file was cut short (interrupted copy or download), get a complete copy",
        file.display()
    )]
    Truncated {
        file: PathBuf,
        format: MeshFormat,
        detail: String,
    },

    #[error("{} uses {feature}, which cagefree does not read; {fix}", file.display())]
    Unsupported {
        file: PathBuf,
        feature: String,
        fix: String,
    },

    #[error(
        "{} refers to the file {uri:?}, outside the glTF's folder; like glTF viewers, cagefree reads only files in the glTF's folder or below it: move the file there and give its relative path",
        file.display()
    )]
    UriOutsideFolder { file: PathBuf, uri: String },

    #[error(
        "{}, {place}: vertex index {index} is past the last vertex (the mesh has {vertex_count} vertices, numbered from {first_index}); fix that face's indices",
        file.display()
    )]
    IndexOutOfRange {
        file: PathBuf,
        /// Where the face is: the file's line, or its face or triangle number.
        place: Place,
        /// The index as the file writes it.
        index: i64,
        vertex_count: usize,
        /// 1 for OBJ, 0 for the other formats and for meshes in memory.
        first_index: u8,
    },

    #[error(
        "{}: vertex {vertex} (counting from 0) has a non-finite coordinate {position:?}; remove or repair that vertex",
        file.display()
    )]
    NonFiniteCoordinate {
        file: PathBuf,
        vertex: usize,
        position: [f64; 3],
    },

    #[error(
        "{}: vertex {vertex} (counting from 0) lies at {position:?}, outside the range of the 32-bit floats {format} stores (±3.4e38); write {}, which keep 64-bit coordinates",
        file.display(),
        extension_list(MeshFormat::ALL.into_iter().filter(|f| !f.stores_f32()))
    )]
    OutsideF32Range {
        file: PathBuf,
        format: MeshFormat,
        vertex: usize,
        position: [f64; 3],
    },

    #[error(
        "{} contains no vertices; choose a file that contains a triangle mesh",
        file.display()
    )]
    NoVertices { file: PathBuf },

    #[error(
        "{} contains no triangles (a point cloud or line set cannot be deformed as a surface); export the surface as triangles or polygons",
        file.display()
    )]
    NoTriangles { file: PathBuf },

    #[error(
        "{} has {count} vertices, more than 32-bit indices address; simplify the mesh first",
        file.display()
    )]
    TooManyVertices { file: PathBuf, count: usize },

    #[error(
        "{}: {format} files cannot store vertex colours; write {} to keep colours",
        file.display(),
        extension_list(MeshFormat::ALL.into_iter().filter(|f| f.holds_vertex_colors()))
    )]
    ColorsUnsupported { file: PathBuf, format: MeshFormat },

    #[error(
        "{}: got {colors} vertex colours for {vertices} vertices; pass exactly one colour per vertex",
        file.display()
    )]
    ColorCountMismatch {
        file: PathBuf,
        colors: usize,
        vertices: usize,
    },

    #[error(
        "{}: the mesh is too large for {format} ({detail}); write .ply or .obj instead",
        file.display()
    )]
    TooLargeToWrite {
        file: PathBuf,
        format: MeshFormat,
        detail: String,
    },

    #[error(
        "{}: an animation needs at least one key; add a key before exporting",
        file.display()
    )]
    NoKeys { file: PathBuf },

    #[error(
        "{}: key {key} is at {time_s} s{}, which glTF's 32-bit float times cannot hold in order; give the keys times of 0 s or later, further apart",
        file.display(),
        previous.map_or_else(String::new, |(key, time_s)| format!(", after key {key} at {time_s} s"))
    )]
    KeyTime {
        file: PathBuf,
        key: usize,
        time_s: f64,
        previous: Option<(usize, f64)>,
    },

    #[error(
        "{}: key {key} has {positions} positions for the {vertices} vertices of the mesh; give one position per vertex",
        file.display()
    )]
    KeyVertexCount {
        file: PathBuf,
        key: usize,
        positions: usize,
        vertices: usize,
    },

    #[error(
        "{}: {} has {count} {what} for the {vertices} vertices of the mesh; give one per vertex (PosedMesh::animation_shapes makes the shapes so)",
        file.display(),
        key.map_or_else(|| "the rest shape".to_owned(), |key| format!("key {key}"))
    )]
    ShapeCount {
        file: PathBuf,
        /// `None`: the rest shape.
        key: Option<usize>,
        what: &'static str,
        count: usize,
        vertices: usize,
    },

    #[error(
        "{}: key {key} (at {time_s} s) puts vertex {vertex} (counting from 0), or its displacement from rest, beyond the ±3.4e38 that glTF's 32-bit floats hold; scale the scene down, or move the control points less far",
        file.display()
    )]
    KeyOutsideF32 {
        file: PathBuf,
        key: usize,
        time_s: f64,
        vertex: usize,
    },
}

impl MeshIoError {
    /// [`MeshIoError::Malformed`] at line `line` of a text file.
    pub(super) fn malformed_line(
        file: &std::path::Path,
        format: MeshFormat,
        line: usize,
        detail: &str,
    ) -> Self {
        Self::Malformed {
            file: file.to_owned(),
            format,
            detail: format!("{}: {detail}", Place::Line(line)),
        }
    }
}

/// Where in a mesh file a face is, in the file's own terms.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Place {
    /// A line of a text file, counting from 1 as editors do.
    Line(usize),
    /// A face of the file (PLY), counting from 0 as the format does.
    Face(usize),
    /// A triangle after polygons are split (glTF, meshes in memory), counting from 0.
    Triangle(usize),
}

impl fmt::Display for Place {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Line(line) => write!(f, "line {line}"),
            Self::Face(face) => write!(f, "face {face} (counting from 0)"),
            Self::Triangle(triangle) => write!(f, "triangle {triangle} (counting from 0)"),
        }
    }
}
