//! The 3D view's own colour and depth attachments, independent of any window surface.

/// Format of the finished image: sRGB, so shaders write linear light and readback gives the bytes
/// a PNG expects.
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
/// The same texels without sRGB decoding, for passes that blend in gamma space like egui.
pub const COLOR_FORMAT_GAMMA_VIEW: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

#[derive(Debug)]
pub struct RenderTargets {
    pub size_px: [u32; 2],
    pub sample_count: u32,
    /// Multisampled colour, resolved into `color` at the end of the pass; `None` without MSAA.
    multisampled_color: Option<wgpu::TextureView>,
    /// The finished single-sample image, which is what gets composited or read back.
    pub color: wgpu::Texture,
    depth: wgpu::TextureView,
}

impl RenderTargets {
    pub fn new(device: &wgpu::Device, size_px: [u32; 2], sample_count: u32) -> Self {
        let size = wgpu::Extent3d {
            width: size_px[0],
            height: size_px[1],
            depth_or_array_layers: 1,
        };
        let texture = |label, sample_count, format, usage, view_formats: &[wgpu::TextureFormat]| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats,
            })
        };
        let color = texture(
            "cagefree view colour",
            1,
            COLOR_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC,
            &[COLOR_FORMAT_GAMMA_VIEW],
        );
        let multisampled_color = (sample_count > 1).then(|| {
            texture(
                "cagefree view colour (multisampled)",
                sample_count,
                COLOR_FORMAT,
                wgpu::TextureUsages::RENDER_ATTACHMENT,
                &[],
            )
            .create_view(&wgpu::TextureViewDescriptor::default())
        });
        let depth = texture(
            "cagefree view depth",
            sample_count,
            DEPTH_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
            &[],
        )
        .create_view(&wgpu::TextureViewDescriptor::default());
        Self {
            size_px,
            sample_count,
            multisampled_color,
            color,
            depth,
        }
    }

    /// A view of the finished image in `format`: [`COLOR_FORMAT`] or [`COLOR_FORMAT_GAMMA_VIEW`].
    pub fn color_view(&self, format: wgpu::TextureFormat) -> wgpu::TextureView {
        self.color.create_view(&wgpu::TextureViewDescriptor {
            format: Some(format),
            ..Default::default()
        })
    }

    /// The 3D pass's attachments: clear, draw, resolve; depth is not needed afterwards.
    pub fn begin_pass<'e>(&self, encoder: &'e mut wgpu::CommandEncoder) -> wgpu::RenderPass<'e> {
        let color_view = self.color_view(COLOR_FORMAT);
        let (view, resolve_target, store) = match &self.multisampled_color {
            Some(multisampled) => (multisampled, Some(&color_view), wgpu::StoreOp::Discard),
            None => (&color_view, None, wgpu::StoreOp::Store),
        };
        encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("cagefree 3D view"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &self.depth,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        })
    }
}
