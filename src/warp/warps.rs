//! What the warps' CPU twins share, and the entry points that reach each warp's twin in
//! kinds/: the CDF search of shaders/lib/warps.wgsl, operation for operation in f32, and a
//! warp's sample, density, CDF and inverse CDF for tests and statistics.

use super::Warp;

/// The largest f32 below pi/2 (f32(pi/2) rounds up).
pub const HALF_PI_BELOW: f32 = f32::from_bits(0x3fc9_0fda);
pub const INV_PI: f32 = 0.318_309_87;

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

/// Mirror of `table_cdf_before`: the CDF before entry k.
pub fn cdf_before(table: &[f32], k: usize) -> f32 {
    if k > 0 { table[k - 1] } else { 0.0 }
}

/// A CDF's value c at x, made exactly 0 and 1 outside the domain's bounds.
pub fn clamp_cdf(domain: &super::Domain, x: f64, c: f64) -> f64 {
    let (lo, hi) = domain.bounds();
    if x <= lo {
        0.0
    } else if x >= hi {
        1.0
    } else {
        c.clamp(0.0, 1.0)
    }
}

/// The angle of (x, y) about the z axis, in turns, in [0, 1).
pub fn angle_turns(p: [f64; 3]) -> f64 {
    (p[1].atan2(p[0]) / (2.0 * std::f64::consts::PI)).rem_euclid(1.0)
}

/// A warp that searches a table, given none (a typed density not tabulated yet): its
/// samples and densities are NaN, never an index out of bounds.
fn missing_table(warp: &Warp, table: &[f32]) -> bool {
    table.is_empty() && warp.kind().searches_table()
}

/// (x, y, z, pdf) for canonical `u`, exactly as the sampling kernel computes it (its full
/// layout stores all four).
pub fn sample(warp: &Warp, table: &[f32], u: [f32; 3]) -> [f32; 4] {
    if missing_table(warp, table) {
        return [f32::NAN, u[0], 0.0, f32::NAN];
    }
    warp.kind().sample(table, u)
}

/// Density (f64) of the warp at a point of its domain (unused coordinates ignored), as the
/// sampler realises it: tables use their f32 CDF, the unnormalised linear warp returns its
/// unnormalised 2x.
pub fn pdf(warp: &Warp, table: &[f32], p: [f64; 3]) -> f64 {
    if missing_table(warp, table) {
        return f64::NAN;
    }
    warp.kind().pdf(table, p)
}

/// Exact CDF (f64) of a 1D continuous warp, None where there is none in closed form.
pub fn cdf(warp: &Warp, table: &[f32], x: f64) -> Option<f64> {
    if missing_table(warp, table) {
        return None;
    }
    warp.kind().cdf(table, x)
}

/// The exact inverse CDF of a 1D warp at u, in f64, with the warp's parameters as the GPU
/// holds them (f32) and its table read as the GPU reads it: the reference its f32 sample is
/// measured against. None for warps without a closed form in one variable.
pub fn inverse_cdf_f64(warp: &Warp, table: &[f32], u: f32) -> Option<f64> {
    if missing_table(warp, table) {
        return None;
    }
    warp.kind().inverse_cdf_f64(table, u)
}

/// Canonical coordinates that produced a sample, recovered through the inverse of the
/// warp; None where it has no closed-form inverse.
pub fn canonical_of(warp: &Warp, table: &[f32], s: [f32; 4]) -> Option<[f64; 2]> {
    if missing_table(warp, table) {
        return None;
    }
    warp.kind().canonical_of(table, [s[0] as f64, s[1] as f64, s[2] as f64])
}
