// Exponential with rate lambda: p(x) = lambda exp(-lambda x) on [0, inf),
// x = -log(1 - xi) / lambda, guarded where the method fails: xi near 0 and near 1.
// Its CPU twin is src/warp/kinds/exponential.rs, operation for operation in f32.

// Laid out as `ExponentialParams` in src/warp/kinds/exponential.rs (checked by src/layout.rs).
struct ExponentialParams {
    lambda: f32,
    _pad0: f32,
    _pad1: f32,
    _pad2: f32,
}
fn exponential_params(s: vec4<f32>) -> ExponentialParams {
    return ExponentialParams(s.x, s.y, s.z, s.w);
}

// -log(1 - u). Below 1/2 as 2 atanh(z) with z = u / (2 - u) <= 1/3, by the odd series
// 2 z (1 + z^2/3 + z^4/5 + ... + z^14/15) (the next term is below 2^-26 of the sum): a
// driver's log loses relative accuracy as its result nears 0 (lavapipe's: 65 ulps at
// u = 0.023, millions at u = 2^-24). Above 1/2, 1 - u <= 1/2 is exact and log(1 - u) is
// at least log 2 in size, where the driver's log keeps its relative accuracy.
fn neg_log1m(u: f32) -> f32 {
    if u < 0.5 {
        let z = u / (2.0 - u);
        let z2 = z * z;
        let s = 1.0 + z2 * (0.33333334 + z2 * (0.2 + z2 * (0.14285715 + z2 * (0.11111111
            + z2 * (0.09090909 + z2 * (0.07692308 + z2 * 0.06666667))))));
        return 2.0 * z * s;
    }
    return -log(1.0 - u);
}
fn exponential_sample(u: f32, lambda: f32) -> f32 {
    return max(neg_log1m(u) / lambda, 0.0);
}
fn exponential_pdf(x: f32, lambda: f32) -> f32 {
    return select(0.0, lambda * exp(-lambda * x), x >= 0.0);
}
