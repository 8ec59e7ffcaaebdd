// The unit disk, uniform, by polar coordinates: r = sqrt(xi1), phi = 2 pi xi2.
// Its CPU twin is src/warp/kinds/disk_polar.rs, operation for operation in f32.
#import warps

fn disk_polar_sample(u: vec2<f32>) -> vec2<f32> {
    let r = sqrt(u.x);
    let phi = TWO_PI * u.y;
    return vec2<f32>(r * cos(phi), r * sin(phi));
}
