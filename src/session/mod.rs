//! The live state of one scene, and the one path from a scene to its figure: the samples
//! on the GPU with their histogram binned there, a CPU copy of the first samples for the
//! statistics, the integrations' traces, and the figure composed from them. The window
//! advances a session a frame at a time; `render` advances one until it settles and draws
//! the same figure. A step never waits for the GPU unless asked to: reads are mapped and
//! taken in when they have arrived.

mod copy;
mod integrations;
pub mod render;
mod statistics;

pub use crate::figure::views::Ladders;
pub use copy::CPU_SAMPLES;
pub use integrations::{FRAMES_TO_TRACE, LiveIntegration};
pub use render::{RenderedFigure, render_scene, render_session};

use crate::figure::model::{
    Panel, chi_square_text, fill_caption, integration_panels, p_text, trace_warnings,
};
use crate::figure::views::{self, GpuInputs, Preparation};
use crate::figure::{Figure, FigureError};
use crate::gpu::histogram::{GpuHistogram, HistogramCounts};
use crate::gpu::sampling::SampleKernel;
use crate::gpu::sampling::{Batch, OFFSET_ALIGNMENT, SampleBuffer, SamplePipeline, max_batch};
use crate::gpu::{Gpu, GpuError};
use crate::scene::Scene;
use crate::stats::suite::Report;
use copy::SampleCopy;
use statistics::{Builder, Built, Statistics};
use std::pin::Pin;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// How far a step advances a session.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pace {
    /// Samples a step adds at most.
    pub samples: u32,
    /// The integrations' speed, or None to run them unpaced, each batch waited for.
    pub integration_speed: Option<f32>,
    /// Wait for every read submitted (the headless path; a window never waits).
    pub wait: bool,
}

impl Pace {
    /// As fast as the GPU goes, waiting for it: `render`.
    pub const SETTLE: Pace = Pace { samples: u32::MAX, integration_speed: None, wait: true };

    /// As fast as the GPU goes, nothing waited for: a page that settles a scene offscreen.
    pub const UNPACED: Pace = Pace { samples: u32::MAX, integration_speed: None, wait: false };

    /// A window's frame: `samples` more, integrations at `speed`, nothing waited for.
    pub fn frame(samples: u32, speed: f32) -> Pace {
        Pace { samples, integration_speed: Some(speed), wait: false }
    }
}

/// One scene being sampled, binned, integrated and drawn.
pub struct Session {
    scene: Scene,
    pipeline: SamplePipeline,
    buffer: SampleBuffer,
    count: u32,
    histogram: Option<GpuHistogram>,
    /// The last counts read back from `histogram`, and the samples they hold.
    counts: Option<(HistogramCounts, u64)>,
    copy: SampleCopy,
    statistics: Statistics,
    integrations: Vec<LiveIntegration>,
    inputs: GpuInputs,
    /// What the views' GPU work and the integrations' set-up have sent, while they run.
    preparing: Option<std::sync::mpsc::Receiver<Result<Ready, FigureError>>>,
    /// That work, where the session's steps drive it (else a worker thread does).
    polled: Option<Pin<Box<dyn Future<Output = ()> + Send>>>,
    /// A preparation's error, kept for `settled` to return (a window shows it instead).
    failure: Option<FigureError>,
    /// Set when the session is dropped: its worker stops.
    stop: Arc<AtomicBool>,
    /// The worker, until it starts: on the second step, once the first frame is on its way
    /// (a device runs one queue: the worker's first dispatch would hold the frame back).
    worker: Option<Box<dyn FnOnce() + Send>>,
    steps: u64,
    /// Sampling stopped on an error (a window's; `render` returns it).
    halted: bool,
    /// Whether the views' GPU work, and the integrations, are still to come from it.
    inputs_pending: bool,
    integrations_pending: bool,
    /// The figure of the CPU copy (or of no samples, before the first arrive), with its
    /// report and the samples it holds.
    built: Built,
    /// `built` with what the GPU reduced since: the histogram of every sample, the
    /// integrations' charts, the footer.
    figure: Figure,
    /// A problem met while stepping, shown with the figure.
    trouble: Vec<String>,
}

impl Session {
    /// Starts `scene` (realised) from sample 0: its pipelines and buffers, and what its
    /// views prepare on the GPU, a future that never waits. A native window's session
    /// (`background`) runs that future and builds its figures on worker threads, so its
    /// first frame never waits for them; `render`'s session, and a browser's (which has no
    /// threads), drive the future at each step and build in place.
    pub fn new(gpu: &Gpu, scene: Scene, ladders: &Ladders, background: bool) -> Result<Session, FigureError> {
        Session::new_with(gpu, scene, ladders, background, background)
    }

    /// [`Session::new`], its integrations `paced` (calibrated for a window's frames) or not
    /// (run as fast as the GPU goes, as `render` runs them). In a browser the background is
    /// the page's event loop: the preparation is a task of its own, woken as each read
    /// arrives.
    pub fn new_with(
        gpu: &Gpu,
        scene: Scene,
        ladders: &Ladders,
        background: bool,
        paced: bool,
    ) -> Result<Session, FigureError> {
        let layout = crate::gpu::sampling::SampleLayout::for_views(&scene.warp);
        let most = (gpu.limits.max_storage_buffer_binding_size / layout.bytes())
            .min(crate::scene::MAX_SCENE_SAMPLES);
        let n = u32::try_from(scene.n)
            .ok()
            .filter(|n| *n as u64 <= most)
            .ok_or_else(|| FigureError::TooManySamples { n: scene.n, adapter: gpu.describe(), most })?;
        let pipeline = SamplePipeline::new(gpu, SampleKernel::for_views(&scene.warp, scene.sampler))?;
        let buffer = SampleBuffer::with_layout(gpu, n, pipeline.layout);
        // A window's first frame waits for none of the views' GPU work, the integrations'
        // pipelines or their calibration: a worker does them.
        // The integrations come first, so they run while the views' work goes on.
        // The work stops early once the session is dropped (a slide left quickly).
        let stop = Arc::new(AtomicBool::new(false));
        let (tx, rx) = std::sync::mpsc::channel();
        let (to_prepare, ladders, stopped, device) =
            (scene.clone(), ladders.clone(), stop.clone(), gpu.clone());
        let preparation = async move {
            let p = Preparation { gpu: &device, ladders: &ladders, stop: &stopped };
            let integrations = set_up_integrations(&to_prepare, &p, paced).await;
            if tx.send(integrations.map(Ready::Integrations)).is_ok() {
                let _ = tx.send(GpuInputs::prepare(&to_prepare, &p).await.map(Ready::Inputs));
            }
        };
        let on_worker = background && cfg!(not(target_arch = "wasm32"));
        #[cfg(target_arch = "wasm32")]
        let preparation = if background {
            wasm_bindgen_futures::spawn_local(preparation);
            None
        } else {
            Some(preparation)
        };
        #[cfg(not(target_arch = "wasm32"))]
        let preparation = Some(preparation);
        type Polled = Pin<Box<dyn Future<Output = ()> + Send>>;
        type Worker = Box<dyn FnOnce() + Send>;
        let (polled, worker): (Option<Polled>, Option<Worker>) = match preparation {
            Some(preparation) if on_worker => {
                let device = gpu.clone();
                let run = move || {
                    let _ = device.block_on(async move {
                        preparation.await;
                        Ok::<(), GpuError>(())
                    });
                };
                (None, Some(Box::new(run)))
            }
            Some(preparation) => (Some(Box::pin(preparation)), None),
            None => (None, None),
        };
        let inputs = GpuInputs::pending(&scene);
        let built = statistics::build(&scene, &[], &inputs);
        // The warp's own samples are binned on the GPU, every one, where a view draws them.
        let histogram = if scene.views.iter().any(|v| views::of(*v).bins_samples(&scene)) {
            let (lo, hi) = scene.warp.domain().display_range();
            let bins = crate::figure::model::MAX_HISTOGRAM_BINS as u32;
            Some(GpuHistogram::new(gpu, lo as f32, hi as f32, bins)?)
        } else {
            None
        };
        let builder = if on_worker { Builder::Worker } else { Builder::InPlace };
        let mut session = Session {
            copy: SampleCopy::new(n, pipeline.layout),
            scene,
            pipeline,
            buffer,
            count: 0,
            histogram,
            counts: None,
            statistics: Statistics::new(builder),
            integrations: Vec::new(),
            inputs,
            stop,
            worker,
            steps: 0,
            halted: false,
            inputs_pending: true,
            integrations_pending: true,
            preparing: Some(rx),
            polled,
            failure: None,
            figure: built.figure.clone(),
            built,
            trouble: Vec::new(),
        };
        session.compose();
        Ok(session)
    }

    /// Starts `scene` and runs it to its settled state, waiting for the GPU (which a
    /// browser cannot: there it is [`GpuError::WouldBlock`] at once).
    pub fn settled(gpu: &Gpu, scene: Scene) -> Result<Session, FigureError> {
        let mut session = Session::new(gpu, scene, &Ladders::default(), false)?;
        session.settle(gpu, |_, _| {})?;
        Ok(session)
    }

    /// Steps the session, waiting for the GPU, until it settles, telling `progress` its
    /// [`Session::progress`] after each step.
    pub fn settle(&mut self, gpu: &Gpu, mut progress: impl FnMut(u64, u64)) -> Result<(), FigureError> {
        if cfg!(target_arch = "wasm32") {
            return Err(GpuError::WouldBlock.into());
        }
        while self.step(gpu, Pace::SETTLE)? {
            if let Some(e) = self.failure.take() {
                return Err(e);
            }
            let (done, total) = self.progress();
            progress(done, total);
        }
        match self.failure.take() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    /// The work a settled session will have done, as (done, total) samples: the scene's
    /// own and every integration's (the views' preparations are not counted).
    pub fn progress(&self) -> (u64, u64) {
        let start = (self.count as u64, self.scene.n);
        self.integrations
            .iter()
            .fold(start, |(done, total), li| (done + li.trace.work_done(), total + li.trace.total_work()))
    }

    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The figure as it stands.
    pub fn figure(&self) -> &Figure {
        &self.figure
    }

    /// The figure, for what the window sets on it as it draws (the deck's title, the orbit).
    pub fn figure_mut(&mut self) -> &mut Figure {
        &mut self.figure
    }

    /// The statistics of the samples the figure holds.
    pub fn report(&self) -> &Report {
        &self.built.report
    }

    /// The buffer the samples are drawn from.
    pub fn buffer(&self) -> &SampleBuffer {
        &self.buffer
    }

    /// Samples drawn so far.
    pub fn count(&self) -> u32 {
        self.count
    }

    pub fn integrations(&self) -> &[LiveIntegration] {
        &self.integrations
    }

    /// `caption` with the numbers it quotes from this session's integrations filled in
    /// ([`fill_caption`]): a deck's caption for the slide this session shows.
    pub fn fill_caption(&self, caption: &str) -> String {
        let Some(spec) = &self.scene.integration else { return caption.to_string() };
        let traces: Vec<_> = self.integrations.iter().map(|li| li.trace.trace.clone()).collect();
        fill_caption(caption, spec.integrand.reference(), &traces)
    }

    /// Whether the views' GPU work or the integrations' set-up is still under way.
    pub fn is_preparing(&self) -> bool {
        self.inputs_pending || self.integrations_pending
    }

    /// Whether samples, counts, copies, statistics or integrations are still to come.
    pub fn is_busy(&self) -> bool {
        let sampling = !self.halted
            && (self.count < self.scene.n as u32
                || self.counts_pending()
                || !self.copy.is_complete()
                || self.statistics.is_running()
                || self.statistics.is_behind(self.copy.samples.len()));
        self.inputs_pending
            || self.integrations_pending
            || sampling
            || self.integrations.iter().any(|li| !li.trace.trace.done)
    }

    /// Advances the session by `pace` (nothing new sampled or integrated while `paused`)
    /// and takes in whatever the GPU and the worker have finished; returns whether it is
    /// still busy.
    pub fn step_paused(&mut self, gpu: &Gpu, pace: Pace, paused: bool) -> Result<bool, GpuError> {
        self.steps += 1;
        if self.steps >= 2
            && let Some(worker) = self.worker.take()
        {
            #[cfg(not(target_arch = "wasm32"))]
            std::thread::spawn(worker);
            #[cfg(target_arch = "wasm32")]
            let _ = worker;
        }
        self.drive_preparation(gpu, pace.wait);
        let mut changed = self.take_in_inputs(pace.wait);
        if !self.halted {
            let sampled = (|| -> Result<bool, GpuError> {
                let mut changed = !paused && self.sample(gpu, pace.samples)?;
                changed |= self.copy.collect(gpu, pace.wait)?;
                changed |= self.take_in_statistics();
                Ok(changed | self.read_counts(gpu, pace.wait)?)
            })();
            match sampled {
                Ok(c) => changed |= c,
                // Settling, the error is the caller's; a window shows it with the figure
                // and stops sampling (its samples no longer add up).
                Err(e) if pace.wait => return Err(e),
                Err(e) => {
                    self.trouble.push(format!("sampling stopped: {e}"));
                    self.halted = true;
                    changed = true;
                }
            }
        }
        if !paused {
            for li in &mut self.integrations {
                let (before, was_done) = (li.trace.trace.points.len(), li.trace.trace.done);
                if let Err(e) = li.step(gpu, pace.integration_speed, pace.wait) {
                    if pace.wait {
                        return Err(e);
                    }
                    self.trouble.push(format!("{}: {e}", li.trace.trace.label));
                    li.trace.trace.done = true;
                }
                changed |= li.trace.trace.points.len() != before || li.trace.trace.done != was_done;
            }
        }
        if changed {
            self.compose();
        }
        Ok(self.is_busy())
    }

    /// [`Session::step_paused`], not paused.
    pub fn step(&mut self, gpu: &Gpu, pace: Pace) -> Result<bool, GpuError> {
        self.step_paused(gpu, pace, false)
    }

    /// Adds up to `most` samples (at least a batch's alignment), binned into the GPU
    /// histogram and copied for the CPU in the same submissions.
    fn sample(&mut self, gpu: &Gpu, most: u32) -> Result<bool, GpuError> {
        let n = self.scene.n as u32;
        if self.count >= n {
            return Ok(false);
        }
        let batch = most.max(OFFSET_ALIGNMENT).min(n - self.count);
        let batch = if self.count + batch < n { batch / OFFSET_ALIGNMENT * OFFSET_ALIGNMENT } else { batch };
        let chunk = max_batch(gpu) / OFFSET_ALIGNMENT * OFFSET_ALIGNMENT;
        let end = self.count + batch;
        gpu.checked(|| {
            // A submission a chunk: the pipeline's parameters are one buffer, which the
            // queue writes before the submission runs.
            let mut first = self.count;
            while first < end {
                let mut encoder = gpu.device.create_command_encoder(&Default::default());
                let count = chunk.min(end - first);
                let b = Batch { first: first as u64, count, total: n as u64, seed: self.scene.seed };
                self.pipeline.encode_at(gpu, &mut encoder, &self.buffer, first, b);
                if let Some(h) = self.histogram.as_mut() {
                    h.add(gpu, &mut encoder, &self.buffer, first, count);
                }
                self.copy.encode(gpu, &mut encoder, &self.buffer, first, count);
                first += count;
                let read =
                    first >= end && self.histogram.as_mut().is_some_and(|h| h.encode_read(&mut encoder));
                gpu.queue.submit([encoder.finish()]);
                self.copy.submitted();
                if read && let Some(h) = self.histogram.as_mut() {
                    h.start_read();
                }
            }
        })
        // The batch was submitted even where the device refused it: counted, so the copy
        // and the histogram stay in step with the count.
        .inspect_err(|_| self.count = end)?;
        self.count = end;
        Ok(true)
    }

    /// Advances the preparation where the steps drive it: the device polled and the future
    /// polled once; with `wait` (natively), until it is done.
    fn drive_preparation(&mut self, gpu: &Gpu, wait: bool) {
        let Some(future) = self.polled.as_mut() else { return };
        let mut cx = std::task::Context::from_waker(std::task::Waker::noop());
        loop {
            gpu.poll();
            if future.as_mut().poll(&mut cx).is_ready() {
                self.polled = None;
                return;
            }
            if !wait || cfg!(target_arch = "wasm32") {
                return;
            }
            std::thread::sleep(std::time::Duration::from_micros(50));
        }
    }

    /// Takes in what the preparation has set up: the integrations, then what the views
    /// prepared (the figure is built again with it). Its error is kept for `settled` to
    /// return where `settling`, else shown with the figure.
    fn take_in_inputs(&mut self, settling: bool) -> bool {
        let Some(rx) = &self.preparing else { return false };
        let mut arrived = Vec::new();
        let stopped = loop {
            match rx.try_recv() {
                Ok(message) => arrived.push(message),
                Err(std::sync::mpsc::TryRecvError::Empty) => break false,
                Err(std::sync::mpsc::TryRecvError::Disconnected) => break true,
            }
        };
        let changed = !arrived.is_empty() || stopped;
        for message in arrived {
            match message {
                Ok(Ready::Integrations(integrations)) => {
                    self.integrations = integrations;
                    self.integrations_pending = false;
                }
                Ok(Ready::Inputs(inputs)) => self.use_inputs(inputs),
                Err(e) if settling => self.failure = Some(e),
                Err(e) => self.trouble.push(e.to_string()),
            }
        }
        if stopped {
            self.preparing = None;
            if self.inputs_pending || self.integrations_pending {
                if self.trouble.is_empty() && self.failure.is_none() {
                    self.trouble.push("the views' GPU work stopped before it was done".into());
                }
                self.integrations_pending = false;
                self.use_inputs(GpuInputs::default());
            }
        }
        changed
    }

    fn use_inputs(&mut self, inputs: GpuInputs) {
        self.inputs_pending = false;
        // Views that prepare nothing drew their panels already.
        if self.inputs.waiting_for().is_empty() {
            return;
        }
        self.inputs = inputs;
        self.statistics.restart();
        // The copy so far is built again at once (no copy yet, as while paused: in place).
        if self.copy.samples.is_empty() {
            self.built = statistics::build(&self.scene, &[], &self.inputs);
        } else if let Some(built) = self.statistics.start(&self.scene, &self.copy.samples, &self.inputs, true)
        {
            self.built = built;
        }
    }

    /// Takes in a finished build of the figure, and starts the next if samples came since.
    fn take_in_statistics(&mut self) -> bool {
        let mut arrived = match self.statistics.finished() {
            Ok(Some(built)) => {
                self.built = built;
                true
            }
            Ok(None) => false,
            Err(e) => {
                self.trouble.push(e);
                true
            }
        };
        let final_copy = self.copy.is_complete();
        if let Some(built) = self.statistics.start(&self.scene, &self.copy.samples, &self.inputs, final_copy)
        {
            self.statistics.record(&built);
            self.built = built;
            arrived = true;
        }
        arrived
    }

    /// Whether the GPU histogram holds samples its last counts read back do not.
    fn counts_pending(&self) -> bool {
        self.histogram.is_some() && self.counts.as_ref().is_none_or(|(_, binned)| *binned < self.count as u64)
    }

    /// Takes in histogram counts that have arrived (with `wait`, those submitted), and
    /// asks again when samples are binned that no read holds.
    fn read_counts(&mut self, gpu: &Gpu, wait: bool) -> Result<bool, GpuError> {
        let Some(h) = self.histogram.as_mut() else { return Ok(false) };
        let mut arrived = false;
        if let Some(counts) = h.try_read(gpu, wait)? {
            self.counts = Some(counts);
            arrived = true;
        }
        if self.counts_pending()
            && let Some(h) = self.histogram.as_mut()
        {
            let mut encoder = gpu.device.create_command_encoder(&Default::default());
            if h.encode_read(&mut encoder) {
                gpu.queue.submit([encoder.finish()]);
                h.start_read();
            }
        }
        Ok(arrived)
    }

    /// The figure: the build of the CPU copy, its histograms redrawn from the GPU's counts
    /// of every sample, the points drawn so far, the integrations' charts, and the footer.
    fn compose(&mut self) {
        let mut figure = self.built.figure.clone();
        let scene = &self.scene;
        let gpu_test = self
            .counts
            .as_ref()
            .and_then(|(counts, binned)| figure.use_gpu_histogram(scene, counts).map(|test| (test, *binned)));
        for panel in &mut figure.panels {
            if let Panel::Points(p) = panel {
                p.count = self.count;
            }
        }
        if let Some(spec) = &scene.integration {
            let traces: Vec<_> = self.integrations.iter().map(|li| li.trace.trace.clone()).collect();
            figure.panels.extend(integration_panels(spec.integrand.reference(), &traces));
            figure.warnings.extend(trace_warnings(&traces));
            figure.caption = fill_caption(&figure.caption, spec.integrand.reference(), &traces);
        }
        figure.warnings.extend(self.trouble.iter().cloned());
        let n = scene.n as u32;
        let drawn =
            if self.count < n { format!("N = {} of {n}, sampling", self.count) } else { format!("N = {n}") };
        let held = self.built.samples;
        let independent = scene.sampler.is_independent();
        let test = match &gpu_test {
            Some((test, binned)) if independent => {
                let of = if *binned == self.count as u64 { "all N".to_string() } else { format!("{binned}") };
                match &test.failure {
                    Some(f) => format!("chi-square: {f}"),
                    None => format!("chi-square of {of}: {}", p_text(test.p_value, test.dof)),
                }
            }
            _ => chi_square_text(&self.built.report, scene.sampler, held),
        };
        let others = if gpu_test.is_some() && independent { "other tests" } else { "statistics" };
        let waiting = self.inputs.waiting_for();
        let waiting = if waiting.is_empty() {
            String::new()
        } else {
            format!("{} on the GPU...  ·  ", waiting.join(", "))
        };
        let statistics = if !views::draw_samples(scene) || held == self.count as usize {
            String::new()
        } else if held == 0 {
            "  ·  statistics as samples arrive".to_string()
        } else {
            format!("  ·  {others} on the first {held}")
        };
        figure.footer = match &scene.integration {
            // A figure that draws none of its samples names what it integrates, and the seed
            // only where a method is random.
            Some(spec) if !views::draw_samples(scene) => {
                let seeded = spec.methods.iter().any(|m| !m.estimator.is_quadrature());
                let seed = if seeded { format!("  ·  seed {}", scene.seed) } else { String::new() };
                format!("{waiting}f = {}{seed}  ·  warpscope {}", spec.integrand.formula(), crate::VERSION)
            }
            _ => {
                let test = if views::draw_samples(scene) { format!("  ·  {test}") } else { String::new() };
                format!(
                    "{waiting}{}  ·  {drawn}, seed {}, {}{test}{statistics}  ·  warpscope {}",
                    scene.warp.describe(),
                    scene.seed,
                    scene.sampler.name(),
                    crate::VERSION,
                )
            }
        };
        self.figure = figure;
    }
}

impl Drop for Session {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
    }
}

/// What a session's worker sends as it is done with it.
enum Ready {
    Integrations(Vec<LiveIntegration>),
    Inputs(GpuInputs),
}

/// `scene`'s integrations, each method's pipeline built (and, to be paced, its throughput
/// measured): ready once the calibration runs have been read back.
async fn set_up_integrations(
    scene: &Scene,
    p: &Preparation<'_>,
    paced: bool,
) -> Result<Vec<LiveIntegration>, FigureError> {
    let mut integrations = Vec::new();
    if let Some(spec) = &scene.integration {
        for method in &spec.methods {
            if p.is_stopped() {
                return Err(FigureError::Stopped);
            }
            let mut li = LiveIntegration::new(p.gpu, method, spec.samples, scene.seed, spec.methods.len())?;
            if paced {
                li.calibrate(p.gpu).await?;
            } else {
                li.trace.prime(p.gpu).await?;
            }
            integrations.push(li);
        }
    }
    Ok(integrations)
}
