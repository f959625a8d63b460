// The 3D view of cagefree: background, lit mesh (optionally as a heatmap), wireframe overlay,
// translucent hull faces, partition edges and control point markers.
//
// Everything shares one uniform block, so all entry points live in this one module. Colours are
// linear and premultiplied by alpha; the colour target is sRGB, so the hardware encodes them on
// store.

struct Frame {
    clip_from_world: mat4x4<f32>,
    view_from_world: mat4x4<f32>,
    clip_from_view: mat4x4<f32>,
    viewport_size_px: vec2<f32>,
    heatmap_range: vec2<f32>,
    hull_fill: vec4<f32>,
    wire_color: vec4<f32>,
    heatmap_enabled: u32,
    pixels_per_point: f32,
    marker_outline_px: f32,
    line_width_px: f32,
}

@group(0) @binding(0) var<uniform> frame: Frame;
@group(0) @binding(1) var colormap: texture_1d<f32>;
@group(0) @binding(2) var colormap_sampler: sampler;

// Scaling a view-space point towards the eye keeps its pixel but brings it slightly closer, so lines
// drawn on a surface win the depth test against that surface without a polygon offset (which
// Vulkan applies to triangles only).
const ON_SURFACE_VIEW_SCALE: f32 = 0.998;

// Fraction of opacity kept by parts of lines and markers hidden behind the mesh: they stay
// visible (interior control points sit inside the mesh) but read as "behind".
const OCCLUDED_OPACITY: f32 = 0.35;

// ---------------------------------------------------------------------------------------------
// Background: a vertical gradient from one full-screen triangle.

struct BackgroundOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) height: f32,
}

@vertex
fn vs_background(@builtin(vertex_index) index: u32) -> BackgroundOut {
    let uv = vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u));
    var out: BackgroundOut;
    out.clip = vec4<f32>(uv * 2.0 - 1.0, 1.0, 1.0);
    out.height = uv.y;
    return out;
}

@fragment
fn fs_background(in: BackgroundOut) -> @location(0) vec4<f32> {
    let bottom = vec3<f32>(0.030, 0.033, 0.040);
    let top = vec3<f32>(0.150, 0.160, 0.190);
    return vec4<f32>(mix(bottom, top, clamp(in.height, 0.0, 1.0)), 1.0);
}

// ---------------------------------------------------------------------------------------------
// Mesh: per-vertex normals, two-sided, headlight + key light + sky fill, like a modeller's solid
// mode. With a heatmap the albedo comes from the colormap and the shading is softened so that the
// colours stay readable against the legend.

struct MeshOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) view_position: vec3<f32>,
    @location(1) view_normal: vec3<f32>,
    @location(2) value: f32,
}

// The unit vector of an octahedral normal (`cagefree_core::packed_normal`): below the equator
// the encoding folded each coordinate by -z towards the rim.
fn unpack_normal(packed: vec2<f32>) -> vec3<f32> {
    let z = 1.0 - abs(packed.x) - abs(packed.y);
    let unfold = max(-z, 0.0);
    let xy = packed - select(vec2<f32>(unfold), vec2<f32>(-unfold), packed < vec2<f32>(0.0));
    return normalize(vec3<f32>(xy, z));
}

@vertex
fn vs_mesh(
    @location(0) position: vec3<f32>,
    @location(1) packed_normal: vec2<f32>,
    @location(2) value: f32,
) -> MeshOut {
    let normal = unpack_normal(packed_normal);
    let view_position = frame.view_from_world * vec4<f32>(position, 1.0);
    var out: MeshOut;
    out.clip = frame.clip_from_view * view_position;
    out.view_position = view_position.xyz;
    out.view_normal = (frame.view_from_world * vec4<f32>(normal, 0.0)).xyz;
    out.value = value;
    return out;
}

struct Lighting {
    diffuse: f32,
    specular: f32,
}

fn light(normal: vec3<f32>, to_eye: vec3<f32>) -> Lighting {
    let headlight = max(dot(normal, to_eye), 0.0);
    let key_direction = normalize(vec3<f32>(-0.50, 0.80, 0.35));
    let key_cosine = dot(normal, key_direction);
    let key = max(key_cosine, 0.0);
    let sky = 0.5 + 0.5 * normal.y;
    let half_vector = normalize(key_direction + to_eye);
    var lighting: Lighting;
    lighting.diffuse = 0.06 + 0.10 * sky + 0.42 * headlight + 0.55 * key;
    lighting.specular = 0.25 * pow(max(dot(normal, half_vector), 0.0), 48.0) * step(0.0, key_cosine);
    return lighting;
}

@fragment
fn fs_mesh(in: MeshOut) -> @location(0) vec4<f32> {
    let to_eye = normalize(-in.view_position);
    var normal = normalize(in.view_normal);
    // Two-sided: light whichever side faces the viewer, so open meshes stay readable inside.
    if dot(normal, to_eye) < 0.0 {
        normal = -normal;
    }
    let lighting = light(normal, to_eye);
    if frame.heatmap_enabled != 0u {
        let span = max(frame.heatmap_range.y - frame.heatmap_range.x, 1e-12);
        let t = clamp((in.value - frame.heatmap_range.x) / span, 0.0, 1.0);
        let albedo = textureSampleLevel(colormap, colormap_sampler, t, 0.0).rgb;
        let shade = 0.55 + 0.45 * min(lighting.diffuse, 1.0);
        return vec4<f32>(albedo * shade + 0.5 * lighting.specular, 1.0);
    }
    let clay = vec3<f32>(0.66, 0.62, 0.56);
    return vec4<f32>(clay * lighting.diffuse + lighting.specular, 1.0);
}

// ---------------------------------------------------------------------------------------------
// Wireframe: the mesh's edges as a line list over the same position buffer.

@vertex
fn vs_wire(@location(0) position: vec3<f32>) -> @builtin(position) vec4<f32> {
    let view_position = frame.view_from_world * vec4<f32>(position, 1.0);
    return frame.clip_from_view * vec4<f32>(view_position.xyz * ON_SURFACE_VIEW_SCALE, 1.0);
}

@fragment
fn fs_wire() -> @location(0) vec4<f32> {
    return frame.wire_color;
}

// ---------------------------------------------------------------------------------------------
// Hull faces of the control points, translucent and unlit so their blending is order independent.

@vertex
fn vs_hull(@location(0) position: vec3<f32>) -> @builtin(position) vec4<f32> {
    return frame.clip_from_world * vec4<f32>(position, 1.0);
}

@fragment
fn fs_hull() -> @location(0) vec4<f32> {
    return frame.hull_fill;
}

// ---------------------------------------------------------------------------------------------
// Screen-space quads shared by thick lines and markers: six vertices per instance.

fn quad_corner(index: u32) -> vec2<f32> {
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(-1.0, 1.0),
    );
    return corners[index];
}

fn clip_offset(clip: vec4<f32>, offset_px: vec2<f32>) -> vec4<f32> {
    return vec4<f32>(clip.xy + offset_px * 2.0 / frame.viewport_size_px * clip.w, clip.zw);
}

// ---------------------------------------------------------------------------------------------
// Partition edges: lines of constant pixel width with antialiased sides.

struct EdgeOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
    // Signed distance from the centre line in pixels.
    @location(1) across_px: f32,
}

@vertex
fn vs_edge(
    @builtin(vertex_index) index: u32,
    @location(0) start: vec3<f32>,
    @location(1) end: vec3<f32>,
    @location(2) color: vec4<f32>,
) -> EdgeOut {
    let corner = quad_corner(index);
    let start_view = frame.view_from_world * vec4<f32>(start, 1.0);
    let end_view = frame.view_from_world * vec4<f32>(end, 1.0);
    let start_clip = frame.clip_from_view * vec4<f32>(start_view.xyz * ON_SURFACE_VIEW_SCALE, 1.0);
    let end_clip = frame.clip_from_view * vec4<f32>(end_view.xyz * ON_SURFACE_VIEW_SCALE, 1.0);
    let start_px = start_clip.xy / start_clip.w * frame.viewport_size_px * 0.5;
    let end_px = end_clip.xy / end_clip.w * frame.viewport_size_px * 0.5;
    var along = end_px - start_px;
    if dot(along, along) < 1e-8 {
        along = vec2<f32>(1.0, 0.0);
    }
    let side = normalize(vec2<f32>(-along.y, along.x));
    let half_width_px = 0.5 * frame.line_width_px + 1.0;
    let endpoint = select(start_clip, end_clip, corner.x > 0.0);
    var out: EdgeOut;
    out.clip = clip_offset(endpoint, side * corner.y * half_width_px);
    out.color = color;
    out.across_px = corner.y * half_width_px;
    return out;
}

fn edge_color(in: EdgeOut) -> vec4<f32> {
    let coverage = clamp(0.5 * frame.line_width_px + 0.5 - abs(in.across_px), 0.0, 1.0);
    return in.color * coverage;
}

@fragment
fn fs_edge_visible(in: EdgeOut) -> @location(0) vec4<f32> {
    return edge_color(in);
}

@fragment
fn fs_edge_occluded(in: EdgeOut) -> @location(0) vec4<f32> {
    return edge_color(in) * OCCLUDED_OPACITY;
}

// ---------------------------------------------------------------------------------------------
// Control point markers: discs of constant pixel radius with a dark outline.

struct MarkerOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) fill: vec4<f32>,
    @location(1) outline: vec4<f32>,
    // Position relative to the disc centre, in pixels.
    @location(2) offset_px: vec2<f32>,
    @location(3) radius_px: f32,
}

@vertex
fn vs_marker(
    @builtin(vertex_index) index: u32,
    @location(0) position: vec3<f32>,
    @location(1) radius_px: f32,
    @location(2) fill: vec4<f32>,
    @location(3) outline: vec4<f32>,
) -> MarkerOut {
    let extent_px = radius_px + 1.0;
    let offset_px = quad_corner(index) * extent_px;
    var out: MarkerOut;
    out.clip = clip_offset(frame.clip_from_world * vec4<f32>(position, 1.0), offset_px);
    out.fill = fill;
    out.outline = outline;
    out.offset_px = offset_px;
    out.radius_px = radius_px;
    return out;
}

fn marker_color(in: MarkerOut) -> vec4<f32> {
    let distance_px = length(in.offset_px);
    let coverage = clamp(in.radius_px + 0.5 - distance_px, 0.0, 1.0);
    let inner_radius_px = in.radius_px - frame.marker_outline_px;
    let fill_weight = clamp(inner_radius_px + 0.5 - distance_px, 0.0, 1.0);
    return mix(in.outline, in.fill, fill_weight) * coverage;
}

@fragment
fn fs_marker_visible(in: MarkerOut) -> @location(0) vec4<f32> {
    return marker_color(in);
}

@fragment
fn fs_marker_occluded(in: MarkerOut) -> @location(0) vec4<f32> {
    return marker_color(in) * OCCLUDED_OPACITY;
}
