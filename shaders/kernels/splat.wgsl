// Point clouds: every sample is splatted into a count per pixel (compute), a round dot of
// one to six pixels across around it (src/figure/points.rs chooses), and each pixel is then drawn as the colour of that many overlapping
// points (fragment).
// Only new samples are splatted while a view stands still, so a frame costs one pass over
// the view's pixels, not one vertex per sample.

// Laid out as `SplatUniforms` in src/figure/points.rs (checked by src/layout.rs).
struct SplatUniforms {
    // Data space (x, y, z) to the view's clip space.
    clip_from_data: mat4x4<f32>,
    // Premultiplied colour of one point.
    color: vec4<f32>,
    // The view in pixels.
    size: vec2<u32>,
    // Samples first .. first + count are splatted by this dispatch.
    first: u32,
    count: u32,
    // Invocations per dispatch row (dispatches are 2D past 65535 workgroups).
    row: u32,
    // 1: plot (x, y); 3: project (x, y, z).
    dims: u32,
    // Side of the square of pixels around a sample that its round dot fills (`in_dot`).
    footprint: u32,
    // f32 components per sample: 4 (x, y, z, pdf) or 2 (x, y) (src/gpu/sampling.rs).
    stride: u32,
}

@group(0) @binding(0) var<uniform> splat: SplatUniforms;
@group(0) @binding(1) var<storage, read> samples: array<f32>;
@group(0) @binding(2) var<storage, read_write> density: array<atomic<u32>>;

// Whether pixel (dx, dy) of a dot's square of side `footprint` is inside the dot: the disc
// through the middles of the square's sides (its CPU twin is `in_dot` in
// src/figure/points.rs).
fn in_dot(dx: u32, dy: u32, footprint: u32) -> bool {
    let c = 0.5 * (f32(footprint) - 1.0);
    let p = vec2<f32>(f32(dx) - c, f32(dy) - c);
    let r = 0.5 * f32(footprint);
    return dot(p, p) <= r * r;
}

@compute @workgroup_size(64)
fn splat_main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x + gid.y * splat.row;
    if i >= splat.count {
        return;
    }
    let at = (splat.first + i) * splat.stride;
    var p = vec4<f32>(samples[at], samples[at + 1u], 0.0, 1.0);
    if splat.dims == 3u {
        p.z = samples[at + 2u];
    }
    let clip = splat.clip_from_data * p;
    let ndc = clip.xy / clip.w;
    // The pixel a one-pixel point at this position covers (y down); a larger footprint
    // takes the block whose centre is nearest.
    let offset = 0.5 * f32(splat.footprint - 1u);
    let px = (ndc.x * 0.5 + 0.5) * f32(splat.size.x) - offset;
    let py = (0.5 - ndc.y * 0.5) * f32(splat.size.y) - offset;
    for (var dy = 0u; dy < splat.footprint; dy++) {
        for (var dx = 0u; dx < splat.footprint; dx++) {
            if !in_dot(dx, dy, splat.footprint) {
                continue;
            }
            let x = px + f32(dx);
            let y = py + f32(dy);
            if x >= 0.0 && y >= 0.0 && x < f32(splat.size.x) && y < f32(splat.size.y) {
                atomicAdd(&density[u32(y) * splat.size.x + u32(x)], 1u);
            }
        }
    }
}

struct DensityOut {
    @builtin(position) position: vec4<f32>,
    // Position in the view, 0 to 1 across, 0 to 1 down.
    @location(0) uv: vec2<f32>,
}

// One triangle covering the view.
@vertex
fn vs_density(@builtin(vertex_index) vertex: u32) -> DensityOut {
    let corner = vec2<f32>(f32((vertex << 1u) & 2u), f32(vertex & 2u));
    var out: DensityOut;
    out.position = vec4<f32>(corner * vec2<f32>(2.0, -2.0) + vec2<f32>(-1.0, 1.0), 0.5, 1.0);
    out.uv = corner;
    return out;
}

@fragment
fn fs_density(in: DensityOut) -> @location(0) vec4<f32> {
    let pixel = vec2<u32>(in.uv * vec2<f32>(splat.size));
    if pixel.x >= splat.size.x || pixel.y >= splat.size.y {
        discard;
    }
    let k = atomicLoad(&density[pixel.y * splat.size.x + pixel.x]);
    if k == 0u {
        discard;
    }
    // k points of alpha a blended over each other: coverage 1 - (1 - a)^k.
    let a = splat.color.a;
    let coverage = 1.0 - pow(1.0 - a, f32(k));
    return splat.color * (coverage / a);
}
