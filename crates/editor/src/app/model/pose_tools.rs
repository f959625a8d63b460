//! The posing tools' settings, kept with the editor (not the document, not undone), as
//! Blender keeps its tool settings: the transform pivot, the 3D cursor and the mirror.

use glam::DVec3;

use super::mirror::Mirror;

/// What rotations and scales turn about.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Pivot {
    /// The mean of the selected points (Blender's "median point").
    #[default]
    MedianPoint,
    /// The 3D cursor, placed with Shift + right click.
    Cursor,
}

impl Pivot {
    pub const ALL: [Self; 2] = [Self::MedianPoint, Self::Cursor];

    pub fn name(self) -> &'static str {
        match self {
            Self::MedianPoint => "median point",
            Self::Cursor => "3D cursor",
        }
    }
}

#[derive(Clone, Debug, Default)]
pub struct PoseTools {
    pub pivot: Pivot,
    /// Where the 3D cursor is, in world coordinates.
    pub cursor: DVec3,
    pub mirror: Mirror,
}
