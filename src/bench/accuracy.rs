//! Time to accuracy: each method's relative RMSE against N and seconds, and the time it
//! takes to reach each target.

use super::BenchError;
use super::integration::cpu_integrate;
use crate::gpu::Gpu;
use crate::sampling::Sampler;
use std::time::{Duration, Instant};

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
    use crate::integrate::integrands::{Integrand, IntegrationDomain};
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
