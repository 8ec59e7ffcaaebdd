//! `warpscope bench`: warp throughput on the GPU in samples/s, against a CPU baseline
//! written as a Rust user would (rand + rand_distr + rayon), measured in the same run.

mod accuracy;
mod baseline;
mod integration;
mod sampler_costs;
mod timing;

pub use accuracy::{
    ACCURACY_SEEDS, ACCURACY_TARGETS, AccuracyPoint, AccuracyRow, TimeToTarget, time_to_accuracy,
    times_to_targets,
};
pub use integration::{BareLoopRow, IntegrationBenchRow, bare_loop_row, run_integration};
pub use sampler_costs::{SAMPLER_TABLE_N, SAMPLER_WARPS, SamplerRow, run_samplers};
pub use timing::{Paired, TURNS};

use crate::gpu::Gpu;
use crate::gpu::sampling::SampleKernel;
use crate::gpu::sampling::{Batch, SampleBuffer, SampleLayout, SamplePipeline, max_batch};
use crate::sampling::Sampler;
use crate::warp::Warp;
use baseline::cpu_fill_turns;
use std::time::Duration;
use timing::{best_run, in_turns};

#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    #[error(transparent)]
    Gpu(#[from] crate::gpu::GpuError),
    #[error("a benchmarked method: {0}")]
    Method(#[from] crate::integrate::method::MethodError),
}

/// One row of the benchmark.
#[derive(Clone, Debug, serde::Serialize)]
pub struct BenchRow {
    pub warp: String,
    pub sampler: String,
    pub gpu_samples_per_s: f64,
    pub cpu_samples_per_s: f64,
    /// GPU throughput over the CPU baseline's: the median of [`TURNS`] turns' ratios (each
    /// rate is its side's best turn).
    pub ratio: f64,
    /// What each side stores per sample (the views' layout).
    pub bytes_per_sample: u64,
}

/// Warps benchmarked, one per family.
pub fn bench_warps() -> Vec<(&'static str, Warp)> {
    let w = |d: &str, p: &[&str]| {
        let pairs: Vec<String> = p.iter().map(|s| s.to_string()).collect();
        Warp::from_cli(d, &pairs).expect("benchmark warps are valid")
    };
    vec![
        ("uniform", w("uniform", &[])),
        ("exponential", w("exponential", &["lambda=2"])),
        ("linear [2,4]", w("linear", &["a=2", "b=4"])),
        ("cosine", w("cosine", &[])),
        ("discrete die", w("discrete", &["weights=1,1,1,1,1,5", "first=1"])),
        ("tabulated gaussian", w("tabulated", &[])),
        ("disk-concentric", w("disk-concentric", &[])),
        ("sphere", w("sphere", &[])),
        ("cosine-hemisphere", w("cosine-hemisphere", &[])),
    ]
}

/// GPU samples/s of a warp, one batch per submission, waited on, nothing read back: a
/// closure timing one turn of `turn` (the pipeline compiled and warmed up first).
fn gpu_warp_turns(
    gpu: &Gpu,
    warp: &Warp,
    sampler: Sampler,
    batch: u32,
    turn: Duration,
) -> Result<impl FnMut() -> Result<f64, BenchError>, BenchError> {
    let pipeline = SamplePipeline::new(gpu, SampleKernel::for_views(warp, sampler))?;
    let out = SampleBuffer::with_layout(gpu, batch, pipeline.layout);
    let mut first = 0u64;
    let mut run = move || {
        pipeline.run(gpu, &out, Batch { first, count: batch, total: u32::MAX as u64, seed: 1 });
        let _ = gpu.device.poll(wgpu::PollType::wait_indefinitely());
        first += batch as u64;
    };
    run();
    Ok(move || Ok(batch as f64 / best_run(turn, 1, &mut run)))
}

/// Benchmarks every warp with `sampler`; `progress` hears each row.
pub fn run(
    gpu: &Gpu,
    sampler: Sampler,
    budget: Duration,
    mut progress: impl FnMut(&BenchRow),
) -> Result<Vec<BenchRow>, BenchError> {
    let batch = max_batch(gpu).min(1 << 24);
    let turn = budget / TURNS;
    let mut rows = Vec::new();
    for (name, warp) in bench_warps() {
        let gpu_turn = gpu_warp_turns(gpu, &warp, sampler, batch, turn)?;
        let paired = match SampleLayout::for_views(&warp) {
            SampleLayout::Full => in_turns(gpu_turn, cpu_fill_turns::<4>(&warp, batch as usize, turn))?,
            SampleLayout::Plane => in_turns(gpu_turn, cpu_fill_turns::<2>(&warp, batch as usize, turn))?,
        };
        let row = BenchRow {
            warp: name.into(),
            sampler: sampler.name().into(),
            gpu_samples_per_s: paired.gpu,
            cpu_samples_per_s: paired.cpu,
            ratio: paired.ratio,
            bytes_per_sample: SampleLayout::for_views(&warp).bytes(),
        };
        progress(&row);
        rows.push(row);
    }
    Ok(rows)
}
