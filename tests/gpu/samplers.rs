//! Stratified and Latin hypercube points keep their promises, on the GPU and in the CPU
//! mirror: one point in each stratum, one point in each 1/N slab of every axis; and they
//! reduce the variance of an estimate by what theory gives, exactly, for a smooth
//! integrand (not by a fudge factor).

use crate::common::gpu;
use std::f64::consts::PI;
use std::sync::Arc;
use warpscope::gpu::sampling::SampleKernel;
use warpscope::gpu::sampling::{Batch, SamplePipeline};
use warpscope::integrate::integrands::Integrand;
use warpscope::integrate::integrate_planned;
use warpscope::integrate::kernel::{DEFAULT_REPLICATES, IntegrationPipeline, Plan};
use warpscope::integrate::method::{Estimator, Method};
use warpscope::sampling::samplers::{CpuSampler, cells_per_axis};
use warpscope::sampling::{Sampler, SamplerConfig};
use warpscope::stats::chi2::upper_regularized_gamma;
use warpscope::stats::strata::{self, Occupancy};
use warpscope::warp::Uniform;
use warpscope::warp::Warp;

fn unit() -> Warp {
    Warp::Uniform(Uniform { a: 0.0, b: 1.0 })
}

/// The canonical points the GPU draws for `sampler`: n points in 1 or 2 dimensions, read
/// from a uniform warp on [0, 1) (whose x is its xi; a 1D warp keeps its xi in y).
fn gpu_points(sampler: Sampler, n: u32, dims: usize, seed: u32) -> Vec<[f32; 2]> {
    let gpu = gpu().expect("a GPU");
    let warp = if dims == 1 { unit() } else { Warp::product(unit(), unit()) };
    let pipeline = SamplePipeline::new(gpu, SampleKernel::full(&warp, sampler)).expect("pipeline");
    let samples = pipeline.generate(gpu, Batch::whole(n, seed)).expect("samples");
    samples.iter().map(|s| if dims == 1 { [s[1], 0.0] } else { [s[0], s[1]] }).collect()
}

fn expect_holds(what: &str, occupancy: Occupancy) {
    assert!(occupancy.holds(), "{what}: {:?}", occupancy.problems);
}

/// (points, dimensions): perfect powers, and counts whose strata leave points over (those
/// past k^d are independent and not checked here).
const STRATIFIED_SETS: [(u32, usize); 5] = [(1000, 1), (65_536, 1), (10_000, 2), (16_384, 2), (10_007, 2)];

#[test]
fn stratified_points_put_one_point_in_every_stratum() {
    if gpu().is_none() {
        return;
    }
    for (n, dims) in STRATIFIED_SETS {
        let k = cells_per_axis(n as u64, dims as u32);
        for seed in [0, 1, 77] {
            let points = gpu_points(Sampler::Stratified, n, dims, seed);
            let what = format!("GPU, {n} points in {dims}D, seed {seed}");
            expect_holds(&what, strata::stratified(k, dims, |i, d| points[i][d]));
        }
    }
    // The mirror in up to 4 dimensions, and replicates of a set as the integrator draws them.
    for (n, dims) in [(4096u64, 3usize), (20_736, 4), (1000, 3)] {
        let base = SamplerConfig::new(5, n, dims as u32);
        for r in [0, 1, 15] {
            let cpu = CpuSampler::new(Sampler::Stratified, base.replicate(r, 16, n));
            let k = cells_per_axis(n, dims as u32);
            let what = format!("mirror, {n} points in {dims}D, replicate {r}");
            expect_holds(&what, strata::stratified(k, dims, |i, d| cpu.xi(i as u64, d as u32)));
        }
    }
}

#[test]
fn latin_hypercube_points_put_one_point_in_every_slab_of_every_axis() {
    if gpu().is_none() {
        return;
    }
    for (n, dims) in [(1000u32, 1usize), (65_536, 1), (50_000, 2), (4096, 2)] {
        for seed in [0, 3] {
            let points = gpu_points(Sampler::LatinHypercube, n, dims, seed);
            let what = format!("GPU, {n} points in {dims}D, seed {seed}");
            expect_holds(&what, strata::latin_hypercube(n as usize, dims, |i, d| points[i][d]));
        }
    }
    for (n, dims) in [(4096u64, 8usize), (1000, 5)] {
        let base = SamplerConfig::new(11, n, dims as u32);
        for r in [0, 9] {
            let cpu = CpuSampler::new(Sampler::LatinHypercube, base.replicate(r, 16, n));
            let what = format!("mirror, {n} points in {dims}D, replicate {r}");
            expect_holds(&what, strata::latin_hypercube(n as usize, dims, |i, d| cpu.xi(i as u64, d as u32)));
        }
    }
}

/// Independent points break both promises: the checks above can fail.
#[test]
fn independent_points_are_not_stratified() {
    if gpu().is_none() {
        return;
    }
    let points = gpu_points(Sampler::Independent, 10_000, 2, 1);
    assert!(!strata::stratified(100, 2, |i, d| points[i][d]).holds());
    assert!(!strata::latin_hypercube(10_000, 2, |i, d| points[i][d]).holds());
}

/// g(x) = (pi/2) cos(pi x / 2), the factor of product-cos on each axis, and its moments
/// over a cell [a, b]: the mean of g and of g^2, in closed form.
fn cell_moments(a: f64, b: f64) -> (f64, f64) {
    let h = b - a;
    let mean = ((0.5 * PI * b).sin() - (0.5 * PI * a).sin()) / h;
    let square = |x: f64| 0.25 * PI * PI * (0.5 * x + (PI * x).sin() / (2.0 * PI));
    (mean, (square(b) - square(a)) / h)
}

/// The exact variance of one estimate of product-cos in `dim` dimensions from `n` points
/// split into `replicates` sets, each drawn by `sampler`:
/// - independent: sigma^2 / N;
/// - stratified, one point in each of k^d strata of a set of m (and m - k^d independent):
///   (sum over strata of the variance of f inside the stratum + (m - k^d) sigma^2) / m^2;
/// - Latin hypercube (McKay, Beckman and Conover 1979): sigma^2 / m + (m - 1)/m Cov(f(X1),
///   f(X2)) for two points of one set, which for a product is prod_d E[g(X1d) g(X2d)] - 1,
///   X1d and X2d uniform in two different random slabs.
///
/// A replicated estimate is the mean of its sets' estimates: the variance over R.
fn exact_variance(sampler: Sampler, dim: u32, n: u64, replicates: u64) -> f64 {
    let (_, g2) = cell_moments(0.0, 1.0);
    let sigma2 = g2.powi(dim as i32) - 1.0;
    let m = n / replicates;
    assert_eq!(m * replicates, n, "equal sets");
    let per_set = match sampler {
        Sampler::Stratified => {
            let k = cells_per_axis(m, dim) as usize;
            let cells: Vec<(f64, f64)> =
                (0..k).map(|c| cell_moments(c as f64 / k as f64, (c + 1) as f64 / k as f64)).collect();
            // Sum over the k^d strata of E[f^2] - E[f]^2, a product over the axes of each.
            let sum_square: f64 = cells.iter().map(|c| c.1).sum::<f64>().powi(dim as i32);
            let sum_mean_square: f64 = cells.iter().map(|c| c.0 * c.0).sum::<f64>().powi(dim as i32);
            let strata = (k as u64).pow(dim);
            (sum_square - sum_mean_square + (m - strata) as f64 * sigma2) / (m * m) as f64
        }
        Sampler::LatinHypercube => {
            let slabs: f64 =
                (0..m).map(|s| cell_moments(s as f64 / m as f64, (s + 1) as f64 / m as f64).0.powi(2)).sum();
            let mf = m as f64;
            let pair = (mf * mf - slabs) / (mf * (mf - 1.0));
            sigma2 / mf + (mf - 1.0) / mf * (pair.powi(dim as i32) - 1.0)
        }
        Sampler::Independent => sigma2 / m as f64,
        other => unreachable!("no closed form here for {}", other.name()),
    };
    per_set / replicates as f64
}

/// The mean squared error of product-cos estimates over `seeds` seeds, against its exact
/// variance: the sum of squared errors over the variance is chi-square with `seeds` degrees
/// of freedom for normal errors, and neither tail may hold less than 0.0005 of it (0.001 in
/// all for each sampler and dimension). A sampler degraded to independent points has a
/// mean squared error 10 (Latin hypercube) to 10^5 (stratified) times its exact variance.
#[test]
fn stratified_and_latin_hypercube_points_reduce_the_variance_as_theory_says() {
    let Some(gpu) = gpu() else { return };
    const SEEDS: u32 = 128;
    const TAIL: f64 = 0.0005;
    let mut report = Vec::new();
    let mut failures = Vec::new();
    for (sampler, dim, n) in [
        (Sampler::Independent, 2, 16 * 1024),
        (Sampler::Stratified, 1, 16 * 1000),
        (Sampler::Stratified, 2, 16 * 1024),
        (Sampler::Stratified, 3, 16 * 1000),
        (Sampler::LatinHypercube, 2, 16 * 1024),
        (Sampler::LatinHypercube, 4, 16 * 1024),
    ] {
        let method =
            Method::new(Integrand::ProductCos { dim }, Estimator::Uniform, None, sampler, 1.0).unwrap();
        let pipeline = Arc::new(IntegrationPipeline::new(gpu, &method).expect("pipeline"));
        let replicates = if sampler.is_independent() { 1 } else { DEFAULT_REPLICATES as u64 };
        let squares: f64 = (0..SEEDS)
            .map(|seed| {
                let plan = Plan::new(&method, n, DEFAULT_REPLICATES);
                let r = integrate_planned(gpu, &pipeline, plan, seed, 1 << 22, |_, _| {}).expect("runs");
                (r.estimate - 1.0).powi(2)
            })
            .sum();
        let variance = exact_variance(sampler, dim, n, replicates);
        let statistic = squares / variance;
        let upper = upper_regularized_gamma(SEEDS as f64 / 2.0, statistic / 2.0);
        let line = format!(
            "{} in {dim}D, N = {n}: MSE {:.3e}, exact variance {variance:.3e} (ratio {:.3}), P(chi2 > it) = {upper:.4}",
            sampler.name(),
            squares / SEEDS as f64,
            statistic / SEEDS as f64
        );
        if !(TAIL..=1.0 - TAIL).contains(&upper) {
            failures.push(line.clone());
        }
        report.push(line);
    }
    eprintln!("{}", report.join("\n"));
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
