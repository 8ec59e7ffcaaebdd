//! The CPU's copy of a scene's first samples, for the statistics and the views drawn on the
//! CPU: copied in the submission that samples them and mapped without waiting.

use crate::gpu::readback::PendingMap;
use crate::gpu::sampling::{SampleBuffer, SampleLayout};
use crate::gpu::{Gpu, GpuError};
use std::collections::VecDeque;

/// Samples copied to the CPU at most: the statistics and the CPU-drawn views hold the
/// first this many; the points and the histogram of the warp's samples come from the GPU
/// for every sample.
pub const CPU_SAMPLES: u32 = 1 << 16;

/// The first `wanted` samples of a run on their way to the CPU, batch by batch.
pub(super) struct SampleCopy {
    wanted: u32,
    layout: SampleLayout,
    /// Samples arrived, in order.
    pub(super) samples: Vec<[f32; 4]>,
    /// Copies submitted and not yet read, oldest first.
    in_flight: VecDeque<PendingMap>,
    /// Copies encoded but not yet submitted (mapped once the submission is made).
    encoded: Vec<wgpu::Buffer>,
    /// Samples copied or on their way.
    requested: u32,
}

impl SampleCopy {
    pub(super) fn new(n: u32, layout: SampleLayout) -> SampleCopy {
        SampleCopy {
            wanted: n.min(CPU_SAMPLES),
            layout,
            samples: Vec::new(),
            in_flight: VecDeque::new(),
            encoded: Vec::new(),
            requested: 0,
        }
    }

    /// Copies what the copy wants of samples `first .. first + count` (just sampled) into a
    /// staging buffer; [`SampleCopy::submitted`] maps it once the encoder is submitted.
    pub(super) fn encode(
        &mut self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        samples: &SampleBuffer,
        first: u32,
        count: u32,
    ) {
        debug_assert!(first >= self.wanted || first == self.requested, "batches are copied in order");
        let end = (first + count).min(self.wanted);
        if first >= end {
            return;
        }
        let bytes = (end - first) as u64 * self.layout.bytes();
        let staging = crate::gpu::readback::staging_buffer(gpu, "sample copy", bytes);
        encoder.copy_buffer_to_buffer(
            &samples.buffer,
            first as u64 * self.layout.bytes(),
            &staging,
            0,
            bytes,
        );
        self.encoded.push(staging);
        self.requested = end;
    }

    /// Starts mapping the copies of the submission just made.
    pub(super) fn submitted(&mut self) {
        for staging in self.encoded.drain(..) {
            self.in_flight.push_back(PendingMap::once(staging));
        }
    }

    /// Takes in the copies that have arrived (with `wait`, every one submitted); returns
    /// whether samples came.
    pub(super) fn collect(&mut self, gpu: &Gpu, wait: bool) -> Result<bool, GpuError> {
        let mut arrived = false;
        if !self.in_flight.is_empty() {
            let _ = gpu.device.poll(wgpu::PollType::Poll);
        }
        while let Some(front) = self.in_flight.front() {
            if !front.is_done() {
                if !wait {
                    break;
                }
                // A browser cannot wait: the copy stays queued for a later step.
                if cfg!(target_arch = "wasm32") {
                    return Err(GpuError::WouldBlock);
                }
            }
            let Some(front) = self.in_flight.pop_front() else { break };
            self.samples.extend(self.layout.expand(&front.wait(gpu)?));
            arrived = true;
        }
        Ok(arrived)
    }

    /// Whether every sample the copy wants has arrived.
    pub(super) fn is_complete(&self) -> bool {
        self.samples.len() as u32 == self.wanted
    }
}
