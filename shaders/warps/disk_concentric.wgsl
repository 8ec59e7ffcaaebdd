// The unit disk, uniform, by Shirley and Chiu's concentric map: it keeps strata compact.
// The square's point o = 2 xi - 1 goes to radius max(|o.x|, |o.y|) at the angle
// (pi/4) o.y/o.x (plus pi where o.x < 0) in the triangles left and right, and
// pi/2 - (pi/4) o.x/o.y (plus pi where o.y < 0) in those above and below: each angle's
// cosine and sine within its triangle's octant, turned by the sign of o.x or o.y.
// Its CPU twin is src/warp/kinds/disk_concentric.rs, operation for operation in f32.
#import warps
#import trig

// max(|o.x|, |o.y|), exact: the cosine-weighted hemisphere's height comes from it.
fn disk_concentric_radius(u: vec2<f32>) -> f32 {
    let o = 2.0 * u - vec2<f32>(1.0);
    return max(abs(o.x), abs(o.y));
}
fn disk_concentric_sample(u: vec2<f32>) -> vec2<f32> {
    let o = 2.0 * u - vec2<f32>(1.0);
    if o.x == 0.0 && o.y == 0.0 {
        return vec2<f32>(0.0);
    }
    if abs(o.x) > abs(o.y) {
        return o.x * sincos_octant(TRIG_QUARTER_PI * (o.y / o.x));
    }
    return o.y * sincos_octant(TRIG_QUARTER_PI * (o.x / o.y)).yx;
}
