// Sampling kernel: canonical points from the scene's sampler, warped by the scene's warp.
// `canonical_point` and `warp` are generated for the scene (src/gpu/compose.rs), so a
// pipeline holds only the sampler and warp it draws.
#import rng
#import samplers
#import warps

// Laid out as `SampleParams` in src/gpu/sampling.rs (checked by src/layout.rs).
struct SampleParams {
    sampler: SamplerConfig,
    first_index: vec2<u32>,
    count: u32,
    table_len: u32,
    warp: WarpParams,
}

@group(0) @binding(0) var<uniform> params: SampleParams;
// Per sample what its readers use (`Stored` and `stored`, generated per layout by
// src/gpu/sampling.rs): (x, y, z, pdf), or (x, y). 1D warps keep the canonical xi in y.
@group(0) @binding(1) var<storage, read_write> samples: array<Stored>;

const WORKGROUP_SIZE: u32 = 256u;
const SAMPLES_PER_INVOCATION: u32 = 8u;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    warp_params = params.warp;
    let cfg = prepare_sampler(params.sampler);
    let stride = groups.x * WORKGROUP_SIZE;
    let first = params.first_index;
    // A batch whose indices share the high word (all but those few that straddle a
    // multiple of 2^32) adds to the low word only: no 64-bit add per sample.
    if first.x <= 0xffffffffu - params.count {
        for (var k = 0u; k < SAMPLES_PER_INVOCATION; k++) {
            let local = gid.x + k * stride;
            if local >= params.count {
                return;
            }
            samples[local] = stored(warp(canonical_point(vec2<u32>(first.x + local, first.y), cfg)));
        }
        return;
    }
    for (var k = 0u; k < SAMPLES_PER_INVOCATION; k++) {
        let local = gid.x + k * stride;
        if local >= params.count {
            return;
        }
        samples[local] = stored(warp(canonical_point(add_u64(first, local), cfg)));
    }
}
