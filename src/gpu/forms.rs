//! Evaluating one form of a formula at every u = k 2^-24 on the GPU: the data behind the
//! stability ladder and the worst-ulps column of `check`.

use super::compose::warp_kernel_pipeline;
use super::readback::read_buffer_async;
use super::sampling::table_buffer;
use super::{Gpu, GpuError, encode_dispatch};
use crate::shaders::resolve_imports_with;
use crate::warp::Uniform;
use crate::warp::Warp;

/// Laid out as `FormParams` in shaders/kernels/stability.wgsl (checked by src/layout.rs).
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct FormParams {
    pub(crate) count: u32,
    pub(crate) table_len: u32,
    pub(crate) _pad: [u32; 2],
    pub(crate) warp: crate::warp::gpu_params::WarpParams,
}
const _: () = assert!(std::mem::size_of::<FormParams>() == 48);

/// Grid points: every multiple of 2^-24 in [0, 1).
pub const GRID_SIZE: u32 = 1 << 24;
const FORMS_PER_INVOCATION: u32 = 16;
const WORKGROUP_SIZE: u32 = 256;

/// u of grid point k.
pub fn grid_u(k: u32) -> f32 {
    k as f32 * crate::sampling::rng::XI_SCALE
}

/// The kernel evaluating `expression` (WGSL in `u`), with a warp's generated functions
/// when the expression calls `warp`.
pub fn form_kernel_source(expression: &str, warp: Option<&Warp>) -> Result<String, GpuError> {
    Ok(format!(
        "{}\n// ---- generated for this form ----\n{}fn form(u: f32) -> f32 {{\n    return {expression};\n}}\n",
        resolve_imports_with("stability", &warp.map(|w| w.wgsl_imports()).unwrap_or_default())?,
        warp.map(|w| w.wgsl_warp_fn()).unwrap_or_default(),
    ))
}

/// `expression` at every u = k 2^-24, k < 2^24, in order. `warp` supplies the generated
/// `warp` function and its table.
pub fn evaluate_on_grid(gpu: &Gpu, expression: &str, warp: Option<&Warp>) -> Result<Vec<f32>, GpuError> {
    gpu.block_on(evaluate_on_grid_async(gpu, expression, warp))
}

/// [`evaluate_on_grid`] as a future, ready once the values have been read back.
pub async fn evaluate_on_grid_async(
    gpu: &Gpu,
    expression: &str,
    warp: Option<&Warp>,
) -> Result<Vec<f32>, GpuError> {
    let source = form_kernel_source(expression, warp)?;
    let pipeline = warp_kernel_pipeline(gpu, &format!("form {expression}"), &source)?;
    let fallback = Warp::Uniform(Uniform { a: 0.0, b: 1.0 });
    let (table, table_len) = table_buffer(gpu, warp.unwrap_or(&fallback))?;
    let form_params = FormParams {
        count: GRID_SIZE,
        table_len,
        _pad: [0; 2],
        warp: warp.map(|w| w.gpu_params()).unwrap_or_default(),
    };
    let size = GRID_SIZE as u64 * 4;
    let values = gpu.checked(|| {
        let params =
            gpu.buffer_with("form params", bytemuck::bytes_of(&form_params), wgpu::BufferUsages::UNIFORM);
        let values = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("form values"),
            size,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        let groups = GRID_SIZE / (WORKGROUP_SIZE * FORMS_PER_INVOCATION);
        encode_dispatch(gpu, &mut encoder, "form bindings", &pipeline, &[&params, &values, &table], groups);
        gpu.queue.submit([encoder.finish()]);
        values
    })?;
    Ok(bytemuck::pod_collect_to_vec(&read_buffer_async(gpu, &values, size).await?))
}
