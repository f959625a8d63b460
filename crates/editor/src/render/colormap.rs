//! The perceptual colormap of heatmaps, shared by the shader's lookup texture and the legend so
//! that both show the same colours.

use egui::Color32;

/// Turbo: perceptually ordered, and with more distinguishable steps than viridis, which matters for
/// coordinates that are small almost everywhere.
const GRADIENT: colorous::Gradient = colorous::TURBO;

/// Entries of the lookup texture; the sampler interpolates between them.
pub const LUT_SIZE: u32 = 256;

/// The colour for `t` in [0, 1] (clamped).
pub fn color_at(t: f32) -> Color32 {
    let color = GRADIENT.eval_continuous(f64::from(t.clamp(0.0, 1.0)));
    Color32::from_rgb(color.r, color.g, color.b)
}

/// The value range of a heatmap of non-negative values (coordinates): from 0 to the largest,
/// or 0..1 when none is positive, so that 0 is always the first colour.
pub fn zero_to_max(values: impl IntoIterator<Item = f32>) -> [f32; 2] {
    let max = values.into_iter().fold(0.0_f32, f32::max);
    [0.0, if max > 0.0 { max } else { 1.0 }]
}

/// The lookup table as sRGB RGBA8 texels, `LUT_SIZE` of them.
pub fn lut_texels() -> Vec<[u8; 4]> {
    (0..LUT_SIZE)
        .map(|i| color_at(i as f32 / (LUT_SIZE - 1) as f32).to_array())
        .collect()
}

/// Uploads the lookup table as a 1D texture for `textureSampleLevel`.
pub fn create_lut_texture(device: &wgpu::Device, queue: &wgpu::Queue) -> wgpu::TextureView {
    let size = wgpu::Extent3d {
        width: LUT_SIZE,
        height: 1,
        depth_or_array_layers: 1,
    };
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("cagefree colormap"),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D1,
        format: wgpu::TextureFormat::Rgba8UnormSrgb,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    queue.write_texture(
        texture.as_image_copy(),
        bytemuck::cast_slice(&lut_texels()),
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(4 * LUT_SIZE),
            rows_per_image: None,
        },
        size,
    );
    texture.create_view(&wgpu::TextureViewDescriptor::default())
}
