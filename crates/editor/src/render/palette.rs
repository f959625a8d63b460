//! Colours and sizes of everything drawn over the mesh, in one place so the 3D view and the
//! overlay match.

use egui::{Color32, Rgba};

use super::scene_geometry::MarkerKind;

/// Marker disc colour for each kind of control point.
pub fn marker_fill(kind: MarkerKind) -> Color32 {
    match kind {
        MarkerKind::Hull => Color32::from_rgb(255, 140, 40),
        MarkerKind::Interior => Color32::from_rgb(40, 200, 235),
        MarkerKind::Selected => Color32::from_rgb(255, 232, 60),
        MarkerKind::Hovered => Color32::from_rgb(250, 250, 250),
        MarkerKind::Unpaired => Color32::from_rgb(230, 40, 200),
    }
}

/// Marker radius in points; the selected and hovered points stand out by size as well as colour.
pub fn marker_radius_pt(kind: MarkerKind) -> f32 {
    match kind {
        MarkerKind::Hull | MarkerKind::Interior | MarkerKind::Unpaired => 5.0,
        MarkerKind::Selected | MarkerKind::Hovered => 7.0,
    }
}

pub const MARKER_OUTLINE: Color32 = Color32::from_rgb(18, 18, 22);
pub const MARKER_OUTLINE_WIDTH_PT: f32 = 1.5;

pub const PARTITION_EDGE: Color32 = Color32::from_rgba_unmultiplied_const(150, 215, 255, 235);
pub const PARTITION_EDGE_WIDTH_PT: f32 = 1.5;

pub const HULL_FILL: Color32 = Color32::from_rgba_unmultiplied_const(90, 160, 255, 45);

pub const WIREFRAME: Color32 = Color32::from_rgba_unmultiplied_const(10, 10, 16, 120);

/// The colour as the shaders take it: linear and premultiplied by alpha.
pub fn linear_premultiplied(color: Color32) -> [f32; 4] {
    Rgba::from(color).to_array()
}
