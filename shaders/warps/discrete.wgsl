// Discrete: outcome k (plus an offset, e.g. 1 for a die) with probability w_k / sum w,
// by searching the outcomes' CDF in `table`.
// Its CPU twin is src/warp/kinds/discrete.rs, operation for operation in f32.
#import warps

// Laid out as `DiscreteParams` in src/warp/kinds/discrete.rs (checked by src/layout.rs).
struct DiscreteParams {
    first: f32,
    _pad0: f32,
    _pad1: f32,
    _pad2: f32,
}
fn discrete_params(s: vec4<f32>) -> DiscreteParams {
    return DiscreteParams(s.x, s.y, s.z, s.w);
}

fn discrete_sample(u: f32, count: u32, offset: f32) -> vec2<f32> {
    let k = cdf_search(u, 0u, count);
    return vec2<f32>(f32(k) + offset, table[k] - table_cdf_before(k, 0u));
}
