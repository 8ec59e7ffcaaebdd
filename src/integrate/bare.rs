//! The bare loop (shaders/kernels/bare_sum.wgsl): the integration kernel's shape summing
//! the quarter circle with one hash a point and nothing else. Timed in the same process as
//! the integration kernel, it shows what the sampler, the diagnostics and the compensated
//! sums cost on top of a loop, as a ratio that a machine's speed does not move.

use super::kernel::{SAMPLES_PER_INVOCATION, WORKGROUP_SIZE};
use crate::gpu::compose::create_shader_module;
use crate::gpu::readback::read_buffer;
use crate::gpu::{Gpu, GpuError};
use crate::shaders::resolve_imports;
use std::time::Instant;

/// Laid out as `BareParams` in shaders/kernels/bare_sum.wgsl.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct BareParams {
    first: u32,
    count: u32,
    pad: [u32; 2],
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
        let pipeline = gpu.checked(|| {
            gpu.device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some("bare sum"),
                layout: None,
                module: &module,
                entry_point: Some("main"),
                compilation_options: wgpu::PipelineCompilationOptions {
                    constants: &constants,
                    ..Default::default()
                },
                cache: None,
            })
        })?;
        let params = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("bare sum params"),
            size: std::mem::size_of::<BareParams>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Ok(BareLoop { pipeline, params })
    }

    /// Sums points 0..n (n up to 2^32 - 1) in one dispatch and reads the partials back,
    /// timed from submission to the sum, as `integrate_with` times its runs.
    pub fn run(&self, gpu: &Gpu, n: u32) -> Result<BareRun, GpuError> {
        let per_group = WORKGROUP_SIZE * SAMPLES_PER_INVOCATION;
        let groups = n.div_ceil(per_group).max(1);
        let size = groups as u64 * WORKGROUP_SIZE as u64 * 4;
        let partials = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("bare sum partials"),
            size,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let bind_group = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("bare sum bindings"),
            layout: &self.pipeline.get_bind_group_layout(0),
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: self.params.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: partials.as_entire_binding() },
            ],
        });
        let params = BareParams { first: 0, count: n, pad: [0; 2] };
        gpu.queue.write_buffer(&self.params, 0, bytemuck::bytes_of(&params));
        let start = Instant::now();
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, &bind_group, &[]);
            pass.dispatch_workgroups(groups, 1, 1);
        }
        gpu.checked(|| gpu.queue.submit([encoder.finish()]))?;
        let bytes = read_buffer(gpu, &partials, size)?;
        let sum: f64 = bytemuck::cast_slice::<u8, f32>(&bytes).iter().map(|&s| s as f64).sum();
        let seconds = start.elapsed().as_secs_f64();
        Ok(BareRun { samples_per_second: n as f64 / seconds, estimate: sum / n as f64 })
    }
}
