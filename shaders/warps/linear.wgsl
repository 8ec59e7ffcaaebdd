// Linear: p(x) proportional to x on [a, b], 0 <= a < b.
// Normalised as in the lecture: c = (b^2 - a^2) / 2, P(x) = (x^2 - a^2) / (b^2 - a^2),
// so x = sqrt(a^2 + u (b^2 - a^2)); a = 2, b = 4 gives 2 sqrt(3u + 1).
// With `normalized` = 0 it keeps the [0,1] recipe (p = 2x, x = sqrt(u)) on purpose:
// the lecture's "nothing happens" failure, every sample outside [2, 4].
// Its CPU twin is src/warp/kinds/linear.rs, operation for operation in f32.

// Laid out as `LinearParams` in src/warp/kinds/linear.rs (checked by src/layout.rs).
// `normalized` is 1 or 0.
struct LinearParams {
    a: f32,
    b: f32,
    normalized: f32,
    _pad0: f32,
}
fn linear_params(s: vec4<f32>) -> LinearParams {
    return LinearParams(s.x, s.y, s.z, s.w);
}

fn linear_sample(u: f32, a: f32, b: f32, normalized: f32) -> f32 {
    if normalized == 0.0 {
        return sqrt(u);
    }
    return clamp(sqrt(a * a + u * (b * b - a * a)), a, b);
}
fn linear_pdf(x: f32, a: f32, b: f32, normalized: f32) -> f32 {
    if normalized == 0.0 {
        return 2.0 * x;
    }
    return select(0.0, 2.0 * x / (b * b - a * a), x >= a && x <= b);
}
