//! Shader composition: a kernel with its imports (`crate::shaders`) and the functions
//! generated per scene (which sampler, which warp), validated by naga before the driver
//! sees it.

use super::sampling::SampleLayout;
use super::{Gpu, GpuError};
use crate::sampling::Sampler;
use crate::shaders::resolve_imports_with;
use crate::warp::Warp;

/// The generated `canonical_point(index, cfg) -> vec3<f32>` for a sampler and dimension
/// count: point `index` of the randomisation `cfg` (prepared by `prepare_sampler`, which
/// comes with it).
pub fn canonical_point_fn(sampler: Sampler, dims: u32) -> String {
    if let Some(point) = joint_point_fn(sampler).filter(|_| dims <= 2) {
        return format!(
            "{}fn canonical_point(index: vec2<u32>, cfg: SamplerConfig) -> vec3<f32> {{\n    \
             return vec3<f32>({point}(index, {}, cfg), 0.0);\n}}\n",
            prepare_sampler_fn(sampler),
            dims > 1
        );
    }
    let f = sampler.wgsl_fn();
    let coord = |d: u32| {
        if d < dims { format!("{f}(index, {d}u, cfg)") } else { "0.0".into() }
    };
    format!(
        "{}fn canonical_point(index: vec2<u32>, cfg: SamplerConfig) -> vec3<f32> {{\n    \
         return vec3<f32>({}, {}, {});\n}}\n",
        prepare_sampler_fn(sampler),
        coord(0),
        coord(1),
        coord(2)
    )
}

/// The samplers.wgsl function of a sampler that draws a point's two coordinates together
/// (a stratum, walks in step) up to two dimensions: `point_X(index, two, cfg)`.
pub fn joint_point_fn(sampler: Sampler) -> Option<&'static str> {
    match sampler {
        Sampler::Stratified => Some("point_stratified"),
        Sampler::LatinHypercube => Some("point_latin_hypercube"),
        _ => None,
    }
}

/// The generated `prepare_sampler(cfg) -> SamplerConfig`: the randomisation `cfg` with the
/// seeds its sampler derives from cfg.seed (`keys`), for kernels to call once per
/// randomisation before their loop.
pub fn prepare_sampler_fn(sampler: Sampler) -> String {
    format!(
        "fn prepare_sampler(cfg: SamplerConfig) -> SamplerConfig {{\n    return {}(cfg);\n}}\n",
        keys_fn(sampler)
    )
}

/// The samplers.wgsl function that derives `sampler`'s keys: keys_X beside sample_X.
fn keys_fn(sampler: Sampler) -> String {
    sampler.wgsl_fn().replacen("sample_", "keys_", 1)
}

/// The generated `canonical_point(index, cfg)` that draws sample `index` as one point,
/// chosen at random, of its own independent randomisation of the sampler's cfg.count
/// points: samples that are independent whatever the sampler, each distributed as a point
/// of the sampler is. Mirrored by `CpuSampler::pick`.
pub fn picked_point_fn(sampler: Sampler, dims: u32) -> String {
    let f = sampler.wgsl_fn();
    let coord = |d: u32| {
        if d < dims { format!("{f}(point, {d}u, cfg)") } else { "0.0".into() }
    };
    let keys = keys_fn(sampler);
    // Each sample is its own randomisation, so its keys are derived per sample and the
    // kernel's prepare_sampler leaves the base configuration as it is.
    format!(
        "{}fn canonical_point(index: vec2<u32>, base: SamplerConfig) -> vec3<f32> {{\n    \
         var cfg = base;\n    cfg.seed = replicate_seed(base.seed, index.x, 0xffffffffu);\n    \
         cfg = {keys}(cfg);\n    \
         let point = vec2<u32>(hash_u32(index, 0x5049434bu, base.seed) % base.count, 0u);\n    \
         return vec3<f32>({}, {}, {});\n}}\n",
        prepare_sampler_fn(Sampler::Independent),
        coord(0),
        coord(1),
        coord(2)
    )
}

/// How a sampling kernel draws its points.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Draw {
    /// Points 0..N of one randomisation of the sampler.
    PointSet,
    /// Sample i is one point of randomisation i (independent samples, for the tests
    /// built for them).
    OnePerRandomisation,
}

/// Full source of the sampling kernel for a warp and sampler, drawing as `draw` says and
/// storing `layout` (see [`crate::gpu::sampling::SampleKernel`]).
pub(crate) fn sample_kernel_source(
    warp: &Warp,
    sampler: Sampler,
    draw: Draw,
    layout: SampleLayout,
) -> Result<String, GpuError> {
    let points = match draw {
        Draw::PointSet => canonical_point_fn(sampler, warp.canonical_dims()),
        Draw::OnePerRandomisation => picked_point_fn(sampler, warp.canonical_dims()),
    };
    Ok(format!(
        "{}\n// ---- generated for this scene ----\n{}\n{}\n{}",
        resolve_imports_with("sample", &warp.wgsl_imports())?,
        points,
        warp.wgsl_warp_fn(),
        layout.wgsl()
    ))
}

/// Full source of the sweep kernel for a 1D warp.
pub fn sweep_kernel_source(warp: &Warp) -> Result<String, GpuError> {
    Ok(format!(
        "{}\n// ---- generated for this warp ----\n{}",
        resolve_imports_with("sweep", &warp.wgsl_imports())?,
        warp.wgsl_warp_fn()
    ))
}

/// Parses and validates WGSL with naga, reporting errors with line and column.
pub fn validate(name: &str, source: &str) -> Result<naga::Module, GpuError> {
    let module = naga::front::wgsl::parse_str(source).map_err(|e| GpuError::Shader {
        name: name.into(),
        message: e.emit_to_string_with_path(source, name),
    })?;
    naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::default())
        .validate(&module)
        .map_err(|e| GpuError::Shader {
            name: name.into(),
            message: e.emit_to_string_with_path(source, name),
        })?;
    Ok(module)
}

/// Validates with naga first, so a bad shader never reaches the driver.
pub fn create_shader_module(gpu: &Gpu, name: &str, source: &str) -> Result<wgpu::ShaderModule, GpuError> {
    validate(name, source)?;
    gpu.checked(|| {
        gpu.device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(name),
            source: wgpu::ShaderSource::Wgsl(source.into()),
        })
    })
}

/// The bind group layout every warp kernel shares: 0 uniform parameters, 1 read-write
/// output, 2 the warp's table (kept even when a warp leaves it unused).
pub fn warp_kernel_layout(gpu: &Gpu) -> wgpu::PipelineLayout {
    let entry = |binding, ty| wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty,
        count: None,
    };
    let storage = |read_only| wgpu::BindingType::Buffer {
        ty: wgpu::BufferBindingType::Storage { read_only },
        has_dynamic_offset: false,
        min_binding_size: None,
    };
    let uniform = wgpu::BindingType::Buffer {
        ty: wgpu::BufferBindingType::Uniform,
        has_dynamic_offset: false,
        min_binding_size: None,
    };
    let group = gpu.device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("warp kernel"),
        entries: &[entry(0, uniform), entry(1, storage(false)), entry(2, storage(true))],
    });
    gpu.device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("warp kernel"),
        bind_group_layouts: &[Some(&group)],
        immediate_size: 0,
    })
}

/// A warp kernel's compute pipeline (entry `main`, the shared layout), from WGSL that
/// naga has validated.
pub fn warp_kernel_pipeline(gpu: &Gpu, label: &str, source: &str) -> Result<wgpu::ComputePipeline, GpuError> {
    warp_kernel_pipeline_with(gpu, label, source, &[])
}

/// As [`warp_kernel_pipeline`], setting the kernel's pipeline-overridable constants.
pub fn warp_kernel_pipeline_with(
    gpu: &Gpu,
    label: &str,
    source: &str,
    constants: &[(&str, f64)],
) -> Result<wgpu::ComputePipeline, GpuError> {
    let module = create_shader_module(gpu, label, source)?;
    let layout = warp_kernel_layout(gpu);
    gpu.checked(|| {
        gpu.device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some(label),
            layout: Some(&layout),
            module: &module,
            entry_point: Some("main"),
            compilation_options: wgpu::PipelineCompilationOptions { constants, ..Default::default() },
            cache: None,
        })
    })
}
