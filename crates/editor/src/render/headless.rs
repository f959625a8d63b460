//! Rendering to an image without a window or display, for the command line and the tests.

use super::RenderError;
use super::gpu_context::{AdapterChoice, GpuContext};
use super::overlay::paint_overlay;
use super::overlay_pass::OverlayPass;
use super::readback::Readback;
use super::render_options::RenderOptions;
use super::render_targets::COLOR_FORMAT_GAMMA_VIEW;
use super::scene_geometry::SceneGeometry;
use super::scene_renderer::SceneRenderer;
use cagefree_core::posing::PackedNormal;
use glam::Vec3;

/// Owns a device, the scene renderer and an egui pass for the overlay; reuse it for several
/// images to pay for the device and pipelines once.
#[derive(Debug)]
pub struct HeadlessRenderer {
    gpu: GpuContext,
    scene: SceneRenderer,
    overlay: OverlayPass,
}

impl HeadlessRenderer {
    pub fn new(choice: AdapterChoice) -> Result<Self, RenderError> {
        Ok(Self::on(GpuContext::new(choice)?))
    }

    /// A renderer (its own pipelines and buffers) on a device already made, shared with its
    /// other users.
    pub fn on(gpu: GpuContext) -> Self {
        let scene = SceneRenderer::new(&gpu.adapter, &gpu.device, &gpu.queue);
        let overlay = OverlayPass::new(&gpu.device);
        Self {
            gpu,
            scene,
            overlay,
        }
    }

    /// The adapter in use, e.g. to report which driver made an image.
    pub fn adapter_info(&self) -> wgpu::AdapterInfo {
        self.gpu.adapter.get_info()
    }

    /// Replaces the mesh, as the editor does once per opened file.
    pub fn set_mesh(
        &mut self,
        positions: &[Vec3],
        normals: &[PackedNormal],
        triangles: &[[u32; 3]],
    ) -> Result<(), RenderError> {
        let GpuContext { device, queue, .. } = &self.gpu;
        self.scene
            .set_mesh(device, queue, positions, normals, triangles)
    }

    /// The editor's per-frame upload of a deformed mesh: only the CPU's writes, which is what
    /// `cagefree bench` times; [`Self::finish`] then lets the GPU copy them.
    pub fn update_vertices(
        &mut self,
        positions: &[Vec3],
        normals: &[PackedNormal],
    ) -> Result<(), RenderError> {
        let GpuContext { device, queue, .. } = &self.gpu;
        self.scene
            .update_vertices(device, queue, positions, normals)
    }

    /// Submits what was written and waits for the GPU, as the end of an editor frame would, so
    /// that the next frame's writes find their staging memory released.
    pub fn finish(&self) -> Result<(), RenderError> {
        let GpuContext { device, queue, .. } = &self.gpu;
        queue.submit([]);
        device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|error| RenderError::DeviceLost {
                reason: error.to_string(),
            })?;
        match self.gpu.take_error() {
            Some(error) => Err(error),
            None => Ok(()),
        }
    }

    /// Renders `geometry` with its overlay (legend, labels) and returns the RGBA image.
    pub fn render(
        &mut self,
        geometry: &SceneGeometry<'_>,
        options: &RenderOptions,
    ) -> Result<image::RgbaImage, RenderError> {
        let GpuContext { device, queue, .. } = &self.gpu;
        self.scene.upload(device, queue, geometry)?;
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("cagefree headless"),
        });
        let targets = self.scene.render(device, queue, &mut encoder, options)?;
        let overlay_commands = self.overlay.record(
            device,
            queue,
            &mut encoder,
            &targets.color_view(COLOR_FORMAT_GAMMA_VIEW),
            options,
            |painter, rect| paint_overlay(painter, rect, geometry, options),
        );
        let readback = Readback::record(device, &mut encoder, &targets.color);
        let submission = queue.submit(overlay_commands.into_iter().chain([encoder.finish()]));
        let image = readback.read(device, submission);
        match self.gpu.take_error() {
            Some(error) => Err(error),
            None => image,
        }
    }
}
