//! Integration throughput: the kernel against a CPU integration and against a bare loop.

use super::timing::{best_run, in_turns};
use super::{BenchError, TURNS};
use crate::gpu::Gpu;
use crate::sampling::Sampler;
use crate::warp::CosineHemisphere;
use crate::warp::Warp;
use rand::{Rng, SeedableRng};
use rand_distr::Distribution;
use rayon::prelude::*;
use std::time::Duration;

/// One row of the integration benchmark.
#[derive(Clone, Debug, serde::Serialize)]
pub struct IntegrationBenchRow {
    pub method: String,
    /// Points of each GPU turn.
    pub samples: u64,
    pub gpu_samples_per_s: f64,
    pub cpu_samples_per_s: f64,
    /// The median of the turns' ratios, as [`BenchRow::ratio`].
    pub ratio: f64,
}

/// The CPU baseline of an integration: rayon over chunks, each with its own SmallRng,
/// summing f/p in f64, as a Rust user would write it.
pub(super) fn cpu_integrate(method: &crate::integrate::method::Method, n: u64, seed: u64) -> f64 {
    use crate::integrate::integrands::IntegrationDomain;
    const CHUNK: u64 = 1 << 16;
    let integrand = &method.integrand;
    let chunks = n.div_ceil(CHUNK);
    let sum: f64 = (0..chunks)
        .into_par_iter()
        .map(|c| {
            let mut rng = rand::rngs::SmallRng::seed_from_u64(c ^ (seed << 40));
            let count = CHUNK.min(n - c * CHUNK);
            let mut sum = 0.0f64;
            match (integrand.domain(), &method.pdf) {
                (IntegrationDomain::Interval { a, b }, _) => {
                    for _ in 0..count {
                        let x = a + (b - a) * rng.random::<f64>();
                        sum += (b - a) * integrand.eval(&[x]);
                    }
                }
                (IntegrationDomain::Hemisphere, _) => {
                    // Malley's method, pdf cos(theta)/pi.
                    for _ in 0..count {
                        let [x, y]: [f64; 2] = rand_distr::UnitDisc.sample(&mut rng);
                        let z = (1.0 - x * x - y * y).max(0.0).sqrt();
                        if z > 0.0 {
                            sum += integrand.eval(&[x, y, z]) * std::f64::consts::PI / z;
                        }
                    }
                }
                (IntegrationDomain::Cube { dim }, _) => {
                    let mut p = [0.0; 8];
                    for _ in 0..count {
                        for v in p.iter_mut().take(dim as usize) {
                            *v = rng.random::<f64>();
                        }
                        sum += integrand.eval(&p);
                    }
                }
            }
            sum
        })
        .sum();
    sum / n as f64
}

/// Integration kernels: GPU samples/s (compiled pipeline, readback and merge included)
/// against the rand + rayon baseline, timed in [`TURNS`] turns.
pub fn run_integration(
    gpu: &Gpu,
    budget: Duration,
    mut progress: impl FnMut(&IntegrationBenchRow),
) -> Result<Vec<IntegrationBenchRow>, BenchError> {
    use crate::integrate::integrands::Integrand;
    use crate::integrate::method::{Estimator, Method};
    let methods = [
        Method::new(Integrand::QuarterCircle, Estimator::Uniform, None, Sampler::Independent, 1.0),
        Method::new(Integrand::QuarterCircle, Estimator::Uniform, None, Sampler::Sobol, 1.0),
        Method::new(
            Integrand::HemisphereSun,
            Estimator::Importance,
            Some(Warp::CosineHemisphere(CosineHemisphere)),
            Sampler::Independent,
            1.0,
        ),
        Method::new(Integrand::ProductCos { dim: 4 }, Estimator::Uniform, None, Sampler::Independent, 1.0),
    ];
    let turn = budget / TURNS;
    let mut rows = Vec::new();
    for method in methods {
        let method = method?;
        let pipeline = std::sync::Arc::new(crate::integrate::kernel::IntegrationPipeline::new(gpu, &method)?);
        // Size a turn's run to about the turn from a first measurement (which compiles).
        let probe = crate::integrate::integrate_with(gpu, &pipeline, 1 << 24, 0, 1 << 24, |_, _| {})?;
        let n = ((probe.samples_per_second * turn.as_secs_f64()) as u64).clamp(1 << 24, 1 << 34);
        let mut seed = 0;
        let gpu_turn = || {
            seed += 1;
            let r = crate::integrate::integrate_with(gpu, &pipeline, n, seed, 1 << 28, |_, _| {})?;
            Ok(r.samples_per_second)
        };
        let cpu_n = 1u64 << 24;
        std::hint::black_box(cpu_integrate(&method, cpu_n, 0));
        let cpu_turn = || {
            cpu_n as f64
                / best_run(turn, 1, || {
                    std::hint::black_box(cpu_integrate(&method, cpu_n, 0));
                })
        };
        let paired = in_turns(gpu_turn, cpu_turn)?;
        let row = IntegrationBenchRow {
            method: format!("{} / {}", method.integrand.name(), method.label()),
            samples: n,
            gpu_samples_per_s: paired.gpu,
            cpu_samples_per_s: paired.cpu,
            ratio: paired.ratio,
        };
        progress(&row);
        rows.push(row);
    }
    Ok(rows)
}

/// The quarter circle's integration kernel against the bare loop of its shape
/// (src/integrate/bare.rs), timed alternately in one run: what the sampler, the
/// diagnostics and the compensated sums cost on top of a loop of one hash and a plain sum.
#[derive(Clone, Debug, serde::Serialize)]
pub struct BareLoopRow {
    /// Points of each kernel run (the loop's runs take four times as many).
    pub samples: u64,
    pub kernel_samples_per_s: f64,
    pub bare_samples_per_s: f64,
    /// The kernel's rate over the bare loop's.
    pub ratio: f64,
    /// The bare loop's mean of sqrt(1 - x^2) (pi/4 within its error: it did the work).
    pub bare_estimate: f64,
}

/// [`BareLoopRow`] from `turns` alternated runs, each side's best: n points of the
/// kernel, four times as many of the loop (about as long a run), so that a spell of a busy
/// machine is as likely to fall on either.
pub fn bare_loop_row(gpu: &Gpu, n: u32, turns: u32) -> Result<BareLoopRow, BenchError> {
    use crate::integrate::bare::BareLoop;
    use crate::integrate::integrands::Integrand;
    use crate::integrate::method::{Estimator, Method};
    let method = Method::new(Integrand::QuarterCircle, Estimator::Uniform, None, Sampler::Independent, 1.0)?;
    let pipeline = std::sync::Arc::new(crate::integrate::kernel::IntegrationPipeline::new(gpu, &method)?);
    let bare = BareLoop::new(gpu)?;
    let bare_n = (4 * n as u64).min(BareLoop::max_points(gpu)).min(u32::MAX as u64) as u32;
    let (mut kernel_rate, mut bare_rate, mut bare_estimate) = (0.0f64, 0.0f64, f64::NAN);
    for seed in 0..turns {
        let r = crate::integrate::integrate_with(gpu, &pipeline, n as u64, seed, n as u64, |_, _| {})?;
        kernel_rate = kernel_rate.max(r.samples_per_second);
        let b = bare.run(gpu, bare_n)?;
        bare_rate = bare_rate.max(b.samples_per_second);
        // The loop has no seed: every turn sums the same points.
        bare_estimate = b.estimate;
    }
    Ok(BareLoopRow {
        samples: n as u64,
        kernel_samples_per_s: kernel_rate,
        bare_samples_per_s: bare_rate,
        ratio: kernel_rate / bare_rate,
        bare_estimate,
    })
}
