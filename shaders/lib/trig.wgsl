// Sine and cosine to f32 accuracy on every backend. WGSL promises its built-in sin and cos
// only to 2^-11 absolute, and only on [-pi, pi]; SwiftShader (a browser without a GPU)
// errs by about 1e-4, enough to take a hemisphere warp's directions off the unit sphere.
// These reduce the argument to [-pi/4, pi/4] (exactly, a quarter turn at a time) and
// evaluate Cephes' sinf and cosf polynomials there (relative error about 1e-7).
// Its CPU twin is src/warp/trig.rs, operation for operation in f32.

const TRIG_QUARTER_PI: f32 = 0.7853982;
const TRIG_HALF_PI: f32 = 1.5707964;
const TRIG_TWO_OVER_PI: f32 = 0.63661975;
// pi/2 as a sum: the first part has 8 significant bits, so k times it is exact.
const TRIG_HALF_PI_HI: f32 = 1.5703125;
const TRIG_HALF_PI_LO: f32 = 0.0004838268;

// (cos r, sin r) for |r| <= pi/4.
fn sincos_octant(r: f32) -> vec2<f32> {
    let z = r * r;
    let s = ((-0.00019515296 * z + 0.008332161) * z - 0.16666655) * z * r + r;
    let c = ((2.4433157e-05 * z - 0.0013887316) * z + 0.041666646) * z * z - 0.5 * z + 1.0;
    return vec2<f32>(c, s);
}
// (cos, sin) of r + k pi/2, given (cos r, sin r): an exact rotation by k quarter turns.
fn trig_quarter_turns(cs: vec2<f32>, k: i32) -> vec2<f32> {
    let once = select(cs, vec2<f32>(-cs.y, cs.x), (k & 1) == 1);
    return select(once, -once, (k & 2) == 2);
}
// (cos 2 pi t, sin 2 pi t): the direction t turns round. 4t and 4t - round(4t) are exact
// (round is half to even).
fn sincos_turns(t: f32) -> vec2<f32> {
    let quarters = 4.0 * t;
    let k = round(quarters);
    return trig_quarter_turns(sincos_octant((quarters - k) * TRIG_HALF_PI), i32(k));
}
// (cos x, sin x) for |x| up to about 10^4, where k times the 8-bit part of pi/2 stays exact.
fn sincos(x: f32) -> vec2<f32> {
    let k = round(x * TRIG_TWO_OVER_PI);
    let r = (x - k * TRIG_HALF_PI_HI) - k * TRIG_HALF_PI_LO;
    return trig_quarter_turns(sincos_octant(r), i32(k));
}
