//! An integration scene's methods traced against N: the estimate with its 95% interval at
//! N = 64, 128, ... doubling up to the scene's N, every point a complete estimate of its
//! kind. Independent, Halton and Sobol points extend: the points are prefixes of one run.
//! A grid, a quadrature rule, a stratification or a Latin hypercube is a design for its N
//! (a prefix of one covers part of the domain, or is merely random), so every N is a run
//! of its own, as `chart convergence` does it. The window advances traces a frame at a time, `render` runs them to
//! the end: both draw the same points.

use super::estimate::ErrorModel;
use super::method::{Estimator, Method};
use super::result;
use crate::gpu::{Gpu, GpuError};
use crate::integrate::kernel::{DEFAULT_REPLICATES, IntegrationPipeline, Integrator, Plan};
use crate::sampling::Sampler;
use std::collections::VecDeque;
use std::sync::Arc;

/// The smallest N a trace shows.
pub const FIRST_N: u64 = 64;

/// A complete estimate at N samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TracePoint {
    pub samples: u64,
    pub estimate: f64,
    /// Half the width of the 95% interval, by the method's error model.
    pub half_width: f64,
}

/// What a chart needs of one method's trace.
#[derive(Clone, Debug, PartialEq)]
pub struct Trace {
    pub label: String,
    /// The method's estimator, sampler and density (its name and scale), which decide the
    /// colour a figure draws it in.
    pub estimator: Estimator,
    pub sampler: Sampler,
    pub pdf: Option<&'static str>,
    pub pdf_scale: f64,
    pub model: ErrorModel,
    pub points: Vec<TracePoint>,
    /// The diagnostics' warnings: those of the method itself from the start, those of its
    /// samples once the trace is complete (so none comes and goes as N grows).
    pub warnings: Vec<String>,
    pub done: bool,
}

/// N = 64, 128, ... doubling below `n`, then `n` itself.
pub fn ladder(n: u64) -> Vec<u64> {
    let mut counts: Vec<u64> = (0..58).map(|k| FIRST_N << k).take_while(|c| *c < n).collect();
    counts.push(n.max(1));
    counts
}

/// One method's trace, with the GPU work behind it.
pub struct MethodTrace {
    pipeline: Arc<IntegrationPipeline>,
    seed: u32,
    n: u64,
    /// Sample counts still to record, smallest first.
    pending: VecDeque<u64>,
    /// Each point a run of its own (grid rules, the grid, stratified and Latin hypercube
    /// points); else prefixes of one.
    separate_runs: bool,
    current: Option<Integrator>,
    pub trace: Trace,
}

impl MethodTrace {
    pub fn new(gpu: &Gpu, method: &Method, n: u64, seed: u32) -> Result<MethodTrace, GpuError> {
        let pipeline = Arc::new(IntegrationPipeline::new(gpu, method)?);
        let model = Plan::new(method, n, DEFAULT_REPLICATES).model;
        let mut warnings = Vec::new();
        warnings.extend(method.uncovered());
        if let Some(mass) = pipeline.pdf_mass
            && (mass - 1.0).abs() > 1e-3
        {
            warnings.push(format!("the pdf integrates to {mass:.4}, not 1: unnormalised"));
        }
        Ok(MethodTrace {
            pipeline,
            seed,
            n,
            pending: ladder(n).into(),
            separate_runs: method.estimator.is_quadrature()
                || matches!(method.sampler, Sampler::Grid | Sampler::Stratified | Sampler::LatinHypercube),
            current: None,
            trace: Trace {
                label: method.label(),
                estimator: method.estimator,
                sampler: method.sampler,
                pdf: method.pdf.as_ref().map(|w| w.name()),
                pdf_scale: method.pdf_scale,
                model,
                points: Vec::new(),
                warnings,
                done: false,
            },
        })
    }

    pub fn method(&self) -> &Method {
        &self.pipeline.method
    }

    /// Samples a second this method's kernel sums, from a run of `n` samples: ready once
    /// the run has been read back (its time then includes the time its driver took to
    /// poll the device).
    pub async fn calibrate(&self, gpu: &Gpu, n: u64) -> Result<f64, GpuError> {
        let plan = Plan::new(&self.pipeline.method, n, DEFAULT_REPLICATES);
        let mut it = Integrator::with_pipeline_async(gpu, self.pipeline.clone(), plan, self.seed).await?;
        let started = web_time::Instant::now();
        it.run(gpu, n, |_, _| {}).await?;
        Ok(it.acc.samples as f64 / started.elapsed().as_secs_f64().max(1e-6))
    }

    /// Samples the whole trace evaluates: one run to N, or a run at every N.
    pub fn total_work(&self) -> u64 {
        if self.separate_runs { ladder(self.n).iter().sum() } else { self.n }
    }

    /// Samples merged so far (of the run in progress, for separate runs).
    pub fn samples(&self) -> u64 {
        self.current.as_ref().map_or(0, |it| it.acc.samples)
    }

    /// Of [`MethodTrace::total_work`], the samples summed so far: the runs recorded and the
    /// one in progress.
    pub fn work_done(&self) -> u64 {
        if self.trace.done {
            return self.total_work();
        }
        let recorded: u64 =
            if self.separate_runs { self.trace.points.iter().map(|p| p.samples).sum() } else { 0 };
        (recorded + self.samples()).min(self.total_work())
    }

    /// Merges what has finished and queues up to `budget` more samples; with `wait`, waits
    /// for the batch in flight. Returns whether the trace goes on.
    pub fn step(&mut self, gpu: &Gpu, budget: u64, wait: bool) -> Result<bool, GpuError> {
        if self.trace.done {
            return Ok(false);
        }
        if self.current.is_none() {
            self.start_next(gpu)?;
            if self.trace.done {
                return Ok(false);
            }
        }
        let it = self.current.as_mut().expect("started");
        it.collect(gpu, wait)?;
        if it.in_flight() == 0 {
            self.record();
        }
        let Some(it) = self.current.as_mut() else {
            // A separate run ended: the next starts on the next call.
            return Ok(!self.trace.done);
        };
        if it.in_flight() == 0 && it.remaining() > 0 {
            // Prefixes stop at the next N to record, so it is recorded exactly there.
            let to_boundary = match self.pending.front() {
                Some(&next) if !self.separate_runs && next > it.next_index => next - it.next_index,
                _ => u64::MAX,
            };
            it.submit(gpu, budget.max(1).min(to_boundary))?;
        }
        Ok(true)
    }

    /// Runs the whole trace, waiting for the GPU.
    pub fn run_to_end(&mut self, gpu: &Gpu) -> Result<(), GpuError> {
        while self.step(gpu, u64::MAX, true)? {}
        Ok(())
    }

    /// Runs the pilot batch of the trace's first run (its shift, which the method's
    /// pipeline keeps for every run after): ready once read back, so that no step after
    /// waits for it (a browser's could not).
    pub async fn prime(&self, gpu: &Gpu) -> Result<(), GpuError> {
        let n = if self.separate_runs { self.pending.front().copied().unwrap_or(self.n) } else { self.n };
        let plan = Plan::new(&self.pipeline.method, n, DEFAULT_REPLICATES);
        Integrator::with_pipeline_async(gpu, self.pipeline.clone(), plan, self.seed).await?;
        Ok(())
    }

    fn start_next(&mut self, gpu: &Gpu) -> Result<(), GpuError> {
        let method = self.pipeline.method.clone();
        let n = if self.separate_runs {
            // Skip counts whose grid is the one already drawn (k^d changes slowly in high d).
            loop {
                let Some(&next) = self.pending.front() else {
                    self.finish();
                    return Ok(());
                };
                let total = Plan::new(&method, next, DEFAULT_REPLICATES).total;
                if self.trace.points.last().is_some_and(|p| p.samples >= total) {
                    self.pending.pop_front();
                    continue;
                }
                break next;
            }
        } else {
            self.n
        };
        let plan = Plan::new(&method, n, DEFAULT_REPLICATES);
        self.current = Some(Integrator::with_pipeline(gpu, self.pipeline.clone(), plan, self.seed)?);
        Ok(())
    }

    /// Records the points the merged samples complete.
    fn record(&mut self) {
        let Some(it) = &self.current else { return };
        let interval = it.acc.interval();
        let point = TracePoint {
            samples: it.acc.samples,
            estimate: interval.estimate,
            half_width: interval.half_width,
        };
        let complete = it.remaining() == 0;
        if self.separate_runs {
            if complete {
                self.trace.points.push(point);
                self.pending.pop_front();
                if self.pending.is_empty() {
                    self.finish();
                } else {
                    self.current = None;
                }
            }
            return;
        }
        while self.pending.front().is_some_and(|&next| point.samples >= next) {
            self.pending.pop_front();
            if self.trace.points.last().is_none_or(|p| p.samples < point.samples) {
                self.trace.points.push(point);
            }
        }
        if complete {
            self.finish();
        }
    }

    fn finish(&mut self) {
        self.trace.done = true;
        // The final run's diagnostics say all the method's own warnings said, and more.
        if let Some(it) = &self.current {
            self.trace.warnings = result(it, 0.0).diagnostics.warnings;
        }
    }
}

/// The traces of every method of an integration, run to the end.
pub fn run_traces(gpu: &Gpu, methods: &[Method], n: u64, seed: u32) -> Result<Vec<Trace>, GpuError> {
    let mut out = Vec::new();
    for method in methods {
        let mut t = MethodTrace::new(gpu, method, n, seed)?;
        t.run_to_end(gpu)?;
        out.push(t.trace);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ladder_doubles_from_64_to_n() {
        assert_eq!(ladder(64), vec![64]);
        assert_eq!(ladder(300), vec![64, 128, 256, 300]);
        assert_eq!(ladder(1 << 10), vec![64, 128, 256, 512, 1024]);
        assert_eq!(ladder(10), vec![10]);
    }
}
