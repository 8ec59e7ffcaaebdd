// Warps: canonical xi in [0,1) mapped through inverse CDFs, with their densities.
// Each formula is written here once; src/warp/warps.rs repeats it operation for operation
// in f32, and tests/gpu/gpu_mirror.rs checks that the two agree.
// Every sample function is guarded where its method fails: xi near 1 (log(1 - xi)),
// asin near 1, sqrt near 0, and rounding past the end of the domain.
#import rng

const PI: f32 = 3.14159265358979;
const TWO_PI: f32 = 6.28318530717959;
const INV_PI: f32 = 0.318309886183791;
// Largest f32 below pi/2: f32(pi/2) rounds up, and cos of it is negative.
const HALF_PI_BELOW: f32 = 1.5707963;

// ---- 1D: uniform on [a, b) ----
fn uniform_sample(u: f32, a: f32, b: f32) -> f32 {
    return clamp(a + (b - a) * u, a, b);
}
fn uniform_pdf(x: f32, a: f32, b: f32) -> f32 {
    return select(0.0, 1.0 / (b - a), x >= a && x <= b);
}

// ---- 1D: exponential with rate lambda, p(x) = lambda exp(-lambda x) on [0, inf) ----
// -log(1 - u). Below 1/2 as 2 atanh(z) with z = u / (2 - u) <= 1/3, by the odd series
// 2 z (1 + z^2/3 + z^4/5 + ... + z^14/15) (the next term is below 2^-26 of the sum): a
// driver's log loses relative accuracy as its result nears 0 (lavapipe's: 65 ulps at
// u = 0.023, millions at u = 2^-24). Above 1/2, 1 - u <= 1/2 is exact and log(1 - u) is
// at least log 2 in size, where the driver's log keeps its relative accuracy.
fn neg_log1m(u: f32) -> f32 {
    if u < 0.5 {
        let z = u / (2.0 - u);
        let z2 = z * z;
        let s = 1.0 + z2 * (0.33333334 + z2 * (0.2 + z2 * (0.14285715 + z2 * (0.11111111
            + z2 * (0.09090909 + z2 * (0.07692308 + z2 * 0.06666667))))));
        return 2.0 * z * s;
    }
    return -log(1.0 - u);
}
fn exponential_sample(u: f32, lambda: f32) -> f32 {
    return max(neg_log1m(u) / lambda, 0.0);
}
fn exponential_pdf(x: f32, lambda: f32) -> f32 {
    return select(0.0, lambda * exp(-lambda * x), x >= 0.0);
}

// ---- 1D: linear, p(x) proportional to x on [a, b], 0 <= a < b ----
// Normalised as in the lecture: c = (b^2 - a^2) / 2, P(x) = (x^2 - a^2) / (b^2 - a^2),
// so x = sqrt(a^2 + u (b^2 - a^2)); a = 2, b = 4 gives 2 sqrt(3u + 1).
// With `normalized` = 0 it keeps the [0,1] recipe (p = 2x, x = sqrt(u)) on purpose:
// the lecture's "nothing happens" failure, every sample outside [2, 4].
fn linear_sample(u: f32, a: f32, b: f32, normalized: f32) -> f32 {
    if normalized == 0.0 {
        return sqrt(u);
    }
    return clamp(sqrt(a * a + u * (b * b - a * a)), a, b);
}
fn linear_pdf(x: f32, a: f32, b: f32, normalized: f32) -> f32 {
    if normalized == 0.0 {
        return 2.0 * x;
    }
    return select(0.0, 2.0 * x / (b * b - a * a), x >= a && x <= b);
}

// ---- 1D: cosine, p(x) = cos x on [0, pi/2), x = asin(u) ----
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
    return select(0.0, max(cos(x), 0.0), x >= 0.0 && x <= HALF_PI_BELOW);
}

// ---- The warps' parameters, as src/warp/gpu_params.rs lays them out ----
// A 1D warp's parameters fill slot x; a product's second warp, slot y. Each warp with
// parameters reads its slot as its own struct, by field name.
struct WarpParams {
    x: vec4<f32>,
    y: vec4<f32>,
}
struct UniformParams {
    a: f32,
    b: f32,
    _pad0: f32,
    _pad1: f32,
}
fn uniform_params(s: vec4<f32>) -> UniformParams {
    return UniformParams(s.x, s.y, s.z, s.w);
}
struct ExponentialParams {
    lambda: f32,
    _pad0: f32,
    _pad1: f32,
    _pad2: f32,
}
fn exponential_params(s: vec4<f32>) -> ExponentialParams {
    return ExponentialParams(s.x, s.y, s.z, s.w);
}
// `normalized` is 1 or 0.
struct LinearParams {
    a: f32,
    b: f32,
    normalized: f32,
    _pad0: f32,
}
fn linear_params(s: vec4<f32>) -> LinearParams {
    return LinearParams(s.x, s.y, s.z, s.w);
}
struct DiscreteParams {
    first: f32,
    _pad0: f32,
    _pad1: f32,
    _pad2: f32,
}
fn discrete_params(s: vec4<f32>) -> DiscreteParams {
    return DiscreteParams(s.x, s.y, s.z, s.w);
}
struct TabulatedParams {
    a: f32,
    b: f32,
    _pad0: f32,
    _pad1: f32,
}
fn tabulated_params(s: vec4<f32>) -> TabulatedParams {
    return TabulatedParams(s.x, s.y, s.z, s.w);
}

// The warp's parameters (`warp` in each kernel's uniforms), copied once per invocation:
// every kernel that imports this file starts with `warp_params = params.warp;`. A uniform
// read inside a loop costs llvmpipe a masked gather per read; a private copy costs nothing.
var<private> warp_params: WarpParams;

// ---- 1D tables: discrete outcomes and tabulated pdfs, both inverted by CDF search ----
// Binding 2 of group 0 is reserved for the table in every kernel that imports this file.
@group(0) @binding(2) var<storage, read> table: array<f32>;

// `table` holds the CDF at the right edge of each entry, last entry exactly 1.
// Returns the first entry k with u < cdf[k]: a zero-weight entry repeats its
// predecessor's CDF and is never picked.
fn cdf_search(u: f32, first: u32, count: u32) -> u32 {
    var lo = 0u;
    var hi = count - 1u;
    while lo < hi {
        let mid = (lo + hi) / 2u;
        if u < table[first + mid] {
            hi = mid;
        } else {
            lo = mid + 1u;
        }
    }
    return lo;
}
fn table_cdf_before(k: u32, first: u32) -> f32 {
    return select(0.0, table[first + k - 1u], k > 0u);
}

// Discrete: outcome k (plus an offset, e.g. 1 for a die) with probability w_k / sum w.
fn discrete_sample(u: f32, count: u32, offset: f32) -> vec2<f32> {
    let k = cdf_search(u, 0u, count);
    return vec2<f32>(f32(k) + offset, table[k] - table_cdf_before(k, 0u));
}

// Tabulated: piecewise-constant pdf on [a, b] with `count` equal bins.
fn tabulated_sample(u: f32, a: f32, b: f32, count: u32) -> vec2<f32> {
    let k = cdf_search(u, 0u, count);
    let lo = table_cdf_before(k, 0u);
    let mass = table[k] - lo;
    let width = (b - a) / f32(count);
    let t = clamp((u - lo) / mass, 0.0, 1.0);
    let x = clamp(a + (f32(k) + t) * width, a, b);
    return vec2<f32>(x, mass / width);
}

// ---- 2D: disks ----
fn disk_polar_sample(u: vec2<f32>) -> vec2<f32> {
    let r = sqrt(u.x);
    let phi = TWO_PI * u.y;
    return vec2<f32>(r * cos(phi), r * sin(phi));
}
// Shirley and Chiu's concentric map: keeps strata compact. Returns (r, theta), r >= 0.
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
fn disk_pdf(x: vec2<f32>) -> f32 {
    return select(0.0, INV_PI, dot(x, x) <= 1.0 + 1e-6);
}

// ---- 3D: sphere and hemispheres (z up) ----
// sin(theta) = sqrt(1 - z^2) as sqrt((1 - z)(1 + z)): for the sphere both factors are exact
// for canonical xi (2 xi and 2 - 2 xi), for the hemisphere 1 + z = 2 - xi rounds once;
// 1 - z * z cancels near the poles (the stability ladder).
fn sphere_sample(u: vec2<f32>) -> vec3<f32> {
    let z = 1.0 - 2.0 * u.x;
    let r = sqrt(max(0.0, (1.0 - z) * (1.0 + z)));
    let phi = TWO_PI * u.y;
    return vec3<f32>(r * cos(phi), r * sin(phi), z);
}
fn sphere_pdf() -> f32 {
    return 0.25 * INV_PI;
}
fn hemisphere_sample(u: vec2<f32>) -> vec3<f32> {
    let z = 1.0 - u.x;
    let r = sqrt(max(0.0, (1.0 - z) * (1.0 + z)));
    let phi = TWO_PI * u.y;
    return vec3<f32>(r * cos(phi), r * sin(phi), z);
}
fn hemisphere_pdf(w: vec3<f32>) -> f32 {
    return select(0.0, 0.5 * INV_PI, w.z >= 0.0);
}
// Malley's method: project the concentric disk up onto the hemisphere. z = sqrt(1 - r^2)
// as sqrt((1 - r)(1 + r)), which keeps its accuracy near the horizon.
fn cosine_hemisphere_sample(u: vec2<f32>) -> vec3<f32> {
    let p = disk_concentric_polar(u);
    let d = p.x * vec2<f32>(cos(p.y), sin(p.y));
    return vec3<f32>(d, sqrt(max(0.0, (1.0 - p.x) * (1.0 + p.x))));
}
fn cosine_hemisphere_pdf(w: vec3<f32>) -> f32 {
    return max(w.z, 0.0) * INV_PI;
}
