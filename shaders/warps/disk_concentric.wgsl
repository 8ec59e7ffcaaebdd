// The unit disk, uniform, by Shirley and Chiu's concentric map: it keeps strata compact.
// Its CPU twin is src/warp/kinds/disk_concentric.rs, operation for operation in f32.
#import warps

// Returns (r, theta), r >= 0.
fn disk_concentric_polar(u: vec2<f32>) -> vec2<f32> {
    let o = 2.0 * u - vec2<f32>(1.0);
    if o.x == 0.0 && o.y == 0.0 {
        return vec2<f32>(0.0);
    }
    if abs(o.x) > abs(o.y) {
        return vec2<f32>(abs(o.x), (PI / 4.0) * (o.y / o.x) + select(0.0, PI, o.x < 0.0));
    }
    return vec2<f32>(abs(o.y), (PI / 2.0) - (PI / 4.0) * (o.x / o.y) + select(0.0, PI, o.y < 0.0));
}
fn disk_concentric_sample(u: vec2<f32>) -> vec2<f32> {
    let p = disk_concentric_polar(u);
    return p.x * vec2<f32>(cos(p.y), sin(p.y));
}
