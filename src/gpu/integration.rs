//! The integration kernel and the progressive integrator that drives it: batches are
//! submitted without waiting, their workgroup partials read back asynchronously and merged
//! on the CPU in f64, so a frame can add a batch without stalling.

use super::compose::{resolve_imports, warp_kernel_pipeline};
use super::readback::PendingMap;
use super::sampling::table_buffer;
use super::{Gpu, GpuError};
use crate::integrate::estimate::{Accumulator, Partial};
use crate::integrate::method::Method;
use crate::sampling::SamplerConfig;
use std::collections::VecDeque;
use std::sync::Arc;

/// Kept in sync with `IntegrateParams` in shaders/integrate.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
struct IntegrateParams {
    sampler: SamplerConfig,
    first_index: [u32; 2],
    count: u32,
    table_len: u32,
    warp: [f32; 8],
    shift: f32,
    nodes_per_axis: u32,
    rule: u32,
    _pad: u32,
}
const _: () = assert!(std::mem::size_of::<IntegrateParams>() == 80);

pub const WORKGROUP_SIZE: u32 = 64;
pub const SAMPLES_PER_INVOCATION: u32 = 1024;
pub const SAMPLES_PER_WORKGROUP: u64 = (WORKGROUP_SIZE * SAMPLES_PER_INVOCATION) as u64;
/// Partials a dispatch of `groups` workgroups writes: one per invocation.
fn partial_count(groups: u32) -> u64 {
    groups as u64 * WORKGROUP_SIZE as u64
}

/// Full source of the integration kernel for a method.
pub fn integrate_kernel_source(method: &Method) -> Result<String, GpuError> {
    Ok(format!(
        "{}\n// ---- generated for this method ----\n{}",
        resolve_imports("integrate")?,
        method.wgsl()
    ))
}

/// The compiled kernel for one method.
pub struct IntegrationPipeline {
    pub method: Method,
    /// The total mass of the pdf the estimator divides by (pdf_scale included), computed
    /// once: 1 for a normalised density, None without one.
    pub pdf_mass: Option<f64>,
    /// A rough mean of the values from an earlier run's pilot batch: later runs (other
    /// seeds) shift by it and skip their own pilot.
    shift_hint: std::sync::Mutex<Option<f64>>,
    pipeline: wgpu::ComputePipeline,
    params: wgpu::Buffer,
    table: wgpu::Buffer,
    table_len: u32,
}

impl IntegrationPipeline {
    pub fn new(gpu: &Gpu, method: &Method) -> Result<IntegrationPipeline, GpuError> {
        let source = integrate_kernel_source(method)?;
        let label = format!("integrate {}", method.label());
        let pipeline = warp_kernel_pipeline(gpu, &label, &source)?;
        let params = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("integrate params"),
            size: std::mem::size_of::<IntegrateParams>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let fallback = crate::warp::Warp::Uniform { a: 0.0, b: 1.0 };
        let (table, table_len) = table_buffer(gpu, method.pdf.as_ref().unwrap_or(&fallback));
        let pdf_mass = method.pdf.as_ref().map(|w| {
            let table = w.table().unwrap_or_default();
            method.pdf_scale * crate::warp::mirror::total_mass(w, &table)
        });
        Ok(IntegrationPipeline {
            method: method.clone(),
            pdf_mass,
            shift_hint: Default::default(),
            pipeline,
            params,
            table,
            table_len,
        })
    }
}

struct InFlight {
    /// Kept alive until the GPU has written it.
    _partials: wgpu::Buffer,
    staging: PendingMap,
    groups: u32,
    shift: f64,
}

/// A progressive integration: N planned samples (grid-like samplers and quadrature need
/// N), added batch by batch.
pub struct Integrator {
    pub pipeline: Arc<IntegrationPipeline>,
    pub acc: Accumulator,
    pub seed: u32,
    pub total: u64,
    /// Quadrature nodes per axis (0 for Monte Carlo).
    pub nodes_per_axis: u32,
    pub next_index: u64,
    shift: f64,
    in_flight: VecDeque<InFlight>,
}

impl Integrator {
    /// Prepares an integration of `total` samples; a small pilot batch sets the shift that
    /// keeps the sums of squares well conditioned.
    pub fn new(gpu: &Gpu, method: &Method, total: u64, seed: u32) -> Result<Integrator, GpuError> {
        Self::with_pipeline(gpu, Arc::new(IntegrationPipeline::new(gpu, method)?), total, seed)
    }

    /// As [`Integrator::new`], reusing a compiled pipeline (many seeds, one method).
    pub fn with_pipeline(
        gpu: &Gpu,
        pipeline: Arc<IntegrationPipeline>,
        total: u64,
        seed: u32,
    ) -> Result<Integrator, GpuError> {
        let method = &pipeline.method;
        let dims = method.dims();
        let nodes_per_axis = if method.estimator.is_quadrature() {
            crate::sampling::sampler::cells_per_axis(total, dims).max(2)
        } else {
            0
        };
        let total = if nodes_per_axis > 0 { (nodes_per_axis as u64).pow(dims) } else { total };
        let mut it = Integrator {
            pipeline,
            acc: Accumulator::default(),
            seed,
            total,
            nodes_per_axis,
            next_index: 0,
            shift: 0.0,
            in_flight: VecDeque::new(),
        };
        let known = *it.pipeline.shift_hint.lock().expect("not poisoned");
        it.shift = match known {
            Some(shift) => shift,
            None => {
                let mut pilot = Accumulator::default();
                it.submit_range(gpu, 0, total.min(1024) as u32)?;
                let batch = it.in_flight.pop_front().expect("just submitted");
                pilot.add_batch(&Self::wait_read(gpu, &batch)?, 0.0);
                let mean = pilot.estimate();
                let shift = if mean.is_finite() { mean } else { 0.0 };
                *it.pipeline.shift_hint.lock().expect("not poisoned") = Some(shift);
                shift
            }
        };
        Ok(it)
    }

    pub fn remaining(&self) -> u64 {
        self.total - self.next_index
    }

    pub fn in_flight(&self) -> usize {
        self.in_flight.len()
    }

    fn submit_range(&mut self, gpu: &Gpu, first: u64, count: u32) -> Result<(), GpuError> {
        let p = &self.pipeline;
        let method = &p.method;
        let params = IntegrateParams {
            sampler: SamplerConfig::new(self.seed, self.total, method.dims()),
            first_index: crate::sampling::rng::split_index(first),
            count,
            table_len: p.table_len,
            warp: method.pdf.as_ref().map(|w| w.gpu_params()).unwrap_or_default(),
            shift: self.shift as f32,
            nodes_per_axis: self.nodes_per_axis.max(1),
            rule: method.estimator.rule(),
            _pad: 0,
        };
        let groups = (count as u64).div_ceil(SAMPLES_PER_WORKGROUP).max(1) as u32;
        let size = partial_count(groups) * std::mem::size_of::<Partial>() as u64;
        let shift = params.shift as f64;
        let batch = gpu.checked(|| {
            gpu.queue.write_buffer(&p.params, 0, bytemuck::bytes_of(&params));
            let partials = gpu.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("partials"),
                size,
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            });
            let staging = gpu.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("partials readback"),
                size,
                usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                mapped_at_creation: false,
            });
            let bind_group = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("integrate bindings"),
                layout: &p.pipeline.get_bind_group_layout(0),
                entries: &[
                    wgpu::BindGroupEntry { binding: 0, resource: p.params.as_entire_binding() },
                    wgpu::BindGroupEntry { binding: 1, resource: partials.as_entire_binding() },
                    wgpu::BindGroupEntry { binding: 2, resource: p.table.as_entire_binding() },
                ],
            });
            let mut encoder = gpu.device.create_command_encoder(&Default::default());
            {
                let mut pass = encoder.begin_compute_pass(&Default::default());
                pass.set_pipeline(&p.pipeline);
                pass.set_bind_group(0, &bind_group, &[]);
                pass.dispatch_workgroups(groups, 1, 1);
            }
            encoder.copy_buffer_to_buffer(&partials, 0, &staging, 0, size);
            gpu.queue.submit([encoder.finish()]);
            InFlight { _partials: partials, staging: PendingMap::start(&staging), groups, shift }
        })?;
        self.in_flight.push_back(batch);
        Ok(())
    }

    /// Queues the next `count` samples (fewer if fewer remain); returns how many.
    pub fn submit(&mut self, gpu: &Gpu, count: u64) -> Result<u64, GpuError> {
        let max = gpu.limits.max_compute_workgroups_per_dimension as u64 * SAMPLES_PER_WORKGROUP;
        let count = count.min(self.remaining()).min(max).min(u32::MAX as u64);
        if count == 0 {
            return Ok(0);
        }
        self.submit_range(gpu, self.next_index, count as u32)?;
        self.next_index += count;
        Ok(count)
    }

    fn wait_read(gpu: &Gpu, batch: &InFlight) -> Result<Vec<Partial>, GpuError> {
        let mut partials: Vec<Partial> = bytemuck::pod_collect_to_vec(&batch.staging.wait(gpu)?);
        partials.truncate(partial_count(batch.groups) as usize);
        Ok(partials)
    }

    /// Waits for the oldest batch in flight and merges it.
    fn merge_front(&mut self, gpu: &Gpu) -> Result<(), GpuError> {
        let Some(front) = self.in_flight.pop_front() else { return Ok(()) };
        let partials = Self::wait_read(gpu, &front)?;
        self.acc.add_batch(&partials, front.shift);
        // Re-centre on the running estimate for the batches still to come.
        if self.acc.estimate().is_finite() {
            self.shift = self.acc.estimate();
        }
        Ok(())
    }

    /// Merges the batches that have finished, in order; with `wait`, all of them.
    /// Returns the number merged.
    pub fn collect(&mut self, gpu: &Gpu, wait: bool) -> Result<usize, GpuError> {
        let _ = gpu.device.poll(wgpu::PollType::Poll);
        let mut merged = 0;
        while let Some(front) = self.in_flight.front() {
            if !wait && !front.staging.is_done() {
                break;
            }
            self.merge_front(gpu)?;
            merged += 1;
        }
        Ok(merged)
    }

    /// Runs every remaining sample in batches of `batch`, keeping two in flight;
    /// `progress` hears (samples merged, total) after each merge.
    pub fn run_to_end(
        &mut self,
        gpu: &Gpu,
        batch: u64,
        mut progress: impl FnMut(u64, u64),
    ) -> Result<(), GpuError> {
        while self.remaining() > 0 || self.in_flight() > 0 {
            while self.in_flight() < 2 && self.remaining() > 0 {
                self.submit(gpu, batch)?;
            }
            if self.collect(gpu, false)? == 0 {
                self.merge_front(gpu)?;
            }
            progress(self.acc.samples, self.total);
        }
        Ok(())
    }
}
