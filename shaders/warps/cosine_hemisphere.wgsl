// The hemisphere z >= 0, cosine-weighted (p = cos(theta) / pi), by Malley's method: the
// concentric disk projected up. z = sqrt(1 - r^2) as sqrt((1 - r)(1 + r)), which keeps its
// accuracy near the horizon.
// Its CPU twin is src/warp/kinds/cosine_hemisphere.rs, operation for operation in f32.
#import disk_concentric

fn cosine_hemisphere_sample(u: vec2<f32>) -> vec3<f32> {
    let p = disk_concentric_polar(u);
    let d = p.x * vec2<f32>(cos(p.y), sin(p.y));
    return vec3<f32>(d, sqrt(max(0.0, (1.0 - p.x) * (1.0 + p.x))));
}
fn cosine_hemisphere_pdf(w: vec3<f32>) -> f32 {
    return max(w.z, 0.0) * INV_PI;
}
