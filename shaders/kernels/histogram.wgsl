// Histogram of the x coordinate of samples, binned on the GPU: equal bins on [lo, hi]
// (hi itself in the last bin), then one count below lo and one above hi or not finite.

// Laid out as `HistogramParams` in src/gpu/histogram.rs (checked by src/layout.rs).
struct HistogramParams {
    lo: f32,
    hi: f32,
    bins: u32,
    first: u32,
    count: u32,
    // Invocations per dispatch row (dispatches are 2D past 65535 workgroups).
    row: u32,
    // f32 components per sample: 4 (x, y, z, pdf) or 2 (x, y) (src/gpu/sampling.rs).
    stride: u32,
    _pad: u32,
}

@group(0) @binding(0) var<uniform> params: HistogramParams;
@group(0) @binding(1) var<storage, read> samples: array<f32>;
@group(0) @binding(2) var<storage, read_write> counts: array<atomic<u32>>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x + gid.y * params.row;
    if i >= params.count {
        return;
    }
    let x = samples[(params.first + i) * params.stride];
    var k = params.bins + 1u;
    if x < params.lo {
        k = params.bins;
    } else if x <= params.hi {
        let t = (x - params.lo) / (params.hi - params.lo) * f32(params.bins);
        k = min(u32(t), params.bins - 1u);
    }
    atomicAdd(&counts[k], 1u);
}
