//! Everything that can stop a render, each variant saying what to do about it.

/// The package that provides a software Vulkan driver (lavapipe) on Debian and Ubuntu.
pub const SOFTWARE_VULKAN_PACKAGE: &str = "mesa-vulkan-drivers";

#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error(
        "no GPU adapter was found ({details}); on a machine without a GPU install the software \
         Vulkan driver: `apt-get install {SOFTWARE_VULKAN_PACKAGE}`"
    )]
    NoAdapter { details: String },

    #[error(
        "the software Vulkan driver (lavapipe/llvmpipe) is not installed, found only [{found}]; \
         reference images are rendered with it: `apt-get install {SOFTWARE_VULKAN_PACKAGE}`"
    )]
    NoSoftwareAdapter { found: String },

    #[error("could not open the GPU device on {adapter}: {source}")]
    RequestDevice {
        adapter: String,
        source: wgpu::RequestDeviceError,
    },

    #[error(
        "the GPU device was lost ({reason}); render again, and update the GPU driver if it repeats"
    )]
    DeviceLost { reason: String },

    #[error("out of GPU memory; render a smaller image or a smaller mesh")]
    OutOfMemory,

    #[error(
        "an image of {width}x{height} px cannot be rendered: each side must be between 1 and \
         {max_side_px} px on this device"
    )]
    InvalidSize {
        width: u32,
        height: u32,
        max_side_px: u32,
    },

    #[error("invalid scene geometry: {0}")]
    InvalidGeometry(#[from] GeometryError),

    #[error("GPU validation failed, this is a bug in cagefree's renderer: {0}")]
    Validation(String),

    #[error("reading the rendered image back from the GPU failed: {0}")]
    Readback(String),
}

/// Scene geometry the renderer refuses: lengths or indices that do not match.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum GeometryError {
    #[error("{normals} normals for {positions} positions; give one normal per vertex")]
    NormalCount { normals: usize, positions: usize },

    #[error(
        "{positions} positions and {normals} normals for a mesh of {vertices} vertices; use set_mesh for a different mesh"
    )]
    VertexCount {
        positions: usize,
        normals: usize,
        vertices: usize,
    },

    #[error("{triangles} triangles are more than the renderer can draw ({max})")]
    TooManyTriangles { triangles: usize, max: usize },

    #[error("a {what} refers to vertex {index} but there are only {count}")]
    DanglingIndex {
        what: &'static str,
        index: u32,
        count: usize,
    },

    #[error(
        "the heatmap has {values} values but the mesh has {vertices} vertices; give one value per vertex"
    )]
    HeatmapValueCount { values: usize, vertices: usize },

    #[error("the heatmap range {low}..{high} is empty or not finite; give low < high")]
    HeatmapRange { low: f32, high: f32 },

    #[error("there is no control point {point}: the scene has {count}, numbered from 0")]
    NoSuchPoint { point: usize, count: usize },
}
