// Progressive integration kernel. Each invocation accumulates many weighted samples
// v = f(X)/p(X) (Monte Carlo) or quadrature terms in registers, shifted by the running
// estimate so the sums of squares do not cancel, and writes one partial; the partials are
// merged without loss in f64 on the CPU (Chan's merge). No workgroup barriers: on a
// software rasteriser they cost more than the samples.
// `point_value` is generated per method (src/integrate/method.rs).
#import rng
#import samplers
#import warps
#import integrands

// Kept in sync with `IntegrateParams` in src/gpu/integration.rs.
struct IntegrateParams {
    sampler: SamplerConfig,
    first_index: vec2<u32>,
    count: u32,
    table_len: u32,
    warp: array<vec4<f32>, 2>,
    // Subtracted from every value before it is summed: the running estimate.
    shift: f32,
    // Quadrature: nodes per axis, and 0 left / 1 midpoint / 2 trapezoid.
    nodes_per_axis: u32,
    rule: u32,
    _pad: u32,
}

// Kept in sync with `Partial` in src/gpu/integration.rs.
struct Partial {
    // Sums of c (v - shift), c (v - shift)^2 and c, with c the quadrature weight (1 for MC).
    sum: f32,
    sum_sq: f32,
    weight: f32,
    // Sum of 1/p over samples inside the integrand's domain: estimates Vol(D) when p is a
    // normalised density covering D.
    inv_pdf: f32,
    max_value: f32,
    // Samples whose value was NaN or Inf (left out of the sums).
    nonfinite: u32,
    // Samples with p = 0 but f != 0: the estimator is biased.
    zero_pdf: u32,
    count: u32,
}

@group(0) @binding(0) var<uniform> params: IntegrateParams;
@group(0) @binding(1) var<storage, read_write> partials: array<Partial>;

const WORKGROUP_SIZE: u32 = 64u;
const SAMPLES_PER_INVOCATION: u32 = 1024u;

// What one sample contributes: (value v, quadrature weight c, 1/p inside D or 0, flags)
// with flags bit 0: p = 0 while f != 0.
struct PointValue {
    value: f32,
    weight: f32,
    inv_pdf: f32,
    zero_pdf: bool,
}

// Monte Carlo: v = f / p, with the bias and domain bookkeeping (branch-free: one
// reciprocal, selects instead of divergent branches).
fn mc_value(f: f32, pdf: f32, inside: bool) -> PointValue {
    let positive = pdf > 0.0;
    let inv = select(0.0, 1.0 / pdf, positive);
    var out: PointValue;
    out.weight = 1.0;
    out.value = f * inv;
    out.inv_pdf = select(0.0, inv, inside);
    out.zero_pdf = !positive && f != 0.0;
    return out;
}

// Node `index` of a tensor grid with nodes_per_axis^dims nodes: (x in [0,1], weight).
fn quadrature_node(index: u32, dim: u32) -> vec2<f32> {
    var cell = index;
    for (var d = 0u; d < dim; d++) {
        cell /= params.nodes_per_axis;
    }
    let k = cell % params.nodes_per_axis;
    let n = f32(params.nodes_per_axis);
    if params.rule == 0u {
        return vec2<f32>(f32(k) / n, 1.0);
    }
    if params.rule == 1u {
        return vec2<f32>((f32(k) + 0.5) / n, 1.0);
    }
    let ends = k == 0u || k + 1u == params.nodes_per_axis;
    return vec2<f32>(f32(k) / (n - 1.0), select(1.0, 0.5, ends));
}

fn finite(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7f800000u) != 0x7f800000u;
}

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let stride = groups.x * WORKGROUP_SIZE;
    // Kahan-compensated sum of c (v - shift); plain sums for the rest.
    var sum = 0.0;
    var compensation = 0.0;
    var sum_sq = 0.0;
    var weight = 0.0;
    var inv_pdf = 0.0;
    var max_value = 0.0;
    var nonfinite = 0u;
    var zero_pdf = 0u;
    // Samples gid, gid + stride, ... below count: at most SAMPLES_PER_INVOCATION.
    var steps = 0u;
    if gid.x < params.count {
        steps = min(SAMPLES_PER_INVOCATION, (params.count - gid.x - 1u) / stride + 1u);
    }
    // Four samples per trip (a fixed inner loop the compiler unrolls), the last trip
    // masked: loop overhead is most of a sample's cost on a software rasteriser.
    for (var k = 0u; k < steps; k += 4u) {
        for (var j = 0u; j < 4u; j++) {
            let valid = k + j < steps;
            let index = add_u64(params.first_index, gid.x + (k + j) * stride);
            let p = point_value(index);
            let ok = valid && finite(p.value) && finite(p.inv_pdf);
            nonfinite += select(0u, 1u, valid && !ok);
            zero_pdf += select(0u, 1u, valid && p.zero_pdf);
            let c = select(0.0, p.weight, ok);
            let d = select(0.0, p.value - params.shift, ok);
            let y = c * d - compensation;
            let t = sum + y;
            compensation = (t - sum) - y;
            sum = t;
            sum_sq += c * d * d;
            weight += c;
            inv_pdf += select(0.0, p.inv_pdf, ok);
            max_value = max(max_value, select(0.0, abs(p.value), ok));
        }
    }
    let count = steps;
    var out: Partial;
    out.sum = sum;
    out.sum_sq = sum_sq;
    out.weight = weight;
    out.inv_pdf = inv_pdf;
    out.max_value = max_value;
    out.nonfinite = nonfinite;
    out.zero_pdf = zero_pdf;
    out.count = count;
    partials[gid.x] = out;
}
