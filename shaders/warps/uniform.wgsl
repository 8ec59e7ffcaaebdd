// Uniform on [a, b): x = a + (b - a) xi, p = 1 / (b - a).
// Its CPU twin is src/warp/kinds/uniform.rs, operation for operation in f32.

// Laid out as `UniformParams` in src/warp/kinds/uniform.rs (checked by src/layout.rs).
struct UniformParams {
    a: f32,
    b: f32,
    _pad0: f32,
    _pad1: f32,
}
fn uniform_params(s: vec4<f32>) -> UniformParams {
    return UniformParams(s.x, s.y, s.z, s.w);
}

fn uniform_sample(u: f32, a: f32, b: f32) -> f32 {
    return clamp(a + (b - a) * u, a, b);
}
fn uniform_pdf(x: f32, a: f32, b: f32) -> f32 {
    return select(0.0, 1.0 / (b - a), x >= a && x <= b);
}
