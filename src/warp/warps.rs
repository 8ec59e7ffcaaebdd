//! CPU twin of `shaders/lib/warps.wgsl`: the same formulas, operation for operation, in f32
//! for comparing against the GPU, plus f64 densities and CDFs for the statistical tests.

use super::Warp;
use std::f64::consts::PI;

/// The largest f32 below pi/2 (f32(pi/2) rounds up).
const HALF_PI_BELOW: f32 = f32::from_bits(0x3fc9_0fda);
const TWO_PI: f32 = 6.283_185_5;
const INV_PI: f32 = 0.318_309_87;

/// Mirror of `neg_log1m` in warps.wgsl: -log(1 - u), by the atanh series below 1/2.
pub fn neg_log1m(u: f32) -> f32 {
    if u < 0.5 {
        let z = u / (2.0 - u);
        let z2 = z * z;
        let s = 1.0
            + z2 * (0.333_333_34
                + z2 * (0.2
                    + z2 * (0.142_857_15
                        + z2 * (0.111_111_11
                            + z2 * (0.090_909_09 + z2 * (0.076_923_08 + z2 * 0.066_666_67))))));
        return 2.0 * z * s;
    }
    -(1.0 - u).ln()
}

/// Mirror of `asin_unit` in warps.wgsl.
pub fn asin_unit(u: f32) -> f32 {
    let a = u.clamp(0.0, 1.0);
    let (mut x, mut z) = (a, a * a);
    let high = a > 0.5;
    if high {
        z = 0.5 * (1.0 - a);
        x = z.sqrt();
    }
    let mut r = ((((0.042_163_2 * z + 0.024_181_31) * z + 0.045_470_025) * z + 0.074_953_005) * z
        + 0.166_667_52)
        * z
        * x
        + x;
    if high {
        r = 1.570_796_4 - (r + r);
    }
    r
}

/// Mirror of `cdf_search` in warps.wgsl.
pub fn cdf_search(table: &[f32], u: f32) -> usize {
    let (mut lo, mut hi) = (0usize, table.len().saturating_sub(1));
    while lo < hi {
        let mid = (lo + hi) / 2;
        if u < table[mid] {
            hi = mid;
        } else {
            lo = mid + 1;
        }
    }
    lo
}

fn cdf_before(table: &[f32], k: usize) -> f32 {
    if k > 0 { table[k - 1] } else { 0.0 }
}

/// (x, pdf) of a 1D warp, as the shader computes them.
/// A warp that searches a table, given none (a typed density not tabulated yet): its
/// samples and densities are NaN, never an index out of bounds.
fn missing_table(warp: &Warp, table: &[f32]) -> bool {
    table.is_empty() && matches!(warp, Warp::Discrete { .. } | Warp::Tabulated { .. })
}

fn sample_1d(warp: &Warp, table: &[f32], u: f32) -> (f32, f32) {
    if missing_table(warp, table) {
        return (f32::NAN, f32::NAN);
    }
    match warp {
        Warp::Uniform { a, b } => {
            let (a, b) = (*a as f32, *b as f32);
            let x = (a + (b - a) * u).clamp(a, b);
            (x, if x >= a && x <= b { 1.0 / (b - a) } else { 0.0 })
        }
        Warp::Exponential { lambda } => {
            let l = *lambda as f32;
            let x = (neg_log1m(u) / l).max(0.0);
            (x, if x >= 0.0 { l * (-l * x).exp() } else { 0.0 })
        }
        Warp::Linear { a, b, normalized } => {
            let (a, b) = (*a as f32, *b as f32);
            if !normalized {
                let x = u.sqrt();
                return (x, 2.0 * x);
            }
            let x = (a * a + u * (b * b - a * a)).sqrt().clamp(a, b);
            (x, if x >= a && x <= b { 2.0 * x / (b * b - a * a) } else { 0.0 })
        }
        Warp::Cosine => {
            let x = asin_unit(u).min(HALF_PI_BELOW);
            (x, if (0.0..=HALF_PI_BELOW).contains(&x) { x.cos().max(0.0) } else { 0.0 })
        }
        Warp::Discrete { first, .. } => {
            let k = cdf_search(table, u);
            (k as f32 + *first as f32, table[k] - cdf_before(table, k))
        }
        Warp::Tabulated { a, b, .. } => {
            let (a, b) = (*a as f32, *b as f32);
            let count = table.len();
            let k = cdf_search(table, u);
            let lo = cdf_before(table, k);
            let mass = table[k] - lo;
            let width = (b - a) / count as f32;
            let t = ((u - lo) / mass).clamp(0.0, 1.0);
            let x = (a + (k as f32 + t) * width).clamp(a, b);
            (x, mass / width)
        }
        _ => unreachable!("sample_1d is only called for 1D warps"),
    }
}

/// Mirror of `disk_concentric_polar`: (r, theta), r >= 0.
fn concentric_polar(u: [f32; 2]) -> (f32, f32) {
    let o = [2.0 * u[0] - 1.0, 2.0 * u[1] - 1.0];
    if o[0] == 0.0 && o[1] == 0.0 {
        return (0.0, 0.0);
    }
    let pi = std::f32::consts::PI;
    if o[0].abs() > o[1].abs() {
        (o[0].abs(), (pi / 4.0) * (o[1] / o[0]) + if o[0] < 0.0 { pi } else { 0.0 })
    } else {
        (o[1].abs(), (pi / 2.0) - (pi / 4.0) * (o[0] / o[1]) + if o[1] < 0.0 { pi } else { 0.0 })
    }
}

fn concentric(u: [f32; 2]) -> [f32; 2] {
    let (r, theta) = concentric_polar(u);
    [r * theta.cos(), r * theta.sin()]
}

fn sphere_point(z: f32, u1: f32) -> [f32; 3] {
    let r = ((1.0 - z) * (1.0 + z)).max(0.0).sqrt();
    let phi = TWO_PI * u1;
    [r * phi.cos(), r * phi.sin(), z]
}

/// (x, y, z, pdf) for canonical `u`, exactly as the sampling kernel computes it (its full
/// layout stores all four).
pub fn sample(warp: &Warp, table: &[f32], u: [f32; 3]) -> [f32; 4] {
    match warp {
        Warp::Product(x, y) => {
            let (sx, px) = sample_1d(x, table, u[0]);
            let (sy, py) = sample_1d(y, table, u[1]);
            [sx, sy, 0.0, px * py]
        }
        Warp::DiskPolar | Warp::DiskConcentric => {
            let d = if matches!(warp, Warp::DiskPolar) {
                let r = u[0].sqrt();
                let phi = TWO_PI * u[1];
                [r * phi.cos(), r * phi.sin()]
            } else {
                concentric([u[0], u[1]])
            };
            let inside = d[0] * d[0] + d[1] * d[1] <= 1.0 + 1e-6;
            [d[0], d[1], 0.0, if inside { INV_PI } else { 0.0 }]
        }
        Warp::Sphere => {
            let w = sphere_point(1.0 - 2.0 * u[0], u[1]);
            [w[0], w[1], w[2], 0.25 * INV_PI]
        }
        Warp::Hemisphere => {
            let w = sphere_point(1.0 - u[0], u[1]);
            [w[0], w[1], w[2], if w[2] >= 0.0 { 0.5 * INV_PI } else { 0.0 }]
        }
        Warp::CosineHemisphere => {
            let (r, theta) = concentric_polar([u[0], u[1]]);
            let d = [r * theta.cos(), r * theta.sin()];
            let z = ((1.0 - r) * (1.0 + r)).max(0.0).sqrt();
            [d[0], d[1], z, z.max(0.0) * INV_PI]
        }
        one_d => {
            let (x, p) = sample_1d(one_d, table, u[0]);
            [x, u[0], 0.0, p]
        }
    }
}

/// Density (f64) of a 1D warp at x, as the sampler actually realises it: tables use their
/// f32 CDF, the unnormalised linear warp returns its unnormalised 2x.
fn pdf_1d(warp: &Warp, table: &[f32], x: f64) -> f64 {
    if missing_table(warp, table) {
        return f64::NAN;
    }
    let (lo, hi) = warp.domain().bounds();
    match warp {
        Warp::Linear { normalized: false, .. } => 2.0 * x,
        _ if x < lo || x > hi => 0.0,
        Warp::Uniform { a, b } => 1.0 / (b - a),
        Warp::Exponential { lambda } => lambda * (-lambda * x).exp(),
        Warp::Linear { a, b, .. } => 2.0 * x / (b * b - a * a),
        Warp::Cosine => x.cos().max(0.0),
        Warp::Discrete { first, .. } => {
            let k = (x - first).round();
            if (x - first - k).abs() > 1e-9 {
                return 0.0;
            }
            let k = k as usize;
            table[k] as f64 - if k > 0 { table[k - 1] as f64 } else { 0.0 }
        }
        Warp::Tabulated { a, b, .. } => {
            let width = (b - a) / table.len() as f64;
            let k = (((x - a) / width) as usize).min(table.len() - 1);
            (table[k] as f64 - if k > 0 { table[k - 1] as f64 } else { 0.0 }) / width
        }
        _ => unreachable!("pdf_1d is only called for 1D warps"),
    }
}

/// Density (f64) of the warp at a point of its domain (unused coordinates ignored).
pub fn pdf(warp: &Warp, table: &[f32], p: [f64; 3]) -> f64 {
    match warp {
        Warp::Product(x, y) => pdf_1d(x, table, p[0]) * pdf_1d(y, table, p[1]),
        Warp::DiskPolar | Warp::DiskConcentric => {
            if p[0] * p[0] + p[1] * p[1] <= 1.0 {
                1.0 / PI
            } else {
                0.0
            }
        }
        Warp::Sphere => 0.25 / PI,
        Warp::Hemisphere => {
            if p[2] >= 0.0 {
                0.5 / PI
            } else {
                0.0
            }
        }
        Warp::CosineHemisphere => p[2].max(0.0) / PI,
        one_d => pdf_1d(one_d, table, p[0]),
    }
}

/// Exact CDF (f64) of a 1D continuous warp, None where there is none in closed form.
pub fn cdf(warp: &Warp, table: &[f32], x: f64) -> Option<f64> {
    if missing_table(warp, table) {
        return None;
    }
    let (lo, hi) = warp.domain().bounds();
    let c = match warp {
        Warp::Uniform { a, b } => (x - a) / (b - a),
        Warp::Exponential { lambda } => -(-lambda * x.max(0.0)).exp_m1(),
        Warp::Linear { normalized: false, .. } => return Some(x * x),
        Warp::Linear { a, b, .. } => (x * x - a * a) / (b * b - a * a),
        Warp::Cosine => x.clamp(0.0, PI / 2.0).sin(),
        Warp::Tabulated { a, b, .. } => {
            let width = (b - a) / table.len() as f64;
            let t = ((x - a) / width).clamp(0.0, table.len() as f64);
            let k = (t as usize).min(table.len() - 1);
            let before = if k > 0 { table[k - 1] as f64 } else { 0.0 };
            before + (table[k] as f64 - before) * (t - k as f64)
        }
        _ => return None,
    };
    Some(if x <= lo {
        0.0
    } else if x >= hi {
        1.0
    } else {
        c.clamp(0.0, 1.0)
    })
}

/// The exact inverse CDF of a 1D warp at u, in f64, with the warp's parameters as the GPU
/// holds them (f32) and its table read as the GPU reads it: the reference its f32 sample is
/// measured against. None for warps without a closed form in one variable.
pub fn inverse_cdf_f64(warp: &Warp, table: &[f32], u: f32) -> Option<f64> {
    if missing_table(warp, table) {
        return None;
    }
    let f32_of = |x: f64| x as f32 as f64;
    let u64 = u as f64;
    Some(match warp {
        Warp::Uniform { a, b } => {
            let (a, b) = (f32_of(*a), f32_of(*b));
            a + (b - a) * u64
        }
        Warp::Exponential { lambda } => -(-u64).ln_1p() / f32_of(*lambda),
        Warp::Linear { normalized: false, .. } => u64.sqrt(),
        Warp::Linear { a, b, .. } => {
            let (a, b) = (f32_of(*a), f32_of(*b));
            (a * a + u64 * (b * b - a * a)).sqrt()
        }
        Warp::Cosine => u64.asin(),
        Warp::Discrete { first, .. } => cdf_search(table, u) as f64 + f32_of(*first),
        Warp::Tabulated { a, b, .. } => {
            let (a, b) = (f32_of(*a), f32_of(*b));
            let k = cdf_search(table, u);
            let lo = cdf_before(table, k) as f64;
            let mass = table[k] as f64 - lo;
            let t = ((u64 - lo) / mass).clamp(0.0, 1.0);
            a + (k as f64 + t) * (b - a) / table.len() as f64
        }
        _ => return None,
    })
}
