//! The live state of the window's scene: its GPU samples, histogram and CPU copy, the
//! figure rebuilt from them on a worker, and the integrations advancing a batch a frame.

use crate::figure::Figure;
use crate::gpu::sampling::{SampleBuffer, SamplePipeline};
use crate::scene::Scene;

/// Samples copied to the CPU for the statistics and the views drawn on the CPU; the
/// points and the histogram of the warp's samples come from the GPU for every sample.
pub(super) const CPU_SAMPLES: u32 = 1 << 16;

/// The sampled state of the current scene: the GPU buffer the points are drawn from, the
/// histogram binned on the GPU, and a CPU copy of the first samples for the statistics.
pub(super) struct Live {
    pub(super) scene: Scene,
    pub(super) pipeline: SamplePipeline,
    pub(super) buffer: SampleBuffer,
    pub(super) count: u32,
    pub(super) cpu: Vec<[f32; 4]>,
    pub(super) histogram: Option<crate::gpu::histogram::GpuHistogram>,
    /// The last counts read back from `histogram`, and the samples they hold.
    pub(super) counts: Option<(crate::gpu::histogram::HistogramCounts, u64)>,
    pub(super) figure: Figure,
    /// Panels of `figure` built from the scene (the integration charts follow them).
    pub(super) scene_panels: usize,
    /// The warnings of `figure` built from the scene (the integrations' follow them).
    pub(super) scene_warnings: Vec<String>,
    pub(super) slots: Vec<usize>,
    pub(super) stale_frames: u32,
    /// The figure being rebuilt from the CPU samples on a worker thread (its statistics
    /// take tens of milliseconds at 10^4 samples: a frame never waits for them), with the
    /// samples it holds, and whether samples came since it started.
    pub(super) rebuild: Option<(std::sync::mpsc::Receiver<(Figure, std::time::Duration)>, usize)>,
    pub(super) rebuild_wanted: bool,
    /// The CPU samples `figure`'s statistics hold.
    pub(super) figure_samples: usize,
    /// When the last rebuild came in and what it cost: while samples arrive, rebuilds are
    /// spaced so that they take at most a fifth of the time (the worker shares the cores
    /// with the rasteriser on a software device).
    pub(super) rebuilt: Option<(std::time::Instant, std::time::Duration)>,
    /// The scene's integrations, advancing a batch a frame while they have samples left.
    pub(super) integrations: Vec<LiveIntegration>,
    /// What the GPU computed for the scene's views as it started (the ladder, the
    /// dimensions chart).
    pub(super) views: crate::figure::model::GpuInputs,
}

impl Live {
    /// Redraws the integration charts (the figure's last panels) and their warnings from
    /// the traces so far, with the function `render` uses.
    pub(super) fn refresh_integration_panels(&mut self) {
        let Some(spec) = &self.scene.integration else { return };
        let traces: Vec<_> = self.integrations.iter().map(|li| li.trace.trace.clone()).collect();
        self.figure.panels.truncate(self.scene_panels);
        self.figure
            .panels
            .extend(crate::figure::model::integration_panels(spec.integrand.reference(), &traces));
        self.figure.warnings = self.scene_warnings.clone();
        self.figure.warnings.extend(crate::figure::model::trace_warnings(&traces));
    }

    /// Takes in a rebuilt figure if one is done (its integration charts redrawn), and
    /// starts the next rebuild if samples came since; returns whether a figure came in.
    pub(super) fn rebuild_figure(&mut self) -> bool {
        let done = match &self.rebuild {
            Some((rx, samples)) => match rx.try_recv() {
                Ok((figure, cost)) => Some(Some((figure, cost, *samples))),
                Err(std::sync::mpsc::TryRecvError::Empty) => None,
                // The worker panicked: the figure stays as it was, and says so.
                Err(std::sync::mpsc::TryRecvError::Disconnected) => {
                    let warning = "the statistics could not be rebuilt: their worker stopped".to_string();
                    self.figure.warnings.push(warning.clone());
                    self.scene_warnings.push(warning);
                    Some(None)
                }
            },
            None => None,
        };
        let mut arrived = false;
        if let Some(result) = done {
            self.rebuild = None;
            if let Some((figure, cost, samples)) = result {
                self.rebuilt = Some((std::time::Instant::now(), cost));
                self.figure_samples = samples;
                self.figure = figure;
                self.scene_warnings = self.figure.warnings.clone();
                self.refresh_integration_panels();
                if samples < self.count as usize {
                    let s = &self.scene;
                    self.figure.footer = format!(
                        "{}  ·  N = {} on the GPU, statistics on the first {samples}  ·  seed {}  ·  sampler {}",
                        s.warp.describe(),
                        self.count,
                        s.seed,
                        s.sampler.name()
                    );
                }
                arrived = true;
            }
        }
        let sampling = self.count < self.scene.n as u32;
        let spaced = self.rebuilt.is_none_or(|(at, cost)| at.elapsed() >= 4 * cost);
        if self.rebuild_wanted && self.rebuild.is_none() && (spaced || !sampling) {
            self.rebuild_wanted = false;
            let (tx, rx) = std::sync::mpsc::channel();
            let (scene, cpu, views) = (self.scene.clone(), self.cpu.clone(), self.views.clone());
            self.rebuild = Some((rx, cpu.len()));
            std::thread::spawn(move || {
                let start = std::time::Instant::now();
                let figure = Figure::new(&scene, &cpu, &views).0;
                let _ = tx.send((figure, start.elapsed()));
            });
        }
        arrived
    }

    /// Whether the GPU histogram holds samples its last counts read back do not.
    pub(super) fn counts_pending(&self) -> bool {
        self.histogram.is_some() && self.counts.as_ref().is_none_or(|(_, binned)| *binned < self.count as u64)
    }
}

/// One method of an integration scene, traced on the GPU a batch a frame.
pub(super) struct LiveIntegration {
    pub(super) trace: crate::integrate::trace::MethodTrace,
    /// Samples a batch takes at most: its share of a frame's GPU time.
    pub(super) batch: u64,
    /// Samples a frame advances at speed 1: the whole trace in about FRAMES_TO_TRACE frames,
    /// so its points arrive one by one on the projector.
    pub(super) pace: u64,
}

/// Frames a trace takes at speed 1 (about four seconds).
pub(super) const FRAMES_TO_TRACE: u64 = 120;
