//! What the 3D view shows, toggled from the View menu and the keyboard.

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ViewSettings {
    pub wireframe: bool,
    /// Hull faces and partition-1 cell edges.
    pub partitions: bool,
    /// Each control point's insertion index next to its marker.
    pub labels: bool,
    /// The coordinate of the selected (or hovered) point as colours on the mesh.
    pub heatmap: bool,
}

impl Default for ViewSettings {
    fn default() -> Self {
        Self {
            wireframe: false,
            partitions: false,
            labels: true,
            heatmap: false,
        }
    }
}
