//! `warpscope check`: the statistical suite over every warp, run on the GPU.

use crate::gpu::compose::Draw;
use crate::gpu::sampling::{Batch, SampleKernel, SamplePipeline};
use crate::gpu::sweep::sweep;
use crate::gpu::{Gpu, GpuError};
use crate::sampling::samplers::CpuSampler;
use crate::sampling::{Sampler, SamplerConfig};
use crate::stats::chi2::sidak;
use crate::stats::suite::{ALPHA, Expected, Report, evaluate, reported_pdf_problem};
use crate::warp::{Density, Warp};
use crate::warp::{Discrete, Product, Tabulated};

/// One warp under test, and whether the suite must reject it.
pub struct Case {
    pub label: String,
    pub warp: Warp,
    pub must_fail: bool,
}

fn case(label: &str, distribution: &str, params: &[&str]) -> Case {
    let pairs: Vec<String> = params.iter().map(|s| s.to_string()).collect();
    let warp = Warp::from_cli(distribution, &pairs).expect("built-in check cases are valid");
    Case { label: label.into(), warp, must_fail: false }
}

/// Every warp, with the lecture's parameters, plus the deliberate failures.
pub fn default_cases() -> Vec<Case> {
    let mut cases = vec![
        case("uniform", "uniform", &[]),
        case("uniform [-2,3]", "uniform", &["a=-2", "b=3"]),
        case("exponential l=2", "exponential", &["lambda=2"]),
        case("exponential l=5", "exponential", &["lambda=5"]),
        case("linear [0,1]", "linear", &[]),
        case("linear [2,4]", "linear", &["a=2", "b=4"]),
        case("cosine", "cosine", &[]),
        case("discrete fair die", "discrete", &["first=1"]),
        case("discrete loaded", "discrete", &["weights=[1,0,1,1,1,5,0]", "first=1"]),
        case("tabulated gaussian", "tabulated", &[]),
        case("tabulated sin2 [0,pi]", "tabulated", &["function=sin2", "a=0", "b=3.14159265", "bins=256"]),
        case("product xi, asin", "product", &["x=uniform", "y=cosine"]),
        case("product sqrt, sqrt", "product", &["x=linear", "y=linear"]),
        case(
            "product exp, linear",
            "product",
            &["x=exponential", "x.lambda=3", "y=linear", "y.a=2", "y.b=4"],
        ),
        case("disk-polar", "disk-polar", &[]),
        case("disk-concentric", "disk-concentric", &[]),
        case("sphere", "sphere", &[]),
        case("hemisphere", "hemisphere", &[]),
        case("cosine-hemisphere", "cosine-hemisphere", &[]),
    ];
    for (label, distribution, params) in [
        ("linear [2,4] unnormalized", "linear", &["a=2", "b=4", "normalized=false"][..]),
        ("disk-polar without its Jacobian", "disk-polar", &["jacobian=false"][..]),
    ] {
        let mut broken = case(label, distribution, params);
        broken.must_fail = true;
        cases.push(broken);
    }
    cases
}

/// Number of hypothesis tests the suite runs over these cases (for Sidak's correction).
pub fn test_count(cases: &[Case]) -> usize {
    cases
        .iter()
        .map(|c| if c.warp.is_1d() && !matches!(c.warp, Warp::Discrete(Discrete { .. })) { 2 } else { 1 })
        .sum()
}

/// Largest total variation distance between the cell frequencies of grid points and the
/// pdf's cell masses that `check` accepts. A lattice of L lines an axis against C chart
/// cells an axis puts floor or ceil of L / C lines in a cell, so a cell's share is off by up
/// to C / L of itself on each axis: the distance is at most about the sum over the axes of
/// C / 2L (1.6% for 32 cells against 1024 lines), and at least 2% is allowed.
pub fn grid_total_variation(warp: &Warp, n: u32) -> f64 {
    let dims = warp.canonical_dims();
    let lines = crate::sampling::samplers::cells_per_axis(n as u64, dims) as f64;
    let (nx, ny) = crate::stats::suite::cells_per_axis(warp, n as usize);
    let per_axis = |cells: usize| if cells > 1 { cells as f64 / (2.0 * lines) } else { 0.0 };
    (per_axis(nx) + if dims > 1 { per_axis(ny) } else { 0.0 }).max(0.02)
}

/// What the suite tests for a sampler, in words.
pub fn what_is_tested(sampler: Sampler) -> &'static str {
    match sampler {
        Sampler::Independent => "chi-square and KS on N independent samples",
        Sampler::Grid => {
            "deterministic points: chi-square and KS do not apply; the cell frequencies must stay within the lattice's total variation from the pdf (2% at 2^20 points)"
        }
        _ => {
            "chi-square and KS on one point, chosen at random, of each of N independent randomisations of N points (the points of one randomisation are not independent)"
        }
    }
}

/// Samples a warp on the GPU and runs the suite on them (and the sweep, for 1D warps):
/// independent samples as they are; a dependent sampler through one point of each of n
/// independent randomisations, for which chi-square and KS hold; the grid by total
/// variation.
pub fn check_warp(
    gpu: &Gpu,
    warp: &Warp,
    sampler: Sampler,
    n: u32,
    seed: u32,
    alpha: f64,
) -> Result<Report, GpuError> {
    check_edited(gpu, warp, sampler, n, seed, alpha, |source| source)
}

/// As [`check_warp`], with the sampling kernel's source passed through `edit` before it is
/// compiled: how a test plants a bug in a warp's WGSL and sees the suite reject it.
pub fn check_edited(
    gpu: &Gpu,
    warp: &Warp,
    sampler: Sampler,
    n: u32,
    seed: u32,
    alpha: f64,
    edit: impl FnOnce(String) -> String,
) -> Result<Report, GpuError> {
    let dims = warp.canonical_dims();
    let draw = if sampler.is_independent() || sampler.is_deterministic() {
        Draw::PointSet
    } else {
        Draw::OnePerRandomisation
    };
    let kernel = SampleKernel::full(warp, sampler).drawing(draw);
    let pipeline = SamplePipeline::from_source(gpu, kernel, &edit(kernel.source()?))?;
    let samples = pipeline.generate(gpu, Batch::whole(n, seed))?;
    let cpu = CpuSampler::new(sampler, SamplerConfig::new(seed, n as u64, dims));
    let xi: Vec<[f32; 3]> = match draw {
        Draw::PointSet => (0..n as u64).map(|i| cpu.point(i, dims)).collect(),
        Draw::OnePerRandomisation => (0..n as u64).map(|i| cpu.pick(i, dims)).collect(),
    };
    let table = warp.table().unwrap_or_default();
    let independent = !sampler.is_deterministic();
    let (typed, failure) = match typed_references(gpu, warp) {
        Ok(masses) => (masses, None),
        Err(e) => ([None, None], Some(format!("the reference quadrature of f: {e}"))),
    };
    let expected = Expected::of(warp, &table, typed);
    let mut report = evaluate(warp, &table, &samples, &xi, &expected, alpha, independent);
    report.problems.extend(failure);
    // The pdf a sample reports is the density it was drawn from: the warp's own table.
    report.problems.extend(reported_pdf_problem(&samples, &Expected::of(warp, &table, [None, None])));
    let tolerance = grid_total_variation(warp, n);
    if !independent && report.total_variation > tolerance {
        report.problems.push(format!(
            "the cell frequencies are {:.2}% from the pdf in total variation (at most {:.2}% for this grid)",
            100.0 * report.total_variation,
            100.0 * tolerance
        ));
    }
    Ok(report)
}

/// The bin masses of each typed density in `warp` (x, then y of a product) by the reference
/// quadrature, apart from the tabulation the samples come from.
fn typed_references(gpu: &Gpu, warp: &Warp) -> Result<[Option<Vec<f64>>; 2], crate::typed::TypedError> {
    let masses = |w: &Warp| match w {
        Warp::Tabulated(Tabulated { density: Density::Typed(t), a, b, bins }) => {
            crate::typed::pdf::reference_masses(gpu, &t.f, *a, *b, *bins).map(Some)
        }
        _ => Ok(None),
    };
    Ok(match warp {
        Warp::Product(Product { x, y }) => [masses(x)?, masses(y)?],
        w => [masses(w)?, None],
    })
}

/// Sweeps every 1D warp inside `warp` through all 2^24 canonical values, adding what fails
/// to the report.
pub fn sweep_warp(gpu: &Gpu, warp: &Warp, report: &mut Report) -> Result<(), GpuError> {
    let sweeps: Vec<&Warp> = match warp {
        Warp::Product(Product { x, y }) => vec![x, y],
        w if w.is_1d() => vec![w],
        _ => vec![],
    };
    for w in sweeps {
        let s = sweep(gpu, w)?;
        if !s.passed() {
            report.problems.push(format!("sweep of all 2^24 xi through {}: {}", w.name(), s.summary()));
        }
        if report.sweep.as_ref().is_none_or(|r| r.passed()) {
            report.sweep = Some(s);
        }
    }
    Ok(())
}

pub struct Row {
    pub case: Case,
    pub report: Report,
    /// The warp's f32 samples at every xi = k 2^-24 against its inverse CDF in f64 (None
    /// for warps of more dimensions, whose maps have no inverse CDF in one variable).
    pub worst_ulps: Option<crate::stability::Errors>,
}

impl Row {
    /// Whether the suite reached the verdict it must: pass, or reject a deliberate failure.
    pub fn as_required(&self) -> bool {
        self.report.passed() != self.case.must_fail
    }
}

/// Runs every case; `progress` hears about each finished row.
pub fn run_suite(
    gpu: &Gpu,
    cases: Vec<Case>,
    sampler: Sampler,
    n: u32,
    seed: u32,
    mut progress: impl FnMut(&Row),
) -> Result<Vec<Row>, GpuError> {
    let alpha = sidak(ALPHA, test_count(&cases));
    let mut rows = Vec::new();
    for case in cases {
        let mut report = check_warp(gpu, &case.warp, sampler, n, seed, alpha)?;
        sweep_warp(gpu, &case.warp, &mut report)?;
        let worst_ulps = crate::stability::worst_ulps(gpu, &case.warp)?;
        let row = Row { case, report, worst_ulps };
        progress(&row);
        rows.push(row);
    }
    Ok(rows)
}

pub fn table_header() -> String {
    format!(
        "{:<27} {:>8} {:>10} {:>5} {:>9} {:>9} {:>9} {:>6} {:>10} {}",
        "warp", "N", "chi2", "dof", "p", "KS p", "trip err", "sweep", "worst ulps", "verdict"
    )
}

pub fn table_row(row: &Row) -> String {
    let r = &row.report;
    let opt = |x: Option<f64>, f: &dyn Fn(f64) -> String| x.map(f).unwrap_or_else(|| "-".into());
    let verdict = match (r.passed(), row.case.must_fail) {
        (true, false) => "PASS".to_string(),
        (false, true) => format!("REJECTED as it must: {}", r.problems.join("; ")),
        (true, true) => "FAIL: a broken warp passed".to_string(),
        (false, false) => format!("FAIL: {}", r.problems.join("; ")),
    };
    format!(
        "{:<27} {:>8} {:>10.2} {:>5} {:>9.3e} {:>9} {:>9} {:>6} {:>10} {}",
        row.case.label,
        r.n,
        r.chi2.statistic,
        r.chi2.dof,
        r.chi2.p_value,
        opt(r.ks.as_ref().map(|k| k.p_value), &|p| format!("{p:.3e}")),
        opt(r.round_trip, &|e| format!("{e:.1e}")),
        r.sweep.as_ref().map(|s| if s.passed() { "ok" } else { "FAIL" }).unwrap_or("-"),
        row.worst_ulps
            .as_ref()
            .map(|e| crate::stability::format_ulps(e.worst_ulps))
            .unwrap_or_else(|| "-".into()),
        verdict
    )
}
