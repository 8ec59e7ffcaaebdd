//! Copying GPU buffers back to the CPU.

use super::{Gpu, GpuError};
use std::sync::{Arc, Mutex};

/// Reads `size` bytes of `buffer` (which needs COPY_SRC) into a Vec.
pub fn read_buffer(gpu: &Gpu, buffer: &wgpu::Buffer, size: u64) -> Result<Vec<u8>, GpuError> {
    read_buffer_range(gpu, buffer, 0, size)
}

/// Reads `size` bytes of `buffer` from byte `offset` on.
pub fn read_buffer_range(
    gpu: &Gpu,
    buffer: &wgpu::Buffer,
    offset: u64,
    size: u64,
) -> Result<Vec<u8>, GpuError> {
    let staging = staging_buffer(gpu, "readback", size);
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    encoder.copy_buffer_to_buffer(buffer, offset, &staging, 0, size);
    gpu.queue.submit([encoder.finish()]);
    map_and_read(gpu, &staging)
}

/// A buffer of `size` bytes to copy GPU results into and map for reading.
pub fn staging_buffer(gpu: &Gpu, label: &str, size: u64) -> wgpu::Buffer {
    gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    })
}

/// Maps a MAP_READ buffer, waits, and copies its contents out.
pub fn map_and_read(gpu: &Gpu, staging: &wgpu::Buffer) -> Result<Vec<u8>, GpuError> {
    PendingMap::start(staging).wait(gpu)
}

/// A MAP_READ buffer on its way to the CPU, whose copy has been submitted: checked each
/// frame without waiting, or waited for.
pub struct PendingMap {
    buffer: wgpu::Buffer,
    result: Arc<Mutex<Option<Result<(), wgpu::BufferAsyncError>>>>,
}

impl PendingMap {
    pub fn start(buffer: &wgpu::Buffer) -> PendingMap {
        let result = Arc::new(Mutex::new(None));
        let slot = result.clone();
        buffer.map_async(wgpu::MapMode::Read, .., move |r| {
            if let Ok(mut slot) = slot.lock() {
                *slot = Some(r);
            }
        });
        PendingMap { buffer: buffer.clone(), result }
    }

    /// Whether the mapping has finished (or failed); the device must have been polled.
    pub fn is_done(&self) -> bool {
        self.result.lock().map_or(true, |r| r.is_some())
    }

    /// Waits for the mapping, then copies the contents out and unmaps. The device is polled
    /// rather than waited on: a blocking wait holds the device lock that presenting a
    /// frame takes (wgpu-core's `snatchable_lock`), so a worker's read would hold back the
    /// window's frames until the worker's GPU work was done.
    pub fn wait(&self, gpu: &Gpu) -> Result<Vec<u8>, GpuError> {
        while !self.is_done() {
            gpu.device.poll(wgpu::PollType::Poll).map_err(|e| GpuError::Readback(e.to_string()))?;
            if !self.is_done() {
                std::thread::sleep(std::time::Duration::from_micros(50));
            }
        }
        let result = self.result.lock().map_err(|e| GpuError::Readback(e.to_string()))?.take();
        result
            .ok_or_else(|| GpuError::Readback("the mapping was already read".into()))?
            .map_err(|e| GpuError::Readback(e.to_string()))?;
        let bytes = self.buffer.get_mapped_range(..).map_err(|e| GpuError::Readback(e.to_string()))?.to_vec();
        self.buffer.unmap();
        Ok(bytes)
    }
}
