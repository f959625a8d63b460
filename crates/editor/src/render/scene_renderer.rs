//! The one renderer of the 3D view. It owns its colour and depth targets, so the editor viewport
//! (which composites the result into egui) and headless rendering (which reads it back) draw
//! exactly the same pixels.

use cagefree_core::posing::PackedNormal;
use glam::{Mat4, Vec3};

use super::colormap;
use super::error::{GeometryError, RenderError};
use super::growable_buffer::GrowableBuffer;
use super::mesh_buffers::MeshBuffers;
use super::palette;
use super::render_options::{Antialiasing, RenderOptions};
use super::render_targets::{COLOR_FORMAT, DEPTH_FORMAT, RenderTargets};
use super::scene_geometry::{
    Heatmap, Marker, SceneGeometry, validate_control_points, validate_heatmap, validate_mesh,
};
use super::scene_pipelines::{
    EdgeInstance, MarkerInstance, QUAD_VERTEX_COUNT, SCENE_SHADER, ScenePipelines,
};

const MSAA_SAMPLE_COUNT: u32 = 4;

/// The uniform block `Frame` of `scene.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
struct FrameUniforms {
    clip_from_world: [[f32; 4]; 4],
    view_from_world: [[f32; 4]; 4],
    clip_from_view: [[f32; 4]; 4],
    viewport_size_px: [f32; 2],
    heatmap_range: [f32; 2],
    hull_fill: [f32; 4],
    wire_color: [f32; 4],
    heatmap_enabled: u32,
    pixels_per_point: f32,
    marker_outline_px: f32,
    line_width_px: f32,
}

#[derive(Debug)]
pub struct SceneRenderer {
    msaa_supported: bool,
    max_side_px: u32,
    shader: wgpu::ShaderModule,
    pipeline_layout: wgpu::PipelineLayout,
    pipelines: ScenePipelines,
    uniforms: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    targets: Option<RenderTargets>,
    mesh: MeshBuffers,
    heatmap_range: Option<[f32; 2]>,
    /// Kept on the CPU to sort them back to front for each camera.
    markers: Vec<Marker>,
    marker_instances: GrowableBuffer,
    hull_positions: GrowableBuffer,
    hull_indices: GrowableBuffer,
    hull_index_count: u32,
    /// What the index and edge buffers were written from, to skip writing them again.
    hull_triangles: Vec<[u32; 3]>,
    partition_edges: Vec<[u32; 2]>,
    edge_instances: GrowableBuffer,
    edge_count: u32,
}

impl SceneRenderer {
    /// Builds the pipelines; `adapter` tells whether 4x MSAA is available.
    pub fn new(adapter: &wgpu::Adapter, device: &wgpu::Device, queue: &wgpu::Queue) -> Self {
        let supports_msaa = |format| {
            adapter
                .get_texture_format_features(format)
                .flags
                .sample_count_supported(MSAA_SAMPLE_COUNT)
        };
        let msaa_supported = supports_msaa(COLOR_FORMAT) && supports_msaa(DEPTH_FORMAT);
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("cagefree scene.wgsl"),
            source: wgpu::ShaderSource::Wgsl(SCENE_SHADER.into()),
        });
        let bind_group_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("cagefree frame"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: wgpu::BufferSize::new(size_of::<FrameUniforms>() as u64),
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D1,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 2,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("cagefree scene"),
            bind_group_layouts: &[Some(&bind_group_layout)],
            immediate_size: 0,
        });
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("cagefree frame uniforms"),
            size: size_of::<FrameUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let colormap = colormap::create_lut_texture(device, queue);
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("cagefree colormap"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("cagefree frame"),
            layout: &bind_group_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: uniforms.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&colormap),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::Sampler(&sampler),
                },
            ],
        });
        let pipelines = ScenePipelines::new(device, &pipeline_layout, &shader, 1);
        let vertex = |label| GrowableBuffer::new(device, label, wgpu::BufferUsages::VERTEX);
        Self {
            msaa_supported,
            max_side_px: device.limits().max_texture_dimension_2d,
            shader,
            pipeline_layout,
            pipelines,
            uniforms,
            bind_group,
            targets: None,
            mesh: MeshBuffers::new(device),
            heatmap_range: None,
            markers: Vec::new(),
            marker_instances: vertex("cagefree markers"),
            hull_positions: vertex("cagefree hull positions"),
            hull_indices: GrowableBuffer::new(
                device,
                "cagefree hull triangles",
                wgpu::BufferUsages::INDEX,
            ),
            hull_index_count: 0,
            hull_triangles: Vec::new(),
            partition_edges: Vec::new(),
            edge_instances: vertex("cagefree partition edges"),
            edge_count: 0,
        }
    }

    /// Uploads a whole scene: mesh topology, vertices, heatmap and control points.
    pub fn upload(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        geometry: &SceneGeometry<'_>,
    ) -> Result<(), RenderError> {
        geometry.validate()?;
        self.mesh.set_mesh(
            device,
            queue,
            geometry.positions,
            geometry.normals,
            geometry.triangles,
        );
        self.set_heatmap(device, queue, geometry.heatmap.as_ref())?;
        self.set_control_points(
            device,
            queue,
            geometry.control_points,
            geometry.hull_triangles,
            geometry.partition_edges,
        )
    }

    /// Replaces the mesh (new topology); drops any heatmap, whose values belonged to the old mesh.
    pub fn set_mesh(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        positions: &[Vec3],
        normals: &[PackedNormal],
        triangles: &[[u32; 3]],
    ) -> Result<(), RenderError> {
        validate_mesh(positions, normals, triangles)?;
        self.mesh
            .set_mesh(device, queue, positions, normals, triangles);
        self.heatmap_range = None;
        Ok(())
    }

    /// The per-frame update while deforming: rewrites only positions and normals.
    pub fn update_vertices(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        positions: &[Vec3],
        normals: &[PackedNormal],
    ) -> Result<(), RenderError> {
        let expected = self.mesh.vertex_count;
        if positions.len() != expected || normals.len() != expected {
            return Err(GeometryError::VertexCount {
                positions: positions.len(),
                normals: normals.len(),
                vertices: expected,
            }
            .into());
        }
        self.mesh.set_vertices(device, queue, positions, normals);
        Ok(())
    }

    /// Shows `heatmap` on the mesh, or the plain shaded mesh with `None`.
    pub fn set_heatmap(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        heatmap: Option<&Heatmap<'_>>,
    ) -> Result<(), RenderError> {
        let Some(heatmap) = heatmap else {
            self.heatmap_range = None;
            return Ok(());
        };
        validate_heatmap(heatmap, self.mesh.vertex_count)?;
        self.mesh.set_values(device, queue, heatmap.values);
        self.heatmap_range = Some(heatmap.value_range);
        Ok(())
    }

    /// Replaces the control points with their hull faces and partition edges (indices into
    /// `markers`, checked). Writes only what differs from what the GPU holds: the viewport
    /// calls it every frame, while the hull and partition 1 change only with the rest state.
    pub fn set_control_points(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        markers: &[Marker],
        hull_triangles: &[[u32; 3]],
        partition_edges: &[[u32; 2]],
    ) -> Result<(), RenderError> {
        validate_control_points(markers.len(), hull_triangles, partition_edges)?;
        let moved = self.markers != markers;
        let new_hull = self.hull_triangles != hull_triangles;
        let new_edges = self.partition_edges != partition_edges;
        if !(moved || new_hull || new_edges) {
            return Ok(());
        }
        self.markers = markers.to_vec();
        let positions: Vec<Vec3> = markers.iter().map(|m| m.position).collect();
        if moved {
            self.hull_positions
                .write(device, queue, bytemuck::cast_slice(&positions));
        }
        if new_hull {
            self.hull_indices
                .write(device, queue, bytemuck::cast_slice(hull_triangles));
            self.hull_index_count = (hull_triangles.len() * 3) as u32;
            self.hull_triangles = hull_triangles.to_vec();
        }
        if !(moved || new_edges) {
            return Ok(());
        }
        self.partition_edges = partition_edges.to_vec();
        let color = palette::linear_premultiplied(palette::PARTITION_EDGE);
        let edges: Vec<EdgeInstance> = partition_edges
            .iter()
            .map(|&[a, b]| EdgeInstance {
                start: positions[a as usize].to_array(),
                end: positions[b as usize].to_array(),
                color,
            })
            .collect();
        self.edge_instances
            .write(device, queue, bytemuck::cast_slice(&edges));
        self.edge_count = edges.len() as u32;
        Ok(())
    }

    /// Records the 3D pass into `encoder` and returns the targets that will hold the image once
    /// the encoder has run.
    pub fn render(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        options: &RenderOptions,
    ) -> Result<&RenderTargets, RenderError> {
        let [width, height] = options.size_px;
        if width == 0 || height == 0 || width > self.max_side_px || height > self.max_side_px {
            return Err(RenderError::InvalidSize {
                width,
                height,
                max_side_px: self.max_side_px,
            });
        }
        let sample_count = match options.antialiasing {
            Antialiasing::Msaa4x if self.msaa_supported => MSAA_SAMPLE_COUNT,
            Antialiasing::Msaa4x | Antialiasing::Deterministic => 1,
        };
        if self.pipelines.sample_count != sample_count {
            self.pipelines =
                ScenePipelines::new(device, &self.pipeline_layout, &self.shader, sample_count);
        }
        queue.write_buffer(
            &self.uniforms,
            0,
            bytemuck::bytes_of(&self.uniforms_for(options)),
        );
        let markers = self.marker_instances_back_to_front(options);
        self.marker_instances
            .write(device, queue, bytemuck::cast_slice(&markers));
        let targets = match self.targets.take() {
            Some(t) if t.size_px == options.size_px && t.sample_count == sample_count => t,
            _ => RenderTargets::new(device, options.size_px, sample_count),
        };
        let targets = self.targets.insert(targets);

        let mut pass = targets.begin_pass(encoder);
        let pipelines = &self.pipelines;
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.set_pipeline(&pipelines.background);
        pass.draw(0..3, 0..1);
        if self.mesh.is_drawable() {
            let mesh = &self.mesh;
            pass.set_pipeline(&pipelines.mesh);
            pass.set_vertex_buffer(0, mesh.positions.slice());
            pass.set_vertex_buffer(1, mesh.normals.slice());
            pass.set_vertex_buffer(2, mesh.values.slice());
            pass.set_index_buffer(mesh.triangle_indices.slice(), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..mesh.triangle_count * 3, 0, 0..1);
            if options.wireframe {
                pass.set_pipeline(&pipelines.wire);
                pass.set_index_buffer(mesh.wire_indices.slice(), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..mesh.triangle_count * 6, 0, 0..1);
            }
        }
        if options.partitions {
            if self.hull_index_count > 0 {
                pass.set_pipeline(&pipelines.hull);
                pass.set_vertex_buffer(0, self.hull_positions.slice());
                pass.set_index_buffer(self.hull_indices.slice(), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..self.hull_index_count, 0, 0..1);
            }
            if self.edge_count > 0 {
                pass.set_vertex_buffer(0, self.edge_instances.slice());
                for pipeline in [&pipelines.edge_occluded, &pipelines.edge_visible] {
                    pass.set_pipeline(pipeline);
                    pass.draw(0..QUAD_VERTEX_COUNT, 0..self.edge_count);
                }
            }
        }
        if !markers.is_empty() {
            pass.set_vertex_buffer(0, self.marker_instances.slice());
            for pipeline in [&pipelines.marker_occluded, &pipelines.marker_visible] {
                pass.set_pipeline(pipeline);
                pass.draw(0..QUAD_VERTEX_COUNT, 0..markers.len() as u32);
            }
        }
        drop(pass);
        Ok(targets)
    }

    fn uniforms_for(&self, options: &RenderOptions) -> FrameUniforms {
        let camera = &options.camera;
        let aspect_ratio = options.aspect_ratio();
        let ppp = options.pixels_per_point;
        let columns = |m: Mat4| m.to_cols_array_2d();
        FrameUniforms {
            clip_from_world: columns(camera.clip_from_world(aspect_ratio)),
            view_from_world: columns(camera.view_from_world()),
            clip_from_view: columns(camera.clip_from_view(aspect_ratio)),
            viewport_size_px: options.size_px.map(|side| side as f32),
            heatmap_range: self.heatmap_range.unwrap_or([0.0, 1.0]),
            hull_fill: palette::linear_premultiplied(palette::HULL_FILL),
            wire_color: palette::linear_premultiplied(palette::WIREFRAME),
            heatmap_enabled: u32::from(self.heatmap_range.is_some()),
            pixels_per_point: ppp,
            marker_outline_px: palette::MARKER_OUTLINE_WIDTH_PT * ppp,
            line_width_px: palette::PARTITION_EDGE_WIDTH_PT * ppp,
        }
    }

    /// Markers blend over each other, so the nearest must be drawn last.
    fn marker_instances_back_to_front(&self, options: &RenderOptions) -> Vec<MarkerInstance> {
        let view_from_world = options.camera.view_from_world();
        let mut by_depth: Vec<(f32, &Marker)> = self
            .markers
            .iter()
            .map(|m| (view_from_world.transform_point3(m.position).z, m))
            .collect();
        // View space looks down -z: the most negative z is the farthest.
        by_depth.sort_by(|a, b| a.0.total_cmp(&b.0));
        let outline = palette::linear_premultiplied(palette::MARKER_OUTLINE);
        by_depth
            .into_iter()
            .map(|(_, marker)| MarkerInstance {
                position: marker.position.to_array(),
                radius_px: palette::marker_radius_pt(marker.kind) * options.pixels_per_point,
                fill: palette::linear_premultiplied(palette::marker_fill(marker.kind)),
                outline,
            })
            .collect()
    }
}
