//! The exhaustive sweep: all 2^24 canonical values through a 1D warp on the GPU.

use super::compose::{sweep_kernel_source, warp_kernel_pipeline};
use super::readback::read_buffer;
use super::sampling::table_buffer;
use super::{Gpu, GpuError, encode_dispatch};
use crate::stats::suite::SweepReport;
use crate::warp::Warp;

/// Laid out as `SweepParams` in shaders/kernels/sweep.wgsl (checked by src/layout.rs).
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct SweepParams {
    pub(crate) domain_lo: f32,
    pub(crate) domain_hi: f32,
    pub(crate) table_len: u32,
    pub(crate) _pad: u32,
    pub(crate) warp: crate::warp::gpu_params::WarpParams,
}

/// Laid out as `SweepCounts` in shaders/kernels/sweep.wgsl (checked by src/layout.rs).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct SweepCounts {
    pub(crate) nan: u32,
    pub(crate) inf: u32,
    pub(crate) outside: u32,
    pub(crate) bad_pdf: u32,
    pub(crate) zero_pdf: u32,
    pub(crate) first_failure: u32,
    pub(crate) min_key: u32,
    pub(crate) max_key: u32,
}

pub const SWEEP_SIZE: u32 = 1 << 24;
const XI_PER_INVOCATION: u32 = 16;

fn from_key(key: u32) -> f32 {
    f32::from_bits(if key & 0x8000_0000 != 0 { key & 0x7fff_ffff } else { !key })
}

/// Sweeps every xi = k 2^-24 through a 1D warp, checking against its closed domain.
pub fn sweep(gpu: &Gpu, warp: &Warp) -> Result<SweepReport, GpuError> {
    assert!(warp.is_1d(), "the sweep covers 1D warps");
    let source = sweep_kernel_source(warp)?;
    let pipeline = warp_kernel_pipeline(gpu, &format!("sweep {}", warp.name()), &source)?;
    let (lo, hi) = warp.domain().bounds();
    let (table, table_len) = table_buffer(gpu, warp)?;
    let params = SweepParams {
        domain_lo: lo as f32,
        domain_hi: hi as f32,
        table_len,
        _pad: 0,
        warp: warp.gpu_params(),
    };
    let initial = SweepCounts { first_failure: u32::MAX, min_key: u32::MAX, ..bytemuck::Zeroable::zeroed() };
    gpu.checked(|| {
        let params =
            gpu.buffer_with("sweep params", bytemuck::bytes_of(&params), wgpu::BufferUsages::UNIFORM);
        let counts = gpu.buffer_with(
            "sweep counts",
            bytemuck::bytes_of(&initial),
            wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        );
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        let groups = SWEEP_SIZE / (256 * XI_PER_INVOCATION);
        encode_dispatch(gpu, &mut encoder, "sweep bindings", &pipeline, &[&params, &counts, &table], groups);
        gpu.queue.submit([encoder.finish()]);
        counts
    })
    .and_then(|counts| {
        let bytes = read_buffer(gpu, &counts, std::mem::size_of::<SweepCounts>() as u64)?;
        let c: SweepCounts = bytemuck::pod_read_unaligned(&bytes);
        Ok(SweepReport {
            nan: c.nan,
            inf: c.inf,
            outside: c.outside,
            bad_pdf: c.bad_pdf,
            first_failure: (c.first_failure != u32::MAX).then(|| c.first_failure as f32 / SWEEP_SIZE as f32),
            min: from_key(c.min_key),
            max: from_key(c.max_key),
        })
    })
}
