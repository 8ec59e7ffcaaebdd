// The unit sphere, uniform: z = 1 - 2 xi1, phi = 2 pi xi2, p = 1 / (4 pi).
// sin(theta) = sqrt(1 - z^2) as sqrt((1 - z)(1 + z)): both factors are exact for
// canonical xi (2 xi and 2 - 2 xi); 1 - z * z cancels near the poles (the stability ladder).
// Its CPU twin is src/warp/kinds/sphere.rs, operation for operation in f32.
#import warps
#import trig

// The point at height z and azimuth 2 pi t.
fn sphere_point(z: f32, t: f32) -> vec3<f32> {
    let r = sqrt(max(0.0, (1.0 - z) * (1.0 + z)));
    return vec3<f32>(r * sincos_turns(t), z);
}
fn sphere_sample(u: vec2<f32>) -> vec3<f32> {
    return sphere_point(1.0 - 2.0 * u.x, u.y);
}
fn sphere_pdf() -> f32 {
    return 0.25 * INV_PI;
}
