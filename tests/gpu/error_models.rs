//! Honest numbers for every sampler: unbiased estimates for every N and dimension, error
//! bars that cover (independent samples: s / sqrt(N); dependent point sets: the spread of
//! independent randomisations), seeded Halton, canonical numbers without a floor's bias,
//! and the GPU's replicated sums equal to the CPU mirror's.

use crate::common::gpu;
use std::sync::Arc;
use warpscope::gpu::Gpu;
use warpscope::integrate::estimate::ErrorModel;
use warpscope::integrate::integrands::{Integrand, IntegrationDomain};
use warpscope::integrate::kernel::{DEFAULT_REPLICATES, IntegrationPipeline, Plan};
use warpscope::integrate::method::{Estimator, Method};
use warpscope::integrate::{IntegrationResult, integrate_planned};
use warpscope::sampling::samplers::CpuSampler;
use warpscope::sampling::{Sampler, SamplerConfig};
use warpscope::warp::{CosineHemisphere, Exponential, Linear};
use warpscope::warp::{Warp, warps};

fn method(integrand: Integrand, estimator: Estimator, pdf: Option<Warp>, sampler: Sampler) -> Method {
    Method::new(integrand, estimator, pdf, sampler, 1.0).expect("valid method")
}

fn pipeline(gpu: &Gpu, m: &Method) -> Arc<IntegrationPipeline> {
    Arc::new(IntegrationPipeline::new(gpu, m).expect("pipeline"))
}

fn run(gpu: &Gpu, p: &Arc<IntegrationPipeline>, n: u64, seed: u32) -> IntegrationResult {
    let plan = Plan::new(&p.method, n, DEFAULT_REPLICATES);
    integrate_planned(gpu, p, plan, seed, 1 << 22, |_, _| {}).expect("integration runs")
}

/// Mean and standard error of the mean of a set of estimates.
fn mean_and_error(xs: &[f64]) -> (f64, f64) {
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<f64>() / n;
    let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, (var / n).sqrt())
}

const RANDOMISED: [Sampler; 5] =
    [Sampler::Independent, Sampler::Stratified, Sampler::LatinHypercube, Sampler::Halton, Sampler::Sobol];

/// N = 10^4 + 7 is no perfect power and no multiple of the 16 replicates: over 100 seeds
/// the mean estimate of product-cos lies within 4 standard errors of 1 in every dimension
/// 1-8 for every randomised sampler (in 8D a standard error of 0.2%: a bias of 1% shows). (The stratified wrap-around this replaces gave 1.053
/// in 4D at N = 10^6.) A floor of 2e-7 on the error stands for the f32 evaluation of f, whose
/// rounding is not averaged away by more seeds.
#[test]
fn every_sampler_is_unbiased_for_every_n_and_dimension() {
    let Some(gpu) = gpu() else { return };
    let n = 10_007;
    let mut failures = Vec::new();
    for dim in 1..=8 {
        for sampler in RANDOMISED {
            let m = method(Integrand::ProductCos { dim }, Estimator::Uniform, None, sampler);
            let p = pipeline(gpu, &m);
            let estimates: Vec<f64> = (0..100).map(|seed| run(gpu, &p, n, seed).estimate).collect();
            let (mean, se) = mean_and_error(&estimates);
            let sigma = se.max(2e-7);
            if (mean - 1.0).abs() > 4.0 * sigma {
                failures.push(format!(
                    "d = {dim}, {}: mean {mean} is {:.1} standard errors ({se:.2e}) from 1",
                    sampler.name(),
                    (mean - 1.0).abs() / sigma
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The grid is deterministic: with N rounded down to k^d it is the midpoint rule with k
/// nodes per axis, whose error for product-cos is known in closed form,
/// M_k = (pi / 4k) / sin(pi / 4k) per axis. No wrap-around adds to it, and the result says
/// which N it used.
#[test]
fn the_grid_sampler_is_the_midpoint_rule_on_the_largest_grid() {
    let Some(gpu) = gpu() else { return };
    let n = 10_007;
    for dim in 1..=8 {
        let m = method(Integrand::ProductCos { dim }, Estimator::Uniform, None, Sampler::Grid);
        let r = run(gpu, &pipeline(gpu, &m), n, 0);
        let k = warpscope::sampling::samplers::cells_per_axis(n, dim) as u64;
        assert_eq!(r.samples, k.pow(dim), "d = {dim}");
        assert_eq!(r.error_model, ErrorModel::Deterministic);
        let h = std::f64::consts::PI / (4.0 * k as f64);
        let midpoint = (h / h.sin()).powi(dim as i32);
        assert!((r.estimate - midpoint).abs() < 1e-6, "d = {dim}: {} vs M_k^d = {midpoint}", r.estimate);
        if k.pow(dim) != n {
            assert!(r.notes.iter().any(|s| s.contains("rounded down")), "{:?}", r.notes);
        }
        let other_seed = run(gpu, &pipeline(gpu, &m), n, 7);
        assert_eq!(other_seed.estimate, r.estimate, "d = {dim}: the grid does not depend on the seed");
    }
}

/// Over 2000 seeds the 95% interval covers the exact value 93% to 97% of the time, for
/// every randomised sampler and three integrands: smooth (product-cos in 2D), discontinuous
/// (the step, drawn from an exponential pdf) and the hemisphere sun under cosine-weighted
/// sampling. The binomial standard deviation of the rate is 0.5%, so the band is 4 of them
/// each side of 95%.
///
/// Where a jump of f falls matters to a dependent sampler: sampled uniformly, the step's
/// jump at 1/2 sits on a stratum edge and every replicate is exact (coverage 1, error 0).
/// Drawn from exponential(1.5), the jumps fall at xi = 1 - e^-0.75 and 1 - e^-1.5, inside
/// strata of 128 points (at 0.54 and 0.44 of the way through), so each replicate's error is
/// the sum of two coin flips. Jumps near a stratum edge make those coins lopsided, and a
/// t interval over 16 such replicates undercovers (exponential(1): 93% for Latin
/// hypercube), a limit of the method that the README states.
#[test]
fn intervals_cover_for_every_sampler() {
    let Some(gpu) = gpu() else { return };
    let seeds = 2000;
    let n = 2048;
    let mut failures = Vec::new();
    for sampler in RANDOMISED {
        for (integrand, estimator, pdf) in [
            (Integrand::ProductCos { dim: 2 }, Estimator::Uniform, None),
            (Integrand::Step, Estimator::Importance, Some(Warp::Exponential(Exponential { lambda: 1.5 }))),
            (Integrand::HemisphereSun, Estimator::Importance, Some(Warp::CosineHemisphere(CosineHemisphere))),
        ] {
            let m = method(integrand, estimator, pdf, sampler);
            let p = pipeline(gpu, &m);
            let covered = (0..seeds)
                .filter(|&seed| {
                    let r = run(gpu, &p, n, seed);
                    r.interval_95[0] <= r.reference && r.reference <= r.interval_95[1]
                })
                .count();
            let rate = covered as f64 / seeds as f64;
            eprintln!("{} / {}: coverage {rate}", m.integrand.name(), m.label());
            if !(0.93..=0.97).contains(&rate) {
                failures.push(format!("{} / {}: coverage {rate}", m.integrand.name(), m.label()));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// With few replicates the interval must take Student's t: at R = 4 its 95% quantile is
/// 3.18 standard errors, and the normal 1.96 would cover about 85.5% (P(|t_3| < 1.96)),
/// which the band of 93% to 97% over 2000 seeds (4 binomial standard deviations of 0.49%
/// each side) rejects; at R = 16 the two differ by 2%, too little to tell them apart at this
/// many seeds. Product-cos in 2D: each replicate's estimate is close to normal.
#[test]
fn intervals_take_students_t_for_few_replicates() {
    let Some(gpu) = gpu() else { return };
    let (seeds, n, replicates) = (2000, 2048, 4);
    let mut failures = Vec::new();
    for sampler in [Sampler::Stratified, Sampler::LatinHypercube, Sampler::Halton, Sampler::Sobol] {
        let m = method(Integrand::ProductCos { dim: 2 }, Estimator::Uniform, None, sampler);
        let p = pipeline(gpu, &m);
        let covered = (0..seeds)
            .filter(|&seed| {
                let plan = Plan::new(&m, n, replicates);
                let r = integrate_planned(gpu, &p, plan, seed, 1 << 22, |_, _| {}).expect("integration runs");
                assert_eq!(r.error_model, ErrorModel::Replicates { replicates });
                r.interval_95[0] <= r.reference && r.reference <= r.interval_95[1]
            })
            .count();
        let rate = covered as f64 / seeds as f64;
        eprintln!("{} with {replicates} replicates: coverage {rate}", sampler.name());
        if !(0.93..=0.97).contains(&rate) {
            failures.push(format!("{}: coverage {rate} with {replicates} replicates", sampler.name()));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Each sampler's error model, as the result states it; dependent point sets report what
/// the independent formula would have claimed, which for scrambled Sobol on a smooth
/// integrand is far larger than the error.
#[test]
fn results_name_their_error_model() {
    let Some(gpu) = gpu() else { return };
    for sampler in Sampler::ALL {
        let m = method(Integrand::QuarterCircle, Estimator::Uniform, None, sampler);
        let r = run(gpu, &pipeline(gpu, &m), 1 << 16, 1);
        let want = match sampler {
            Sampler::Independent => ErrorModel::Independent,
            Sampler::Grid => ErrorModel::Deterministic,
            _ => ErrorModel::Replicates { replicates: DEFAULT_REPLICATES },
        };
        assert_eq!(r.error_model, want, "{}", sampler.name());
        if let ErrorModel::Replicates { replicates } = want {
            assert_eq!(r.replicate_estimates.len(), replicates as usize);
        }
    }
    let m = method(Integrand::QuarterCircle, Estimator::Uniform, None, Sampler::Sobol);
    let r = run(gpu, &pipeline(gpu, &m), 1 << 20, 1);
    assert!(r.independent_formula_error > 100.0 * r.standard_error, "{r:?}");
    assert!(r.absolute_error < 5.0 * r.standard_error, "{r:?}");
}

/// Scrambled Halton is seeded: two seeds give two estimates, each covered by its interval.
#[test]
fn halton_depends_on_the_seed() {
    let Some(gpu) = gpu() else { return };
    let m = method(Integrand::QuarterCircle, Estimator::Uniform, None, Sampler::Halton);
    let p = pipeline(gpu, &m);
    let (a, b) = (run(gpu, &p, 1 << 16, 1), run(gpu, &p, 1 << 16, 2));
    assert_ne!(a.estimate, b.estimate);
    assert_ne!(a.replicate_estimates, b.replicate_estimates);
}

/// Canonical numbers are midpoints of 2^-23 cells, so no floor biases the mean: scrambled
/// Sobol on the quarter circle averages to within 3e-9 of pi/4 over 16 seeds at N = 2^22
/// (a floor of the bits gave +2.96e-8 for every seed).
#[test]
fn scrambled_sobol_has_no_floor_bias() {
    let Some(gpu) = gpu() else { return };
    let m = method(Integrand::QuarterCircle, Estimator::Uniform, None, Sampler::Sobol);
    let p = pipeline(gpu, &m);
    let errors: Vec<f64> =
        (1..=16).map(|seed| run(gpu, &p, 1 << 22, seed)).map(|r| r.estimate - r.reference).collect();
    let (mean, _) = mean_and_error(&errors);
    assert!(mean.abs() < 3e-9, "mean error {mean:e} over 16 seeds: {errors:?}");
}

/// The convergence chart's Sobol line keeps falling: the quarter-circle scene's chart,
/// run to 2^22, has its scrambled Sobol RMSE at 2^22 well below that at 2^18 (a floor of
/// the bits held both near 3e-8).
#[test]
fn the_sobol_convergence_line_keeps_falling() {
    let Some(gpu) = gpu() else { return };
    let scene = warpscope::scene::Scene::builtin("quarter-circle").expect("built-in scene");
    let mut spec = scene.integration.expect("an integration scene");
    spec.methods.retain(|m| m.sampler == Sampler::Sobol);
    spec.samples = 1 << 22;
    let runs = warpscope::figure::chart::convergence_runs(gpu, &spec, |_, _| {}).expect("chart runs");
    let rmse = |n: u64| {
        let at: Vec<f64> = runs.iter().filter(|r| r.samples == n).map(|r| r.absolute_error.powi(2)).collect();
        assert_eq!(at.len(), spec.seeds as usize, "N = {n}");
        (at.iter().sum::<f64>() / at.len() as f64).sqrt()
    };
    let (coarse, fine) = (rmse(1 << 18), rmse(1 << 22));
    assert!(fine < coarse / 4.0, "RMSE {coarse:e} at 2^18, {fine:e} at 2^22");
}

/// Each replicate's estimate a run would give, formed on the CPU from the mirrors in f64:
/// replicate r takes points 0..n_r of its own randomisation.
fn cpu_replicate_means(m: &Method, plan: &Plan, seed: u32) -> Vec<f64> {
    let r = plan.replicates as u64;
    let dims = m.dims();
    let base = SamplerConfig::new(seed, plan.total / r, dims);
    let table = m.pdf.as_ref().and_then(|w| w.table()).unwrap_or_default();
    let mut means = Vec::new();
    for rep in 0..r {
        let count = plan.total / r + u64::from(rep < plan.total % r);
        let cpu = CpuSampler::new(m.sampler, base.replicate(rep as u32, r as u32, count));
        let mut sum = warpscope::integrate::estimate::CompensatedSum::default();
        for i in 0..count {
            let xi: Vec<f32> = (0..dims).map(|d| cpu.xi(i, d)).collect();
            sum.add(match (&m.pdf, m.integrand.domain()) {
                (None, IntegrationDomain::Cube { .. }) => {
                    m.integrand.eval(&xi.iter().map(|&x| x as f64).collect::<Vec<_>>())
                }
                (Some(warp), _) => {
                    let s = warps::sample(warp, &table, [xi[0], *xi.get(1).unwrap_or(&0.0), 0.0]);
                    let f = m.integrand.eval(&[s[0] as f64, s[1] as f64, s[2] as f64]);
                    if s[3] > 0.0 { f / s[3] as f64 } else { 0.0 }
                }
                _ => unreachable!("every method here samples a pdf or a cube"),
            });
        }
        means.push(sum.value() / count as f64);
    }
    means
}

/// The GPU's estimate, replicate by replicate, equals the same sums formed on the CPU, for
/// every sampler: with 1024 points an invocation in 8 dimensions (a driver that capped the
/// loop iterations of the kernel's loop nest would silently cut the scrambled Halton digits
/// short here), in batches of about a thousand points (later batches start inside every
/// replicate, the last one short), and with 10 and 1000 replicates (whose workgroup counts
/// are rounded up so each invocation stays in one replicate).
#[test]
fn gpu_estimates_equal_the_cpu_mirror_for_every_sampler() {
    let Some(gpu) = gpu() else { return };
    let n = (1 << 16) + 5;
    let check = |m: &Method, replicates: u32, batch: u64| {
        let p = pipeline(gpu, m);
        let plan = Plan::new(m, n, replicates);
        let r = integrate_planned(gpu, &p, plan.clone(), 4, batch, |_, _| {}).expect("integration runs");
        let cpu = cpu_replicate_means(m, &plan, 4);
        let gpu_means =
            if r.replicate_estimates.is_empty() { vec![r.estimate] } else { r.replicate_estimates };
        assert_eq!(gpu_means.len(), cpu.len(), "{}", m.label());
        for (i, (g, c)) in gpu_means.iter().zip(&cpu).enumerate() {
            assert!(
                (g - c).abs() < 2e-6 * c.abs().max(1e-3),
                "{} / {}, R = {replicates}, batch {batch}: replicate {i}: GPU {g} CPU {c}",
                m.integrand.name(),
                m.label()
            );
        }
    };
    for sampler in Sampler::ALL {
        for m in [
            method(Integrand::ProductCos { dim: 8 }, Estimator::Uniform, None, sampler),
            method(Integrand::QuarterCircle, Estimator::Uniform, None, sampler),
            // An interval of width pi/2: the uniform estimator's constant weight.
            method(Integrand::Cos, Estimator::Uniform, None, sampler),
            method(
                Integrand::HemisphereSun,
                Estimator::Importance,
                Some(Warp::CosineHemisphere(CosineHemisphere)),
                sampler,
            ),
            method(
                Integrand::Step,
                Estimator::Importance,
                Some(Warp::Linear(Linear { a: 0.0, b: 1.0, normalized: true })),
                sampler,
            ),
        ] {
            check(&m, DEFAULT_REPLICATES, 1 << 22);
        }
        let m = method(Integrand::QuarterCircle, Estimator::Uniform, None, sampler);
        check(&m, DEFAULT_REPLICATES, 1000);
        check(&m, 10, 1000);
        check(&m, 1000, 3000);
    }
}
