//! Monte Carlo integration: integrands with exact values, estimators, the progressive
//! estimate with honest error bars, and the diagnostics of methods that fail.

pub mod estimate;
pub mod integrand;
pub mod method;

use crate::gpu::Gpu;
use crate::gpu::integration::{IntegrationPipeline, Integrator};
use estimate::Diagnostics;
use integrand::Integrand;
use method::Method;
use serde::Serialize;
use std::sync::Arc;

/// The outcome of one integration, as `warpscope integrate --json` prints it.
#[derive(Clone, Debug, Serialize)]
pub struct IntegrationResult {
    pub integrand: String,
    pub method: String,
    pub estimate: f64,
    pub standard_error: f64,
    pub interval_95: [f64; 2],
    pub reference: f64,
    pub absolute_error: f64,
    pub relative_error: f64,
    pub samples: u64,
    pub seconds: f64,
    pub samples_per_second: f64,
    pub seed: u32,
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
) -> anyhow::Result<IntegrationResult> {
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
) -> anyhow::Result<IntegrationResult> {
    let start = std::time::Instant::now();
    let mut it = Integrator::with_pipeline(gpu, pipeline.clone(), n, seed)?;
    it.run_to_end(gpu, batch, progress)?;
    let seconds = start.elapsed().as_secs_f64();
    Ok(result(&it, seconds))
}

/// Summarises an integrator's state.
pub fn result(it: &Integrator, seconds: f64) -> IntegrationResult {
    let method = &it.pipeline.method;
    let seed = it.seed;
    let acc = &it.acc;
    let estimate = acc.estimate();
    let quadrature = method.estimator.is_quadrature();
    let se = if quadrature { 0.0 } else { acc.standard_error() };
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
        standard_error: se,
        interval_95: [estimate - 1.96 * se, estimate + 1.96 * se],
        reference,
        absolute_error: (estimate - reference).abs(),
        relative_error: (estimate - reference).abs() / reference.abs(),
        samples: acc.samples,
        seconds,
        samples_per_second: acc.samples as f64 / seconds.max(1e-12),
        seed,
        diagnostics,
    }
}

/// Integrand names with their formulas and exact values, for `warpscope list`.
pub fn integrand_table() -> Vec<(String, String, f64)> {
    Integrand::NAMED.iter().map(|i| (i.name().to_string(), i.formula(), i.reference())).collect()
}
