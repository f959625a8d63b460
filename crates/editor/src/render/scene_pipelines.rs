//! The render pipelines of the 3D view, all built from `shaders/scene.wgsl` for one sample count.

use super::render_targets::{COLOR_FORMAT, DEPTH_FORMAT};

pub const SCENE_SHADER: &str = include_str!("../../../../shaders/scene.wgsl");

const FLOAT3: u64 = 12;

const POSITION_LAYOUT: wgpu::VertexBufferLayout<'static> = wgpu::VertexBufferLayout {
    array_stride: FLOAT3,
    step_mode: wgpu::VertexStepMode::Vertex,
    attributes: &wgpu::vertex_attr_array![0 => Float32x3],
};
/// Octahedral normals (`cagefree_core::packed_normal`), decoded by the shader.
const NORMAL_LAYOUT: wgpu::VertexBufferLayout<'static> = wgpu::VertexBufferLayout {
    array_stride: 4,
    step_mode: wgpu::VertexStepMode::Vertex,
    attributes: &wgpu::vertex_attr_array![1 => Snorm16x2],
};
const VALUE_LAYOUT: wgpu::VertexBufferLayout<'static> = wgpu::VertexBufferLayout {
    array_stride: 4,
    step_mode: wgpu::VertexStepMode::Vertex,
    attributes: &wgpu::vertex_attr_array![2 => Float32],
};

/// Per-instance data of a partition edge, matching `vs_edge`.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct EdgeInstance {
    pub start: [f32; 3],
    pub end: [f32; 3],
    pub color: [f32; 4],
}

const EDGE_LAYOUT: wgpu::VertexBufferLayout<'static> = wgpu::VertexBufferLayout {
    array_stride: size_of::<EdgeInstance>() as u64,
    step_mode: wgpu::VertexStepMode::Instance,
    attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x4],
};

/// Per-instance data of a control point marker, matching `vs_marker`.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct MarkerInstance {
    pub position: [f32; 3],
    pub radius_px: f32,
    pub fill: [f32; 4],
    pub outline: [f32; 4],
}

const MARKER_LAYOUT: wgpu::VertexBufferLayout<'static> = wgpu::VertexBufferLayout {
    array_stride: size_of::<MarkerInstance>() as u64,
    step_mode: wgpu::VertexStepMode::Instance,
    attributes: &wgpu::vertex_attr_array![
        0 => Float32x3, 1 => Float32, 2 => Float32x4, 3 => Float32x4
    ],
};

/// Vertices per screen-space quad instance (two triangles, see `quad_corner`).
pub const QUAD_VERTEX_COUNT: u32 = 6;

#[derive(Debug)]
pub struct ScenePipelines {
    pub sample_count: u32,
    pub background: wgpu::RenderPipeline,
    pub mesh: wgpu::RenderPipeline,
    pub wire: wgpu::RenderPipeline,
    pub hull: wgpu::RenderPipeline,
    /// Drawn first, where the mesh is in front: faint.
    pub edge_occluded: wgpu::RenderPipeline,
    pub edge_visible: wgpu::RenderPipeline,
    pub marker_occluded: wgpu::RenderPipeline,
    pub marker_visible: wgpu::RenderPipeline,
}

/// How one pipeline differs from the others.
struct PipelineSpec<'a> {
    label: &'static str,
    vertex_entry: &'static str,
    fragment_entry: &'static str,
    buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
    topology: wgpu::PrimitiveTopology,
    depth_write: bool,
    depth_compare: wgpu::CompareFunction,
    blend: Option<wgpu::BlendState>,
}

impl ScenePipelines {
    pub fn new(
        device: &wgpu::Device,
        layout: &wgpu::PipelineLayout,
        shader: &wgpu::ShaderModule,
        sample_count: u32,
    ) -> Self {
        use wgpu::CompareFunction::{Always, Greater, LessEqual};
        use wgpu::PrimitiveTopology::{LineList, TriangleList};
        let blend = Some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING);
        let create =
            |spec: PipelineSpec<'_>| create_pipeline(device, layout, shader, sample_count, &spec);
        let quad = |label, vertex_entry, fragment_entry, layout, depth_compare| {
            create(PipelineSpec {
                label,
                vertex_entry,
                fragment_entry,
                buffers: &[Some(layout)],
                topology: TriangleList,
                depth_write: false,
                depth_compare,
                blend,
            })
        };
        Self {
            sample_count,
            background: create(PipelineSpec {
                label: "cagefree background",
                vertex_entry: "vs_background",
                fragment_entry: "fs_background",
                buffers: &[],
                topology: TriangleList,
                depth_write: false,
                depth_compare: Always,
                blend: None,
            }),
            mesh: create(PipelineSpec {
                label: "cagefree mesh",
                vertex_entry: "vs_mesh",
                fragment_entry: "fs_mesh",
                buffers: &[
                    Some(POSITION_LAYOUT),
                    Some(NORMAL_LAYOUT),
                    Some(VALUE_LAYOUT),
                ],
                topology: TriangleList,
                depth_write: true,
                depth_compare: LessEqual,
                blend: None,
            }),
            wire: create(PipelineSpec {
                label: "cagefree wireframe",
                vertex_entry: "vs_wire",
                fragment_entry: "fs_wire",
                buffers: &[Some(POSITION_LAYOUT)],
                topology: LineList,
                depth_write: false,
                depth_compare: LessEqual,
                blend,
            }),
            hull: create(PipelineSpec {
                label: "cagefree hull faces",
                vertex_entry: "vs_hull",
                fragment_entry: "fs_hull",
                buffers: &[Some(POSITION_LAYOUT)],
                topology: TriangleList,
                depth_write: false,
                depth_compare: LessEqual,
                blend,
            }),
            edge_occluded: quad(
                "cagefree partition edges (occluded)",
                "vs_edge",
                "fs_edge_occluded",
                EDGE_LAYOUT,
                Greater,
            ),
            edge_visible: quad(
                "cagefree partition edges",
                "vs_edge",
                "fs_edge_visible",
                EDGE_LAYOUT,
                LessEqual,
            ),
            marker_occluded: quad(
                "cagefree markers (occluded)",
                "vs_marker",
                "fs_marker_occluded",
                MARKER_LAYOUT,
                Greater,
            ),
            marker_visible: quad(
                "cagefree markers",
                "vs_marker",
                "fs_marker_visible",
                MARKER_LAYOUT,
                LessEqual,
            ),
        }
    }
}

fn create_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    shader: &wgpu::ShaderModule,
    sample_count: u32,
    spec: &PipelineSpec<'_>,
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(spec.label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module: shader,
            entry_point: Some(spec.vertex_entry),
            compilation_options: wgpu::PipelineCompilationOptions::default(),
            buffers: spec.buffers,
        },
        primitive: wgpu::PrimitiveState {
            topology: spec.topology,
            // Two-sided: open meshes and hull faces are seen from both sides.
            cull_mode: None,
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(spec.depth_write),
            depth_compare: Some(spec.depth_compare),
            stencil: wgpu::StencilState::default(),
            bias: wgpu::DepthBiasState::default(),
        }),
        multisample: wgpu::MultisampleState {
            count: sample_count,
            ..Default::default()
        },
        fragment: Some(wgpu::FragmentState {
            module: shader,
            entry_point: Some(spec.fragment_entry),
            compilation_options: wgpu::PipelineCompilationOptions::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: COLOR_FORMAT,
                blend: spec.blend,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}
