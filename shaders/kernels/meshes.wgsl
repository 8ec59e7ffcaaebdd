// egui's triangles, drawn as egui-wgpu draws them but with one texture filter and no
// branch (src/figure/meshes.rs). Positions are in points, colours premultiplied and
// gamma-encoded, written to a gamma-encoded target. llvmpipe runs both sides of every
// branch under a lane mask, so egui-wgpu's shader paid at every pixel for the software
// filter it keeps behind a uniform flag (integer divisions, one lane at a time).

struct Screen {
    size_in_points: vec2<f32>,
    unused: vec2<f32>,
}

@group(0) @binding(0) var<uniform> screen: Screen;
@group(1) @binding(0) var image: texture_2d<f32>;

struct VertexOutput {
    @builtin(position) position: vec4<f32>,
    @location(0) uv: vec2<f32>,
    // Gamma-encoded, premultiplied.
    @location(1) color: vec4<f32>,
}

@vertex
fn vs_mesh(@location(0) pos: vec2<f32>, @location(1) uv: vec2<f32>, @location(2) color: u32) -> VertexOutput {
    var out: VertexOutput;
    out.position = vec4<f32>(
        2.0 * pos.x / screen.size_in_points.x - 1.0,
        1.0 - 2.0 * pos.y / screen.size_in_points.y,
        0.0,
        1.0,
    );
    out.uv = uv;
    out.color = vec4<f32>(
        f32(color & 255u),
        f32((color >> 8u) & 255u),
        f32((color >> 16u) & 255u),
        f32((color >> 24u) & 255u),
    ) / 255.0;
    return out;
}

// Bilinear from the four nearest texels, clamped to the edge: the same arithmetic on every
// GPU, and egui-wgpu's own with predictable filtering (how figures and snapshots are drawn).
fn sample_image(uv: vec2<f32>) -> vec4<f32> {
    let size = vec2<i32>(textureDimensions(image, 0));
    let texel = uv * vec2<f32>(size) - 0.5;
    let f = fract(texel);
    let corner = vec2<i32>(floor(texel));
    let last = size - vec2<i32>(1, 1);
    let tl = textureLoad(image, clamp(corner, vec2<i32>(0, 0), last), 0);
    let tr = textureLoad(image, clamp(corner + vec2<i32>(1, 0), vec2<i32>(0, 0), last), 0);
    let bl = textureLoad(image, clamp(corner + vec2<i32>(0, 1), vec2<i32>(0, 0), last), 0);
    let br = textureLoad(image, clamp(corner + vec2<i32>(1, 1), vec2<i32>(0, 0), last), 0);
    return mix(mix(tl, tr, f.x), mix(bl, br, f.x), f.y);
}

@fragment
fn fs_mesh(in: VertexOutput) -> @location(0) vec4<f32> {
    return in.color * sample_image(in.uv);
}

// Triangles whose corners all sit on egui's white texel (filled shapes and lines, most of a
// figure's pixels): the texel is 1 exactly, so the colour is what the texture would give.
@fragment
fn fs_flat(in: VertexOutput) -> @location(0) vec4<f32> {
    return in.color;
}

// For an sRGB target, which decodes what it is given: the colour leaves linear.
fn linear_from_gamma(c: vec4<f32>) -> vec4<f32> {
    let linear = select(pow((c.rgb + 0.055) / 1.055, vec3<f32>(2.4)), c.rgb / 12.92, c.rgb < vec3<f32>(0.04045));
    return vec4<f32>(linear, c.a);
}

@fragment
fn fs_mesh_srgb_target(in: VertexOutput) -> @location(0) vec4<f32> {
    return linear_from_gamma(in.color * sample_image(in.uv));
}

@fragment
fn fs_flat_srgb_target(in: VertexOutput) -> @location(0) vec4<f32> {
    return linear_from_gamma(in.color);
}
