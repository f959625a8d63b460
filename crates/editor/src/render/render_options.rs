//! How to draw a frame, separate from what is drawn.

use super::camera::OrbitCamera;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Antialiasing {
    /// 4x multisampling where the device supports it: smooth edges for the editor.
    Msaa4x,
    /// One sample per pixel: the output depends only on the scene and the driver, which tests and
    /// the command line rely on.
    Deterministic,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderOptions {
    /// Image size in physical pixels, width then height.
    pub size_px: [u32; 2],
    pub camera: OrbitCamera,
    /// Draw the mesh's edges over its faces.
    pub wireframe: bool,
    /// Draw the hull faces and the partition-1 cell edges.
    pub partitions: bool,
    /// Write each control point's number next to its marker.
    pub marker_labels: bool,
    pub antialiasing: Antialiasing,
    /// Physical pixels per logical point: scales markers, lines and text with the display.
    pub pixels_per_point: f32,
}

impl RenderOptions {
    /// A plain deterministic render of `size_px` through `camera`.
    pub fn new(size_px: [u32; 2], camera: OrbitCamera) -> Self {
        Self {
            size_px,
            camera,
            wireframe: false,
            partitions: false,
            marker_labels: false,
            antialiasing: Antialiasing::Deterministic,
            pixels_per_point: 1.0,
        }
    }

    /// Width over height.
    pub fn aspect_ratio(&self) -> f32 {
        self.size_px[0] as f32 / self.size_px[1].max(1) as f32
    }
}
