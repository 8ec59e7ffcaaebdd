//! An integration scene's methods, traced on the GPU a batch a step: paced so a trace
//! fills over a few seconds in the window, run as fast as the GPU goes to settle.

use crate::gpu::{Gpu, GpuError};
use crate::integrate::method::Method;
use crate::integrate::trace::{FIRST_N, MethodTrace};

/// GPU time a frame gives the scene's integrations, all methods together: each batch is
/// sized from its method's throughput, measured as the session starts (the best of a few
/// runs waited for, after one that compiles the kernel), so a long integration never holds
/// the GPU (on a software rasteriser, the CPU) longer than a frame can spare.
const INTEGRATION_SECONDS_PER_FRAME: f64 = 0.003;
const CALIBRATION_BATCH: u64 = 1 << 16;
const CALIBRATION_RUNS: usize = 3;
const MIN_INTEGRATION_BATCH: u64 = 1024;
const MAX_INTEGRATION_BATCH: u64 = 1 << 28;

/// Frames a trace takes at speed 1 (about four seconds).
pub const FRAMES_TO_TRACE: u64 = 120;

/// One method of an integration scene and its trace.
pub struct LiveIntegration {
    pub trace: MethodTrace,
    /// Samples a paced batch takes at most (its share of a frame's GPU time), measured as
    /// the session starts (else on the first paced step).
    pub batch: Option<u64>,
    /// Samples a paced step advances at speed 1: the whole trace in about
    /// [`FRAMES_TO_TRACE`] steps, so its points arrive one by one on the projector.
    pub pace: u64,
    /// The frame's share of GPU time this method takes.
    share: f64,
}

impl LiveIntegration {
    pub(super) fn new(
        gpu: &Gpu,
        method: &Method,
        n: u64,
        seed: u32,
        methods: usize,
    ) -> Result<Self, GpuError> {
        let trace = MethodTrace::new(gpu, method, n, seed)?;
        let pace = (trace.total_work() / FRAMES_TO_TRACE).max(FIRST_N);
        let share = INTEGRATION_SECONDS_PER_FRAME / methods.max(1) as f64;
        Ok(LiveIntegration { trace, batch: None, pace, share })
    }

    /// Measures the method's throughput on a run waited for, and sizes its paced batches
    /// from it.
    pub(super) async fn calibrate(&mut self, gpu: &Gpu) -> Result<u64, GpuError> {
        // A first run compiles the kernel for the device (a software device's JIT): timed,
        // it would make the method look slow. Of the timed runs the fastest counts: a
        // software device shares its cores with the window's drawing.
        self.trace.calibrate(gpu, CALIBRATION_BATCH / 16).await?;
        let mut rate = 0.0f64;
        for _ in 0..CALIBRATION_RUNS {
            rate = rate.max(self.trace.calibrate(gpu, CALIBRATION_BATCH).await?);
        }
        let batch = ((rate * self.share) as u64).clamp(MIN_INTEGRATION_BATCH, MAX_INTEGRATION_BATCH);
        Ok(*self.batch.insert(batch))
    }

    /// Advances the trace: paced at `speed` (batches sized from a calibration run made on
    /// the first such step), or unpaced, each batch waited for where `wait` (else taken in
    /// once it has arrived). Returns whether it goes on.
    pub(super) fn step(&mut self, gpu: &Gpu, paced: Option<f32>, wait: bool) -> Result<bool, GpuError> {
        match paced {
            Some(speed) => {
                let batch = match self.batch {
                    Some(b) => b,
                    None => gpu.block_on(self.calibrate(gpu))?,
                };
                let budget = batch.min((self.pace as f64 * speed as f64) as u64);
                self.trace.step(gpu, budget, false)
            }
            None => self.trace.step(gpu, u64::MAX, wait),
        }
    }
}
