//! Monte Carlo integration: integrands with exact values, estimators, the progressive
//! estimate with honest error bars, and the diagnostics of methods that fail.

pub mod bare;
pub mod estimate;
pub mod integrands;
pub mod kernel;
pub mod method;
pub mod trace;

use crate::gpu::{Gpu, GpuError};
use crate::integrate::kernel::{DEFAULT_REPLICATES, IntegrationPipeline, Integrator, Plan};
use estimate::{Diagnostics, ErrorModel};
use integrands::Integrand;
use method::Method;
use serde::Serialize;
use std::sync::Arc;

/// The outcome of one integration, as `warpscope integrate --json` prints it.
#[derive(Clone, Debug, Serialize)]
pub struct IntegrationResult {
    pub integrand: String,
    pub method: String,
    pub estimate: f64,
    /// The standard error by `error_model` (0 for deterministic points).
    pub standard_error: f64,
    pub interval_95: [f64; 2],
    /// How the error is known: independent samples, replicates, or deterministic points.
    pub error_model: ErrorModel,
    /// Each replicate's estimate (empty unless the error model has replicates).
    pub replicate_estimates: Vec<f64>,
    /// What s / sqrt(N) would claim if the samples were independent: for a dependent point
    /// set it is not the error.
    pub independent_formula_error: f64,
    pub reference: f64,
    pub absolute_error: f64,
    pub relative_error: f64,
    pub samples: u64,
    pub seconds: f64,
    pub samples_per_second: f64,
    pub seed: u32,
    /// What was done with the N asked for, when it is not simply N samples.
    pub notes: Vec<String>,
    pub diagnostics: Diagnostics,
}

/// Default samples per batch: about 0.03 s of work on a software rasteriser.
pub const DEFAULT_BATCH: u64 = 1 << 24;

/// Integrates with `n` samples (quadrature: about n nodes) on the GPU.
pub fn integrate(
    gpu: &Gpu,
    method: &Method,
    n: u64,
    seed: u32,
    batch: u64,
    progress: impl FnMut(u64, u64),
) -> Result<IntegrationResult, GpuError> {
    let pipeline = Arc::new(IntegrationPipeline::new(gpu, method)?);
    integrate_with(gpu, &pipeline, n, seed, batch, progress)
}

/// As [`integrate`], with a compiled pipeline; the time counted starts after compilation.
pub fn integrate_with(
    gpu: &Gpu,
    pipeline: &Arc<IntegrationPipeline>,
    n: u64,
    seed: u32,
    batch: u64,
    progress: impl FnMut(u64, u64),
) -> Result<IntegrationResult, GpuError> {
    gpu.block_on(integrate_with_async(gpu, pipeline, n, seed, batch, progress))
}

/// [`integrate_with`] as a future (it never waits: the device is polled by its driver).
pub async fn integrate_with_async(
    gpu: &Gpu,
    pipeline: &Arc<IntegrationPipeline>,
    n: u64,
    seed: u32,
    batch: u64,
    progress: impl FnMut(u64, u64),
) -> Result<IntegrationResult, GpuError> {
    let plan = Plan::new(&pipeline.method, n, DEFAULT_REPLICATES);
    integrate_planned_async(gpu, pipeline, plan, seed, batch, progress).await
}

/// As [`integrate_with`], laid out by a plan (`Plan::new` chooses the replicates).
pub fn integrate_planned(
    gpu: &Gpu,
    pipeline: &Arc<IntegrationPipeline>,
    plan: Plan,
    seed: u32,
    batch: u64,
    progress: impl FnMut(u64, u64),
) -> Result<IntegrationResult, GpuError> {
    gpu.block_on(integrate_planned_async(gpu, pipeline, plan, seed, batch, progress))
}

/// [`integrate_planned`] as a future.
pub async fn integrate_planned_async(
    gpu: &Gpu,
    pipeline: &Arc<IntegrationPipeline>,
    plan: Plan,
    seed: u32,
    batch: u64,
    progress: impl FnMut(u64, u64),
) -> Result<IntegrationResult, GpuError> {
    let start = web_time::Instant::now();
    let mut it = Integrator::with_pipeline_async(gpu, pipeline.clone(), plan, seed).await?;
    it.run(gpu, batch, progress).await?;
    let seconds = start.elapsed().as_secs_f64();
    Ok(result(&it, seconds))
}

/// Summarises an integrator's state.
pub fn result(it: &Integrator, seconds: f64) -> IntegrationResult {
    let method = &it.pipeline.method;
    let seed = it.seed;
    let acc = &it.acc;
    let interval = acc.interval();
    let estimate = interval.estimate;
    let quadrature = method.estimator.is_quadrature();
    let reference = method.integrand.reference();
    let diagnostics = Diagnostics::new(
        acc,
        method.integrand.domain().volume(),
        !quadrature,
        it.pipeline.pdf_mass,
        method.uncovered(),
    );
    IntegrationResult {
        integrand: method.integrand.name().into(),
        method: method.label(),
        estimate,
        standard_error: interval.standard_error,
        interval_95: [estimate - interval.half_width, estimate + interval.half_width],
        error_model: acc.model,
        replicate_estimates: match acc.model {
            ErrorModel::Replicates { .. } => acc.replicate_means(),
            _ => Vec::new(),
        },
        independent_formula_error: if quadrature { 0.0 } else { acc.naive_standard_error() },
        reference,
        absolute_error: (estimate - reference).abs(),
        relative_error: (estimate - reference).abs() / reference.abs(),
        samples: acc.samples,
        seconds,
        samples_per_second: acc.samples as f64 / seconds.max(1e-12),
        seed,
        notes: it.plan.notes.clone(),
        diagnostics,
    }
}

/// Integrand names with their formulas and exact values, for `warpscope list`.
pub fn integrand_table() -> Vec<(String, String, f64)> {
    Integrand::NAMED.iter().map(|i| (i.name().to_string(), i.formula(), i.reference())).collect()
}
