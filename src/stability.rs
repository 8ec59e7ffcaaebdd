//! The stability ladder: the lecture's formulas have numerically different forms (the same
//! function, or the same distribution, computed in other ways). Each form is evaluated in
//! f32 on the GPU at every u = k 2^-24 and compared with f64, in units in the last place of
//! the f64 value: the largest error and where, NaN and Inf counts, and the error map near
//! u = 0 and near u = 1 where formulas fail. `warpscope stability WARP`, the `stability`
//! view, and the worst-ulps column of `check`.

use crate::gpu::forms::{evaluate_on_grid, evaluate_on_grid_async, grid_u};
use crate::gpu::{Gpu, GpuError};
use crate::warp::Product;
use crate::warp::{Domain, Warp, warps};
use rayon::prelude::*;

/// One way of computing a formula.
#[derive(Clone, Copy, Debug)]
pub struct Form {
    pub label: &'static str,
    /// WGSL in `u` (shaders/kernels/stability.wgsl and shaders/lib/warps.wgsl define what it calls).
    pub wgsl: &'static str,
    /// The exact value at u, in f64.
    pub reference: fn(f64) -> f64,
    /// Whether warpscope's warp computes this form.
    pub used: bool,
    /// The largest error the form may have on any driver, in ulps, and why: what WGSL's
    /// accuracy rules allow the built-ins it calls, with what its own arithmetic adds.
    pub bound_ulps: f64,
    pub bound_why: &'static str,
}

/// WGSL lets log be off by 2^-21 absolutely on [0.5, 2]: near log(1) = 0 that is up to
/// 2^-21 / ulp(2^-24) = 2^26 ulps of the result.
const LOG_NEAR_ONE: (f64, &str) = (
    67_108_864.0,
    "WGSL allows log an absolute error of 2^-21 on [0.5, 2]: 2^26 ulps of a result near 2^-24",
);
/// Each form's own bound, in ulps, with why.
const FEW_ROUNDINGS: (f64, &str) = (8.0, "a few roundings and WGSL's sqrt (2.5 ulps through inverseSqrt)");

/// The forms of one warp's formula.
#[derive(Clone, Debug)]
pub struct Ladder {
    pub warp: &'static str,
    pub title: &'static str,
    pub forms: Vec<Form>,
}

/// The warps with a ladder.
pub const LADDER_WARPS: [&str; 5] = ["exponential", "cosine", "sphere", "hemisphere", "linear"];

fn neg_log_one_minus(u: f64) -> f64 {
    -(-u).ln_1p()
}
fn sphere_sin(u: f64) -> f64 {
    2.0 * (u * (1.0 - u)).sqrt()
}
fn hemisphere_sin(u: f64) -> f64 {
    (u * (2.0 - u)).sqrt()
}

/// The ladder of a scene's warp: the linear ladder is the lecture's range [2, 4].
pub fn ladder_for(warp: &Warp) -> Option<Ladder> {
    warp.kind().ladder().and_then(ladder)
}

/// The ladder of `warp`, or None for a warp without one.
pub fn ladder(warp: &str) -> Option<Ladder> {
    let form = |label, wgsl, reference, used, (bound_ulps, bound_why): (f64, &'static str)| Form {
        label,
        wgsl,
        reference,
        used,
        bound_ulps,
        bound_why,
    };
    // sqrt(1 - z^2) near a pole: z * z rounds by up to 2^-25, and 1 - z^2 is about 4 xi, so
    // sqrt(1 - z^2) is off by about 2^-25 / (16 xi) relatively once xi >= 2^-13.5, and less
    // below (z * z is then nearly exact): at most about 2^8.5 ulps, doubled.
    let cancellation = (
        1024.0,
        "1 - z * z cancels near the poles: z * z's rounding of up to 2^-25 reaches 2^8.5 ulps, doubled",
    );
    let (title, forms) = match warp {
        "exponential" => (
            "exponential (lambda = 1): x = -log(1 - xi), three ways",
            vec![
                form(
                    "-log(1 - xi), the driver's log",
                    "form_neg_log_one_minus(u)",
                    neg_log_one_minus as fn(f64) -> f64,
                    false,
                    LOG_NEAR_ONE,
                ),
                form(
                    "-log(xi) (mirrored: same distribution)",
                    "form_neg_log(u)",
                    |u: f64| -u.ln(),
                    false,
                    LOG_NEAR_ONE,
                ),
                form(
                    "2 atanh(xi / (2 - xi)) below 1/2, -log(1 - xi) above",
                    "exponential_sample(u, 1.0)",
                    neg_log_one_minus,
                    true,
                    (4.0, "the atanh series to 2.6 ulps on llvmpipe below 1/2, a log of 1 - xi >= 1/2 above"),
                ),
            ],
        ),
        "cosine" => (
            "cosine: x = asin(xi)",
            vec![
                form(
                    "asin(xi), the driver's",
                    "form_asin_builtin(u)",
                    f64::asin,
                    false,
                    (
                        8192.0,
                        "WGSL's asin inherits atan2's 4096 ulps; doubled for the cancellation in 1 - xi^2",
                    ),
                ),
                form(
                    "Cephes' polynomial, through 1 - xi above 1/2",
                    "cosine_sample(u)",
                    f64::asin,
                    true,
                    (4.0, "Cephes' polynomial to 2.4 ulps on llvmpipe, and one sqrt"),
                ),
            ],
        ),
        "sphere" => (
            "sphere: sin(theta) = sqrt(1 - z^2), z = 1 - 2 xi",
            vec![
                form(
                    "sqrt(1 - z^2)",
                    "form_sqrt_one_minus_square(1.0 - 2.0 * u)",
                    sphere_sin,
                    false,
                    cancellation,
                ),
                form(
                    "sqrt((1 - z)(1 + z))",
                    "sphere_sample(vec2<f32>(u, 0.0)).x",
                    sphere_sin,
                    true,
                    (2.0, "both factors exact for canonical xi: one product and one sqrt"),
                ),
                form(
                    "2 sqrt(xi (1 - xi))",
                    "form_two_sqrt_u_one_minus_u(u)",
                    sphere_sin,
                    false,
                    FEW_ROUNDINGS,
                ),
            ],
        ),
        "hemisphere" => (
            "hemisphere: sin(theta) = sqrt(1 - z^2), z = 1 - xi",
            vec![
                form(
                    "sqrt(1 - z^2)",
                    "form_sqrt_one_minus_square(1.0 - u)",
                    hemisphere_sin,
                    false,
                    cancellation,
                ),
                form(
                    "sqrt((1 - z)(1 + z))",
                    "hemisphere_sample(vec2<f32>(u, 0.0)).x",
                    hemisphere_sin,
                    true,
                    (2.0, "1 + z = 2 - xi rounds once: one product and one sqrt"),
                ),
                form("sqrt(xi (2 - xi))", "form_sqrt_u_two_minus_u(u)", hemisphere_sin, false, FEW_ROUNDINGS),
            ],
        ),
        "linear" => (
            "linear on [2, 4]: x = 2 sqrt(3 xi + 1)",
            vec![
                form(
                    "2 sqrt(3 xi + 1), the lecture's",
                    "form_linear_lecture(u)",
                    |u: f64| 2.0 * (3.0 * u + 1.0).sqrt(),
                    false,
                    FEW_ROUNDINGS,
                ),
                form(
                    "sqrt(a^2 + xi (b^2 - a^2))",
                    "linear_sample(u, 2.0, 4.0, 1.0)",
                    |u: f64| 2.0 * (3.0 * u + 1.0).sqrt(),
                    true,
                    (2.0, "a product, a sum and a sqrt on [4, 16]"),
                ),
            ],
        ),
        _ => return None,
    };
    Some(Ladder { warp: LADDER_WARPS.iter().find(|w| **w == warp).copied()?, title, forms })
}

/// |got - reference| in units in the last place of an f32 at |reference|; magnitudes below
/// `floor` count as `floor` (errors there are measured absolutely).
pub fn ulps(got: f32, reference: f64, floor: f64) -> f64 {
    let scale = reference.abs().max(floor).max(f32::MIN_POSITIVE as f64);
    let ulp = 2f64.powi(scale.log2().floor() as i32 - 23);
    (got as f64 - reference).abs() / ulp
}

/// Bins per octave of the error maps, and the octaves they cover (2^-24 to 1/2).
const BINS_PER_OCTAVE: i32 = 4;
const OCTAVES: i32 = 23;
const BINS: usize = (BINS_PER_OCTAVE * OCTAVES) as usize;

/// Bin of a distance d in [2^-24, 1/2] from an end of [0, 1).
fn bin(d: f64) -> usize {
    let b = ((d.log2() + 24.0) * BINS_PER_OCTAVE as f64).floor();
    (b.max(0.0) as usize).min(BINS - 1)
}

/// The left edge of bin b.
pub fn bin_start(b: usize) -> f64 {
    2f64.powf(b as f64 / BINS_PER_OCTAVE as f64 - 24.0)
}

/// An error-map bin that no grid point fell in.
pub const EMPTY_BIN: f64 = f64::NEG_INFINITY;

/// What one form's errors were over the grid.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Errors {
    pub worst_ulps: f64,
    /// The u of the worst error.
    pub worst_at: f32,
    pub nan: u32,
    pub inf: u32,
    /// Whether the value at u = 0 (not a canonical number: never drawn) was NaN or Inf.
    pub nonfinite_at_zero: bool,
    /// The largest error in log-spaced bins of u near 0 and of 1 - u near 1; a bin that holds
    /// no grid point (the finest near 0 hold none or one) is [`EMPTY_BIN`].
    #[serde(skip)]
    pub near_zero: Vec<f64>,
    #[serde(skip)]
    pub near_one: Vec<f64>,
}

impl Errors {
    fn empty() -> Errors {
        Errors {
            worst_ulps: 0.0,
            worst_at: 0.0,
            nan: 0,
            inf: 0,
            nonfinite_at_zero: false,
            near_zero: vec![EMPTY_BIN; BINS],
            near_one: vec![EMPTY_BIN; BINS],
        }
    }

    fn merge(mut self, other: Errors) -> Errors {
        if other.worst_ulps > self.worst_ulps {
            self.worst_ulps = other.worst_ulps;
            self.worst_at = other.worst_at;
        }
        self.nan += other.nan;
        self.inf += other.inf;
        self.nonfinite_at_zero |= other.nonfinite_at_zero;
        for (a, b) in self.near_zero.iter_mut().zip(&other.near_zero) {
            *a = a.max(*b);
        }
        for (a, b) in self.near_one.iter_mut().zip(&other.near_one) {
            *a = a.max(*b);
        }
        self
    }

    /// Compares `values` (at u = k 2^-24) with `reference(u)`.
    pub fn measure(values: &[f32], reference: impl Fn(f32) -> f64 + Sync, floor: f64) -> Errors {
        values
            .par_chunks(1 << 16)
            .enumerate()
            .map(|(chunk, vs)| {
                let mut e = Errors::empty();
                for (j, &got) in vs.iter().enumerate() {
                    let u = grid_u((chunk << 16 | j) as u32);
                    if u == 0.0 && !got.is_finite() {
                        e.nonfinite_at_zero = true;
                    }
                    if got.is_nan() {
                        e.nan += 1;
                        continue;
                    }
                    if got.is_infinite() {
                        e.inf += 1;
                        continue;
                    }
                    let want = reference(u);
                    let err = if want.is_finite() { ulps(got, want, floor) } else { f64::INFINITY };
                    if err > e.worst_ulps {
                        e.worst_ulps = err;
                        e.worst_at = u;
                    }
                    if u > 0.0 {
                        let u = u as f64;
                        if u <= 0.5 {
                            e.near_zero[bin(u)] = e.near_zero[bin(u)].max(err);
                        }
                        if u >= 0.5 {
                            e.near_one[bin(1.0 - u)] = e.near_one[bin(1.0 - u)].max(err);
                        }
                    }
                }
                e
            })
            .reduce(Errors::empty, Errors::merge)
    }
}

/// One form's row of the ladder.
#[derive(Clone, Debug, serde::Serialize)]
pub struct FormReport {
    pub label: String,
    pub wgsl: String,
    pub used: bool,
    /// The bound its error must stay within on any driver ([`Form::bound_ulps`]), and why.
    pub bound_ulps: f64,
    pub bound_why: String,
    #[serde(flatten)]
    pub errors: Errors,
}

/// A ladder, measured.
#[derive(Clone, Debug, serde::Serialize)]
pub struct LadderReport {
    pub warp: String,
    pub title: String,
    pub forms: Vec<FormReport>,
}

/// Evaluates every form of `ladder` on the GPU and measures it against f64.
pub fn measure_ladder(gpu: &Gpu, ladder: &Ladder) -> Result<LadderReport, GpuError> {
    Ok(gpu.block_on(measure_ladder_while(gpu, ladder, &|| true))?.expect("never stopped"))
}

/// [`measure_ladder`], stopped between forms once `go_on` says no (None then).
pub async fn measure_ladder_while(
    gpu: &Gpu,
    ladder: &Ladder,
    go_on: &(dyn Fn() -> bool + Sync),
) -> Result<Option<LadderReport>, GpuError> {
    let mut forms = Vec::new();
    for form in &ladder.forms {
        if !go_on() {
            return Ok(None);
        }
        let values = evaluate_on_grid_async(gpu, form.wgsl, None).await?;
        let errors = Errors::measure(&values, |u| (form.reference)(u as f64), 0.0);
        forms.push(FormReport {
            label: form.label.into(),
            wgsl: form.wgsl.into(),
            used: form.used,
            bound_ulps: form.bound_ulps,
            bound_why: form.bound_why.into(),
            errors,
        });
    }
    Ok(Some(LadderReport { warp: ladder.warp.into(), title: ladder.title.into(), forms }))
}

/// The largest error of a 1D warp's sample x over every u = k 2^-24 against its exact
/// inverse CDF in f64 (its parameters as the GPU holds them, in f32). On a range that
/// straddles 0, x = a + (b - a) t cancels as it crosses 0, so errors there are counted in
/// ulps of the range's larger end; elsewhere in ulps of x. Products take the worse of their
/// two warps; None for warps of more dimensions.
pub fn worst_ulps(gpu: &Gpu, warp: &Warp) -> Result<Option<Errors>, GpuError> {
    if let Warp::Product(Product { x, y }) = warp {
        let (ex, ey) = (worst_ulps(gpu, x)?, worst_ulps(gpu, y)?);
        return Ok(match (ex, ey) {
            (Some(a), Some(b)) => Some(a.merge(b)),
            _ => None,
        });
    }
    if !warp.is_1d() {
        return Ok(None);
    }
    if let Some(f) = warp.untabulated() {
        return Err(GpuError::unrealised(f));
    }
    let table = warp.table().unwrap_or_default();
    if warps::inverse_cdf_f64(warp, &table, 0.5).is_none() {
        return Ok(None);
    }
    let floor = match warp.domain() {
        Domain::Interval { lo, hi } if lo < 0.0 && hi > 0.0 => lo.abs().max(hi.abs()),
        Domain::Discrete { first, count } if first < 0.0 => first.abs().max((first + count as f64).abs()),
        _ => 0.0,
    };
    let values = evaluate_on_grid(gpu, "warp(vec3<f32>(u, 0.5, 0.5)).x", Some(warp))?;
    let reference = |u: f32| warps::inverse_cdf_f64(warp, &table, u).unwrap_or(f64::NAN);
    Ok(Some(Errors::measure(&values, reference, floor)))
}

/// The table rows of a ladder.
pub fn ladder_table(report: &LadderReport) -> Vec<String> {
    let mut rows = vec![format!(
        "{:<56} {:>12} {:>14} {:>6} {:>6} {:>10}",
        "form", "worst ulps", "at xi", "NaN", "Inf", "bound"
    )];
    for f in &report.forms {
        rows.push(format!(
            "{:<56} {:>12} {:>14.8e} {:>6} {:>6} {:>10}",
            format!("{}{}", f.label, if f.used { " *" } else { "" }),
            format_ulps(f.errors.worst_ulps),
            f.errors.worst_at,
            f.errors.nan,
            f.errors.inf,
            format_ulps(f.bound_ulps)
        ));
    }
    rows
}

/// Ulps as a table shows them: one decimal below 100, else in e-notation.
pub fn format_ulps(u: f64) -> String {
    if u < 100.0 { format!("{u:.1}") } else { format!("{u:.2e}") }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ulps_count_f32_spacings() {
        assert_eq!(ulps(1.0, 1.0, 0.0), 0.0);
        assert_eq!(ulps(1.0 + f32::EPSILON, 1.0, 0.0), 1.0);
        assert_eq!(ulps(0.5, 0.5 + 2f64.powi(-25), 0.0), 0.5);
        // Below the floor errors are absolute: 2^-30 off at 0 is 2^-30 / ulp(2^-24).
        assert_eq!(ulps(2f32.powi(-30), 0.0, 2f64.powi(-24)), 2f64.powi(-30) / 2f64.powi(-47));
    }

    #[test]
    fn bins_cover_both_ends() {
        assert_eq!(bin(2f64.powi(-24)), 0);
        assert_eq!(bin(0.5), BINS - 1);
        assert!(bin_start(1) > bin_start(0));
    }

    #[test]
    fn bins_no_grid_point_reaches_stay_empty_and_exact_ones_read_zero() {
        // u = k 2^-24 for k < 16: k = 1 falls in bin 0, k = 2 in bin 4, none in bins 1 to 3.
        let values: Vec<f32> = (0..16).map(grid_u).collect();
        let e = Errors::measure(&values, |u| u as f64, 0.0);
        assert_eq!(e.near_zero[0], 0.0);
        assert_eq!(e.near_zero[4], 0.0);
        assert!(e.near_zero[1..4].iter().all(|&b| b == EMPTY_BIN), "{:?}", &e.near_zero[..5]);
        assert!(e.near_one.iter().all(|&b| b == EMPTY_BIN));
    }

    #[test]
    fn every_ladder_warp_has_a_ladder_with_its_used_form() {
        for warp in LADDER_WARPS {
            let l = ladder(warp).expect("ladder");
            assert_eq!(l.forms.iter().filter(|f| f.used).count(), 1, "{warp}");
        }
        assert!(ladder("uniform").is_none());
    }
}
