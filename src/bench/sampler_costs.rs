//! Samplers against each other: the cost of each canonical point set through a few warps.

use super::timing::{best_time, median};
use super::{BenchError, bench_warps};
use crate::gpu::Gpu;
use crate::gpu::sampling::SampleKernel;
use crate::gpu::sampling::{Batch, SampleBuffer, SamplePipeline, max_batch};
use crate::sampling::Sampler;
use std::time::Duration;

/// One sampler's throughput on one workload, against the independent sampler's on the
/// same workload in the same run.
#[derive(Clone, Debug, serde::Serialize)]
pub struct SamplerRow {
    pub workload: String,
    pub sampler: String,
    pub samples_per_s: f64,
    /// Throughput over the independent sampler's.
    pub ratio_to_independent: f64,
}

/// Warps of the sampler table, of one, two and three canonical dimensions; the quarter
/// circle's integration follows them.
pub const SAMPLER_WARPS: [&str; 3] = ["uniform", "disk-concentric", "sphere"];
/// Points of a run in the sampler table's warps: not a power of two, as a user's N mostly
/// is not (Latin hypercube and stratified permutations walk cycles there).
pub const SAMPLER_TABLE_N: u64 = 100_000_000;
/// Turns of the sampler table: each sampler is timed once per turn, right after the
/// others. A sampler's ratio to the independent one is the median of its turns' ratios,
/// and its rate its best turn's, so a slow spell of the machine (which lasts seconds here)
/// falls on the samplers of one turn alike and on few turns.
const SAMPLER_TURNS: u32 = 7;

/// The samplers' rows of a workload from each turn's rates (independent first).
fn sampler_rows(workload: &str, turns: &[Vec<f64>]) -> Vec<SamplerRow> {
    Sampler::ALL
        .iter()
        .enumerate()
        .map(|(k, s)| SamplerRow {
            workload: workload.into(),
            sampler: s.name().into(),
            samples_per_s: turns.iter().map(|t| t[k]).fold(0.0, f64::max),
            ratio_to_independent: median(turns.iter().map(|t| t[k] / t[0]).collect()),
        })
        .collect()
}

/// Every sampler on each workload of the sampler table, timed in turns; `progress`
/// hears each workload's rows (independent first).
pub fn run_samplers(
    gpu: &Gpu,
    budget: Duration,
    mut progress: impl FnMut(&[SamplerRow]),
) -> Result<Vec<SamplerRow>, BenchError> {
    use crate::integrate::integrands::Integrand;
    use crate::integrate::kernel::IntegrationPipeline;
    use crate::integrate::method::{Estimator, Method};
    let turn = budget / SAMPLER_TURNS;
    // Batches of 2^24 points, or of 2^20 where a turn is too short for one of those (a
    // budget that checks the table's shape, not its rates).
    let smallest: u32 = if turn < Duration::from_millis(20) { 1 << 20 } else { 1 << 24 };
    let batch = max_batch(gpu).min(smallest);
    let mut rows = Vec::new();
    let mut finish = |workload: &str, turns: Vec<Vec<f64>>| {
        let workload_rows = sampler_rows(workload, &turns);
        progress(&workload_rows);
        rows.extend(workload_rows);
    };
    for (name, warp) in bench_warps().into_iter().filter(|(n, _)| SAMPLER_WARPS.contains(n)) {
        let pipelines = Sampler::ALL
            .iter()
            .map(|&s| SamplePipeline::new(gpu, SampleKernel::for_views(&warp, s)))
            .collect::<Result<Vec<_>, _>>()?;
        let out = SampleBuffer::with_layout(gpu, batch, pipelines[0].layout);
        // Batches of one run of SAMPLER_TABLE_N points, from its start again at its end.
        let total = SAMPLER_TABLE_N.max(2 * batch as u64);
        let turns = (0..SAMPLER_TURNS)
            .map(|_| {
                pipelines
                    .iter()
                    .map(|pipeline| {
                        let mut first = 0u64;
                        let seconds = best_time(turn, || {
                            pipeline.run(gpu, &out, Batch { first, count: batch, total, seed: 1 });
                            let _ = gpu.device.poll(wgpu::PollType::wait_indefinitely());
                            first = if first + 2 * batch as u64 <= total { first + batch as u64 } else { 0 };
                        });
                        batch as f64 / seconds
                    })
                    .collect()
            })
            .collect();
        finish(name, turns);
    }
    let pipelines = Sampler::ALL
        .iter()
        .map(|&s| {
            let method = Method::new(Integrand::QuarterCircle, Estimator::Uniform, None, s, 1.0)?;
            Ok(std::sync::Arc::new(IntegrationPipeline::new(gpu, &method)?))
        })
        .collect::<Result<Vec<_>, BenchError>>()?;
    let probe = crate::integrate::integrate_with(gpu, &pipelines[0], smallest as u64, 0, 1 << 24, |_, _| {})?;
    let n = ((probe.samples_per_second * turn.as_secs_f64()) as u64).clamp(smallest as u64, 1 << 31);
    let turns = (0..SAMPLER_TURNS)
        .map(|seed| {
            pipelines
                .iter()
                .map(|pipeline| {
                    let r = crate::integrate::integrate_with(gpu, pipeline, n, seed, 1 << 28, |_, _| {})?;
                    Ok(r.samples_per_second)
                })
                .collect::<Result<Vec<f64>, BenchError>>()
        })
        .collect::<Result<Vec<_>, _>>()?;
    finish("quarter-circle integration", turns);
    Ok(rows)
}
