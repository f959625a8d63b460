//! Which mesh file format a path names.

use std::fmt;
use std::path::Path;

use super::MeshIoError;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MeshFormat {
    Obj,
    Ply,
    Gltf,
    Glb,
    Stl,
    Off,
}

impl MeshFormat {
    /// Every format, in the order file dialogs list them.
    pub const ALL: [Self; 6] = [
        Self::Obj,
        Self::Ply,
        Self::Gltf,
        Self::Glb,
        Self::Stl,
        Self::Off,
    ];

    /// The formats [`super::write_mesh`] writes (glTF is written as GLB, OFF not at all).
    pub const WRITABLE: [Self; 4] = [Self::Obj, Self::Ply, Self::Glb, Self::Stl];

    /// The format named by the path's extension, compared case-insensitively (`BUNNY.PLY` is PLY).
    pub fn from_path(path: &Path) -> Result<Self, MeshIoError> {
        let extension = path
            .extension()
            .map(|extension| extension.to_string_lossy().to_ascii_lowercase())
            .unwrap_or_default();
        Self::ALL
            .into_iter()
            .find(|format| format.extension() == extension)
            .ok_or_else(|| MeshIoError::UnknownExtension {
                file: path.display().to_string(),
                extension,
            })
    }

    /// The lower-case file extension, without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            Self::Obj => "obj",
            Self::Ply => "ply",
            Self::Gltf => "gltf",
            Self::Glb => "glb",
            Self::Stl => "stl",
            Self::Off => "off",
        }
    }

    /// Whether [`super::write_mesh`] can store per-vertex colours in this format.
    pub fn holds_vertex_colors(self) -> bool {
        matches!(self, Self::Ply | Self::Glb)
    }
}

impl fmt::Display for MeshFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Obj => "OBJ",
            Self::Ply => "PLY",
            Self::Gltf => "glTF",
            Self::Glb => "GLB",
            Self::Stl => "STL",
            Self::Off => "OFF",
        })
    }
}
