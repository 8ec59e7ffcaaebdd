//! The sampling kernel: canonical points from a sampler, warped, written per sample into a
//! storage buffer as the views need them ([`SampleLayout`]). Many samples per invocation,
//! no per-sample readback.

use super::compose::{Draw, sample_kernel_source, warp_kernel_pipeline};
use super::{Gpu, GpuError};
use crate::sampling::{Sampler, SamplerConfig};
use crate::warp::Warp;

/// Laid out as `SampleParams` in shaders/kernels/sample.wgsl (checked by src/layout.rs).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct SampleParams {
    pub sampler: SamplerConfig,
    pub first_index: [u32; 2],
    pub count: u32,
    pub table_len: u32,
    pub warp: crate::warp::gpu_params::WarpParams,
}
const _: () = assert!(std::mem::size_of::<SampleParams>() == 112);

pub const WORKGROUP_SIZE: u32 = 256;
pub const SAMPLES_PER_INVOCATION: u32 = 8;
/// Bytes per sample of the widest layout ([`SampleLayout::Full`]).
pub const SAMPLE_BYTES: u64 = 16;
/// Sample offsets into a buffer are multiples of this (256-byte binding alignment in the
/// narrowest layout).
pub const OFFSET_ALIGNMENT: u32 = 32;

/// What the sampling kernel writes per sample. Storing costs llvmpipe one pass over the
/// lanes per store, each component written apart, so a layout holds what its readers use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SampleLayout {
    /// (x, y, z, pdf) as vec4: the GPU's pdf too (the checks and tests compare it).
    Full,
    /// (x, y) as vec2: a 2D warp's point, or a 1D warp's x with its canonical xi as y.
    Plane,
}

impl SampleLayout {
    /// What the views and exports of `warp` read: x and y (1D warps: xi) up to two
    /// dimensions, else all four components.
    pub fn for_views(warp: &Warp) -> SampleLayout {
        if warp.dims() <= 2 { SampleLayout::Plane } else { SampleLayout::Full }
    }

    /// f32 components per sample.
    pub fn floats(self) -> u32 {
        match self {
            SampleLayout::Full => 4,
            SampleLayout::Plane => 2,
        }
    }

    pub fn bytes(self) -> u64 {
        self.floats() as u64 * 4
    }

    /// The WGSL the sampling kernel is composed with: `Stored` and `stored(s)`.
    pub fn wgsl(self) -> &'static str {
        match self {
            SampleLayout::Full => {
                "alias Stored = vec4<f32>;\nfn stored(s: vec4<f32>) -> Stored {\n    return s;\n}\n"
            }
            SampleLayout::Plane => {
                "alias Stored = vec2<f32>;\nfn stored(s: vec4<f32>) -> Stored {\n    return s.xy;\n}\n"
            }
        }
    }

    /// Samples as read back from a buffer of this layout, as (x, y, z, pdf): z = 0 and
    /// pdf = NaN where the layout does not store them.
    pub fn expand(self, bytes: &[u8]) -> Vec<[f32; 4]> {
        match self {
            SampleLayout::Full => bytemuck::pod_collect_to_vec(bytes),
            SampleLayout::Plane => bytemuck::pod_collect_to_vec::<u8, [f32; 2]>(bytes)
                .into_iter()
                .map(|[x, y]| [x, y, 0.0, f32::NAN])
                .collect(),
        }
    }
}

/// Samples first..first + count of an N = `total` sample run (grid, stratified and Latin
/// hypercube points depend on N), drawn with `seed`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Batch {
    pub first: u64,
    pub count: u32,
    pub total: u64,
    pub seed: u32,
}

impl Batch {
    /// All of an n-sample run in one batch.
    pub fn whole(n: u32, seed: u32) -> Batch {
        Batch { first: 0, count: n, total: n as u64, seed }
    }
}

/// A storage buffer of samples, reusable across batches.
pub struct SampleBuffer {
    pub buffer: wgpu::Buffer,
    pub capacity: u32,
    pub layout: SampleLayout,
}

impl SampleBuffer {
    /// A buffer of `capacity` samples in the full layout.
    pub fn new(gpu: &Gpu, capacity: u32) -> SampleBuffer {
        Self::with_layout(gpu, capacity, SampleLayout::Full)
    }

    pub fn with_layout(gpu: &Gpu, capacity: u32, layout: SampleLayout) -> SampleBuffer {
        let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("samples"),
            size: capacity.max(1) as u64 * layout.bytes(),
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        SampleBuffer { buffer, capacity, layout }
    }

    /// Samples first..first + count, read back and expanded to (x, y, z, pdf).
    pub fn read(&self, gpu: &Gpu, first: u32, count: u32) -> Result<Vec<[f32; 4]>, GpuError> {
        let bytes = super::readback::read_buffer_range(
            gpu,
            &self.buffer,
            first as u64 * self.layout.bytes(),
            count as u64 * self.layout.bytes(),
        )?;
        Ok(self.layout.expand(&bytes))
    }
}

/// The compute pipeline for one warp and one sampler.
pub struct SamplePipeline {
    pub warp: Warp,
    pub sampler: Sampler,
    pub layout: SampleLayout,
    pipeline: wgpu::ComputePipeline,
    params: wgpu::Buffer,
    table: wgpu::Buffer,
    table_len: u32,
}

/// Largest batch one dispatch may write, given the device limits.
pub fn max_batch(gpu: &Gpu) -> u32 {
    let by_binding = gpu.limits.max_storage_buffer_binding_size / SAMPLE_BYTES;
    let by_groups = gpu.limits.max_compute_workgroups_per_dimension as u64
        * (WORKGROUP_SIZE * SAMPLES_PER_INVOCATION) as u64;
    by_binding.min(by_groups).min(1 << 24) as u32
}

/// Uploads a warp's CDF table (a one-entry placeholder for warps without one).
pub fn table_buffer(gpu: &Gpu, warp: &Warp) -> Result<(wgpu::Buffer, u32), GpuError> {
    if let Some(f) = warp.untabulated() {
        return Err(GpuError::unrealised(f));
    }
    let table = warp.table().unwrap_or_else(|| vec![1.0]);
    let buffer = gpu.buffer_with("warp table", bytemuck::cast_slice(&table), wgpu::BufferUsages::STORAGE);
    Ok((buffer, table.len() as u32))
}

/// What a sampling kernel is built for: a warp and a sampler, what it stores per sample
/// and how it draws its points.
#[derive(Clone, Copy, Debug)]
pub struct SampleKernel<'a> {
    pub warp: &'a Warp,
    pub sampler: Sampler,
    pub layout: SampleLayout,
    pub draw: Draw,
}

impl<'a> SampleKernel<'a> {
    /// Every component of each sample, (x, y, z, pdf), of the sampler's point set.
    pub fn full(warp: &'a Warp, sampler: Sampler) -> SampleKernel<'a> {
        SampleKernel { warp, sampler, layout: SampleLayout::Full, draw: Draw::PointSet }
    }

    /// What the views and exports of `warp` read ([`SampleLayout::for_views`]).
    pub fn for_views(warp: &'a Warp, sampler: Sampler) -> SampleKernel<'a> {
        SampleKernel { layout: SampleLayout::for_views(warp), ..Self::full(warp, sampler) }
    }

    /// Drawing its points as `draw` says.
    pub fn drawing(self, draw: Draw) -> SampleKernel<'a> {
        SampleKernel { draw, ..self }
    }

    /// Storing `layout` per sample.
    pub fn storing(self, layout: SampleLayout) -> SampleKernel<'a> {
        SampleKernel { layout, ..self }
    }

    /// The kernel's WGSL, composed.
    pub fn source(&self) -> Result<String, GpuError> {
        sample_kernel_source(self.warp, self.sampler, self.draw, self.layout)
    }
}

impl SamplePipeline {
    /// The sampling kernel of `kernel`, compiled.
    pub fn new(gpu: &Gpu, kernel: SampleKernel<'_>) -> Result<SamplePipeline, GpuError> {
        Self::from_source(gpu, kernel, &kernel.source()?)
    }

    /// The sampling kernel compiled from `source`, a [`SampleKernel::source`] of `kernel`
    /// (edited, where a test plants a bug in it).
    pub fn from_source(
        gpu: &Gpu,
        kernel: SampleKernel<'_>,
        source: &str,
    ) -> Result<SamplePipeline, GpuError> {
        let SampleKernel { warp, sampler, layout, .. } = kernel;
        let label = format!("sample {} / {}", warp.name(), sampler.name());
        let pipeline = warp_kernel_pipeline(gpu, &label, source)?;
        let params = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("sample params"),
            size: std::mem::size_of::<SampleParams>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let (table, table_len) = table_buffer(gpu, warp)?;
        Ok(SamplePipeline { warp: warp.clone(), sampler, layout, pipeline, params, table, table_len })
    }

    /// Records one dispatch writing samples first..first+count of an N-sample run into `out`.
    /// The parameters are written at once, so submit before the next call.
    pub fn encode(&self, gpu: &Gpu, encoder: &mut wgpu::CommandEncoder, out: &SampleBuffer, batch: Batch) {
        self.encode_at(gpu, encoder, out, 0, batch);
    }

    /// As [`SamplePipeline::encode`], writing from sample `offset` of `out` on; the offset
    /// must be a multiple of [`OFFSET_ALIGNMENT`] samples.
    pub fn encode_at(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        out: &SampleBuffer,
        offset: u32,
        batch: Batch,
    ) {
        let Batch { first, count, total, seed } = batch;
        assert!(offset.is_multiple_of(OFFSET_ALIGNMENT), "sample offset not aligned");
        assert!(offset as u64 + count as u64 <= out.capacity as u64, "batch larger than its buffer");
        assert_eq!(out.layout, self.layout, "a buffer of another layout");
        let params = SampleParams {
            sampler: SamplerConfig::new(seed, total, self.warp.canonical_dims()),
            first_index: crate::sampling::rng::split_index(first),
            count,
            table_len: self.table_len,
            warp: self.warp.gpu_params(),
        };
        gpu.queue.write_buffer(&self.params, 0, bytemuck::bytes_of(&params));
        let bind_group = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("sample bindings"),
            layout: &self.pipeline.get_bind_group_layout(0),
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: self.params.as_entire_binding() },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                        buffer: &out.buffer,
                        offset: offset as u64 * self.layout.bytes(),
                        size: std::num::NonZeroU64::new(count.max(1) as u64 * self.layout.bytes()),
                    }),
                },
                wgpu::BindGroupEntry { binding: 2, resource: self.table.as_entire_binding() },
            ],
        });
        let per_group = WORKGROUP_SIZE * SAMPLES_PER_INVOCATION;
        let mut pass = encoder.begin_compute_pass(&Default::default());
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &bind_group, &[]);
        pass.dispatch_workgroups(count.div_ceil(per_group).max(1), 1, 1);
    }

    /// Runs one batch and submits it.
    pub fn run(&self, gpu: &Gpu, out: &SampleBuffer, batch: Batch) {
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        self.encode(gpu, &mut encoder, out, batch);
        gpu.queue.submit([encoder.finish()]);
    }

    /// Generates samples first..first+count and reads them back.
    pub fn generate(&self, gpu: &Gpu, batch: Batch) -> Result<Vec<[f32; 4]>, GpuError> {
        let out = SampleBuffer::with_layout(gpu, batch.count, self.layout);
        gpu.checked(|| self.run(gpu, &out, batch))?;
        out.read(gpu, 0, batch.count)
    }

    /// [`SamplePipeline::generate`] as a future that never waits: ready once the device
    /// has been polled (natively) or the event loop has turned (in a browser).
    pub async fn generate_async(&self, gpu: &Gpu, batch: Batch) -> Result<Vec<[f32; 4]>, GpuError> {
        let out = SampleBuffer::with_layout(gpu, batch.count, self.layout);
        gpu.checked(|| self.run(gpu, &out, batch))?;
        let bytes =
            super::readback::read_buffer_async(gpu, &out.buffer, batch.count as u64 * self.layout.bytes())
                .await?;
        Ok(self.layout.expand(&bytes))
    }

    /// Generates all N samples in batches, calling `sink` with each batch in order.
    pub fn generate_all<E: From<GpuError>>(
        &self,
        gpu: &Gpu,
        total: u64,
        seed: u32,
        mut sink: impl FnMut(u64, &[[f32; 4]]) -> Result<(), E>,
    ) -> Result<(), E> {
        let batch = total.clamp(1, max_batch(gpu) as u64) as u32;
        let out = SampleBuffer::with_layout(gpu, batch, self.layout);
        let mut first = 0u64;
        while first < total {
            let count = (total - first).min(batch as u64) as u32;
            gpu.checked(|| self.run(gpu, &out, Batch { first, count, total, seed }))?;
            sink(first, &out.read(gpu, 0, count)?)?;
            first += count as u64;
        }
        Ok(())
    }
}
