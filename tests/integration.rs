//! Monte Carlo integration on the GPU: estimates within 4 sigma of the exact values,
//! honest 95% intervals, zero variance when p is proportional to f, diagnostics for the
//! methods that fail, quadrature error orders, lossless accumulation, GPU against CPU.

mod common;

use common::gpu;
use warpscope::gpu::Gpu;
use warpscope::gpu::integration::IntegrationPipeline;
use warpscope::integrate::integrand::{Integrand, IntegrationDomain};
use warpscope::integrate::method::{Estimator, Method};
use warpscope::integrate::{IntegrationResult, integrate, integrate_with};
use warpscope::sampling::Sampler;
use warpscope::warp::Warp;

fn run(gpu: &Gpu, method: &Method, n: u64, seed: u32) -> IntegrationResult {
    integrate(gpu, method, n, seed, 1 << 22, |_, _| {}).expect("integration runs")
}

fn method(integrand: &Integrand, estimator: Estimator, pdf: Option<Warp>, sampler: Sampler) -> Method {
    Method::new(integrand.clone(), estimator, pdf, sampler, 1.0).expect("valid method")
}

/// Every finite-variance integrand with uniform sampling, and the importance pairs.
fn finite_variance_methods() -> Vec<Method> {
    let mut methods = Vec::new();
    for integrand in Integrand::NAMED.into_iter().filter(|i| i.finite_variance()) {
        for sampler in [Sampler::Independent, Sampler::Stratified, Sampler::Sobol] {
            methods.push(method(&integrand, Estimator::Uniform, None, sampler));
        }
        // Pairs whose weights f/p stay within a few times their mean.
        let pdf = match &integrand {
            Integrand::Linear | Integrand::Cubic => Some(Warp::Linear { a: 0.0, b: 1.0, normalized: true }),
            Integrand::Cos => Some(Warp::Cosine),
            i if i.domain() == IntegrationDomain::Hemisphere => Some(Warp::CosineHemisphere),
            _ => None,
        };
        if let Some(pdf) = pdf {
            methods.push(method(&integrand, Estimator::Importance, Some(pdf), Sampler::Independent));
        }
    }
    methods
}

#[test]
fn estimates_lie_within_four_sigma_of_the_reference() {
    let Some(gpu) = gpu() else { return };
    let mut failures = Vec::new();
    for m in finite_variance_methods() {
        let r = run(&gpu, &m, 1 << 20, 11);
        let sigma = r.standard_error.max(1e-7 * r.reference.abs());
        if r.absolute_error > 4.0 * sigma || !r.diagnostics.warnings.is_empty() {
            failures.push(format!(
                "{} / {}: {} vs {} ({:.1} sigma) {:?}",
                r.integrand,
                r.method,
                r.estimate,
                r.reference,
                r.absolute_error / sigma,
                r.diagnostics.warnings
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Over 1000 seeds the 95% interval covers the exact value 93% to 97% of the time
/// (a binomial standard deviation is 0.7%).
#[test]
fn the_95_percent_interval_covers_the_reference_95_percent_of_the_time() {
    let Some(gpu) = gpu() else { return };
    for m in [
        method(&Integrand::QuarterCircle, Estimator::Uniform, None, Sampler::Independent),
        method(
            &Integrand::HemisphereSun,
            Estimator::Importance,
            Some(Warp::CosineHemisphere),
            Sampler::Independent,
        ),
    ] {
        let seeds = 1000;
        let pipeline = std::sync::Arc::new(IntegrationPipeline::new(&gpu, &m).unwrap());
        let covered = (0..seeds)
            .filter(|&seed| {
                let r = integrate_with(&gpu, &pipeline, 4096, seed, 4096, |_, _| {}).unwrap();
                r.interval_95[0] <= r.reference && r.reference <= r.interval_95[1]
            })
            .count();
        let rate = covered as f64 / seeds as f64;
        assert!((0.93..=0.97).contains(&rate), "{}: coverage {rate}", m.label());
    }
}

#[test]
fn importance_sampling_with_p_proportional_to_f_has_zero_variance() {
    let Some(gpu) = gpu() else { return };
    for (integrand, pdf) in [
        (Integrand::Cos, Warp::Cosine),
        (Integrand::Linear, Warp::Linear { a: 0.0, b: 1.0, normalized: true }),
        (Integrand::ConstantSky, Warp::CosineHemisphere),
    ] {
        let m = method(&integrand, Estimator::Importance, Some(pdf), Sampler::Independent);
        let r = run(&gpu, &m, 1 << 20, 5);
        // f/p is constant up to f32 rounding (and measure-zero points where f = p = 0).
        assert!(r.relative_error < 1e-6, "{}: {} vs {}", r.method, r.estimate, r.reference);
        assert!(r.standard_error < 1e-6 * r.reference, "{}: se {}", r.method, r.standard_error);
        let uniform =
            run(&gpu, &method(&integrand, Estimator::Uniform, None, Sampler::Independent), 1 << 20, 5);
        assert!(uniform.standard_error > 1e3 * r.standard_error.max(1e-12));
    }
}

#[test]
fn a_pdf_that_is_zero_where_f_is_not_is_flagged_as_biased() {
    let Some(gpu) = gpu() else { return };
    let m = method(
        &Integrand::Cos,
        Estimator::Importance,
        Some(Warp::Uniform { a: 0.0, b: 1.0 }),
        Sampler::Independent,
    );
    let r = run(&gpu, &m, 1 << 18, 1);
    assert!(r.absolute_error > 10.0 * r.standard_error, "the estimate is biased");
    assert!(r.diagnostics.warnings.iter().any(|w| w.contains("biased")), "{:?}", r.diagnostics.warnings);
    let inv = r.diagnostics.mean_inverse_pdf.unwrap();
    assert!(inv < 0.7 * r.diagnostics.domain_volume, "E[1/p] {inv} shows the uncovered part of D");
}

#[test]
fn infinite_variance_is_flagged() {
    let Some(gpu) = gpu() else { return };
    let m = method(&Integrand::InverseSqrt, Estimator::Uniform, None, Sampler::Independent);
    let r = run(&gpu, &m, 1 << 22, 2);
    assert!(r.diagnostics.warnings.iter().any(|w| w.contains("heavy tail")), "{:?}", r.diagnostics.warnings);
    // A finite-variance integrand of the same size is not flagged.
    let ok = run(
        &gpu,
        &method(&Integrand::Polynomial, Estimator::Uniform, None, Sampler::Independent),
        1 << 22,
        2,
    );
    assert!(ok.diagnostics.warnings.is_empty(), "{:?}", ok.diagnostics.warnings);
}

#[test]
fn an_unnormalised_pdf_is_flagged() {
    let Some(gpu) = gpu() else { return };
    let pdf = Some(Warp::Cosine);
    let m = Method::new(Integrand::Cos, Estimator::Importance, pdf, Sampler::Independent, 2.0).unwrap();
    let r = run(&gpu, &m, 1 << 18, 3);
    assert!((r.estimate - 0.5).abs() < 1e-5, "dividing by 2p halves the estimate: {}", r.estimate);
    assert!(
        r.diagnostics.warnings.iter().any(|w| w.contains("unnormalised")),
        "{:?}",
        r.diagnostics.warnings
    );
    let inv = r.diagnostics.mean_inverse_pdf.unwrap();
    assert!((inv / r.diagnostics.domain_volume - 0.5).abs() < 0.05, "E[1/p] = {inv}");
}

/// Midpoint and trapezoid errors fall like h^2 (x4 per halving), left Riemann like h.
#[test]
fn quadrature_error_orders() {
    let Some(gpu) = gpu() else { return };
    for (estimator, order) in
        [(Estimator::Midpoint, 2.0), (Estimator::Trapezoid, 2.0), (Estimator::Left, 1.0)]
    {
        let m = method(&Integrand::Cubic, estimator, None, Sampler::Independent);
        let coarse = run(&gpu, &m, 64, 0).absolute_error;
        let fine = run(&gpu, &m, 128, 0).absolute_error;
        let observed = (coarse / fine).log2();
        assert!((observed - order).abs() < 0.1, "{}: order {observed}", estimator.name());
    }
    // In 2D, N^2 points: the midpoint rule on the separable product still converges as h^2.
    let m = method(&Integrand::ProductCos { dim: 2 }, Estimator::Midpoint, None, Sampler::Independent);
    let coarse = run(&gpu, &m, 32 * 32, 0);
    let fine = run(&gpu, &m, 64 * 64, 0);
    assert_eq!((coarse.samples, fine.samples), (1024, 4096));
    assert!(((coarse.absolute_error / fine.absolute_error).log2() - 2.0).abs() < 0.1);
}

#[test]
fn a_regular_grid_aliases_on_the_high_frequency_sine() {
    let Some(gpu) = gpu() else { return };
    // 64 midpoints land on the zeros of sin^2(128 pi x): the estimate is 0, not 1/2.
    let m = method(&Integrand::HighFrequency, Estimator::Midpoint, None, Sampler::Independent);
    let r = run(&gpu, &m, 64, 0);
    assert!(r.estimate.abs() < 1e-6, "{}", r.estimate);
    let mc =
        run(&gpu, &method(&Integrand::HighFrequency, Estimator::Uniform, None, Sampler::Independent), 64, 0);
    assert!(mc.absolute_error < 5.0 * mc.standard_error);
}

/// 2^36 samples of a constant: every sample counted once across the 64-bit index, the sum
/// exact, so the estimate is 1 to 1e-12.
#[test]
fn a_constant_summed_over_2_pow_36_samples_is_exact() {
    let Some(gpu) = gpu() else { return };
    let m = method(&Integrand::Constant, Estimator::Uniform, None, Sampler::Independent);
    let n = 1u64 << 36;
    let r = integrate(&gpu, &m, n, 9, 1 << 30, |_, _| {}).expect("runs");
    assert_eq!(r.samples, n);
    assert!((r.estimate - 1.0).abs() < 1e-12, "{}", r.estimate);
    assert_eq!(r.standard_error, 0.0);
}

/// The GPU estimate equals the same sum formed on the CPU from the mirrors, in f64.
#[test]
fn gpu_estimate_equals_the_cpu_mirror() {
    use warpscope::sampling::SamplerConfig;
    use warpscope::sampling::sampler::CpuSampler;
    let Some(gpu) = gpu() else { return };
    let n = 1u64 << 16;
    for m in [
        method(&Integrand::QuarterCircle, Estimator::Uniform, None, Sampler::Sobol),
        method(
            &Integrand::HemisphereSun,
            Estimator::Importance,
            Some(Warp::CosineHemisphere),
            Sampler::Independent,
        ),
        method(
            &Integrand::Step,
            Estimator::Importance,
            Some(Warp::Linear { a: 0.0, b: 1.0, normalized: true }),
            Sampler::Halton,
        ),
    ] {
        let r = run(&gpu, &m, n, 4);
        let warp = m.pdf.as_ref().unwrap();
        let cpu = CpuSampler::new(m.sampler, SamplerConfig::new(4, n, warp.canonical_dims()));
        let mut sum = 0.0;
        for i in 0..n {
            let s = warpscope::warp::mirror::sample(warp, &[], cpu.point(i, warp.canonical_dims()));
            let f = m.integrand.eval(&[s[0] as f64, s[1] as f64, s[2] as f64]);
            if s[3] > 0.0 {
                sum += f / s[3] as f64;
            }
        }
        let cpu_estimate = sum / n as f64;
        assert!(
            (r.estimate - cpu_estimate).abs() < 1e-5 * cpu_estimate.abs(),
            "{}: GPU {} CPU {cpu_estimate}",
            m.label(),
            r.estimate
        );
    }
}

#[test]
fn bad_methods_are_refused_with_reasons() {
    let err = |e, pdf, s: f64| Method::new(Integrand::Cos, e, pdf, Sampler::Independent, s).unwrap_err();
    assert!(err(Estimator::Importance, None, 1.0).contains("needs --pdf"));
    assert!(err(Estimator::Midpoint, Some(Warp::Cosine), 1.0).contains("drop --pdf"));
    assert!(err(Estimator::Importance, Some(Warp::Sphere), 1.0).contains("needs a 1D warp"));
    assert!(err(Estimator::Importance, Some(Warp::Cosine), 0.0).contains("> 0"));
    let hemi = Method::new(Integrand::ConstantSky, Estimator::Trapezoid, None, Sampler::Independent, 1.0);
    assert!(hemi.unwrap_err().contains("not the hemisphere"));
    assert!(Integrand::from_name("product-cos", Some(9)).unwrap_err().contains("1 to 8"));
    assert!(Integrand::from_name("gauss", None).unwrap_err().contains("valid integrands"));
}
