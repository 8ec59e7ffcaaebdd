//! Copying GPU buffers back to the CPU. Every read is a mapping that is ready once the
//! device has been polled (natively) or the event loop has run (in a browser): taken when
//! it has arrived, awaited, or (natively only) waited for.

use super::{Gpu, GpuError};
use std::sync::{Arc, Mutex};
use std::task::{Poll, Waker};

/// Reads `size` bytes of `buffer` (which needs COPY_SRC) into a Vec, waiting for the GPU.
pub fn read_buffer(gpu: &Gpu, buffer: &wgpu::Buffer, size: u64) -> Result<Vec<u8>, GpuError> {
    gpu.block_on(read_buffer_async(gpu, buffer, size))
}

/// [`read_buffer`] as a future: ready once the copy has arrived (the device is polled by
/// whoever drives it: [`Gpu::block_on`], a session's step, or the browser's event loop).
pub async fn read_buffer_async(gpu: &Gpu, buffer: &wgpu::Buffer, size: u64) -> Result<Vec<u8>, GpuError> {
    read_buffer_range_async(gpu, buffer, 0, size).await
}

/// Reads `size` bytes of `buffer` from byte `offset` on, waiting for the GPU.
pub fn read_buffer_range(
    gpu: &Gpu,
    buffer: &wgpu::Buffer,
    offset: u64,
    size: u64,
) -> Result<Vec<u8>, GpuError> {
    gpu.block_on(read_buffer_range_async(gpu, buffer, offset, size))
}

/// [`read_buffer_range`] as a future.
pub async fn read_buffer_range_async(
    gpu: &Gpu,
    buffer: &wgpu::Buffer,
    offset: u64,
    size: u64,
) -> Result<Vec<u8>, GpuError> {
    let staging = staging_buffer(gpu, "readback", size);
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    encoder.copy_buffer_to_buffer(buffer, offset, &staging, 0, size);
    gpu.queue.submit([encoder.finish()]);
    PendingMap::once(staging).read().await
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

/// What a mapping's callback leaves: its result, and the task to wake.
#[derive(Default)]
struct MapSlot {
    result: Option<Result<(), wgpu::BufferAsyncError>>,
    waker: Option<Waker>,
}

/// A buffer destroyed as soon as it is dropped. A browser's WebGPU frees a dropped buffer
/// only when its garbage collector runs (wgpu's WebGPU backend never destroys one), so a
/// page that reads back thousands of batches would otherwise hold them all.
pub struct Transient(pub wgpu::Buffer);

impl Drop for Transient {
    fn drop(&mut self) {
        self.0.destroy();
    }
}

/// Mappings finished since the process (or page) began: what a loop that steps a session
/// without waiting tells progress by.
static MAPS_DONE: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

/// How many mappings have finished (or failed) so far.
pub fn maps_done() -> u64 {
    MAPS_DONE.load(std::sync::atomic::Ordering::Relaxed)
}

/// A MAP_READ buffer on its way to the CPU, whose copy has been submitted: checked each
/// frame without waiting, or waited for.
pub struct PendingMap {
    buffer: wgpu::Buffer,
    slot: Arc<Mutex<MapSlot>>,
    /// Whether the buffer was made for this one read ([`PendingMap::once`]), and is
    /// destroyed with it.
    once: bool,
}

impl Drop for PendingMap {
    fn drop(&mut self) {
        if self.once {
            self.buffer.destroy();
        }
    }
}

impl PendingMap {
    /// Maps `buffer`, which stays its owner's for further reads.
    pub fn start(buffer: &wgpu::Buffer) -> PendingMap {
        Self::mapping(buffer, false)
    }

    /// Maps a staging buffer made for this one read: it is destroyed when the PendingMap (or
    /// its `read` future) is dropped.
    pub fn once(buffer: wgpu::Buffer) -> PendingMap {
        Self::mapping(&buffer, true)
    }

    fn mapping(buffer: &wgpu::Buffer, once: bool) -> PendingMap {
        let slot = Arc::new(Mutex::new(MapSlot::default()));
        let callback_slot = slot.clone();
        buffer.map_async(wgpu::MapMode::Read, .., move |r| {
            MAPS_DONE.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            if let Ok(mut slot) = callback_slot.lock() {
                slot.result = Some(r);
                if let Some(waker) = slot.waker.take() {
                    waker.wake();
                }
            }
        });
        PendingMap { buffer: buffer.clone(), slot, once }
    }

    /// Whether the mapping has finished (or failed); the device must have been polled.
    pub fn is_done(&self) -> bool {
        self.slot.lock().map_or(true, |s| s.result.is_some())
    }

    /// The contents once mapped: a future that never blocks (the device must be polled
    /// for it to be ready, or the browser's event loop run).
    pub fn read(self) -> impl Future<Output = Result<Vec<u8>, GpuError>> {
        std::future::poll_fn(move |cx| {
            let mut slot = match self.slot.lock() {
                Ok(slot) => slot,
                Err(e) => return Poll::Ready(Err(GpuError::Readback(e.to_string()))),
            };
            if slot.result.is_none() {
                slot.waker = Some(cx.waker().clone());
                return Poll::Pending;
            }
            drop(slot);
            Poll::Ready(self.take())
        })
    }

    /// The contents of a finished mapping, copied out; the buffer is unmapped.
    fn take(&self) -> Result<Vec<u8>, GpuError> {
        let result = self.slot.lock().map_err(|e| GpuError::Readback(e.to_string()))?.result.take();
        result
            .ok_or_else(|| GpuError::Readback("the mapping was already read".into()))?
            .map_err(|e| GpuError::Readback(e.to_string()))?;
        let bytes = self.buffer.get_mapped_range(..).map_err(|e| GpuError::Readback(e.to_string()))?.to_vec();
        self.buffer.unmap();
        Ok(bytes)
    }

    /// Waits for the mapping, then copies the contents out and unmaps. The device is polled
    /// rather than waited on: a blocking wait holds the device lock that presenting a
    /// frame takes (wgpu-core's `snatchable_lock`), so a worker's read would hold back the
    /// window's frames until the worker's GPU work was done.
    /// In a browser, which cannot wait, a mapping not yet finished is an error.
    pub fn wait(&self, gpu: &Gpu) -> Result<Vec<u8>, GpuError> {
        #[cfg(target_arch = "wasm32")]
        if !self.is_done() {
            return Err(GpuError::WouldBlock);
        }
        while !self.is_done() {
            gpu.device.poll(wgpu::PollType::Poll).map_err(|e| GpuError::Readback(e.to_string()))?;
            if !self.is_done() {
                std::thread::sleep(std::time::Duration::from_micros(50));
            }
        }
        self.take()
    }

    /// The contents if the mapping has finished (None while it has not): never waits.
    pub fn try_take(&self) -> Option<Result<Vec<u8>, GpuError>> {
        self.is_done().then(|| self.take())
    }
}
