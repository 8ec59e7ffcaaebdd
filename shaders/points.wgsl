// Point cloud: one small quad per sample, read straight from the sample buffer.

// Kept in sync with `PointUniforms` in src/figure/points.rs.
struct PointUniforms {
    // Data space (x, y, z) to the clip space of the callback's viewport.
    clip_from_data: mat4x4<f32>,
    color: vec4<f32>,
    // Half the quad's extent in clip units, per axis.
    half_size: vec2<f32>,
    // 1: plot (x, y); 3: project (x, y, z) through clip_from_data.
    dims: u32,
    _pad: u32,
}

@group(0) @binding(0) var<uniform> uniforms: PointUniforms;
@group(0) @binding(1) var<storage, read> samples: array<vec4<f32>>;

struct VertexOut {
    @builtin(position) position: vec4<f32>,
    @location(0) color: vec4<f32>,
}

const CORNERS: array<vec2<f32>, 6> = array<vec2<f32>, 6>(
    vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
    vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(-1.0, 1.0),
);

@vertex
fn vs_main(@builtin(vertex_index) vertex: u32, @builtin(instance_index) instance: u32) -> VertexOut {
    let s = samples[instance];
    var p = vec4<f32>(s.xy, 0.0, 1.0);
    if uniforms.dims == 3u {
        p = vec4<f32>(s.xyz, 1.0);
    }
    var clip = uniforms.clip_from_data * p;
    clip = clip / clip.w;
    var out: VertexOut;
    out.position = vec4<f32>(clip.xy + CORNERS[vertex] * uniforms.half_size, 0.5, 1.0);
    out.color = uniforms.color;
    return out;
}

// Dense clouds: one pixel per sample, no quad (six times fewer vertices).
@vertex
fn vs_pixel(@builtin(vertex_index) vertex: u32) -> VertexOut {
    let s = samples[vertex];
    var p = vec4<f32>(s.xy, 0.0, 1.0);
    if uniforms.dims == 3u {
        p = vec4<f32>(s.xyz, 1.0);
    }
    let clip = uniforms.clip_from_data * p;
    var out: VertexOut;
    out.position = vec4<f32>(clip.xy / clip.w, 0.5, 1.0);
    out.color = uniforms.color;
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    return in.color;
}
