//! The one error type of mesh reading and writing. Every variant names the file, what is wrong
//! and what the user can do about it, because these messages end up in the editor's status bar.

use std::io;

use super::MeshFormat;

#[derive(Debug, thiserror::Error)]
pub enum MeshIoError {
    #[error(
        "{file}: unknown mesh file extension {extension:?}; use one of .obj, .ply, .gltf, .glb, .stl, .off"
    )]
    UnknownExtension { file: String, extension: String },

    #[error("cannot read {file}: {source}; check that the file exists and is readable")]
    Read {
        file: String,
        #[source]
        source: io::Error,
    },

    #[error("cannot write {file}: {source}; check that the folder exists and is writable")]
    Write {
        file: String,
        #[source]
        source: io::Error,
    },

    #[error("{file} is not a valid {format} file: {detail}; repair it or export it again")]
    Malformed {
        file: String,
        format: MeshFormat,
        detail: String,
    },

    #[error(
        "{file} is truncated: {detail}; the {format} file was cut short (interrupted copy or download), get a complete copy"
    )]
    Truncated {
        file: String,
        format: MeshFormat,
        detail: String,
    },

    #[error("{file} uses {feature}, which cagefree does not read; {fix}")]
    Unsupported {
        file: String,
        feature: String,
        fix: String,
    },

    #[error(
        "{file}: triangle {triangle} refers to vertex {index} (counting from 0), but there are only {vertex_count} vertices; fix the face indices"
    )]
    IndexOutOfRange {
        file: String,
        triangle: usize,
        index: i64,
        vertex_count: usize,
    },

    #[error(
        "{file}: vertex {vertex} has a non-finite coordinate {position:?}; remove or repair that vertex"
    )]
    NonFiniteCoordinate {
        file: String,
        vertex: usize,
        position: [f64; 3],
    },

    #[error("{file} contains no vertices; choose a file that contains a triangle mesh")]
    NoVertices { file: String },

    #[error(
        "{file} contains no triangles (a point cloud or line set cannot be deformed as a surface); export the surface as triangles or polygons"
    )]
    NoTriangles { file: String },

    #[error(
        "{file} has {count} vertices, more than 32-bit indices address; simplify the mesh first"
    )]
    TooManyVertices { file: String, count: usize },

    #[error(
        "{file}: {format} files cannot store vertex colours; write .ply or .glb to keep colours"
    )]
    ColorsUnsupported { file: String, format: MeshFormat },

    #[error(
        "{file}: got {colors} vertex colours for {vertices} vertices; pass exactly one colour per vertex"
    )]
    ColorCountMismatch {
        file: String,
        colors: usize,
        vertices: usize,
    },

    #[error(
        "{file}: cagefree does not write {format} files; write .obj, .ply, .glb or .stl instead"
    )]
    WriteUnsupported { file: String, format: MeshFormat },

    #[error("{file}: the mesh is too large for {format} ({detail}); write .ply or .obj instead")]
    TooLargeToWrite {
        file: String,
        format: MeshFormat,
        detail: String,
    },

    #[error("{file}: an animation needs at least one key; add a key before exporting")]
    NoKeys { file: String },

    #[error(
        "{file}: key {key} is at {time_s} s{}, which glTF's 32-bit float times cannot hold in order; give the keys times of 0 s or later, further apart",
        previous.map_or_else(String::new, |(key, time_s)| format!(", after key {key} at {time_s} s"))
    )]
    KeyTime {
        file: String,
        key: usize,
        time_s: f64,
        previous: Option<(usize, f64)>,
    },

    #[error(
        "{file}: key {key} has {positions} positions for the {vertices} vertices of the mesh; give one position per vertex"
    )]
    KeyVertexCount {
        file: String,
        key: usize,
        positions: usize,
        vertices: usize,
    },

    #[error(
        "{file}: {shape} puts vertex {vertex} (or its displacement from rest) beyond the ±3.4e38 that glTF's 32-bit floats hold; scale the scene down, or move the control points less far"
    )]
    KeyOutsideF32 {
        file: String,
        shape: String,
        vertex: usize,
    },
}
