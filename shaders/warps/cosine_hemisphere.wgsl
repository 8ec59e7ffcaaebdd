// The hemisphere z >= 0, cosine-weighted (p = cos(theta) / pi), by Malley's method: the
// concentric disk projected up. z = sqrt(1 - r^2) as sqrt((1 - r)(1 + r)), which keeps its
// accuracy near the horizon.
// Its CPU twin is src/warp/kinds/cosine_hemisphere.rs, operation for operation in f32.
#import disk_concentric

fn cosine_hemisphere_sample(u: vec2<f32>) -> vec3<f32> {
    let r = disk_concentric_radius(u);
    return vec3<f32>(disk_concentric_sample(u), sqrt(max(0.0, (1.0 - r) * (1.0 + r))));
}
fn cosine_hemisphere_pdf(w: vec3<f32>) -> f32 {
    return max(w.z, 0.0) * INV_PI;
}
