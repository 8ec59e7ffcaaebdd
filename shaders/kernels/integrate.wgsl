// Progressive integration kernel. Each invocation accumulates many weighted samples
// v = f(X)/p(X) (Monte Carlo) or quadrature terms in registers (the values themselves,
// compensated by two-sum, and their squares shifted by the running estimate so they do not
// cancel), and writes one partial; the partials are
// merged in f64 on the CPU (Chan's merge). No workgroup barriers: on a
// software rasteriser they cost more than the samples.
// `point_value` is generated per method (src/integrate/method.rs).
#import rng
#import samplers
#import warps
#import integrands

// Laid out as `IntegrateParams` in src/integrate/kernel.rs (checked by src/layout.rs).
struct IntegrateParams {
    // The sampler's base configuration: each replicate's seed is replicate_seed(seed, r),
    // its count floor(N / R), one more below `remainder`.
    sampler: SamplerConfig,
    // The first point of this batch within each replicate (64-bit).
    first_index: vec2<u32>,
    // Points in this batch, all replicates together: point j of the batch is point
    // first_index + j / R of replicate j mod R.
    count: u32,
    table_len: u32,
    warp: WarpParams,
    // Subtracted from every value before it is squared: the running estimate.
    shift: f32,
    // Quadrature on cubes: nodes per axis; the rule, 0 left / 1 midpoint / 2 trapezoid.
    nodes_per_axis: u32,
    rule: u32,
    // R independent randomisations of the sampler (1 for independent points).
    replicates: u32,
    // Replicates below this have one point more than sampler.count.
    remainder: u32,
    // 1.0 compensates the sums (two-sum), 0.0 sums plainly (tests compare the two). Read
    // from a buffer, so no compiler can fold the compensation away (Mesa's does, else).
    compensate: f32,
    // Nodes of a 1D rule (64-bit).
    nodes: vec2<u32>,
    // The cube's dimension, read by kernels built for any dimension (`cube_dims`).
    dims: u32,
}

// Laid out as `Partial` in src/integrate/estimate.rs (checked by src/layout.rs).
struct Partial {
    // Sum of c v with c the quadrature weight (1 for MC), and the sum of its rounding
    // errors: the sum is sum + compensation.
    sum: f32,
    compensation: f32,
    // Sums of c (v - shift)^2 and c.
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
// params.dims, read once by `main` for a `point_value` built for any dimension.
var<private> cube_dims: u32;
@group(0) @binding(1) var<storage, read_write> partials: array<Partial>;

const WORKGROUP_SIZE: u32 = 64u;
// Set per pipeline: 1 when the integrand has loops of its own, since llvmpipe stops every
// loop of an invocation once they have run 65535 iterations in all (src/integrate/kernel.rs).
override SAMPLES_PER_INVOCATION: u32 = 1024u;
// Samples a trip of the loop takes: four (the last trip masked), or one.
override LANES: u32 = select(1u, 4u, SAMPLES_PER_INVOCATION >= 4u);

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

// A 64-bit integer (low, high word) as the nearest f32: the top 32 bits with a sticky bit
// for the rest are converted once, so the result is rounded once.
fn u64_to_f32(v: vec2<u32>) -> f32 {
    if v.y == 0u {
        return f32(v.x);
    }
    let shift = 32u - countLeadingZeros(v.y);
    if shift == 32u {
        return ldexp(f32(v.y | select(0u, 1u, v.x != 0u)), 32);
    }
    let top = (v.y << (32u - shift)) | (v.x >> shift);
    let sticky = select(0u, 1u, (v.x << (32u - shift)) != 0u);
    return ldexp(f32(top | sticky), i32(shift));
}

// Node `index` of a 1D rule with params.nodes nodes (both 64-bit): (x in [0,1], weight).
// The midpoint (2k + 1) / 2n is rounded once per term, so for n a power of two the nodes'
// rounding errors cancel in pairs.
fn quadrature_node_1d(index: vec2<u32>) -> vec2<f32> {
    let n = params.nodes;
    if params.rule == 1u {
        let odd = vec2<u32>((index.x << 1u) | 1u, (index.y << 1u) | (index.x >> 31u));
        let twice_n = vec2<u32>(n.x << 1u, (n.y << 1u) | (n.x >> 31u));
        return vec2<f32>(u64_to_f32(odd) / u64_to_f32(twice_n), 1.0);
    }
    if params.rule == 0u {
        return vec2<f32>(u64_to_f32(index) / u64_to_f32(n), 1.0);
    }
    let last = vec2<u32>(n.x - 1u, n.y - select(0u, 1u, n.x == 0u));
    let ends = all(index == vec2<u32>(0u)) || all(index == last);
    return vec2<f32>(u64_to_f32(index) / u64_to_f32(last), select(1.0, 0.5, ends));
}

fn finite(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7f800000u) != 0x7f800000u;
}

// The sums `acc` with one more point (the caller counts the points of a trip): non-finite
// values are counted and left out, the value's sum is compensated, the rest are plain sums.
fn add_point(acc: Partial, p: PointValue, valid: bool, shift: f32, compensate: f32) -> Partial {
    let ok = valid && finite(p.value) && finite(p.inv_pdf);
    let c = select(0.0, p.weight, ok);
    let v = select(0.0, p.value, ok);
    // Knuth's two-sum: sum + y = t + e exactly, and the errors e are summed apart, so
    // (sum, compensation) is the invocation's sum to about u^2 of it. In exact arithmetic
    // e is 0, and Mesa's optimiser folds it to 0 (plain summation, bit for bit) unless t
    // and z pass through a factor it cannot see: the uniform `compensate`, 1.0 (or 0.0 to
    // sum plainly).
    let y = c * v;
    let t = acc.sum + y;
    let t_seen = t * compensate;
    let z = (t_seen - acc.sum) * compensate;
    let e = (acc.sum - (t_seen - z)) + (y - z);
    // The shifted value is squared, not summed: its rounding stays out of the mean.
    let d = v - shift;
    var out: Partial;
    out.sum = t;
    out.compensation = acc.compensation + e * compensate;
    out.sum_sq = acc.sum_sq + c * d * d;
    out.weight = acc.weight + c;
    out.inv_pdf = acc.inv_pdf + select(0.0, p.inv_pdf, ok);
    // v is finite: a compare and a select, where max() also handles NaN.
    let size = abs(v);
    out.max_value = select(acc.max_value, size, size > acc.max_value);
    out.nonfinite = acc.nonfinite + select(0u, 1u, valid && !ok);
    out.zero_pdf = acc.zero_pdf + select(0u, 1u, valid && p.zero_pdf);
    out.count = acc.count;
    return out;
}

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    // The uniforms every sample reads are read once here: llvmpipe reads a uniform inside
    // a loop once per lane.
    warp_params = params.warp;
    cube_dims = params.dims;
    let shift = params.shift;
    let compensate = params.compensate;
    // The stride is a multiple of R (the host rounds the workgroups up), so every point an
    // invocation visits belongs to one replicate, and its partial to that replicate.
    let stride = groups.x * WORKGROUP_SIZE;
    let replicates = params.replicates;
    let replicate = gid.x % replicates;
    var cfg = params.sampler;
    cfg.seed = replicate_seed(params.sampler.seed, replicate, replicates);
    cfg.count = params.sampler.count + select(0u, 1u, replicate < params.remainder);
    cfg = prepare_sampler(cfg);
    let first = add_u64(params.first_index, gid.x / replicates);
    let point_stride = stride / replicates;
    // Points gid, gid + stride, ... of the batch below count: at most SAMPLES_PER_INVOCATION.
    var steps = 0u;
    if gid.x < params.count {
        steps = min(SAMPLES_PER_INVOCATION, (params.count - gid.x - 1u) / stride + 1u);
    }
    // LANES samples per trip, the last trip masked. A trip's samples are one chain of
    // values and the sums are stored once per trip: llvmpipe blends every store inside a
    // loop with the lanes' mask, which cost more than the samples when each was stored.
    var out: Partial;
    for (var k = 0u; k < steps; k += LANES) {
        // A batch's points share the high word of their index (the host splits batches
        // there), so a sample's index is one 32-bit add.
        let at = first.x + k * point_stride;
        if LANES == 4u {
            let s1 = add_point(out, point_value(vec2<u32>(at, first.y), cfg), true, shift, compensate);
            let s2 = add_point(s1, point_value(vec2<u32>(at + point_stride, first.y), cfg), k + 1u < steps, shift, compensate);
            let s3 = add_point(s2, point_value(vec2<u32>(at + 2u * point_stride, first.y), cfg), k + 2u < steps, shift, compensate);
            out = add_point(s3, point_value(vec2<u32>(at + 3u * point_stride, first.y), cfg), k + 3u < steps, shift, compensate);
        } else {
            out = add_point(out, point_value(vec2<u32>(at, first.y), cfg), true, shift, compensate);
        }
        // Points summed, counted as their trips run: a driver that cut the loop short
        // shows here.
        out.count += min(LANES, steps - k);
    }
    partials[gid.x] = out;
}
