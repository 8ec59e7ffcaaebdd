// The hemisphere z >= 0, uniform: z = 1 - xi1, phi = 2 pi xi2, p = 1 / (2 pi).
// sin(theta) as sqrt((1 - z)(1 + z)), where 1 + z = 2 - xi rounds once.
// Its CPU twin is src/warp/kinds/hemisphere.rs, operation for operation in f32.
#import sphere

fn hemisphere_sample(u: vec2<f32>) -> vec3<f32> {
    return sphere_point(1.0 - u.x, u.y);
}
fn hemisphere_pdf(w: vec3<f32>) -> f32 {
    return select(0.0, 0.5 * INV_PI, w.z >= 0.0);
}
