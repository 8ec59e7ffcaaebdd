//! The derivation checker: a hand-derived inverse CDF `inv(u)` against the numerical inverse
//! of a typed density, with a chi-square test of the samples it produces and, when it is
//! wrong, the step of the recipe (integrate, normalise, offset, invert) that likely went wrong.
//!
//! The diagnosis reads the inverse through the density's antiderivative F(x) = int_a^x f:
//! a correct inverse gives F(inv(u)) = c u exactly. Fitting F(inv(u)) = alpha + beta u,
//! beta != c means the constant c was not divided out (not normalised), and alpha != 0
//! means P(a) != 0 (the offset k = -P(a) is missing, as when integrating from 0, not a).

use super::pdf::{bin_masses, nodes};
use super::{Recent, TypedError, evaluate};
use crate::gpu::Gpu;
use crate::sampling::rng::rng_xi;
use crate::snippet::{Role, Snippet};
use crate::stats::chi2::{ChiSquare, chi_square};
use crate::warp::Tabulation;
use std::sync::Arc;

/// Significance of the chi-square test.
pub const ALPHA: f64 = 0.01;
/// Points of the u grid the two inverses are compared on (u = k / (GRID - 1), the last
/// one the largest canonical value below 1).
pub const GRID: usize = 1025;

/// What the checker found.
#[derive(Clone, Debug)]
pub struct InverseCheck {
    pub a: f64,
    pub b: f64,
    pub c: f64,
    /// (u, yours, numerical) on the grid; yours may be NaN. For a decreasing inverse the
    /// numerical one is P^-1(1 - u).
    pub curve: Vec<(f64, f64, f64)>,
    /// Largest |yours - numerical| over the grid, and the u where it is.
    pub max_difference: f64,
    pub at_u: f64,
    /// The difference tolerated: two bins (the numerical inverse stays in the right bin).
    pub tolerance: f64,
    pub samples: usize,
    pub outside: usize,
    pub nonfinite: usize,
    pub chi_square: ChiSquare,
    /// F(inv(u)) / c = alpha + beta u fitted over the grid, with the rms deviation from the
    /// line; None where F is unknown (f not finite where inv lands).
    pub fit: Option<(f64, f64, f64)>,
    /// Each finding in words, the likely mistake first.
    pub findings: Vec<String>,
    pub passed: bool,
}

/// The largest canonical value, 1 - 2^-24.
const U_MAX: f64 = 1.0 - 1.0 / 16_777_216.0;

/// The density an inverse is checked against: f and its tabulation on [a, b].
#[derive(Clone, Copy)]
pub struct Tabulated<'a> {
    pub f: &'a Snippet,
    pub table: &'a Tabulation,
    pub a: f64,
    pub b: f64,
}

/// Checks `source` as the inverse CDF of `pdf` with `samples` samples from `seed`, on `gpu`,
/// waiting for the GPU.
pub fn check_inverse(
    gpu: &Gpu,
    pdf: Tabulated<'_>,
    source: &str,
    samples: usize,
    seed: u32,
) -> Result<InverseCheck, TypedError> {
    gpu.block_on(check_inverse_async(gpu, pdf, source, samples, seed))
}

/// [`check_inverse`] as a future, ready once its evaluations have been read back.
pub async fn check_inverse_async(
    gpu: &Gpu,
    pdf: Tabulated<'_>,
    source: &str,
    samples: usize,
    seed: u32,
) -> Result<InverseCheck, TypedError> {
    let Tabulated { f, table, a, b } = pdf;
    let inv = Snippet::new(Role::Inverse, source)?;
    let bins = table.masses.len();
    let width = (b - a) / bins as f64;
    let edges = cdf_edges(&table.masses);
    let numerical = |u: f64| numerical_inverse(&table.masses, &edges, a, width, u);

    let grid: Vec<f64> = (0..GRID).map(|k| (k as f64 / (GRID - 1) as f64).min(U_MAX)).collect();
    let xi: Vec<f64> = (0..samples as u64).map(|i| rng_xi(i, 0, seed) as f64).collect();
    let mut points = grid.clone();
    points.extend(&xi);
    let values = evaluate(gpu, &inv, &points).await?;
    if let Some(i) = values.iter().position(|e| e.looped) {
        return Err(TypedError::Looped { what: "inv".into(), x: points[i] });
    }
    let yours: Vec<f64> = values[..GRID].iter().map(|e| e.value as f64).collect();
    let drawn: Vec<f64> = values[GRID..].iter().map(|e| e.value as f64).collect();

    // A decreasing inverse (P^-1(1 - u), as valid as P^-1(u)) is compared with its mirror.
    let decreasing = matches!((yours.first(), yours.last()), (Some(f), Some(l)) if l < f);
    let curve: Vec<(f64, f64, f64)> = grid
        .iter()
        .zip(&yours)
        .map(|(&u, &y)| (u, y, numerical(if decreasing { 1.0 - u } else { u })))
        .collect();
    let (mut max_difference, mut at_u) = (0.0f64, 0.0);
    for &(u, y, n) in &curve {
        let d = if y.is_finite() { (y - n).abs() } else { f64::INFINITY };
        if d > max_difference {
            (max_difference, at_u) = (d, u);
        }
    }
    let rounding = 8.0 * f32::EPSILON as f64 * a.abs().max(b.abs());
    let tolerance = 2.0 * width + rounding;

    // Chi-square over cells aligned with the table's bins.
    let cells = (1..=100usize).rev().find(|k| bins.is_multiple_of(*k)).unwrap_or(1);
    let per_cell = bins / cells;
    let expected: Vec<f64> =
        table.masses.chunks(per_cell).map(|m| m.iter().sum::<f64>() / table.c * samples as f64).collect();
    let mut observed = vec![0.0; cells];
    let (mut outside, mut nonfinite) = (0, 0);
    for &x in &drawn {
        if !x.is_finite() {
            nonfinite += 1;
        } else if x < a || x > b {
            outside += 1;
        } else {
            observed[(((x - a) / (b - a) * cells as f64) as usize).min(cells - 1)] += 1.0;
        }
    }
    let chi_square = chi_square(&observed, &expected);

    let fit = fit_antiderivative(gpu, f, a, b, table.c, &grid, &yours).await;
    let findings = explain(&Explain {
        a,
        b,
        c: table.c,
        grid: &grid,
        yours: &yours,
        fit,
        outside,
        nonfinite,
        samples,
        chi_square: &chi_square,
        max_difference,
        at_u,
        tolerance,
    });
    let passed = nonfinite == 0
        && outside == 0
        && chi_square.failure.is_none()
        && chi_square.p_value >= ALPHA
        && max_difference <= tolerance;
    Ok(InverseCheck {
        a,
        b,
        c: table.c,
        curve,
        max_difference,
        at_u,
        tolerance,
        samples,
        outside,
        nonfinite,
        chi_square,
        fit,
        findings,
        passed,
    })
}

/// [`check_inverse`], remembering the last few checks: figures are rebuilt as samples
/// arrive, and the check depends only on its inputs.
pub async fn check_inverse_cached(
    gpu: &Gpu,
    pdf: Tabulated<'_>,
    source: &str,
    samples: usize,
    seed: u32,
) -> Result<Arc<InverseCheck>, TypedError> {
    type Key = (String, u32, u64, u64, String, usize, u32);
    static RECENT: Recent<Key, Result<Arc<InverseCheck>, TypedError>> = Recent::new(8);
    let bins = pdf.table.masses.len() as u32;
    let key =
        (pdf.f.source.clone(), bins, pdf.a.to_bits(), pdf.b.to_bits(), source.to_string(), samples, seed);
    RECENT
        .get_or_keep(
            key,
            async { check_inverse_async(gpu, pdf, source, samples, seed).await.map(Arc::new) },
            super::not_a_gpu_failure,
        )
        .await
}

/// CDF at the left edge of every bin, and 1 at the end (f64).
fn cdf_edges(masses: &[f64]) -> Vec<f64> {
    let total: f64 = masses.iter().sum();
    let mut edges = Vec::with_capacity(masses.len() + 1);
    let mut running = 0.0;
    edges.push(0.0);
    for m in masses {
        running += m;
        edges.push(running / total);
    }
    edges
}

/// The exact inverse of the tabulated (piecewise-linear) CDF.
fn numerical_inverse(masses: &[f64], edges: &[f64], a: f64, width: f64, u: f64) -> f64 {
    let k = (edges.partition_point(|&e| e <= u).saturating_sub(1)).min(masses.len() - 1);
    let mass = edges[k + 1] - edges[k];
    let t = if mass > 0.0 { ((u - edges[k]) / mass).clamp(0.0, 1.0) } else { 0.0 };
    a + (k as f64 + t) * width
}

/// Fits F(inv(u)) / c = alpha + beta u where F(x) = int_a^x f is known: f is tabulated
/// again on a range covering [a, b] and where inv lands (at most 4 (b - a) beyond each end),
/// outward from a until f stops being finite. Returns (alpha, beta, rms deviation).
async fn fit_antiderivative(
    gpu: &Gpu,
    f: &Snippet,
    a: f64,
    b: f64,
    c: f64,
    grid: &[f64],
    yours: &[f64],
) -> Option<(f64, f64, f64)> {
    let finite: Vec<f64> = yours.iter().copied().filter(|y| y.is_finite()).collect();
    let span = b - a;
    let lo = finite.iter().copied().fold(a, f64::min).max(a - 4.0 * span);
    let hi = finite.iter().copied().fold(b, f64::max).min(b + 4.0 * span);
    const BINS: u32 = 8192;
    let width = (hi - lo) / BINS as f64;
    let points = nodes(lo, hi, BINS);
    let values = evaluate(gpu, f, &points).await.ok()?;
    let masses: Vec<Option<f64>> =
        bin_masses(&values, width).into_iter().map(|m| m.is_finite().then_some(m)).collect();
    // Cumulative F from lo, valid on the longest run of finite bins around a.
    let mut cumulative = vec![Some(0.0)];
    for m in &masses {
        let last = *cumulative.last().expect("non-empty");
        cumulative.push(last.zip(*m).map(|(s, m)| s + m));
    }
    let a_bin = (((a - lo) / width).round() as usize).min(BINS as usize);
    let at_a = cumulative[a_bin]?;
    let antiderivative = |x: f64| -> Option<f64> {
        let t = ((x - lo) / width).clamp(0.0, BINS as f64);
        let k = (t as usize).min(BINS as usize - 1);
        // Every bin between a and x must be finite.
        let (from, to) = (k.min(a_bin), k.max(a_bin));
        if masses[from..to].iter().any(Option::is_none) {
            return None;
        }
        Some(cumulative[k]? + masses[k]? * (t - k as f64) - at_a)
    };
    let pairs: Vec<(f64, f64)> = grid
        .iter()
        .zip(yours)
        .filter(|(_, y)| y.is_finite() && (lo..=hi).contains(*y))
        .filter_map(|(&u, &y)| Some((u, antiderivative(y)? / c)))
        .collect();
    if pairs.len() < grid.len() / 2 {
        return None;
    }
    let n = pairs.len() as f64;
    let (su, sy) = pairs.iter().fold((0.0, 0.0), |(su, sy), (u, y)| (su + u, sy + y));
    let (mu, my) = (su / n, sy / n);
    let (suu, suy) =
        pairs.iter().fold((0.0, 0.0), |(a, b), (u, y)| (a + (u - mu) * (u - mu), b + (u - mu) * (y - my)));
    let beta = suy / suu;
    let alpha = my - beta * mu;
    let rms = (pairs.iter().map(|(u, y)| (y - alpha - beta * u).powi(2)).sum::<f64>() / n).sqrt();
    Some((alpha, beta, rms))
}

struct Explain<'a> {
    a: f64,
    b: f64,
    c: f64,
    grid: &'a [f64],
    yours: &'a [f64],
    fit: Option<(f64, f64, f64)>,
    outside: usize,
    nonfinite: usize,
    samples: usize,
    chi_square: &'a ChiSquare,
    max_difference: f64,
    at_u: f64,
    tolerance: f64,
}

/// Tolerance on the fitted alpha and beta (as fractions of P).
const FIT_TOLERANCE: f64 = 2e-3;

fn explain(e: &Explain) -> Vec<String> {
    let mut out = Vec::new();
    let (a, b, c) = (e.a, e.b, e.c);
    let first = e.yours.first().copied().unwrap_or(f64::NAN);
    let last = e.yours.last().copied().unwrap_or(f64::NAN);
    let bad: Vec<f64> = e.grid.iter().zip(e.yours).filter(|(_, y)| !y.is_finite()).map(|(u, _)| *u).collect();
    if !bad.is_empty() {
        out.push(format!(
            "inv(u) is not finite at {} of {} grid points, first at u = {:.4} (a square root or log of a \
             negative number, or a division by zero?)",
            bad.len(),
            e.grid.len(),
            bad[0]
        ));
    }
    // Monotonicity over the finite grid values.
    let finite: Vec<(f64, f64)> =
        e.grid.iter().zip(e.yours).filter(|(_, y)| y.is_finite()).map(|(u, y)| (*u, *y)).collect();
    let slack = 4.0 * f32::EPSILON as f64 * a.abs().max(b.abs()).max(1.0);
    let rises = finite.windows(2).find(|w| w[1].1 > w[0].1 + slack);
    let falls = finite.windows(2).find(|w| w[1].1 < w[0].1 - slack);
    match (rises, falls) {
        (Some(_), Some(w)) => out.push(format!(
            "not monotone: inv falls from {:.5} at u = {:.4} to {:.5} at u = {:.4} though it rises elsewhere; \
             an inverse CDF increases with u (check the branch of the square root, or the sign)",
            w[0].1, w[0].0, w[1].1, w[1].0
        )),
        (None, Some(_)) => out.push(
            "decreasing: inv(u) = P^-1(1 - u), compared with that; the samples still follow p (1 - u is \
             uniform too), but stratified and low-discrepancy points come in reverse order"
                .into(),
        ),
        _ => {}
    }
    // A decreasing inverse is read against 1 - u: F/c = alpha + beta u = (alpha + beta) - beta (1 - u).
    let (alpha, beta, rms) = match e.fit {
        Some((alpha, beta, rms)) if beta < 0.0 => (alpha + beta, -beta, rms),
        Some(fit) => fit,
        None => (f64::NAN, f64::NAN, f64::NAN),
    };
    let fitted = e.fit.is_some() && rms < FIT_TOLERANCE;
    if fitted && (beta - 1.0).abs() > FIT_TOLERANCE {
        out.push(format!(
            "not normalised: inv solves int_a^x f = {:.6} u, but c = int_{a}^{b} f(x) dx = {c:.6}; \
             P(x) = F(x) / c reaches 1 at x = b only after dividing by c",
            beta * c
        ));
    }
    if fitted && alpha.abs() > FIT_TOLERANCE && (beta - 1.0).abs() <= FIT_TOLERANCE {
        out.push(format!(
            "forgot the offset: your P(a) = {:.6} instead of 0 (inv(0) = {first:.5}, not a = {a}); \
             add the constant k = -P(a) = {:.6}, as when integrating from a rather than from 0",
            -alpha / beta,
            alpha / beta
        ));
    } else if fitted && alpha.abs() > FIT_TOLERANCE {
        out.push(format!(
            "the offset is missing too: P(a) = {:.6} instead of 0 (inv(0) = {first:.5}, not a = {a})",
            -alpha / beta
        ));
    }
    if e.fit.is_some() && !fitted {
        out.push(format!(
            "inv is not the inverse of any P proportional to int_a^x f: F(inv(u)) / c departs from a straight \
             line in u by {rms:.2e} (rms); re-check the antiderivative F, then the algebra solving P(x) = u"
        ));
    }
    if e.fit.is_none() && e.nonfinite < e.samples {
        // Without F where inv lands, judge by the ends.
        if (first - a).abs() > e.tolerance {
            out.push(format!(
                "inv(0) = {first:.5}, not a = {a}: P(a) must be 0 (is the offset k = -P(a) missing?)"
            ));
        }
        if (last - b).abs() > e.tolerance {
            out.push(format!(
                "inv(1) = {last:.5}, not b = {b}: P(b) must be 1 (is c = int_a^b f divided out?)"
            ));
        }
    }
    if e.outside > 0 {
        let lo = finite.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
        let hi = finite.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
        out.push(format!(
            "{} of {} samples ({:.1}%) fall outside [{a}, {b}]: inv maps [0, 1) onto [{lo:.4}, {hi:.4}]",
            e.outside,
            e.samples,
            100.0 * e.outside as f64 / e.samples as f64,
        ));
    }
    let chi = e.chi_square;
    let verdict = if chi.failure.is_some() || chi.p_value < ALPHA { "fails" } else { "passes" };
    out.push(format!(
        "chi-square {verdict} at {ALPHA}: statistic {:.1}, {} dof, p = {:.3e} ({} samples)",
        chi.statistic, chi.dof, chi.p_value, e.samples
    ));
    out.push(format!(
        "largest difference from the numerical inverse: {:.3e} at u = {:.4} (tolerance {:.1e}, two table bins)",
        e.max_difference, e.at_u, e.tolerance
    ));
    out
}
