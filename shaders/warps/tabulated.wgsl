// Tabulated: a piecewise-constant pdf on [a, b] with `count` equal bins, inverted by
// searching their CDF in `table` (a built-in f, or one typed as WGSL, tabulated first).
// Its CPU twin is src/warp/kinds/tabulated.rs, operation for operation in f32.
#import warps

// Laid out as `TabulatedParams` in src/warp/kinds/tabulated.rs (checked by src/layout.rs).
// The range the table's bins cover.
struct TabulatedParams {
    a: f32,
    b: f32,
    _pad0: f32,
    _pad1: f32,
}
fn tabulated_params(s: vec4<f32>) -> TabulatedParams {
    return TabulatedParams(s.x, s.y, s.z, s.w);
}

fn tabulated_sample(u: f32, a: f32, b: f32, count: u32) -> vec2<f32> {
    let k = cdf_search(u, 0u, count);
    let lo = table_cdf_before(k, 0u);
    let mass = table[k] - lo;
    let width = (b - a) / f32(count);
    let t = clamp((u - lo) / mass, 0.0, 1.0);
    let x = clamp(a + (f32(k) + t) * width, a, b);
    return vec2<f32>(x, mass / width);
}
