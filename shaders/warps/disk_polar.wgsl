// The unit disk, uniform, by polar coordinates: r = sqrt(xi1), phi = 2 pi xi2; and the
// classic mistake, r = xi1 (the area element r dr dphi forgotten), which crowds the centre.
// Its CPU twin is src/warp/kinds/disk_polar.rs, operation for operation in f32.
#import warps
#import trig

fn disk_polar_sample(u: vec2<f32>) -> vec2<f32> {
    return sqrt(u.x) * sincos_turns(u.y);
}

fn disk_polar_without_jacobian(u: vec2<f32>) -> vec2<f32> {
    return u.x * sincos_turns(u.y);
}
