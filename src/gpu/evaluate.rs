//! Evaluating a typed function on the GPU at points the CPU chooses.

use super::compose::create_shader_module;
use super::readback::read_buffer_async;
use super::{Gpu, GpuError, compute_pipeline, dispatch_2d};
use crate::shaders::resolve_imports;
use crate::snippet::Snippet;

/// Laid out as `EvaluateParams` in shaders/kernels/evaluate.wgsl (checked by src/layout.rs).
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct EvaluateParams {
    pub(crate) count: u32,
    pub(crate) row: u32,
    pub(crate) _pad: [u32; 2],
}

const WORKGROUP_SIZE: u32 = 64;
/// Points per dispatch; larger inputs are evaluated in chunks.
const CHUNK: usize = 1 << 22;

/// One evaluation: the value, and whether the snippet's loops ran past their guard.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Evaluation {
    pub value: f32,
    pub looped: bool,
}

/// Full source of the evaluation kernel for a snippet.
pub fn evaluate_kernel_source(snippet: &Snippet) -> Result<String, GpuError> {
    Ok(format!("{}\n{}", resolve_imports("evaluate")?, snippet.wgsl("user_fn")))
}

/// A compiled evaluation kernel for one snippet.
pub struct Evaluator {
    pipeline: wgpu::ComputePipeline,
}

impl Evaluator {
    pub fn new(gpu: &Gpu, snippet: &Snippet) -> Result<Evaluator, GpuError> {
        let source = evaluate_kernel_source(snippet)?;
        let module = create_shader_module(gpu, "evaluate", &source)?;
        let pipeline = compute_pipeline(gpu, "evaluate", &module, "main")?;
        Ok(Evaluator { pipeline })
    }

    /// g(x) at every input: ready once the values have been read back.
    pub async fn run(&self, gpu: &Gpu, inputs: &[f32]) -> Result<Vec<Evaluation>, GpuError> {
        let mut out = Vec::with_capacity(inputs.len());
        for chunk in inputs.chunks(CHUNK) {
            out.extend(self.run_chunk(gpu, chunk).await?);
        }
        Ok(out)
    }

    async fn run_chunk(&self, gpu: &Gpu, inputs: &[f32]) -> Result<Vec<Evaluation>, GpuError> {
        if inputs.is_empty() {
            return Ok(Vec::new());
        }
        let (gx, gy, row) = dispatch_2d(inputs.len() as u32, WORKGROUP_SIZE);
        let params = EvaluateParams { count: inputs.len() as u32, row, _pad: [0; 2] };
        let uniform =
            gpu.buffer_with("evaluate params", bytemuck::bytes_of(&params), wgpu::BufferUsages::UNIFORM);
        let input =
            gpu.buffer_with("evaluate inputs", bytemuck::cast_slice(inputs), wgpu::BufferUsages::STORAGE);
        let size = inputs.len() as u64 * 8;
        let output = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("evaluate outputs"),
            size,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let bind_group = gpu.checked(|| {
            gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("evaluate"),
                layout: &self.pipeline.get_bind_group_layout(0),
                entries: &[
                    wgpu::BindGroupEntry { binding: 0, resource: uniform.as_entire_binding() },
                    wgpu::BindGroupEntry { binding: 1, resource: input.as_entire_binding() },
                    wgpu::BindGroupEntry { binding: 2, resource: output.as_entire_binding() },
                ],
            })
        })?;
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, &bind_group, &[]);
            pass.dispatch_workgroups(gx, gy, 1);
        }
        gpu.queue.submit([encoder.finish()]);
        let bytes = read_buffer_async(gpu, &output, size).await?;
        let values: &[[f32; 2]] = bytemuck::cast_slice(&bytes);
        Ok(values.iter().map(|v| Evaluation { value: v[0], looped: v[1] != 0.0 }).collect())
    }
}
