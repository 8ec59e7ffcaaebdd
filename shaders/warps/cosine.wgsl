// Cosine: p(x) = cos x on [0, pi/2), x = asin(u).
// Its CPU twin is src/warp/kinds/cosine.rs, operation for operation in f32.
#import warps
#import trig

// asin for u in [0, 1] by Cephes' asinf polynomial: above 1/2 through
// asin(u) = pi/2 - 2 asin(sqrt((1 - u)/2)), where 1 - u is exact, so it stays accurate
// as u nears 1 (the built-in asin may lose four digits there).
fn asin_unit(u: f32) -> f32 {
    let a = clamp(u, 0.0, 1.0);
    var x = a;
    var z = a * a;
    let high = a > 0.5;
    if high {
        z = 0.5 * (1.0 - a);
        x = sqrt(z);
    }
    var r = ((((0.042163199 * z + 0.024181311) * z + 0.045470025) * z + 0.074953005) * z + 0.16666752) * z * x + x;
    if high {
        r = 1.5707964 - (r + r);
    }
    return r;
}
fn cosine_sample(u: f32) -> f32 {
    return min(asin_unit(u), HALF_PI_BELOW);
}
fn cosine_pdf(x: f32) -> f32 {
    return select(0.0, max(sincos(x).x, 0.0), x >= 0.0 && x <= HALF_PI_BELOW);
}
