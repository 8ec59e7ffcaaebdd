//! `warpscope chart`: speed against accuracy. Convergence of every method of a scene
//! (|error| against N and against time, estimate with its interval, efficiency), and the
//! curse of dimensionality (error against dimension at a fixed budget). Each chart is a
//! figure drawn like every other, with its data written as CSV beside it.

use crate::figure::Figure;
use crate::figure::model::{Hue, LineChart, MethodKind, Panel, Series};
use crate::gpu::Gpu;
use crate::integrate::integrands::Integrand;
use crate::integrate::kernel::IntegrationPipeline;
use crate::integrate::method::{Estimator, Method};
use crate::integrate::{DEFAULT_BATCH, integrate_with, integrate_with_async};
use crate::sampling::Sampler;
use crate::scene::{IntegrationSpec, Scene};
use std::sync::Arc;

/// One integration behind a chart.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Run {
    pub method: String,
    pub samples: u64,
    pub seed: u32,
    pub estimate: f64,
    pub standard_error: f64,
    /// The 95% interval, by the run's error model.
    pub interval_95: [f64; 2],
    pub absolute_error: f64,
    pub seconds: f64,
    #[serde(skip)]
    pub error_model: crate::integrate::estimate::ErrorModel,
    /// The diagnostics' warnings for this run.
    #[serde(skip)]
    pub warnings: Vec<String>,
}

impl Run {
    fn new(method: String, seed: u32, r: &crate::integrate::IntegrationResult) -> Run {
        Run {
            method,
            samples: r.samples,
            seed,
            estimate: r.estimate,
            standard_error: r.standard_error,
            interval_95: r.interval_95,
            absolute_error: r.absolute_error,
            seconds: r.seconds,
            error_model: r.error_model,
            warnings: r.diagnostics.warnings.clone(),
        }
    }
}

/// N = 2^6, 2^8, ... up to `max` (and `max` itself).
pub fn sample_counts(max: u64) -> Vec<u64> {
    let mut counts: Vec<u64> = (6..40).step_by(2).map(|k| 1u64 << k).take_while(|n| *n < max).collect();
    counts.push(max);
    counts
}

/// Runs every method at every N over the scene's seeds (quadrature once: it has no seed),
/// timed as `warpscope bench` times its accuracy table: after a warm-up run that pays for
/// the pipeline's first dispatch, and summarised by the median run.
pub fn convergence_runs(
    gpu: &Gpu,
    spec: &IntegrationSpec,
    mut progress: impl FnMut(usize, usize),
) -> Result<Vec<Run>, super::FigureError> {
    let counts = sample_counts(spec.samples);
    let total: usize = spec.methods.iter().map(|m| counts.len() * seeds_for(m, spec.seeds) as usize).sum();
    let mut runs = Vec::new();
    for method in &spec.methods {
        let pipeline = Arc::new(IntegrationPipeline::new(gpu, method)?);
        integrate_with(gpu, &pipeline, counts[0], 0, DEFAULT_BATCH, |_, _| {})?;
        for &n in &counts {
            for seed in 0..seeds_for(method, spec.seeds) {
                let r = integrate_with(gpu, &pipeline, n, seed, DEFAULT_BATCH, |_, _| {})?;
                runs.push(Run::new(method.label(), seed, &r));
                progress(runs.len(), total);
            }
        }
    }
    Ok(runs)
}

fn seeds_for(method: &Method, seeds: u32) -> u32 {
    if method.estimator.is_quadrature() { 1 } else { seeds }
}

/// (N, RMSE over seeds, median seconds, seed-0 run) per sample count, for one method.
fn summarise<'a>(runs: &'a [Run], method: &str) -> Vec<(u64, f64, f64, &'a Run)> {
    let mut counts: Vec<u64> = runs.iter().filter(|r| r.method == method).map(|r| r.samples).collect();
    counts.dedup();
    counts
        .into_iter()
        .map(|n| {
            let at: Vec<&Run> = runs.iter().filter(|r| r.method == method && r.samples == n).collect();
            let rmse = (at.iter().map(|r| r.absolute_error.powi(2)).sum::<f64>() / at.len() as f64).sqrt();
            let mut times: Vec<f64> = at.iter().map(|r| r.seconds).collect();
            times.sort_by(f64::total_cmp);
            let seconds = times[times.len() / 2];
            (n, rmse, seconds, at[0])
        })
        .collect()
}

fn reference_line(name: &str, anchor: (f64, f64), xs: &[f64], power: f64) -> Series {
    Series {
        name: name.into(),
        points: xs.iter().map(|&x| [x, anchor.1 * (x / anchor.0).powf(power)]).collect(),
        color: None,
        band: Vec::new(),
        dotted: power == -1.0,
        markers: true,
        points_only: false,
        segments: false,
    }
}

/// The convergence figure of a scene's integration.
pub fn convergence_figure(scene: &Scene, spec: &IntegrationSpec, runs: &[Run]) -> Figure {
    let methods: Vec<String> = spec.methods.iter().map(|m| m.label()).collect();
    let mut by_n = Vec::new();
    let mut by_time = Vec::new();
    let mut estimates = Vec::new();
    let mut efficiency = Vec::new();
    let mut all_n = Vec::new();
    let hues = Hue::of_methods(spec.methods.iter().map(MethodKind::shaded));
    for (name, hue) in methods.iter().zip(hues) {
        let rows = summarise(runs, name);
        all_n.extend(rows.iter().map(|r| r.0 as f64));
        let series = |points: Vec<[f64; 2]>| Series::measured(name.clone(), points, hue);
        by_n.push(series(rows.iter().map(|r| [r.0 as f64, r.1]).collect()));
        by_time.push(series(rows.iter().map(|r| [r.2, r.1]).collect()));
        efficiency.push(series(rows.iter().map(|r| [r.0 as f64, 1.0 / (r.1 * r.1 * r.2)]).collect()));
        let mut e = series(rows.iter().map(|r| [r.0 as f64, r.3.estimate]).collect());
        e.band = rows.iter().map(|r| [r.0 as f64, r.3.interval_95[0], r.3.interval_95[1]]).collect();
        estimates.push(e);
    }
    all_n.sort_by(f64::total_cmp);
    all_n.dedup();
    if let Some(anchor) = by_n.first().and_then(|s| s.points.first()).map(|p| (p[0], p[1]))
        && anchor.1 > 0.0
    {
        by_n.push(reference_line("N^-1/2", anchor, &all_n, -0.5));
        by_n.push(reference_line("N^-1", anchor, &all_n, -1.0));
    }
    let reference = spec.integrand.reference();
    estimates.push(Series::exact(reference, all_n.iter().map(|&n| [n, reference]).collect()));
    let chart = |title: &str, x: &str, y: &str, log_y: bool, series: Vec<Series>| {
        Panel::Lines(LineChart {
            title: title.into(),
            x_label: x.into(),
            y_label: y.into(),
            log_x: true,
            log_y,
            series,
            y_marks: Vec::new(),
        })
    };
    let seeds = spec.seeds;
    Figure {
        title: scene.title.clone(),
        caption: scene.caption.clone(),
        footer: format!(
            "{} = {}  ·  exact {reference}  ·  RMSE over {seeds} seeds (quadrature: one run)  ·  warpscope {}",
            spec.integrand.name(),
            spec.integrand.formula(),
            crate::VERSION
        ),
        warnings: largest_run_warnings(runs),
        panels: vec![
            chart("|error| against N (RMSE)", "N", "RMSE", true, by_n),
            chart("|error| against time", "median seconds per run", "RMSE", true, by_time),
            chart(
                &format!(
                    "estimate, 95% interval (seed 0): {}",
                    crate::integrate::estimate::interval_note(runs.iter().map(|r| r.error_model))
                ),
                "N",
                "estimate",
                false,
                estimates,
            ),
            chart("efficiency 1 / (MSE x time)", "N", "1/(MSE s)", true, efficiency),
        ],
    }
}

/// The diagnostics of each method's largest seed-0 run, as figure warnings.
fn largest_run_warnings(runs: &[Run]) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    let mut methods: Vec<&str> = runs.iter().map(|r| r.method.as_str()).collect();
    methods.dedup();
    for method in methods {
        let largest = runs.iter().filter(|r| r.method == method && r.seed == 0).max_by_key(|r| r.samples);
        for w in largest.map(|r| r.warnings.clone()).unwrap_or_default() {
            out.push(format!("{method}: {w}"));
        }
    }
    out
}

/// Writes runs as CSV (quoted where a method's label needs it).
pub fn write_runs_csv(path: &std::path::Path, runs: &[Run]) -> Result<(), super::FigureError> {
    let write = || -> Result<(), csv::Error> {
        let mut out = csv::Writer::from_path(path)?;
        out.write_record([
            "method",
            "samples",
            "seed",
            "estimate",
            "standard_error",
            "absolute_error",
            "seconds",
        ])?;
        for r in runs {
            let number = |x: f64| format!("{x:e}");
            out.write_record([
                r.method.clone(),
                r.samples.to_string(),
                r.seed.to_string(),
                number(r.estimate),
                number(r.standard_error),
                number(r.absolute_error),
                number(r.seconds),
            ])?;
        }
        out.flush()?;
        Ok(())
    };
    write().map_err(|source| super::FigureError::Csv { path: path.display().to_string(), source })
}

/// Error against dimension at a fixed budget: midpoint grids of floor(B^(1/d))^d points
/// against B independent and B scrambled-Sobol samples (RMSE over seeds). Each method
/// compiles one kernel, for any dimension. `progress` hears of each run by the dimensions
/// done, and stops the runs by breaking.
pub async fn dimension_runs(
    gpu: &Gpu,
    integrand: impl Fn(u32) -> Integrand,
    max_dim: u32,
    budget: u64,
    seeds: u32,
    mut progress: impl FnMut(u32) -> std::ops::ControlFlow<()>,
) -> Result<Vec<Run>, super::FigureError> {
    let mut runs = Vec::new();
    let kernels = DIMENSION_METHODS
        .iter()
        .map(|&(estimator, sampler)| {
            let method = Method::new(integrand(1), estimator, None, sampler, 1.0)?;
            Ok(IntegrationPipeline::any_dimension(gpu, &method)?)
        })
        .collect::<Result<Vec<_>, super::FigureError>>()?;
    for dim in 1..=max_dim {
        let f = integrand(dim);
        for ((estimator, sampler), kernel) in DIMENSION_METHODS.into_iter().zip(&kernels) {
            // A grid is one run: it has no seed.
            let seeds = if estimator.is_quadrature() { 1 } else { seeds };
            let method = Method::new(f.clone(), estimator, None, sampler, 1.0)?;
            let pipeline = Arc::new(kernel.for_method(gpu, &method)?);
            for seed in 0..seeds {
                let r = integrate_with_async(gpu, &pipeline, budget, seed, DEFAULT_BATCH, |_, _| {}).await?;
                runs.push(Run::new(format!("{}|{dim}", method.label()), seed, &r));
                if progress(dim - 1).is_break() {
                    return Err(super::FigureError::Stopped);
                }
            }
        }
        if progress(dim).is_break() {
            return Err(super::FigureError::Stopped);
        }
    }
    Ok(runs)
}

/// The methods of the dimensions chart: a midpoint grid, independent and Sobol samples.
const DIMENSION_METHODS: [(Estimator, Sampler); 3] = [
    (Estimator::Midpoint, Sampler::Independent),
    (Estimator::Uniform, Sampler::Independent),
    (Estimator::Uniform, Sampler::Sobol),
];

/// The curse-of-dimensionality figure.
pub fn dimensions_figure(integrand: Integrand, budget: u64, seeds: u32, runs: &[Run]) -> Figure {
    // Each run names its method by label; the label's method says its colour.
    let hue_of = |name: &str| {
        DIMENSION_METHODS
            .iter()
            .find(|(e, s)| Method::new(integrand.clone(), *e, None, *s, 1.0).is_ok_and(|m| m.label() == name))
            .map_or(Hue::Ordinal(0), |(e, s)| Hue::Method(MethodKind::of(*e, *s), 0))
    };
    let mut names: Vec<String> = Vec::new();
    for r in runs {
        let name = r.method.split('|').next().unwrap_or("").to_string();
        if !names.contains(&name) {
            names.push(name);
        }
    }
    let series: Vec<Series> = names
        .iter()
        .map(|name| {
            let mut dims: Vec<u32> = runs
                .iter()
                .filter_map(|r| {
                    r.method.split_once('|').filter(|(n, _)| n == name).and_then(|(_, d)| d.parse().ok())
                })
                .collect();
            dims.dedup();
            let points = dims
                .iter()
                .map(|d| {
                    let at: Vec<&Run> = runs.iter().filter(|r| r.method == format!("{name}|{d}")).collect();
                    let rmse =
                        (at.iter().map(|r| r.absolute_error.powi(2)).sum::<f64>() / at.len() as f64).sqrt();
                    [*d as f64, rmse]
                })
                .collect();
            Series::measured(name.clone(), points, hue_of(name))
        })
        .collect();
    Figure {
        title: "The curse of dimensionality".into(),
        caption: format!(
            "{} at a budget of {budget} points: a grid gets floor(B^(1/d)) points per axis, Monte Carlo keeps N^-1/2 in every dimension",
            integrand.formula().replace("^2", "^d")
        ),
        footer: format!(
            "RMSE over {seeds} seeds for Monte Carlo and scrambled Sobol; one midpoint grid  ·  warpscope {}",
            crate::VERSION
        ),
        warnings: Vec::new(),
        panels: vec![Panel::Lines(LineChart {
            title: "RMSE over seeds against dimension (a grid: its one run)".into(),
            x_label: "dimension d".into(),
            y_label: "RMSE".into(),
            log_x: false,
            log_y: true,
            series,
            y_marks: Vec::new(),
        })],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_labels_with_commas_and_quotes_read_back_whole() {
        let method = "importance(typed(fn f(x) { return \"x\"; }), a, b), sobol".to_string();
        let run = Run {
            method: method.clone(),
            samples: 64,
            seed: 3,
            estimate: 0.5,
            standard_error: 0.01,
            interval_95: [0.48, 0.52],
            absolute_error: 0.001,
            seconds: 1e-3,
            error_model: Default::default(),
            warnings: Vec::new(),
        };
        let path = std::env::temp_dir().join(format!("warpscope-csv-{}.csv", std::process::id()));
        write_runs_csv(&path, &[run]).unwrap();
        let mut reader = csv::Reader::from_path(&path).unwrap();
        let row = reader.records().next().unwrap().unwrap();
        assert_eq!(&row[0], method.as_str());
        assert_eq!(row[1].parse::<u64>().unwrap(), 64);
        assert_eq!(row[3].parse::<f64>().unwrap(), 0.5);
        let _ = std::fs::remove_file(path);
    }
}
