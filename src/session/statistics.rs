//! The figure built from the CPU's copy of the samples, with its statistics: tens of
//! milliseconds at 10^4 samples, so the window builds it on a worker thread (a frame never
//! waits for it) and `render` in place.

use crate::figure::Figure;
use crate::figure::model::GpuInputs;
use crate::scene::Scene;
use crate::stats::suite::Report;
use std::sync::mpsc::{Receiver, TryRecvError};
use std::time::Duration;
use web_time::Instant;

/// A figure built from the first `samples` samples, and what building it cost.
pub(super) struct Built {
    pub(super) figure: Figure,
    pub(super) report: Report,
    pub(super) samples: usize,
    pub(super) cost: Duration,
}

/// Where figures are built: a worker thread, or in place.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Builder {
    Worker,
    InPlace,
}

/// Builds of the figure, at most one at a time.
pub(super) struct Statistics {
    builder: Builder,
    running: Option<(Receiver<Built>, usize)>,
    /// Samples the last build started with (or 0 before any).
    started_with: usize,
    /// When the last build came in and what it cost: while samples arrive, builds are
    /// spaced so that they take at most a fifth of the time (the worker shares the cores
    /// with the rasteriser on a software device).
    last: Option<(Instant, Duration)>,
}

impl Statistics {
    pub(super) fn new(builder: Builder) -> Statistics {
        Statistics { builder, running: None, started_with: 0, last: None }
    }

    pub(super) fn is_running(&self) -> bool {
        self.running.is_some()
    }

    /// Whether `samples` copied samples are more than the last build started with.
    pub(super) fn is_behind(&self, samples: usize) -> bool {
        samples > self.started_with
    }

    /// Starts a build from `samples` if it is behind and none runs, as soon as `final_copy`
    /// (no sample will come) or, while samples arrive, once spaced from the last; returns a
    /// build made in place.
    pub(super) fn start(
        &mut self,
        scene: &Scene,
        samples: &[[f32; 4]],
        inputs: &GpuInputs,
        final_copy: bool,
    ) -> Option<Built> {
        if self.running.is_some() || !self.is_behind(samples.len()) {
            return None;
        }
        let spaced = self.last.is_none_or(|(at, cost)| at.elapsed() >= 4 * cost);
        if !(final_copy || spaced && self.builder == Builder::Worker) {
            return None;
        }
        self.started_with = samples.len();
        match self.builder {
            Builder::InPlace => Some(build(scene, samples, inputs)),
            // A browser has no threads (its sessions build in place).
            #[cfg(target_arch = "wasm32")]
            Builder::Worker => Some(build(scene, samples, inputs)),
            #[cfg(not(target_arch = "wasm32"))]
            Builder::Worker => {
                let (tx, rx) = std::sync::mpsc::channel();
                let (scene, samples, inputs) = (scene.clone(), samples.to_vec(), inputs.clone());
                self.running = Some((rx, samples.len()));
                std::thread::spawn(move || {
                    let _ = tx.send(build(&scene, &samples, &inputs));
                });
                None
            }
        }
    }

    /// The build that has finished, if one has; an error if its worker stopped.
    pub(super) fn finished(&mut self) -> Result<Option<Built>, String> {
        let Some((rx, _)) = &self.running else { return Ok(None) };
        match rx.try_recv() {
            Ok(built) => {
                self.running = None;
                self.last = Some((Instant::now(), built.cost));
                Ok(Some(built))
            }
            Err(TryRecvError::Empty) => Ok(None),
            Err(TryRecvError::Disconnected) => {
                self.running = None;
                Err("the statistics could not be rebuilt: their worker stopped".into())
            }
        }
    }

    /// Forgets the builds so far (their inputs changed): the next starts at once, and one
    /// running now is never taken in.
    pub(super) fn restart(&mut self) {
        self.running = None;
        self.started_with = 0;
        self.last = None;
    }

    /// Records a build made in place.
    pub(super) fn record(&mut self, built: &Built) {
        self.last = Some((Instant::now(), built.cost));
    }
}

pub(super) fn build(scene: &Scene, samples: &[[f32; 4]], inputs: &GpuInputs) -> Built {
    let start = Instant::now();
    let (figure, report) = Figure::new(scene, samples, inputs);
    Built { figure, report, samples: samples.len(), cost: start.elapsed() }
}
