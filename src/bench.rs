//! `warpscope bench`: warp throughput on the GPU in samples/s, against a CPU baseline
//! written as a Rust user would (rand + rand_distr + rayon), measured in the same run.

use crate::gpu::Gpu;
use crate::gpu::sampling::{Batch, SampleBuffer, SampleLayout, SamplePipeline, max_batch};
use crate::sampling::Sampler;
use crate::warp::Warp;
use rand::{Rng, SeedableRng};
use rand_distr::Distribution;
use rayon::prelude::*;
use std::time::{Duration, Instant};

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

/// Runs `f` once to warm up, then until `budget` has passed (at least twice), returning
/// the best seconds per run.
fn best_time(budget: Duration, mut f: impl FnMut()) -> f64 {
    f();
    best_run(budget, 2, f)
}

/// Turns of the tables that time the GPU against the CPU baseline: each side is timed once
/// a turn, right after the other. A row's ratio is the median of its turns' ratios and
/// each side's rate its best turn's, so a slow spell of the machine (seconds long on a
/// shared machine) falls on both sides of a turn alike and on few turns.
pub const TURNS: u32 = 5;

/// Runs `f` (already warmed up) until `turn` has passed, at least `min_runs` times: the
/// best seconds of a run.
fn best_run(turn: Duration, min_runs: u32, mut f: impl FnMut()) -> f64 {
    let start = Instant::now();
    let mut best = f64::INFINITY;
    let mut runs = 0;
    while runs < min_runs || start.elapsed() < turn {
        let t = Instant::now();
        f();
        best = best.min(t.elapsed().as_secs_f64());
        runs += 1;
    }
    best
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The rates of two sides timed in turns, `rates[turn] = [gpu, cpu]`: each side's best
/// rate and the median of the turns' ratios of the first to the second.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Paired {
    pub gpu: f64,
    pub cpu: f64,
    pub ratio: f64,
}

impl Paired {
    pub fn from_turns(rates: &[[f64; 2]]) -> Paired {
        Paired {
            gpu: rates.iter().map(|r| r[0]).fold(0.0, f64::max),
            cpu: rates.iter().map(|r| r[1]).fold(0.0, f64::max),
            ratio: median(rates.iter().map(|r| r[0] / r[1]).collect()),
        }
    }
}

/// Times `gpu` and `cpu` (each returning a rate) in [`TURNS`] turns, one after the other.
fn in_turns(
    mut gpu: impl FnMut() -> Result<f64, BenchError>,
    mut cpu: impl FnMut() -> f64,
) -> Result<Paired, BenchError> {
    let rates = (0..TURNS).map(|_| Ok([gpu()?, cpu()])).collect::<Result<Vec<_>, BenchError>>()?;
    Ok(Paired::from_turns(&rates))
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
    let pipeline = SamplePipeline::for_views(gpu, warp, sampler)?;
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

/// The first K of a sample's (x, y, z, pdf): what the GPU stores for the same warp.
fn pack<const K: usize>(s: [f32; 4]) -> [f32; K] {
    std::array::from_fn(|i| s[i])
}

/// The same distribution drawn on the CPU with rayon into records of the GPU's layout
/// (x, y, z, pdf or x, y), each chunk with its own seeded SmallRng, through rand_distr
/// where it has the distribution.
fn cpu_fill<const K: usize>(warp: &Warp, out: &mut [[f32; K]]) {
    const CHUNK: usize = 1 << 16;
    out.par_chunks_mut(CHUNK).enumerate().for_each(|(c, chunk)| {
        let mut rng = rand::rngs::SmallRng::seed_from_u64(c as u64);
        match warp {
            Warp::Uniform { a, b } => {
                let d = rand_distr::Uniform::new(*a as f32, *b as f32).expect("a < b");
                let p = 1.0 / (*b - *a) as f32;
                chunk.iter_mut().for_each(|s| *s = pack([d.sample(&mut rng), 0.0, 0.0, p]));
            }
            Warp::Exponential { lambda } => {
                let l = *lambda as f32;
                let d = rand_distr::Exp::new(l).expect("lambda > 0");
                chunk.iter_mut().for_each(|s| {
                    let x = d.sample(&mut rng);
                    *s = pack([x, 0.0, 0.0, l * (-l * x).exp()])
                });
            }
            Warp::Linear { a, b, .. } => {
                let (a2, range) = ((a * a) as f32, (b * b - a * a) as f32);
                chunk.iter_mut().for_each(|s| {
                    let x = (a2 + rng.random::<f32>() * range).sqrt();
                    *s = pack([x, 0.0, 0.0, 2.0 * x / range])
                });
            }
            Warp::Cosine => chunk.iter_mut().for_each(|s| {
                let x = rng.random::<f32>().asin();
                *s = pack([x, 0.0, 0.0, x.cos()])
            }),
            Warp::Discrete { weights, first } => {
                let d = rand_distr::weighted::WeightedIndex::new(weights).expect("valid weights");
                let total: f64 = weights.iter().sum();
                chunk.iter_mut().for_each(|s| {
                    let k = d.sample(&mut rng);
                    *s = pack([k as f32 + *first as f32, 0.0, 0.0, (weights[k] / total) as f32])
                });
            }
            Warp::Tabulated { .. } => {
                // A user would tabulate once and search: WeightedIndex over the bin masses.
                let masses = warp_masses(warp);
                let d = rand_distr::weighted::WeightedIndex::new(&masses).expect("valid table");
                let Warp::Tabulated { a, b, bins, .. } = warp else { unreachable!() };
                let width = ((b - a) / *bins as f64) as f32;
                chunk.iter_mut().for_each(|s| {
                    let k = d.sample(&mut rng);
                    let x = *a as f32 + (k as f32 + rng.random::<f32>()) * width;
                    *s = pack([x, 0.0, 0.0, masses[k] as f32 / width])
                });
            }
            Warp::DiskConcentric | Warp::DiskPolar => chunk.iter_mut().for_each(|s| {
                let [x, y]: [f32; 2] = rand_distr::UnitDisc.sample(&mut rng);
                *s = pack([x, y, 0.0, std::f32::consts::FRAC_1_PI])
            }),
            Warp::Sphere | Warp::Hemisphere => chunk.iter_mut().for_each(|s| {
                let [x, y, z]: [f32; 3] = rand_distr::UnitSphere.sample(&mut rng);
                *s = pack([x, y, z, 0.25 * std::f32::consts::FRAC_1_PI])
            }),
            Warp::CosineHemisphere => chunk.iter_mut().for_each(|s| {
                let [x, y]: [f32; 2] = rand_distr::UnitDisc.sample(&mut rng);
                let z = (1.0 - x * x - y * y).max(0.0).sqrt();
                *s = pack([x, y, z, z * std::f32::consts::FRAC_1_PI])
            }),
            Warp::Product(..) => unreachable!("not benchmarked"),
        }
    });
}

fn warp_masses(warp: &Warp) -> Vec<f64> {
    match warp {
        Warp::Tabulated { density: crate::warp::Density::Builtin(f), a, b, bins } => {
            crate::warp::tabulate(*f, *a, *b, *bins).expect("validated warp")
        }
        Warp::Tabulated { density: crate::warp::Density::Typed(t), .. } => {
            t.tabulation.as_ref().map_or_else(Vec::new, |t| t.masses.clone())
        }
        _ => unreachable!("tables only"),
    }
}

/// The baseline's samples/s filling n records of K floats: a closure timing one turn of
/// `turn` (warmed up first).
fn cpu_fill_turns<const K: usize>(warp: &Warp, n: usize, turn: Duration) -> impl FnMut() -> f64 + '_ {
    let mut out = vec![[0.0f32; K]; n];
    cpu_fill(warp, &mut out);
    move || {
        let seconds = best_run(turn, 1, || cpu_fill(warp, &mut out));
        std::hint::black_box(&out);
        n as f64 / seconds
    }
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
    use crate::integrate::integrand::Integrand;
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
            .map(|&s| SamplePipeline::for_views(gpu, &warp, s))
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
fn cpu_integrate(method: &crate::integrate::method::Method, n: u64, seed: u64) -> f64 {
    use crate::integrate::integrand::IntegrationDomain;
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
    use crate::integrate::integrand::Integrand;
    use crate::integrate::method::{Estimator, Method};
    let methods = [
        Method::new(Integrand::QuarterCircle, Estimator::Uniform, None, Sampler::Independent, 1.0),
        Method::new(Integrand::QuarterCircle, Estimator::Uniform, None, Sampler::Sobol, 1.0),
        Method::new(
            Integrand::HemisphereSun,
            Estimator::Importance,
            Some(Warp::CosineHemisphere),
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
    use crate::integrate::integrand::Integrand;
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

/// The relative errors the time-to-accuracy table reaches for.
pub const ACCURACY_TARGETS: [f64; 3] = [1e-3, 1e-4, 1e-6];
/// Independent runs behind each RMSE.
pub const ACCURACY_SEEDS: u32 = 8;

/// One sample count of a time-to-accuracy ladder.
#[derive(Clone, Debug, serde::Serialize)]
pub struct AccuracyPoint {
    pub samples: u64,
    /// sqrt(mean((estimate - exact)^2)) / |exact| over the seeds (one run for a rule).
    pub relative_rmse: f64,
    /// Median seconds of one run, compiled pipeline, readback included.
    pub seconds: f64,
}

/// The time one method takes to reach a relative error.
#[derive(Clone, Debug, serde::Serialize)]
pub struct TimeToTarget {
    pub relative_error: f64,
    /// None where the errors measured do not fall (a floor, or too few points).
    pub seconds: Option<f64>,
    pub samples: Option<f64>,
    /// Reached within the measured ladder; false: extrapolated along the fitted rate.
    pub measured: bool,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct AccuracyRow {
    pub integrand: String,
    pub method: String,
    pub points: Vec<AccuracyPoint>,
    /// The fitted rate: RMSE proportional to N^-rate over the last points.
    pub rate: Option<f64>,
    pub targets: Vec<TimeToTarget>,
}

/// The seconds to each target from a ladder of (N, relative RMSE, seconds): the first
/// point that reaches it, else the last point carried along the rate fitted (least squares
/// in log-log) to the last five points, time proportional to N.
pub fn times_to_targets(points: &[AccuracyPoint]) -> (Option<f64>, Vec<TimeToTarget>) {
    let usable: Vec<&AccuracyPoint> = points.iter().filter(|p| p.relative_rmse > 0.0).collect();
    let tail = &usable[usable.len().saturating_sub(5)..];
    let rate = (tail.len() >= 2).then(|| {
        let xs: Vec<f64> = tail.iter().map(|p| (p.samples as f64).ln()).collect();
        let ys: Vec<f64> = tail.iter().map(|p| p.relative_rmse.ln()).collect();
        let (mx, my) = (xs.iter().sum::<f64>() / xs.len() as f64, ys.iter().sum::<f64>() / ys.len() as f64);
        let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
        let sxx: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
        -sxy / sxx
    });
    let targets = ACCURACY_TARGETS
        .iter()
        .map(|&target| {
            if let Some(p) = points.iter().find(|p| p.relative_rmse <= target) {
                return TimeToTarget {
                    relative_error: target,
                    seconds: Some(p.seconds),
                    samples: Some(p.samples as f64),
                    measured: true,
                };
            }
            let extrapolated = match (rate, usable.last()) {
                (Some(r), Some(last)) if r > 0.1 => {
                    let samples = last.samples as f64 * (last.relative_rmse / target).powf(1.0 / r);
                    Some((samples, last.seconds * samples / last.samples as f64))
                }
                _ => None,
            };
            TimeToTarget {
                relative_error: target,
                seconds: extrapolated.map(|e| e.1),
                samples: extrapolated.map(|e| e.0),
                measured: false,
            }
        })
        .collect();
    (rate, targets)
}

/// Time to accuracy: for the quarter circle, the hemisphere with a sun and product-cos in
/// 4 dimensions, each method's relative RMSE over [`ACCURACY_SEEDS`] runs at N = 2^10,
/// 2^12, ... as long as the next level fits in `budget` (per method), then the time to
/// each of [`ACCURACY_TARGETS`]; and the rand + rayon plain Monte Carlo baseline, its
/// error measured at 2^22 samples and carried along N^-1/2 at its measured rate.
pub fn time_to_accuracy(
    gpu: &Gpu,
    budget: Duration,
    mut progress: impl FnMut(&AccuracyRow),
) -> Result<Vec<AccuracyRow>, BenchError> {
    use crate::integrate::integrand::{Integrand, IntegrationDomain};
    use crate::integrate::method::{Estimator, Method};
    let integrands = [Integrand::QuarterCircle, Integrand::HemisphereSun, Integrand::ProductCos { dim: 4 }];
    let samplers = [Sampler::Independent, Sampler::Stratified, Sampler::LatinHypercube, Sampler::Sobol];
    let mut rows = Vec::new();
    for integrand in integrands {
        let mut methods: Vec<Method> = Vec::new();
        for sampler in samplers {
            methods.push(Method::new(integrand.clone(), Estimator::Uniform, None, sampler, 1.0)?);
        }
        if integrand.domain() != IntegrationDomain::Hemisphere {
            methods.push(Method::new(
                integrand.clone(),
                Estimator::Midpoint,
                None,
                Sampler::Independent,
                1.0,
            )?);
        }
        for method in methods {
            let pipeline =
                std::sync::Arc::new(crate::integrate::kernel::IntegrationPipeline::new(gpu, &method)?);
            let deterministic = method.estimator.is_quadrature();
            let seeds = if deterministic { 1 } else { ACCURACY_SEEDS };
            let most = if deterministic { 1u64 << 34 } else { method.sampler.max_count().min(1 << 34) };
            // The first dispatch of a pipeline pays for its compilation: not timed.
            crate::integrate::integrate_with(gpu, &pipeline, 1 << 10, 0, 1 << 28, |_, _| {})?;
            let start = Instant::now();
            let mut points = Vec::new();
            let mut n = 1u64 << 10;
            while n <= most {
                let mut squares = 0.0;
                let mut times = Vec::new();
                for seed in 0..seeds {
                    let r = crate::integrate::integrate_with(gpu, &pipeline, n, seed, 1 << 28, |_, _| {})?;
                    squares += ((r.estimate - r.reference) / r.reference).powi(2);
                    times.push(r.seconds);
                }
                times.sort_by(f64::total_cmp);
                let point = AccuracyPoint {
                    samples: n,
                    relative_rmse: (squares / seeds as f64).sqrt(),
                    seconds: times[times.len() / 2],
                };
                let reached = point.relative_rmse <= ACCURACY_TARGETS[2];
                let next = point.seconds * 4.0 * seeds as f64;
                points.push(point);
                if reached || start.elapsed().as_secs_f64() + next > budget.as_secs_f64() {
                    break;
                }
                n *= 4;
            }
            let (rate, targets) = times_to_targets(&points);
            let row = AccuracyRow {
                integrand: integrand.name().into(),
                method: method.label(),
                points,
                rate,
                targets,
            };
            progress(&row);
            rows.push(row);
        }
        // The CPU baseline: plain Monte Carlo (cosine-weighted on the hemisphere, as
        // `cpu_integrate` draws it) at its measured rate.
        let baseline = Method::new(integrand.clone(), Estimator::Uniform, None, Sampler::Independent, 1.0)?;
        let n = 1u64 << 22;
        let exact = integrand.reference();
        let mut squares = 0.0;
        let start = Instant::now();
        for seed in 0..ACCURACY_SEEDS {
            let estimate = cpu_integrate(&baseline, n, seed as u64 + 1);
            squares += ((estimate - exact) / exact).powi(2);
        }
        let seconds = start.elapsed().as_secs_f64() / ACCURACY_SEEDS as f64;
        let rmse = (squares / ACCURACY_SEEDS as f64).sqrt();
        let point = AccuracyPoint { samples: n, relative_rmse: rmse, seconds };
        let targets = ACCURACY_TARGETS
            .iter()
            .map(|&target| {
                let samples = n as f64 * (rmse / target).powi(2);
                // Derived from one measured N at the known rate: never "measured".
                TimeToTarget {
                    relative_error: target,
                    seconds: Some(seconds * samples / n as f64),
                    samples: Some(samples),
                    measured: false,
                }
            })
            .collect();
        let row = AccuracyRow {
            integrand: integrand.name().into(),
            method: "rand + rayon on the CPU (see below)".into(),
            points: vec![point],
            rate: Some(0.5),
            targets,
        };
        progress(&row);
        rows.push(row);
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paired_turns_take_each_sides_best_and_the_median_ratio() {
        let p = Paired::from_turns(&[[2.0, 1.0], [1.0, 2.0], [4.0, 1.0]]);
        assert_eq!(p, Paired { gpu: 4.0, cpu: 2.0, ratio: 2.0 });
        // One turn whose GPU side fell on a quiet spell leaves the median ratio at 1, where
        // the ratio of the bests would read 10 / 3.
        let p = Paired::from_turns(&[[3.0, 3.0], [10.0, 3.0], [3.0, 3.0]]);
        assert_eq!((p.gpu / p.cpu, p.ratio), (10.0 / 3.0, 1.0));
    }

    fn ladder(rate: f64) -> Vec<AccuracyPoint> {
        (0..4)
            .map(|k| {
                let n = 1024u64 << (2 * k);
                AccuracyPoint { samples: n, relative_rmse: (n as f64).powf(-rate), seconds: n as f64 * 1e-9 }
            })
            .collect()
    }

    #[test]
    fn times_to_targets_measure_where_they_can_and_extrapolate_along_the_rate() {
        // N^-1/2 from 2^10 to 2^16: 1e-3 is never reached (2^16 gives 3.9e-3); N = 10^6
        // does, at 1 ns a sample.
        let (rate, t) = times_to_targets(&ladder(0.5));
        assert!((rate.unwrap() - 0.5).abs() < 1e-12);
        assert!(!t[0].measured);
        assert!((t[0].samples.unwrap() / 1e6 - 1.0).abs() < 1e-9, "{:?}", t[0]);
        assert!((t[0].seconds.unwrap() / 1e-3 - 1.0).abs() < 1e-9);
        // N^-1 reaches 1e-3 at 2^10 = 1024 (9.8e-4): measured, the first point's time.
        let (_, t) = times_to_targets(&ladder(1.0));
        assert!(t[0].measured && t[0].samples == Some(1024.0));
        // A floor never reaches the targets: no time at all.
        let flat: Vec<AccuracyPoint> =
            ladder(0.5).into_iter().map(|p| AccuracyPoint { relative_rmse: 0.1, ..p }).collect();
        assert!(times_to_targets(&flat).1.iter().all(|t| t.seconds.is_none()));
    }
}
