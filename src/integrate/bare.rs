//! The bare loop (shaders/kernels/bare_sum.wgsl): the integration kernel's shape summing
//! the quarter circle with one hash a point and nothing else. Timed in the same process as
//! the integration kernel, it shows what the sampler, the diagnostics and the compensated
//! sums cost on top of a loop, as a ratio: on a software rasteriser both are bound by the
//! same cores, so a machine's speed moves them together.

use super::kernel::{SAMPLES_PER_INVOCATION, WORKGROUP_SIZE};
use crate::gpu::compose::create_shader_module;
use crate::gpu::readback::read_buffer;
use crate::gpu::{Gpu, GpuError, compute_pipeline_with, encode_dispatch};
use crate::shaders::resolve_imports;
use std::time::Instant;

/// Laid out as `BareParams` in shaders/kernels/bare_sum.wgsl (checked by src/layout.rs).
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct BareParams {
    pub(crate) count: u32,
    pad: [u32; 3],
}

/// One run of the bare loop.
#[derive(Clone, Copy, Debug)]
pub struct BareRun {
    pub samples_per_second: f64,
    /// The mean of sqrt(1 - x^2): pi/4 within Monte Carlo error, so the loop did its work.
    pub estimate: f64,
}

pub struct BareLoop {
    pipeline: wgpu::ComputePipeline,
    params: wgpu::Buffer,
}

impl BareLoop {
    pub fn new(gpu: &Gpu) -> Result<BareLoop, GpuError> {
        let source = resolve_imports("bare_sum")?;
        let module = create_shader_module(gpu, "bare sum", &source)?;
        // The integration kernel's points per invocation.
        let constants = [("SAMPLES_PER_INVOCATION", SAMPLES_PER_INVOCATION as f64)];
        let pipeline = compute_pipeline_with(gpu, "bare sum", &module, "main", &constants)?;
        let params = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("bare sum params"),
            size: std::mem::size_of::<BareParams>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Ok(BareLoop { pipeline, params })
    }

    /// The most points one run may sum: one dispatch, its workgroups within the device's
    /// limit.
    pub fn max_points(gpu: &Gpu) -> u64 {
        gpu.limits.max_compute_workgroups_per_dimension as u64
            * (WORKGROUP_SIZE * SAMPLES_PER_INVOCATION) as u64
    }

    /// Sums points 0..n in one dispatch and reads the partials back, timed from the first
    /// buffer it creates to the sum, as `integrate_with` times a run from its integrator's.
    pub fn run(&self, gpu: &Gpu, n: u32) -> Result<BareRun, GpuError> {
        if n as u64 > Self::max_points(gpu) {
            return Err(GpuError::Validation(format!(
                "the bare loop sums at most {} points in its one dispatch, not {n}",
                Self::max_points(gpu)
            )));
        }
        let start = Instant::now();
        let per_group = WORKGROUP_SIZE * SAMPLES_PER_INVOCATION;
        let groups = n.div_ceil(per_group).max(1);
        let size = groups as u64 * WORKGROUP_SIZE as u64 * 4;
        let partials = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("bare sum partials"),
            size,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let params = BareParams { count: n, pad: [0; 3] };
        gpu.queue.write_buffer(&self.params, 0, bytemuck::bytes_of(&params));
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        encode_dispatch(
            gpu,
            &mut encoder,
            "bare sum bindings",
            &self.pipeline,
            &[&self.params, &partials],
            groups,
        );
        gpu.checked(|| gpu.queue.submit([encoder.finish()]))?;
        let bytes = read_buffer(gpu, &partials, size)?;
        let sum: f64 = bytemuck::cast_slice::<u8, f32>(&bytes).iter().map(|&s| s as f64).sum();
        let seconds = start.elapsed().as_secs_f64();
        Ok(BareRun { samples_per_second: n as f64 / seconds, estimate: sum / n as f64 })
    }
}
