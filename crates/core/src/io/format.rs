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
    /// Every format, in the order file dialogs list them; each is read and written.
    pub const ALL: [Self; 6] = [
        Self::Obj,
        Self::Ply,
        Self::Gltf,
        Self::Glb,
        Self::Stl,
        Self::Off,
    ];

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
                file: path.to_owned(),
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
        matches!(self, Self::Ply | Self::Gltf | Self::Glb)
    }

    /// Whether the format stores coordinates as 32-bit floats, so that writing it narrows them.
    pub fn stores_f32(self) -> bool {
        matches!(self, Self::Gltf | Self::Glb | Self::Stl)
    }
}

/// The extensions of `formats` for a message: `.ply, .gltf or .glb`.
pub(crate) fn extension_list(formats: impl IntoIterator<Item = MeshFormat>) -> String {
    let names: Vec<String> = formats
        .into_iter()
        .map(|format| format!(".{}", format.extension()))
        .collect();
    match names.split_last() {
        None => String::new(),
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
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
