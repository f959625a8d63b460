// Draws the finished 3D view (a texture) as a quad covering the egui viewport it was rendered for.
// The texture view is chosen to match the egui target's encoding, so the bytes pass through as-is.

@group(0) @binding(0) var view_texture: texture_2d<f32>;
@group(0) @binding(1) var view_sampler: sampler;

struct CompositeOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
}

@vertex
fn vs_composite(@builtin(vertex_index) index: u32) -> CompositeOut {
    let uv = vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u));
    var out: CompositeOut;
    out.clip = vec4<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 0.0, 1.0);
    out.uv = uv;
    return out;
}

@fragment
fn fs_composite(in: CompositeOut) -> @location(0) vec4<f32> {
    return vec4<f32>(textureSample(view_texture, view_sampler, in.uv).rgb, 1.0);
}
