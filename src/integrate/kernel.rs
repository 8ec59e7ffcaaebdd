//! The integration kernel and the progressive integrator that drives it: batches are
//! submitted without waiting, their workgroup partials read back asynchronously and merged
//! on the CPU in f64, so a frame can add a batch without stalling.

use super::estimate::{Accumulator, ErrorModel, Partial};
use super::method::{CubeDimension, Method};
use crate::gpu::compose::warp_kernel_pipeline_with;
use crate::gpu::readback::{PendingMap, Transient};
use crate::gpu::sampling::table_buffer;
use crate::gpu::{Gpu, GpuError, encode_dispatch};
use crate::sampling::SamplerConfig;
use crate::sampling::samplers::cells_per_axis;
use crate::shaders::resolve_imports_with;
use crate::warp::Uniform;
use std::collections::VecDeque;
use std::sync::Arc;

/// Laid out as `IntegrateParams` in shaders/kernels/integrate.wgsl (checked by src/layout.rs).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct IntegrateParams {
    pub(crate) sampler: SamplerConfig,
    pub(crate) first_index: [u32; 2],
    pub(crate) count: u32,
    pub(crate) table_len: u32,
    pub(crate) warp: crate::warp::gpu_params::WarpParams,
    pub(crate) shift: f32,
    pub(crate) nodes_per_axis: u32,
    pub(crate) rule: u32,
    pub(crate) replicates: u32,
    pub(crate) remainder: u32,
    pub(crate) compensate: f32,
    pub(crate) nodes: [u32; 2],
    pub(crate) dims: u32,
    pub(crate) _pad: [u32; 3],
}
const _: () = assert!(std::mem::size_of::<IntegrateParams>() == 160);

pub const WORKGROUP_SIZE: u32 = 64;
/// Points an invocation sums, unless the integrand has loops of its own.
pub const SAMPLES_PER_INVOCATION: u32 = 1024;
/// llvmpipe stops every loop of an invocation, silently, once all of them together have
/// run 65535 iterations: an integrand with loops (a typed one, each evaluation guarded at
/// 32768 iterations) takes one point an invocation, so no sum is cut short. Every partial
/// also counts the points it summed, and a batch that comes back short is an error.
pub const SAMPLES_PER_INVOCATION_WITH_LOOPS: u32 = 1;
// A kernel built for any dimension loops over the cube's dimensions; a grid's or a rule's
// node on axis d loops d times, and the stratified and Latin hypercube samplers walk a
// permutation's cycle on each axis (about two steps on average). In MAX_DIM dimensions
// these loops, with the invocation's own (a trip per four samples), stay under llvmpipe's
// 65535; each partial's count checks it again.
const _: () = {
    let d = crate::integrate::integrands::MAX_DIM;
    let per_sample = d + d * (d - 1) / 2 + 2 * d;
    assert!(SAMPLES_PER_INVOCATION * per_sample + SAMPLES_PER_INVOCATION / 4 < 65535);
};
/// Replicates a replicated estimator runs unless told otherwise.
pub const DEFAULT_REPLICATES: u32 = 16;
/// The most replicates one integration may run.
pub const MAX_REPLICATES: u32 = 1024;
/// Partials a dispatch of `groups` workgroups writes: one per invocation.
fn partial_count(groups: u32) -> u64 {
    groups as u64 * WORKGROUP_SIZE as u64
}

/// Full source of the integration kernel for a method, as [`IntegrationPipeline::new`]
/// compiles it.
pub fn integrate_kernel_source(method: &Method) -> Result<String, GpuError> {
    integrate_kernel_source_for(method, CubeDimension::of(method))
}

/// [`integrate_kernel_source`], with a cube's dimension written in or read from the
/// parameters; only a cube's integrand without a pdf has a kernel that reads it.
pub fn integrate_kernel_source_for(method: &Method, dimension: CubeDimension) -> Result<String, GpuError> {
    if dimension == CubeDimension::Parameter && !method.has_any_dimension() {
        return Err(GpuError::Shader {
            name: format!("integrate {}", method.label()),
            message: "only an integrand on a cube, without a pdf, has a kernel for any dimension".into(),
        });
    }
    Ok(format!(
        "{}\n// ---- generated for this method ----\n{}",
        resolve_imports_with("integrate", &method.wgsl_imports())?,
        method.wgsl_for(dimension)
    ))
}

/// How each invocation sums its values in f32.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Summation {
    /// Knuth's two-sum: the rounding errors are summed apart and written out with the sum.
    Compensated,
    /// Plain recursive summation (for tests that show what the compensation buys).
    Plain,
}

/// The compiled kernel for one method.
pub struct IntegrationPipeline {
    pub method: Method,
    pub summation: Summation,
    /// Whether the kernel reads its cube's dimension from its parameters.
    pub dimension: CubeDimension,
    /// Points each invocation sums.
    pub samples_per_invocation: u32,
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
    /// Points a workgroup sums.
    pub fn samples_per_workgroup(&self) -> u64 {
        (WORKGROUP_SIZE * self.samples_per_invocation) as u64
    }

    pub fn new(gpu: &Gpu, method: &Method) -> Result<IntegrationPipeline, GpuError> {
        Self::with_summation(gpu, method, Summation::Compensated)
    }

    /// As [`IntegrationPipeline::new`], choosing how the kernel sums (tests compare).
    pub fn with_summation(
        gpu: &Gpu,
        method: &Method,
        summation: Summation,
    ) -> Result<IntegrationPipeline, GpuError> {
        Self::with_options(gpu, method, summation, CubeDimension::of(method))
    }

    /// A kernel that integrates `method`'s integrand on a cube of any dimension, read from
    /// its parameters ([`CubeDimension::Parameter`]); [`IntegrationPipeline::for_method`]
    /// lends it to the method in each dimension. Only a cube's integrand without a pdf
    /// has one ([`Method::has_any_dimension`]).
    pub fn any_dimension(gpu: &Gpu, method: &Method) -> Result<IntegrationPipeline, GpuError> {
        Self::with_options(gpu, method, Summation::Compensated, CubeDimension::Parameter)
    }

    /// This kernel, built for any dimension, lent to `method`: the same integrand and
    /// sampler in another dimension (or another rule: a rule is a parameter too). A method
    /// whose kernel would differ is an error.
    pub fn for_method(&self, gpu: &Gpu, method: &Method) -> Result<IntegrationPipeline, GpuError> {
        let same_kernel = self.dimension == CubeDimension::Parameter
            && method.has_any_dimension()
            && method.wgsl_for(CubeDimension::Parameter) == self.method.wgsl_for(CubeDimension::Parameter)
            && method.wgsl_imports() == self.method.wgsl_imports();
        if !same_kernel {
            return Err(GpuError::Shader {
                name: format!("integrate {}", self.method.label()),
                message: format!("its kernel is not built for any dimension of {}", method.label()),
            });
        }
        Ok(IntegrationPipeline {
            method: method.clone(),
            params: params_buffer(gpu),
            shift_hint: Default::default(),
            pipeline: self.pipeline.clone(),
            table: self.table.clone(),
            ..*self
        })
    }

    /// As [`IntegrationPipeline::with_summation`], choosing where a cube's dimension comes
    /// from (tests compare the two kernels).
    pub fn with_options(
        gpu: &Gpu,
        method: &Method,
        summation: Summation,
        dimension: CubeDimension,
    ) -> Result<IntegrationPipeline, GpuError> {
        if let Some(f) = method.integrand.unscanned() {
            return Err(GpuError::unrealised(f));
        }
        let source = integrate_kernel_source_for(method, dimension)?;
        let label = format!("integrate {}", method.label());
        let samples_per_invocation = if method.integrand.has_loops() {
            SAMPLES_PER_INVOCATION_WITH_LOOPS
        } else {
            SAMPLES_PER_INVOCATION
        };
        let constants = [("SAMPLES_PER_INVOCATION", samples_per_invocation as f64)];
        let pipeline = warp_kernel_pipeline_with(gpu, &label, &source, &constants)?;
        let params = params_buffer(gpu);
        let fallback = crate::warp::Warp::Uniform(Uniform { a: 0.0, b: 1.0 });
        let (table, table_len) = table_buffer(gpu, method.pdf.as_ref().unwrap_or(&fallback))?;
        let pdf_mass = method.pdf.as_ref().map(|w| {
            let table = w.table().unwrap_or_default();
            method.pdf_scale * crate::stats::quadrature::total_mass(w, &table)
        });
        Ok(IntegrationPipeline {
            method: method.clone(),
            summation,
            dimension,
            samples_per_invocation,
            pdf_mass,
            shift_hint: Default::default(),
            pipeline,
            params,
            table,
            table_len,
        })
    }
}

/// The uniform buffer a pipeline's batches write their `IntegrateParams` to.
fn params_buffer(gpu: &Gpu) -> wgpu::Buffer {
    gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("integrate params"),
        size: std::mem::size_of::<IntegrateParams>() as u64,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

struct InFlight {
    /// Kept until the batch has been read; destroyed then.
    _partials: Transient,
    staging: PendingMap,
    groups: u32,
    /// Points the batch holds.
    count: u32,
    shift: f64,
}

/// How an integration of N samples is laid out: its points, replicates and error model.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Samples (or quadrature nodes) in all.
    pub total: u64,
    /// Independent randomisations; point j is point j / R of replicate j mod R.
    pub replicates: u32,
    /// Quadrature nodes per axis (0 for Monte Carlo).
    pub nodes_per_axis: u64,
    pub model: ErrorModel,
    /// What was done with the N asked for, when it is not simply N samples.
    pub notes: Vec<String>,
}

impl Plan {
    /// The layout of `method` with `n` samples asked for and `replicates` for samplers whose
    /// points are not independent.
    pub fn new(method: &Method, n: u64, replicates: u32) -> Plan {
        let dims = method.dims();
        let mut notes = Vec::new();
        if method.estimator.is_quadrature() {
            let k = if dims == 1 { n.max(2) } else { cells_per_axis(n, dims).max(2) as u64 };
            let total = k.pow(dims);
            if total != n {
                notes.push(format!("{}: {k}^{dims} = {total} nodes for N = {n}", method.estimator.name()));
            }
            return Plan { total, replicates: 1, nodes_per_axis: k, model: ErrorModel::Deterministic, notes };
        }
        let sampler = method.sampler;
        if sampler.is_independent() {
            return Plan {
                total: n,
                replicates: 1,
                nodes_per_axis: 0,
                model: ErrorModel::Independent,
                notes,
            };
        }
        if sampler.is_deterministic() {
            let total = sampler.points_for(n, dims);
            notes.extend(sampler.count_note(n, dims));
            return Plan { total, replicates: 1, nodes_per_axis: 0, model: ErrorModel::Deterministic, notes };
        }
        // At least two replicates of at least one point each.
        let n = n.max(2);
        let r = (replicates.clamp(2, MAX_REPLICATES) as u64).min(n / 2).max(2) as u32;
        let per = n / r as u64;
        let extra = n % r as u64;
        notes.push(if extra == 0 {
            format!("{r} randomisations of {per} {} points", sampler.name())
        } else {
            format!("{r} randomisations of {per} or {} {} points", per + 1, sampler.name())
        });
        notes.extend(sampler.count_note(per, dims).map(|n| format!("each replicate: {n}")));
        Plan {
            total: n,
            replicates: r,
            nodes_per_axis: 0,
            model: ErrorModel::Replicates { replicates: r },
            notes,
        }
    }
}

/// A progressive integration: N planned samples (grid-like samplers and quadrature need
/// N), added batch by batch.
pub struct Integrator {
    pub pipeline: Arc<IntegrationPipeline>,
    pub acc: Accumulator,
    pub seed: u32,
    pub plan: Plan,
    pub total: u64,
    pub next_index: u64,
    shift: f64,
    in_flight: VecDeque<InFlight>,
}

impl Integrator {
    /// Prepares an integration of `n` samples (replicated samplers: the default number of
    /// replicates); a small pilot batch sets the shift that keeps the sums of squares well
    /// conditioned.
    pub fn new(gpu: &Gpu, method: &Method, n: u64, seed: u32) -> Result<Integrator, GpuError> {
        let plan = Plan::new(method, n, DEFAULT_REPLICATES);
        Self::with_pipeline(gpu, Arc::new(IntegrationPipeline::new(gpu, method)?), plan, seed)
    }

    /// As [`Integrator::new`], reusing a compiled pipeline (many seeds, one method).
    pub fn with_pipeline(
        gpu: &Gpu,
        pipeline: Arc<IntegrationPipeline>,
        plan: Plan,
        seed: u32,
    ) -> Result<Integrator, GpuError> {
        gpu.block_on(Self::with_pipeline_async(gpu, pipeline, plan, seed))
    }

    /// [`Integrator::with_pipeline`] as a future: ready at once where the pipeline's shift
    /// is known, else once its pilot batch has been read back.
    pub async fn with_pipeline_async(
        gpu: &Gpu,
        pipeline: Arc<IntegrationPipeline>,
        plan: Plan,
        seed: u32,
    ) -> Result<Integrator, GpuError> {
        let mut it = Integrator {
            pipeline,
            acc: Accumulator::new(plan.model),
            seed,
            total: plan.total,
            plan,
            next_index: 0,
            shift: 0.0,
            in_flight: VecDeque::new(),
        };
        let known = *it.pipeline.shift_hint.lock().expect("not poisoned");
        it.shift = match known {
            Some(shift) => shift,
            None => {
                let mut pilot = Accumulator::default();
                it.submit_range(gpu, 0, it.total.min(1024) as u32)?;
                let batch = it.in_flight.pop_front().expect("just submitted");
                pilot.add_batch(&Self::read(batch).await?, 0.0);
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

    /// Submits points first..first + count of the run (first a multiple of R).
    fn submit_range(&mut self, gpu: &Gpu, first: u64, count: u32) -> Result<(), GpuError> {
        let p = &self.pipeline;
        let method = &p.method;
        let plan = &self.plan;
        let r = plan.replicates.max(1);
        debug_assert_eq!(first % r as u64, 0, "batches start at a multiple of R");
        let per_replicate = self.total / r as u64;
        let params = IntegrateParams {
            sampler: SamplerConfig::new(self.seed, per_replicate, method.dims()),
            first_index: crate::sampling::rng::split_index(first / r as u64),
            count,
            table_len: p.table_len,
            warp: method.pdf.as_ref().map(|w| w.gpu_params()).unwrap_or_default(),
            shift: self.shift as f32,
            nodes_per_axis: plan.nodes_per_axis.clamp(1, u32::MAX as u64) as u32,
            rule: method.estimator.rule(),
            replicates: r,
            remainder: (self.total % r as u64) as u32,
            compensate: if p.summation == Summation::Compensated { 1.0 } else { 0.0 },
            nodes: crate::sampling::rng::split_index(plan.nodes_per_axis.max(1)),
            dims: method.dims(),
            _pad: [0; 3],
        };
        let groups = workgroups(count, r, p.samples_per_workgroup());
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
            let staging = crate::gpu::readback::staging_buffer(gpu, "partials readback", size);
            let mut encoder = gpu.device.create_command_encoder(&Default::default());
            let buffers = [&p.params, &partials, &p.table];
            encode_dispatch(gpu, &mut encoder, "integrate bindings", &p.pipeline, &buffers, groups);
            encoder.copy_buffer_to_buffer(&partials, 0, &staging, 0, size);
            gpu.queue.submit([encoder.finish()]);
            InFlight {
                _partials: Transient(partials),
                staging: PendingMap::once(staging),
                groups,
                count,
                shift,
            }
        })?;
        self.in_flight.push_back(batch);
        Ok(())
    }

    /// Queues the next `count` samples (fewer if fewer remain; a multiple of R unless it
    /// ends the run); returns how many.
    pub fn submit(&mut self, gpu: &Gpu, count: u64) -> Result<u64, GpuError> {
        let count = batch_size(
            self.next_index,
            count,
            self.remaining(),
            self.plan.replicates,
            max_groups(gpu, self.plan.replicates),
            self.pipeline.samples_per_workgroup(),
        );
        if count == 0 {
            return Ok(0);
        }
        self.submit_range(gpu, self.next_index, count as u32)?;
        self.next_index += count;
        Ok(count)
    }

    /// A batch's partials once they have arrived.
    async fn read(batch: InFlight) -> Result<Vec<Partial>, GpuError> {
        let groups = batch.groups;
        let mut partials: Vec<Partial> = bytemuck::pod_collect_to_vec(&batch.staging.read().await?);
        partials.truncate(partial_count(groups) as usize);
        Ok(partials)
    }

    /// Merges the oldest batch in flight once it has arrived.
    async fn merge_front(&mut self) -> Result<(), GpuError> {
        let Some(front) = self.in_flight.pop_front() else { return Ok(()) };
        let (count, shift) = (front.count, front.shift);
        let partials = Self::read(front).await?;
        let summed: u64 = partials.iter().map(|p| p.count as u64).sum();
        if summed != count as u64 {
            return Err(GpuError::Validation(format!(
                "the GPU summed {summed} of the batch's {count} points: the driver cut the kernel's loops short"
            )));
        }
        self.acc.add_batch(&partials, shift);
        // Re-centre on the running estimate for the batches still to come.
        if self.acc.estimate().is_finite() {
            self.shift = self.acc.estimate();
        }
        Ok(())
    }

    /// Merges the batches that have finished, in order; with `wait`, all of them (in a
    /// browser, which cannot wait, that is [`GpuError::WouldBlock`] while one is out).
    /// Returns the number merged.
    pub fn collect(&mut self, gpu: &Gpu, wait: bool) -> Result<usize, GpuError> {
        gpu.poll();
        let mut merged = 0;
        while let Some(front) = self.in_flight.front() {
            if !front.staging.is_done() {
                if !wait {
                    break;
                }
                // A browser cannot wait: the batch stays queued for a later step.
                if cfg!(target_arch = "wasm32") {
                    return Err(GpuError::WouldBlock);
                }
            }
            gpu.block_on(self.merge_front())?;
            merged += 1;
        }
        Ok(merged)
    }

    /// Runs every remaining sample in batches of `batch`, keeping two in flight;
    /// `progress` hears (samples merged, total) after each merge. Waits for the GPU.
    pub fn run_to_end(
        &mut self,
        gpu: &Gpu,
        batch: u64,
        progress: impl FnMut(u64, u64),
    ) -> Result<(), GpuError> {
        gpu.block_on(self.run(gpu, batch, progress))
    }

    /// [`Integrator::run_to_end`] as a future, ready once the last batch has been merged.
    pub async fn run(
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
                self.merge_front().await?;
            }
            progress(self.acc.samples, self.total);
        }
        Ok(())
    }
}

fn gcd(a: u32, b: u32) -> u32 {
    if b == 0 { a } else { gcd(b, a % b) }
}

/// Workgroups a dispatch grows in: a dispatch's stride, workgroups x 64 invocations, must
/// be a multiple of R so that each invocation's points belong to one replicate.
fn workgroup_step(replicates: u32) -> u32 {
    let r = replicates.max(1);
    r / gcd(r, WORKGROUP_SIZE)
}

/// Workgroups for a batch of `count` points: enough for them, rounded up to the step.
fn workgroups(count: u32, replicates: u32, per_workgroup: u64) -> u32 {
    let step = workgroup_step(replicates);
    let groups = (count as u64).div_ceil(per_workgroup).max(1) as u32;
    groups.div_ceil(step) * step
}

/// The most workgroups a dispatch may have: the device's limit, what the partials' buffer
/// can bind, rounded down to the step.
fn max_groups(gpu: &Gpu, replicates: u32) -> u32 {
    let step = workgroup_step(replicates);
    let by_binding = gpu.limits.max_storage_buffer_binding_size
        / (std::mem::size_of::<Partial>() as u64 * WORKGROUP_SIZE as u64);
    (gpu.limits.max_compute_workgroups_per_dimension as u64).min(by_binding) as u32 / step * step
}

/// Points the next batch, from point `first` of the run (a multiple of R) on, takes when
/// `requested` are asked for and `remaining` are left: at least R, at most a dispatch
/// holds, a multiple of R unless it ends the run. A batch never carries its replicates'
/// point indices past a multiple of 2^32, so the kernel adds to their low word only.
fn batch_size(
    first: u64,
    requested: u64,
    remaining: u64,
    replicates: u32,
    max_groups: u32,
    per_workgroup: u64,
) -> u64 {
    let r = replicates.max(1) as u64;
    let left_in_word = (1u64 << 32) - (first / r) % (1u64 << 32);
    let max = (max_groups as u64 * per_workgroup).min(u32::MAX as u64) / r * r;
    let mut count = requested.max(r).min(remaining).min(max).min(left_in_word.saturating_mul(r));
    if count < remaining {
        count -= count % r;
    }
    count
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::integrands::Integrand;
    use crate::integrate::method::Estimator;
    use crate::sampling::Sampler;

    fn plan(sampler: Sampler, n: u64, replicates: u32) -> Plan {
        let m = Method::new(Integrand::QuarterCircle, Estimator::Uniform, None, sampler, 1.0).unwrap();
        Plan::new(&m, n, replicates)
    }

    #[test]
    fn plans_choose_replicates_and_error_models() {
        assert_eq!(plan(Sampler::Independent, 1000, 16).model, ErrorModel::Independent);
        assert_eq!(plan(Sampler::Grid, 1000, 16).model, ErrorModel::Deterministic);
        let p = plan(Sampler::Sobol, 10_007, 16);
        assert_eq!((p.total, p.replicates), (10_007, 16));
        assert_eq!(p.model, ErrorModel::Replicates { replicates: 16 });
        // Past 2^32 the replicate count is not truncated to 32 bits.
        assert_eq!(plan(Sampler::Sobol, 1 << 32, 16).replicates, 16);
        assert_eq!(plan(Sampler::Sobol, (1 << 32) + 10, 16).replicates, 16);
        // Tiny N: two replicates of at least one point.
        for n in [1, 2, 3] {
            let p = plan(Sampler::Sobol, n, 16);
            assert_eq!(p.replicates, 2, "n = {n}");
            assert!(p.total / 2 >= 1, "n = {n}");
        }
        assert_eq!(plan(Sampler::Halton, 100, 1000).replicates, 50);
    }

    #[test]
    fn dispatch_strides_are_multiples_of_the_replicates() {
        for r in [1u32, 2, 10, 16, 48, 1000, 1024] {
            for count in [1u32, 63, 64, 1000, 65_536, 1 << 24] {
                let groups = workgroups(count, r, 65_536);
                assert_eq!(groups * WORKGROUP_SIZE % r, 0, "R = {r}, count = {count}");
                assert!(groups as u64 * 65_536 >= count as u64);
            }
        }
    }

    #[test]
    fn batches_are_multiples_of_the_replicates_until_the_last() {
        let (r, max) = (10u32, 65_535 / 5 * 5);
        let mut remaining = 1_000_003u64;
        let mut first = 0u64;
        while remaining > 0 {
            let count = batch_size(first, 4321, remaining, r, max, 65_536);
            assert!(count > 0);
            assert_eq!(first % r as u64, 0, "every batch starts at a multiple of R");
            if count < remaining {
                assert_eq!(count % r as u64, 0);
            }
            first += count;
            remaining -= count;
        }
        assert_eq!(batch_size(0, 5, 3, 16, 1000, 65_536), 3, "the last batch takes what is left");
        assert!(batch_size(0, u64::MAX, u64::MAX, 1, u32::MAX, 65_536) <= u32::MAX as u64);
    }

    /// The kernel adds to the low word of a point's index only: a batch stops where the
    /// next replicate point would carry into the high word, and the next one starts there.
    #[test]
    fn batches_stop_at_multiples_of_2_to_the_32() {
        let word = 1u64 << 32;
        for r in [1u32, 3, 16] {
            let r64 = r as u64;
            let mut first = (word - 1000) * r64;
            let mut remaining = 5000 * r64 + 7;
            while remaining > 0 {
                let count = batch_size(first, u64::MAX, remaining, r, u32::MAX, 1 << 20);
                let (lo, hi) = (first / r64, (first + count).div_ceil(r64) - 1);
                assert_eq!(lo >> 32, hi >> 32, "R = {r}: points {lo}..={hi} cross a word");
                first += count;
                remaining -= count;
            }
            assert_eq!(first, (word - 1000) * r64 + 5000 * r64 + 7);
        }
        assert_eq!(batch_size(word - 10, u64::MAX, u64::MAX, 1, u32::MAX, 1 << 20), 10);
    }
}
