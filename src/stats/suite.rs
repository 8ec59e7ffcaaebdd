//! The statistical suite over a set of warp samples: domain and finiteness checks, the
//! pdf's total mass, chi-square over chart cells, Kolmogorov-Smirnov and the inverse round
//! trip for 1D warps. `warpscope check` runs it for every warp, with the GPU sweep.

use super::chi2::{ChiSquare, chi_square};
use super::ks::{KolmogorovSmirnov, kolmogorov_smirnov};
use super::quadrature::{chart_dims, from_unit, integrate_cells, to_unit};
pub use super::reference::{Expected, PDF_TOLERANCE};
use crate::warp::{Discrete, Hemisphere, Product, Sphere, Tabulated};
use crate::warp::{Domain, Warp, warps};

/// What the exhaustive sweep (all 2^24 canonical values through a 1D warp) found.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepReport {
    pub nan: u32,
    pub inf: u32,
    pub outside: u32,
    pub bad_pdf: u32,
    /// The smallest xi that failed any check.
    pub first_failure: Option<f32>,
    pub min: f32,
    pub max: f32,
}

impl SweepReport {
    pub fn passed(&self) -> bool {
        self.nan == 0 && self.inf == 0 && self.outside == 0 && self.bad_pdf == 0
    }

    pub fn summary(&self) -> String {
        if self.passed() {
            return "ok".into();
        }
        let mut parts = Vec::new();
        for (n, what) in
            [(self.nan, "NaN"), (self.inf, "Inf"), (self.outside, "outside"), (self.bad_pdf, "pdf<0 or NaN")]
        {
            if n > 0 {
                parts.push(format!("{n} {what}"));
            }
        }
        if let Some(xi) = self.first_failure {
            parts.push(format!("first at xi={xi}"));
        }
        parts.join(", ")
    }
}

/// Family-wise significance of `warpscope check`, split over its tests by Sidak's correction.
pub const ALPHA: f64 = 0.01;
/// Largest allowed |CDF(sample(xi)) - xi|, in canonical units (about 84 f32 ulps at 1).
pub const ROUND_TRIP_TOLERANCE: f64 = 5e-6;
/// Largest allowed |integral of the pdf over the domain - 1|.
pub const MASS_TOLERANCE: f64 = 1e-3;

/// Everything the suite concluded about one sample set.
#[derive(Clone, Debug)]
pub struct Report {
    pub n: usize,
    pub nonfinite: usize,
    pub outside: usize,
    pub mass: f64,
    /// Half the summed |observed - expected| frequency over the cells.
    pub total_variation: f64,
    pub chi2: ChiSquare,
    /// The counts chi-square compared, cell by cell: (observed, expected).
    pub cells: Vec<(f64, f64)>,
    pub ks: Option<KolmogorovSmirnov>,
    pub round_trip: Option<f64>,
    pub sweep: Option<SweepReport>,
    /// Whether chi-square and KS decided: they assume independent samples.
    pub independent: bool,
    /// Why the set failed, in words; empty when it passed.
    pub problems: Vec<String>,
}

impl Report {
    pub fn passed(&self) -> bool {
        self.problems.is_empty()
    }
}

/// Cells per chart axis for `n` samples of a warp: at most 100 (1D) or 32 x 32 (2D), and
/// few enough that a cell expects about 20 samples.
pub fn cells_per_axis(warp: &Warp, n: usize) -> (usize, usize) {
    let one_d = (n / 20).clamp(8, 100);
    match warp {
        // Align cell edges with table steps so every cell integrates exactly.
        Warp::Tabulated(Tabulated { bins, .. }) => {
            let most = one_d.min(128) as u32;
            ((1..=most).rev().find(|c| bins % c == 0).unwrap_or(1) as usize, 1)
        }
        w if chart_dims(&w.domain()) == 1 => (one_d, 1),
        _ => {
            let side = (((n / 20) as f64).sqrt() as usize).clamp(4, 32);
            (side, side)
        }
    }
}

/// Observed counts per cell, with the number of non-finite and out-of-domain samples.
fn bin(domain: &Domain, samples: &[[f32; 4]], nx: usize, ny: usize) -> (Vec<f64>, usize, usize) {
    let (mut nonfinite, mut outside) = (0, 0);
    let mut counts = vec![0.0; nx * ny];
    for s in samples {
        let p = [s[0] as f64, s[1] as f64, s[2] as f64];
        let used = if chart_dims(domain) == 1 { 1 } else { 3 };
        if p[..used].iter().any(|c| !c.is_finite()) {
            nonfinite += 1;
            continue;
        }
        let cell = match domain {
            Domain::Discrete { first, count } => {
                let k = (p[0] - first).round();
                ((p[0] - first - k).abs() < 1e-6 && k >= 0.0 && (k as usize) < *count).then_some(k as usize)
            }
            _ => to_unit(domain, p).map(|[u, v]| {
                let i = ((u * nx as f64) as usize).min(nx - 1);
                let j = ((v * ny as f64) as usize).min(ny - 1);
                j * nx + i
            }),
        };
        match cell {
            Some(c) => counts[c] += 1.0,
            None => outside += 1,
        }
    }
    (counts, nonfinite, outside)
}

/// Canonical coordinates that produced a sample, recovered through the inverse CDF(s);
/// None where the warp has no closed-form inverse.
pub fn invert(warp: &Warp, table: &[f32], s: [f32; 4]) -> Option<[f64; 2]> {
    warps::canonical_of(warp, table, s)
}

/// Runs the suite on `samples` of `warp`. `expected` is the distribution claimed for them
/// (the warp's reference, or a deliberately wrong one in tests), `xi` the canonical points
/// that made them, `alpha` the per-test significance. Chi-square and KS assume independent
/// samples: for a dependent point set (`independent` false) they are computed but decide
/// nothing. The round trip inverts through the warp's own `table`.
pub fn evaluate(
    warp: &Warp,
    table: &[f32],
    samples: &[[f32; 4]],
    xi: &[[f32; 3]],
    expected: &Expected,
    alpha: f64,
    independent: bool,
) -> Report {
    let pdf = |p: [f64; 3]| expected.pdf(p);
    let domain = warp.domain();
    let n = samples.len();
    let mut problems = Vec::new();

    let (nx, ny) = cells_per_axis(warp, n);
    let (observed, nonfinite, outside) = match &domain {
        Domain::Discrete { count, .. } => bin(&domain, samples, *count, 1),
        _ => bin(&domain, samples, nx, ny),
    };
    if nonfinite > 0 {
        problems.push(format!("{nonfinite} samples are NaN or Inf"));
    }
    if outside > 0 {
        problems.push(format!("{outside} of {n} samples lie outside the domain {}", domain.bounds_text()));
    }

    // A 1D density's cells by its CDF, exactly; others by quadrature.
    let by_cdf = || -> Option<Vec<f64>> {
        let edge = |i: usize| from_unit(&domain, i as f64 / nx as f64, 0.0).0[0];
        (0..nx).map(|i| expected.mass_between(edge(i), edge(i + 1))).collect()
    };
    let masses = match &domain {
        Domain::Discrete { first, count } => (0..*count).map(|k| pdf([first + k as f64, 0.0, 0.0])).collect(),
        d if chart_dims(d) == 1 => by_cdf().unwrap_or_else(|| integrate_cells(&domain, nx, ny, pdf)),
        _ => integrate_cells(&domain, nx, ny, pdf),
    };
    let mass: f64 = masses.iter().sum();
    if !mass.is_finite() || (mass - 1.0).abs() > MASS_TOLERANCE {
        problems
            .push(format!("the pdf integrates to {mass:.6} over the domain, not 1: it is not normalised"));
    }

    let counts: Vec<f64> = masses.iter().map(|m| m * n as f64).collect();
    let chi2 = chi_square(&observed, &counts);
    let total_variation =
        observed.iter().zip(&counts).map(|(o, e)| (o - e).abs()).sum::<f64>() / (2.0 * n.max(1) as f64);
    if let Some(f) = &chi2.failure {
        problems.push(f.clone());
    } else if independent && chi2.p_value < alpha {
        problems.push(format!("chi-square rejects the pdf: p = {:.3e} < {alpha:.2e}", chi2.p_value));
    }

    let continuous_1d = warp.is_1d() && !matches!(warp, Warp::Discrete(Discrete { .. }));
    let ks = continuous_1d.then(|| {
        let mut xs: Vec<f64> = samples.iter().map(|s| s[0] as f64).collect();
        kolmogorov_smirnov(&mut xs, |x| expected.cdf(x).unwrap_or(f64::NAN))
    });
    if let Some(ks) = &ks
        && independent
        && ks.p_value < alpha
    {
        problems.push(format!("Kolmogorov-Smirnov rejects the CDF: p = {:.3e} < {alpha:.2e}", ks.p_value));
    }

    let round_trip = round_trip_error(warp, table, samples, xi);
    if let Some(err) = round_trip
        && (err.is_nan() || err > ROUND_TRIP_TOLERANCE)
    {
        problems
            .push(format!("CDF(sample(xi)) misses xi by {err:.3e} (tolerance {ROUND_TRIP_TOLERANCE:.0e})"));
    }

    Report {
        n,
        nonfinite,
        outside,
        mass,
        total_variation,
        chi2,
        cells: observed.iter().copied().zip(counts.iter().copied()).collect(),
        ks,
        round_trip,
        sweep: None,
        independent,
        problems,
    }
}

/// Where the pdf a kernel reports at its samples (their fourth value) is not the density
/// they are drawn from, in words: the first sample farther from the expected density than
/// [`PDF_TOLERANCE`] and the table's slack allow, None when every one agrees. A sample on a
/// jump of the density (a table's bin edge) may report either side's value.
pub fn reported_pdf_problem(samples: &[[f32; 4]], expected: &Expected) -> Option<String> {
    samples.iter().enumerate().find_map(|(i, s)| {
        let p = [s[0] as f64, s[1] as f64, s[2] as f64];
        if !p.iter().all(|c| c.is_finite()) {
            return None;
        }
        let reported = s[3] as f64;
        let near = |c: f64| c + 4.0 * f32::EPSILON as f64 * c.abs().max(1.0);
        let sides = [p, p.map(near), p.map(|c| -near(-c))].map(|q| expected.pdf(q));
        let agrees = |want: f64| {
            (reported - want).abs() <= PDF_TOLERANCE * want.abs() + expected.pdf_slack(p)
                || (reported.is_nan() && want.is_nan())
        };
        (!sides.iter().any(|w| agrees(*w))).then(|| {
            format!(
                "the kernel's pdf at its sample {i} ({}, {}, {}) is {reported:.6e}, but it draws with density {:.6e} there",
                s[0], s[1], s[2], sides[0]
            )
        })
    })
}

/// Largest |inverse(sample(xi)) - xi| over the samples (angles compared on the circle),
/// beyond what the f32 rounding of a 1D sample explains: x within 4 ulps moves its CDF by up
/// to 4 ulp(x) p(x), which a steep density (p = 1000 on a narrow range) makes larger than
/// [`ROUND_TRIP_TOLERANCE`]. NaN anywhere gives NaN.
pub fn round_trip_error(warp: &Warp, table: &[f32], samples: &[[f32; 4]], xi: &[[f32; 3]]) -> Option<f64> {
    let circular = matches!(warp, Warp::DiskPolar(_) | Warp::Sphere(Sphere) | Warp::Hemisphere(Hemisphere));
    let ulp = |x: f32| 2f64.powi((x.abs().max(f32::MIN_POSITIVE) as f64).log2().floor() as i32 - 23);
    let resolution = |w: &Warp, x: f32| 4.0 * ulp(x) * warps::pdf(w, table, [x as f64, 0.0, 0.0]).abs();
    let mut worst: f64 = 0.0;
    for (s, u) in samples.iter().zip(xi) {
        let back = invert(warp, table, *s)?;
        for d in 0..warp.canonical_dims() as usize {
            let mut err = (back[d] - u[d] as f64).abs();
            if circular && d == 1 {
                err = err.min(1.0 - err);
            }
            // Angles are undefined at the poles and the centre.
            let degenerate = circular && d == 1 && (s[0] as f64).hypot(s[1] as f64) < 1e-3;
            if err.is_nan() {
                return Some(f64::NAN);
            }
            let allowed = match warp {
                Warp::Product(Product { x, y }) => resolution(if d == 0 { x } else { y }, s[d]),
                w if w.is_1d() => resolution(w, s[0]),
                _ => 0.0,
            };
            if !degenerate {
                worst = worst.max(err - allowed.min(err));
            }
        }
    }
    Some(worst)
}

impl Domain {
    fn bounds_text(&self) -> String {
        match self {
            Domain::Interval { lo, hi } => format!("[{lo}, {hi}]"),
            Domain::HalfLine { lo, .. } => format!("[{lo}, inf)"),
            Domain::Discrete { first, count } => {
                format!("{{{first}, ..., {}}}", first + *count as f64 - 1.0)
            }
            Domain::Rect(x, y) => format!("{} x {}", x.bounds_text(), y.bounds_text()),
            Domain::Disk => "unit disk".into(),
            Domain::Sphere => "unit sphere".into(),
            Domain::Hemisphere => "unit hemisphere z >= 0".into(),
        }
    }
}
