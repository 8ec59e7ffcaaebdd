// Integrands for Monte Carlo integration, each returning f at a point of its domain and 0
// outside it. Reference values and their derivations: src/integrate/integrands.rs, which
// also mirrors these formulas on the CPU. Sines and cosines are trig.wgsl's: WGSL's
// built-ins may err by 2^-11.
#import trig

const INTEGRAND_PI: f32 = 3.14159265358979;

fn f_constant(x: f32) -> f32 {
    return select(0.0, 1.0, x >= 0.0 && x <= 1.0);
}
// The lecture's quarter circle sqrt(1 - x^2), written (1 - x)(1 + x) to stay accurate near 1.
fn f_quarter_circle(x: f32) -> f32 {
    return select(0.0, sqrt(max(0.0, (1.0 - x) * (1.0 + x))), x >= 0.0 && x <= 1.0);
}
fn f_linear(x: f32) -> f32 {
    return select(0.0, x, x >= 0.0 && x <= 1.0);
}
fn f_cubic(x: f32) -> f32 {
    return select(0.0, x * x * x, x >= 0.0 && x <= 1.0);
}
fn f_polynomial(x: f32) -> f32 {
    return select(0.0, 1.0 + x * (2.0 + 3.0 * x), x >= 0.0 && x <= 1.0);
}
fn f_cos(x: f32) -> f32 {
    return select(0.0, max(sincos(x).x, 0.0), x >= 0.0 && x <= 1.5707964);
}
fn f_step(x: f32) -> f32 {
    return select(0.0, select(0.25, 1.0, x < 0.5), x >= 0.0 && x <= 1.0);
}
// sin^2(128 pi x): 64 periods on [0, 1]. The argument is reduced exactly (64x and fract
// are exact in f32) to turns.
fn f_high_frequency(x: f32) -> f32 {
    let s = sincos_turns(fract(64.0 * x)).y;
    return select(0.0, s * s, x >= 0.0 && x <= 1.0);
}
// 1/sqrt(x) on (0, 1]: infinite at 0, on purpose.
fn f_inverse_sqrt(x: f32) -> f32 {
    return select(0.0, 1.0 / sqrt(x), x >= 0.0 && x <= 1.0);
}
// One factor (pi/2) cos(pi x / 2) of the separable product on [0, 1]^d.
fn f_product_cos_factor(x: f32) -> f32 {
    return select(0.0, 0.5 * INTEGRAND_PI * sincos(0.5 * INTEGRAND_PI * x).x, x >= 0.0 && x <= 1.0);
}

// Hemisphere integrands: L(w) cos(theta) over directions w with z up.
// Kept in sync with SUN_* in src/integrate/integrands.rs.
// The sun's direction: zenith angle 0.6.
const SUN_SIN_ZENITH: f32 = 0.5646425;
const SUN_COS_ZENITH: f32 = 0.8253356;
const SUN_COS_HALF_ANGLE: f32 = 0.96891242;
const SUN_RADIANCE: f32 = 20.0;
const SKY_RADIANCE: f32 = 1.0;

fn on_hemisphere(w: vec3<f32>) -> bool {
    return w.z >= 0.0 && abs(dot(w, w) - 1.0) < 1e-4;
}
fn f_constant_sky(w: vec3<f32>) -> f32 {
    return select(0.0, SKY_RADIANCE * w.z, on_hemisphere(w));
}
fn sun_sky_radiance(w: vec3<f32>) -> f32 {
    let sun = vec3<f32>(SUN_SIN_ZENITH, 0.0, SUN_COS_ZENITH);
    return select(SKY_RADIANCE, SUN_RADIANCE, dot(w, sun) >= SUN_COS_HALF_ANGLE);
}
fn f_hemisphere_sun(w: vec3<f32>) -> f32 {
    return select(0.0, sun_sky_radiance(w) * w.z, on_hemisphere(w));
}
// A wall blocks every direction with y > 0: half the sky and half the sun.
fn f_hemisphere_shadow(w: vec3<f32>) -> f32 {
    return select(0.0, sun_sky_radiance(w) * w.z, on_hemisphere(w) && w.y <= 0.0);
}
