//! The mesh on the GPU. Topology is uploaded once per mesh; while the user drags, only positions
//! and normals are rewritten.

use cagefree_core::posing::PackedNormal;
use glam::Vec3;

use super::growable_buffer::GrowableBuffer;

#[derive(Debug)]
pub struct MeshBuffers {
    pub positions: GrowableBuffer,
    pub normals: GrowableBuffer,
    /// The heatmap's per-vertex values; zeros while no heatmap is shown.
    pub values: GrowableBuffer,
    pub triangle_indices: GrowableBuffer,
    /// Each triangle's three edges as a line list; shared edges are drawn twice, which an opaque
    /// colour makes invisible and which saves building an edge set for million-triangle meshes.
    pub wire_indices: GrowableBuffer,
    pub vertex_count: usize,
    pub triangle_count: u32,
}

impl MeshBuffers {
    pub fn new(device: &wgpu::Device) -> Self {
        let vertex = |label| GrowableBuffer::new(device, label, wgpu::BufferUsages::VERTEX);
        let index = |label| GrowableBuffer::new(device, label, wgpu::BufferUsages::INDEX);
        Self {
            positions: vertex("cagefree mesh positions"),
            normals: vertex("cagefree mesh normals"),
            values: vertex("cagefree mesh heatmap values"),
            triangle_indices: index("cagefree mesh triangles"),
            wire_indices: index("cagefree mesh wireframe"),
            vertex_count: 0,
            triangle_count: 0,
        }
    }

    /// Uploads a new mesh; the caller has validated it.
    pub fn set_mesh(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        positions: &[Vec3],
        normals: &[PackedNormal],
        triangles: &[[u32; 3]],
    ) {
        self.vertex_count = positions.len();
        self.triangle_count = u32::try_from(triangles.len()).unwrap_or(u32::MAX);
        self.set_vertices(device, queue, positions, normals);
        self.set_values(device, queue, &vec![0.0; positions.len()]);
        self.triangle_indices
            .write(device, queue, bytemuck::cast_slice(triangles));
        let wire: Vec<[u32; 6]> = triangles
            .iter()
            .map(|&[a, b, c]| [a, b, b, c, c, a])
            .collect();
        self.wire_indices
            .write(device, queue, bytemuck::cast_slice(&wire));
    }

    /// Rewrites positions and normals of the current mesh (same vertex count).
    pub fn set_vertices(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        positions: &[Vec3],
        normals: &[PackedNormal],
    ) {
        self.positions
            .write(device, queue, bytemuck::cast_slice(positions));
        self.normals
            .write(device, queue, bytemuck::cast_slice(normals));
    }

    pub fn set_values(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, values: &[f32]) {
        self.values
            .write(device, queue, bytemuck::cast_slice(values));
    }

    /// Whether there is anything to draw; wgpu does not allow binding empty buffers.
    pub fn is_drawable(&self) -> bool {
        self.vertex_count > 0 && self.triangle_count > 0
    }
}
