//! Runs egui without a window to paint the overlay onto a rendered image, using the same
//! egui-wgpu renderer as the editor's window.

use egui::{Painter, Pos2, Rect, ViewportId};

use super::render_options::RenderOptions;
use super::render_targets::COLOR_FORMAT_GAMMA_VIEW;

pub struct OverlayPass {
    context: egui::Context,
    renderer: egui_wgpu::Renderer,
}

impl std::fmt::Debug for OverlayPass {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("OverlayPass").finish_non_exhaustive()
    }
}

impl OverlayPass {
    pub fn new(device: &wgpu::Device) -> Self {
        Self {
            context: egui::Context::default(),
            // Egui blends in gamma space, as it does in a window, so it draws into a non-sRGB view.
            renderer: egui_wgpu::Renderer::new(
                device,
                COLOR_FORMAT_GAMMA_VIEW,
                egui_wgpu::RendererOptions::PREDICTABLE,
            ),
        }
    }

    /// Runs one egui pass of `paint` over an image of `options.size_px` and records its drawing
    /// onto `target` (a [`COLOR_FORMAT_GAMMA_VIEW`] view, kept as it is underneath). Returns egui's
    /// own command buffers, to be submitted before `encoder`.
    pub fn record(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        options: &RenderOptions,
        mut paint: impl FnMut(&Painter, Rect),
    ) -> Vec<wgpu::CommandBuffer> {
        let RenderOptions {
            size_px,
            pixels_per_point,
            ..
        } = *options;
        let size_pt = egui::vec2(size_px[0] as f32, size_px[1] as f32) / pixels_per_point;
        let mut input = egui::RawInput {
            screen_rect: Some(Rect::from_min_size(Pos2::ZERO, size_pt)),
            ..Default::default()
        };
        input
            .viewports
            .entry(ViewportId::ROOT)
            .or_default()
            .native_pixels_per_point = Some(pixels_per_point);
        let mut output = self
            .context
            .run_ui(input, |ui| paint(ui.painter(), ui.max_rect()));
        // Distinct textures: the hash map's order does not matter.
        for (id, deltas) in output.textures_delta.set.drain() {
            for delta in &deltas {
                self.renderer.update_texture(device, queue, id, delta);
            }
        }
        let primitives = self
            .context
            .tessellate(output.shapes, output.pixels_per_point);
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: size_px,
            pixels_per_point: output.pixels_per_point,
        };
        let command_buffers =
            self.renderer
                .update_buffers(device, queue, encoder, &primitives, &screen);
        {
            let mut pass = encoder
                .begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some("cagefree overlay"),
                    color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                        view: target,
                        depth_slice: None,
                        resolve_target: None,
                        ops: wgpu::Operations {
                            load: wgpu::LoadOp::Load,
                            store: wgpu::StoreOp::Store,
                        },
                    })],
                    ..Default::default()
                })
                .forget_lifetime();
            self.renderer.render(&mut pass, &primitives, &screen);
        }
        for id in output.textures_delta.free.drain() {
            self.renderer.free_texture(&id);
        }
        command_buffers
    }
}
