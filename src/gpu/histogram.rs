//! Histograms binned on the GPU as samples arrive, read back without waiting: the window's
//! histogram of every sample, with no copy of the samples through the CPU.

use super::compose::create_shader_module;
use super::readback::PendingMap;
use super::sampling::SampleBuffer;
use super::{Gpu, GpuError, compute_pipeline, dispatch_2d};
use crate::shaders::resolve_imports;

/// Laid out as `HistogramParams` in shaders/kernels/histogram.wgsl (checked by src/layout.rs).
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct HistogramParams {
    pub(crate) lo: f32,
    pub(crate) hi: f32,
    pub(crate) bins: u32,
    pub(crate) first: u32,
    pub(crate) count: u32,
    pub(crate) row: u32,
    pub(crate) stride: u32,
    pub(crate) _pad: u32,
}

/// Counts per bin, then below the range, then above it or not finite.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct HistogramCounts {
    pub bins: Vec<u32>,
    pub below: u32,
    pub above: u32,
}

impl HistogramCounts {
    pub fn total(&self) -> u64 {
        self.bins.iter().map(|&c| c as u64).sum::<u64>() + self.below as u64 + self.above as u64
    }
}

/// A histogram on [lo, hi] that samples are added to batch by batch.
pub struct GpuHistogram {
    pub lo: f32,
    pub hi: f32,
    pub bins: u32,
    pipeline: wgpu::ComputePipeline,
    counts: wgpu::Buffer,
    staging: wgpu::Buffer,
    /// The read on its way, if any.
    reading: Option<PendingMap>,
    /// Samples binned in the counts the pending read will return.
    binned: u64,
    read_binned: u64,
}

impl GpuHistogram {
    pub fn new(gpu: &Gpu, lo: f32, hi: f32, bins: u32) -> Result<GpuHistogram, GpuError> {
        let module = create_shader_module(gpu, "histogram", &resolve_imports("histogram")?)?;
        let pipeline = compute_pipeline(gpu, "histogram", &module, "main")?;
        let size = (bins as u64 + 2) * 4;
        let counts = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("histogram counts"),
            size,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let staging = super::readback::staging_buffer(gpu, "histogram readback", size);
        Ok(GpuHistogram { lo, hi, bins, pipeline, counts, staging, reading: None, binned: 0, read_binned: 0 })
    }

    /// Bins samples `first .. first + count` of `samples`.
    pub fn add(
        &mut self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        samples: &SampleBuffer,
        first: u32,
        count: u32,
    ) {
        if count == 0 {
            return;
        }
        let (gx, gy, row) = dispatch_2d(count, 64);
        let stride = samples.layout.floats();
        let params =
            HistogramParams { lo: self.lo, hi: self.hi, bins: self.bins, first, count, row, stride, _pad: 0 };
        // A buffer of its own for each batch of an encoder, written by the queue: a
        // browser refuses buffers mapped at creation once a few hundred frames have made
        // them (Chromium: "too large for the implementation when mappedAtCreation").
        let uniform = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("histogram params"),
            size: std::mem::size_of::<HistogramParams>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        gpu.queue.write_buffer(&uniform, 0, bytemuck::bytes_of(&params));
        let bind_group = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("histogram"),
            layout: &self.pipeline.get_bind_group_layout(0),
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: uniform.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: samples.buffer.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 2, resource: self.counts.as_entire_binding() },
            ],
        });
        let mut pass = encoder.begin_compute_pass(&Default::default());
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &bind_group, &[]);
        pass.dispatch_workgroups(gx, gy, 1);
        self.binned += count as u64;
    }

    /// Copies the counts for reading, unless a read is already on its way; call
    /// [`GpuHistogram::start_read`] after submitting the encoder.
    pub fn encode_read(&mut self, encoder: &mut wgpu::CommandEncoder) -> bool {
        if self.reading.is_some() {
            return false;
        }
        encoder.copy_buffer_to_buffer(&self.counts, 0, &self.staging, 0, None);
        self.read_binned = self.binned;
        true
    }

    /// Maps the staging copy once the submitted work is done.
    pub fn start_read(&mut self) {
        self.reading = Some(PendingMap::start(&self.staging));
    }

    /// The counts of the last read, if it has arrived (with `wait`, once it has), with the
    /// samples they hold.
    pub fn try_read(&mut self, gpu: &Gpu, wait: bool) -> Result<Option<(HistogramCounts, u64)>, GpuError> {
        let _ = gpu.device.poll(wgpu::PollType::Poll);
        let Some(reading) = self.reading.take_if(|r| wait || r.is_done()) else { return Ok(None) };
        Ok(Some((self.unpack(&reading.wait(gpu)?), self.read_binned)))
    }

    fn unpack(&self, bytes: &[u8]) -> HistogramCounts {
        let counts: Vec<u32> = bytemuck::pod_collect_to_vec(bytes);
        let n = self.bins as usize;
        HistogramCounts { bins: counts[..n].to_vec(), below: counts[n], above: counts[n + 1] }
    }

    /// Adds every sample of `samples` and waits for the counts (figures and tests).
    pub fn count_all(
        &mut self,
        gpu: &Gpu,
        samples: &SampleBuffer,
        count: u32,
    ) -> Result<HistogramCounts, GpuError> {
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        encoder.clear_buffer(&self.counts, 0, None);
        self.binned = 0;
        self.add(gpu, &mut encoder, samples, 0, count);
        gpu.queue.submit([encoder.finish()]);
        let bytes = super::readback::read_buffer(gpu, &self.counts, (self.bins as u64 + 2) * 4)?;
        Ok(self.unpack(&bytes))
    }
}
