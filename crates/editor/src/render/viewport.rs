//! The 3D view inside the editor window. As in rerun, an egui-wgpu paint callback renders the scene
//! into the scene renderer's own targets in `prepare` and draws that image as a quad in `paint`,
//! so the window shows exactly what headless rendering reads back.

use super::RenderError;
use super::render_options::RenderOptions;
use super::render_targets::{COLOR_FORMAT, COLOR_FORMAT_GAMMA_VIEW};
use super::scene_renderer::SceneRenderer;

const COMPOSITE_SHADER: &str = include_str!("../../../../shaders/composite.wgsl");

/// The scene renderer plus the quad that puts its image into egui's pass. Lives in egui-wgpu's
/// callback resources: install it once, then update it and paint [`ViewportCallback`]s.
#[derive(Debug)]
pub struct ViewportRenderer {
    scene: SceneRenderer,
    composite_pipeline: wgpu::RenderPipeline,
    composite_layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    /// How the composite samples the image: sRGB-decoded for an sRGB egui target (the hardware
    /// re-encodes), raw bytes for a gamma-space one.
    view_format: wgpu::TextureFormat,
    /// Binds the image rendered in this frame's `prepare`.
    composite: Option<wgpu::BindGroup>,
    last_error: Option<RenderError>,
}

impl ViewportRenderer {
    /// Creates the renderer and stores it in `render_state`'s callback resources. Call once, from
    /// eframe's creation context. `egui_options` are the egui-wgpu options eframe renders with
    /// (its multisampling and depth buffer), which the composite pipeline must match;
    /// `RendererOptions::default()` matches eframe's defaults.
    pub fn install(
        render_state: &egui_wgpu::RenderState,
        egui_options: &egui_wgpu::RendererOptions,
    ) {
        let device = &render_state.device;
        let scene = SceneRenderer::new(&render_state.adapter, device, &render_state.queue);
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("cagefree composite.wgsl"),
            source: wgpu::ShaderSource::Wgsl(COMPOSITE_SHADER.into()),
        });
        let composite_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("cagefree composite"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("cagefree composite"),
            bind_group_layouts: &[Some(&composite_layout)],
            immediate_size: 0,
        });
        let composite_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("cagefree composite"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &shader,
                entry_point: Some("vs_composite"),
                compilation_options: wgpu::PipelineCompilationOptions::default(),
                buffers: &[],
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: egui_options.depth_stencil_format.map(|format| {
                wgpu::DepthStencilState {
                    format,
                    depth_write_enabled: Some(false),
                    depth_compare: Some(wgpu::CompareFunction::Always),
                    stencil: wgpu::StencilState::default(),
                    bias: wgpu::DepthBiasState::default(),
                }
            }),
            multisample: wgpu::MultisampleState {
                count: egui_options.msaa_samples.max(1),
                ..Default::default()
            },
            fragment: Some(wgpu::FragmentState {
                module: &shader,
                entry_point: Some("fs_composite"),
                compilation_options: wgpu::PipelineCompilationOptions::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: render_state.target_format,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("cagefree composite"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let view_format = if render_state.target_format.is_srgb() {
            COLOR_FORMAT
        } else {
            COLOR_FORMAT_GAMMA_VIEW
        };
        render_state
            .renderer
            .write()
            .callback_resources
            .insert(Self {
                scene,
                composite_pipeline,
                composite_layout,
                sampler,
                view_format,
                composite: None,
                last_error: None,
            });
    }

    /// Runs `update` on the installed scene renderer, e.g. `upload` for a new scene or
    /// `update_vertices` while dragging. `None` if [`Self::install`] was not called.
    pub fn update<R>(
        render_state: &egui_wgpu::RenderState,
        update: impl FnOnce(&mut SceneRenderer, &wgpu::Device, &wgpu::Queue) -> R,
    ) -> Option<R> {
        let mut renderer = render_state.renderer.write();
        let viewport = renderer.callback_resources.get_mut::<Self>()?;
        Some(update(
            &mut viewport.scene,
            &render_state.device,
            &render_state.queue,
        ))
    }

    /// Why the last frame's 3D view could not be drawn (the viewport is then left empty).
    pub fn take_error(render_state: &egui_wgpu::RenderState) -> Option<RenderError> {
        let mut renderer = render_state.renderer.write();
        renderer
            .callback_resources
            .get_mut::<Self>()?
            .last_error
            .take()
    }

    fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        options: &RenderOptions,
    ) {
        self.composite = match self.scene.render(device, queue, encoder, options) {
            Ok(targets) => Some(device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("cagefree composite"),
                layout: &self.composite_layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: wgpu::BindingResource::TextureView(
                            &targets.color_view(self.view_format),
                        ),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::Sampler(&self.sampler),
                    },
                ],
            })),
            Err(error) => {
                self.last_error = Some(error);
                None
            }
        };
    }

    fn paint(&self, render_pass: &mut wgpu::RenderPass<'static>) {
        if let Some(bind_group) = &self.composite {
            render_pass.set_pipeline(&self.composite_pipeline);
            render_pass.set_bind_group(0, bind_group, &[]);
            render_pass.draw(0..3, 0..1);
        }
    }
}

/// One frame of the 3D view in an egui rect. Carries only options: the geometry is already on the
/// GPU through [`ViewportRenderer::update`].
#[derive(Clone, Copy, Debug)]
pub struct ViewportCallback {
    options: RenderOptions,
}

impl ViewportCallback {
    /// The paint callback that draws the 3D view into `rect`; `options.size_px` and
    /// `options.pixels_per_point` are set from `rect` and `pixels_per_point`. Add it with
    /// `ui.painter().add(...)`, then paint the overlay with [`super::overlay::paint_overlay`].
    pub fn paint_callback(
        rect: egui::Rect,
        pixels_per_point: f32,
        mut options: RenderOptions,
    ) -> egui::PaintCallback {
        let size_px = (rect.size() * pixels_per_point).round();
        options.size_px = [size_px.x.max(1.0) as u32, size_px.y.max(1.0) as u32];
        options.pixels_per_point = pixels_per_point;
        egui_wgpu::Callback::new_paint_callback(rect, Self { options })
    }
}

impl egui_wgpu::CallbackTrait for ViewportCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen_descriptor: &egui_wgpu::ScreenDescriptor,
        egui_encoder: &mut wgpu::CommandEncoder,
        callback_resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        if let Some(viewport) = callback_resources.get_mut::<ViewportRenderer>() {
            viewport.prepare(device, queue, egui_encoder, &self.options);
        }
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        render_pass: &mut wgpu::RenderPass<'static>,
        callback_resources: &egui_wgpu::CallbackResources,
    ) {
        if let Some(viewport) = callback_resources.get::<ViewportRenderer>() {
            viewport.paint(render_pass);
        }
    }
}
