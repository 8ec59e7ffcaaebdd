// The integration kernel's shape with nothing but the quarter circle's plain sum: 64
// invocations a workgroup, SAMPLES_PER_INVOCATION points each, four a trip, one partial
// each; a point is one PCG hash (Jarzynski and Olano, "Hash Functions for GPU Rendering",
// 2020) and sqrt(1 - x^2). No sampler keys, no diagnostics, no compensation. `warpscope
// bench` and the throughput guard time the integration kernel against it in one process
// (src/integrate/bare.rs): what the rest costs on top of a bare loop.
#import rng

// Laid out as `BareParams` in src/integrate/bare.rs: points 0..count are summed.
struct BareParams {
    count: u32,
    _pad0: u32,
    _pad1: vec2<u32>,
}

@group(0) @binding(0) var<uniform> params: BareParams;
@group(0) @binding(1) var<storage, read_write> partials: array<f32>;

const WORKGROUP_SIZE: u32 = 64u;
override SAMPLES_PER_INVOCATION: u32 = 1024u;

fn pcg_hash(i: u32) -> u32 {
    let state = i * 747796405u + 2891336453u;
    let word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

fn quarter_circle_at(i: u32) -> f32 {
    let x = xi_from_bits(pcg_hash(i));
    return sqrt(1.0 - x * x);
}

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let stride = groups.x * WORKGROUP_SIZE;
    var steps = 0u;
    if gid.x < params.count {
        steps = min(SAMPLES_PER_INVOCATION, (params.count - gid.x - 1u) / stride + 1u);
    }
    var sum = 0.0;
    for (var k = 0u; k < steps; k += 4u) {
        let at = gid.x + k * stride;
        sum += quarter_circle_at(at)
            + select(0.0, quarter_circle_at(at + stride), k + 1u < steps)
            + select(0.0, quarter_circle_at(at + 2u * stride), k + 2u < steps)
            + select(0.0, quarter_circle_at(at + 3u * stride), k + 3u < steps);
    }
    partials[gid.x] = sum;
}
