//! Interval history: many repeated experiments' 95% intervals stacked, one row each, those
//! that miss the integral red and marked, and the share that covers it, for each Monte Carlo method
//! of the scene (one per sampler). Each run's interval is the independent-sample one,
//! F_N +- 1.96 s / sqrt(N): it covers 95% of the time for independent points, and more for
//! stratified or quasi-random ones, whose error s / sqrt(N) overstates.

use super::{Drawn, FigureView, Preparation, Prepared, Preparing, Samples};
use crate::figure::FigureError;
use crate::figure::model::{Hue, LineChart, MethodKind, Panel, Series};
use crate::integrate::estimate::ErrorModel;
use crate::integrate::kernel::{IntegrationPipeline, Integrator, Plan};
use crate::scene::Scene;
use std::sync::Arc;

/// Runs of each method, and the samples in each run.
pub const INTERVAL_RUNS: u32 = 400;
pub const INTERVAL_N: u64 = 256;
/// Rows drawn of each method's runs (the share that covers counts them all).
const ROWS: usize = 40;
/// The normal quantile of a two-sided 95% interval.
const Z95: f64 = 1.959_963_985;

pub(super) struct Intervals;

/// One method's runs: each run's estimate and the half-width of its 95% interval.
#[derive(Clone, Debug)]
pub struct MethodIntervals {
    pub label: String,
    pub hue: Hue,
    pub runs: Vec<(f64, f64)>,
}

impl MethodIntervals {
    /// The runs whose interval holds `reference`.
    pub fn covering(&self, reference: f64) -> usize {
        self.runs.iter().filter(|(m, h)| (m - reference).abs() <= *h).count()
    }
}

/// Every Monte Carlo method's runs, and the integral.
#[derive(Clone, Debug)]
pub struct IntervalRuns {
    pub reference: f64,
    pub methods: Vec<MethodIntervals>,
}

impl FigureView for Intervals {
    fn draws_samples(&self) -> bool {
        false
    }

    fn preparing(&self) -> Option<&'static str> {
        Some("running the intervals' experiments")
    }

    fn prepare<'a>(&'a self, scene: &'a Scene, p: &'a Preparation<'a>) -> Preparing<'a> {
        Box::pin(async move {
            match &scene.integration {
                Some(_) => Ok(Prepared::Intervals(Arc::new(interval_runs(p, scene).await?))),
                None => Ok(Prepared::Nothing),
            }
        })
    }

    fn draw(&self, _: &Samples<'_>, prepared: &Prepared, out: &mut Drawn) {
        match prepared {
            Prepared::Intervals(runs) => out.panels.push(intervals_chart(runs)),
            Prepared::Pending => {}
            _ => out.warnings.push("the intervals view: the runs have not been made".into()),
        }
    }
}

/// [`INTERVAL_RUNS`] runs of [`INTERVAL_N`] samples of each Monte Carlo method of `scene`:
/// one integration a method, whose replicates are the runs.
pub async fn interval_runs(p: &Preparation<'_>, scene: &Scene) -> Result<IntervalRuns, FigureError> {
    let spec = scene.integration.as_ref().expect("the view fits only scenes that integrate");
    let methods: Vec<_> = spec.methods.iter().filter(|m| !m.estimator.is_quadrature()).collect();
    let hues = Hue::of_methods(methods.iter().map(|m| MethodKind::shaded(m)));
    let mut out = Vec::new();
    for (i, (method, hue)) in methods.into_iter().zip(hues).enumerate() {
        if p.is_stopped() {
            return Err(FigureError::Stopped);
        }
        let pipeline = Arc::new(IntegrationPipeline::new(p.gpu, method)?);
        let r = INTERVAL_RUNS;
        let plan = Plan {
            total: INTERVAL_N * r as u64,
            replicates: r,
            nodes_per_axis: 0,
            model: ErrorModel::Replicates { replicates: r },
            notes: Vec::new(),
        };
        let seed = scene.seed.wrapping_add(1000 + i as u32);
        let mut it = Integrator::with_pipeline_async(p.gpu, pipeline, plan, seed).await?;
        it.run(p.gpu, INTERVAL_N * r as u64, |_, _| {}).await?;
        let runs = it
            .acc
            .replicates
            .iter()
            .zip(it.acc.replicate_means())
            .map(|(m, mean)| {
                let variance = if m.weight > 1.0 { m.m2 / (m.weight - 1.0) } else { f64::NAN };
                (mean, Z95 * (variance / m.weight).sqrt())
            })
            .collect();
        out.push(MethodIntervals { label: method.label(), hue, runs });
    }
    if out.is_empty() {
        return Err(FigureError::FixedRule(spec.methods[0].label()));
    }
    Ok(IntervalRuns { reference: spec.integrand.reference(), methods: out })
}

/// The first [`ROWS`] runs of each method as rows of intervals, a method's block above the
/// next, the misses red and marked at their estimate; the title says each method's share.
pub fn intervals_chart(runs: &IntervalRuns) -> Panel {
    let mut series = Vec::new();
    let mut shares = Vec::new();
    // Each block is named (on the y axis and in the title) by what tells the methods apart:
    // their samplers where those differ, else their whole labels.
    let samplers: Vec<&str> =
        runs.methods.iter().map(|m| m.label.rsplit(", ").next().unwrap_or(&m.label)).collect();
    let distinct = samplers.iter().enumerate().all(|(i, s)| !samplers[..i].contains(s));
    let mut row = 0.0;
    let mut y_marks = Vec::new();
    for (k, m) in runs.methods.iter().enumerate() {
        let first = row + 1.0;
        let (mut covers, mut misses) = (Vec::new(), Vec::new());
        for &(mean, half) in m.runs.iter().take(ROWS) {
            row += 1.0;
            let ends = [[mean - half, row], [mean + half, row]];
            if (mean - runs.reference).abs() <= half { covers.extend(ends) } else { misses.extend(ends) }
        }
        let name = if distinct { samplers[k].to_string() } else { m.label.clone() };
        y_marks.push(((first + row) / 2.0, name.clone()));
        row += ROWS as f64 / 10.0;
        let covering = m.covering(runs.reference);
        let percent = 100.0 * covering as f64 / m.runs.len() as f64;
        shares.push(format!("{name} {covering}/{} ({percent:.0}%)", m.runs.len()));
        // The covering rows take the method's own label: its colour and legend entry are
        // those of its estimates in the charts beside.
        series.push(Series::segments(m.label.clone(), covers, m.hue, false));
        if !misses.is_empty() {
            series.push(Series::segments(format!("{}: misses", m.label), misses, Hue::Miss, true));
        }
    }
    series.push(Series::exact(runs.reference, vec![[runs.reference, 0.0], [runs.reference, row]]));
    Panel::Lines(LineChart {
        title: format!("intervals holding the integral: {}", shares.join("; ")),
        x_label: "F_N +- 1.96 s / sqrt(N)".into(),
        y_label: format!("{ROWS} runs of each method"),
        log_x: false,
        log_y: false,
        series,
        y_marks,
    })
}
