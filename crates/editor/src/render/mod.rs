//! The 3D view: one wgpu renderer used by the editor viewport and by headless rendering.
//!
//! [`SceneRenderer`] draws a [`SceneGeometry`] into its own colour and depth targets.
//! [`ViewportCallback`] puts that image into an egui window, [`HeadlessRenderer`] reads it back to
//! an image; both paint the same egui [`overlay`] (heatmap legend, marker labels) on top.
//! Shaders are `shaders/*.wgsl` at the repository root.

mod camera;
pub mod colormap;
mod error;
mod gpu_context;
mod growable_buffer;
mod headless;
mod mesh_buffers;
pub mod overlay;
mod overlay_pass;
mod palette;
mod readback;
mod render_options;
mod render_targets;
mod scene_geometry;
mod scene_pipelines;
mod scene_renderer;
mod viewport;

pub use camera::{BoundingSphere, OrbitCamera, ViewRay};
pub use error::{GeometryError, RenderError, SOFTWARE_VULKAN_PACKAGE};
pub use gpu_context::{AdapterChoice, GpuContext};
pub use headless::HeadlessRenderer;
pub use render_options::{Antialiasing, RenderOptions};
pub use scene_geometry::{Heatmap, Marker, MarkerKind, SceneGeometry};
pub use scene_renderer::SceneRenderer;
pub use viewport::{ViewportCallback, ViewportRenderer};
