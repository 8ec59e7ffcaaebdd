//! The GPU agrees with its CPU mirror: canonical numbers bit for bit where they are pure
//! integer arithmetic, warps within stated tolerances, and sample i never depends on how
//! the run is batched.

use crate::common::{gpu, unit_ulps};
use warpscope::check::default_cases;
use warpscope::gpu::sampling::SampleKernel;
use warpscope::gpu::sampling::{Batch, SamplePipeline};
use warpscope::sampling::samplers::CpuSampler;
use warpscope::sampling::{Sampler, SamplerConfig};
use warpscope::warp::{Discrete, DiskConcentric, Exponential, Linear, Sphere, Uniform};
use warpscope::warp::{Domain, Warp, warps};

/// Samplers whose xi is pure integer arithmetic (hash bits, Sobol bits): bit-exact.
const EXACT_SAMPLERS: [Sampler; 2] = [Sampler::Independent, Sampler::Sobol];
/// The others divide in f32; WGSL allows 2.5 ulp for division.
const ARITHMETIC_SAMPLER_ULPS: f32 = 3.0;
/// Warps use log, exp and sqrt, whose GPU accuracy differs from libm's: allowed error in
/// f32 epsilons at max(1, |x|).
const WARP_UNIT_ULPS: f32 = 8.0;
/// The disks and spheres compute their sines and cosines in trig.wgsl, as their twins do:
/// they differ by a fused multiply-add at most.
const TRIG_WARP_UNIT_ULPS: f32 = 2.0;

fn uniform01() -> Warp {
    Warp::Uniform(Uniform { a: 0.0, b: 1.0 })
}

#[test]
fn canonical_numbers_match_the_cpu_mirror() {
    let Some(gpu) = gpu() else { return };
    // A power of two, and a count whose grid and strata divide by multiply and shifts.
    for (n, sampler) in [1 << 16, 50_000].into_iter().flat_map(|n| Sampler::ALL.map(|s| (n, s))) {
        // A 1D warp keeps its canonical xi in the y slot.
        let pipeline = SamplePipeline::new(gpu, SampleKernel::full(&uniform01(), sampler)).expect("pipeline");
        let samples = pipeline.generate(gpu, Batch::whole(n, 42)).expect("samples");
        let cpu = CpuSampler::new(sampler, SamplerConfig::new(42, n as u64, 1));
        let mut worst = 0.0f32;
        for (i, s) in samples.iter().enumerate() {
            let want = cpu.xi(i as u64, 0);
            if EXACT_SAMPLERS.contains(&sampler) {
                assert_eq!(s[1].to_bits(), want.to_bits(), "{} sample {i} of {n}", sampler.name());
            }
            worst = worst.max(unit_ulps(s[1], want));
            assert!(s[1] < 1.0 && s[1] >= 0.0, "{} sample {i} = {}", sampler.name(), s[1]);
        }
        assert!(worst <= ARITHMETIC_SAMPLER_ULPS, "{}: {worst} ulps", sampler.name());
    }
}

#[test]
fn two_dimensional_canonical_points_match() {
    let Some(gpu) = gpu() else { return };
    let warp = Warp::product(uniform01(), uniform01());
    // 128^2 and 100^2 points: 100 cells per axis divide by multiply and shifts.
    for (n, sampler) in [1 << 14, 10_000].into_iter().flat_map(|n| Sampler::ALL.map(|s| (n, s))) {
        let pipeline = SamplePipeline::new(gpu, SampleKernel::full(&warp, sampler)).expect("pipeline");
        let samples = pipeline.generate(gpu, Batch::whole(n, 9)).expect("samples");
        let cpu = CpuSampler::new(sampler, SamplerConfig::new(9, n as u64, 2));
        for (i, s) in samples.iter().enumerate() {
            let want = cpu.point(i as u64, 2);
            for d in 0..2 {
                let ulps = unit_ulps(s[d], want[d]);
                assert!(
                    ulps <= ARITHMETIC_SAMPLER_ULPS,
                    "{} sample {i} of {n} dim {d}: {ulps} ulps",
                    sampler.name()
                );
            }
        }
    }
}

/// Every Halton dimension above the first, at indices across the 32-bit range (small ones,
/// hashed ones, the last below 2^32 and each dimension's period b^m), equals the mirror bit
/// for bit: its digits and xi are integer arithmetic.
#[test]
fn every_halton_dimension_matches_the_mirror_at_any_index() {
    use warpscope::sampling::halton::{HALTON_DIMS, halton};
    use wgpu::util::DeviceExt;
    let Some(gpu) = gpu() else { return };
    let seed = 77u32;
    let mut indices: Vec<u32> = (0..4096).chain(u32::MAX - 4096..=u32::MAX).collect();
    indices.extend((0..8192u32).map(|i| warpscope::sampling::rng::mix_bits(i.wrapping_mul(0x9e37_79b9))));
    indices.extend(warpscope::sampling::halton::HALTON_BASES.iter().flat_map(|&(_, _, p)| [p - 1, p, p + 1]));
    for dim in 1..HALTON_DIMS {
        let source = format!(
            "{}\n@group(0) @binding(0) var<storage, read> indices: array<u32>;\n\
             @group(0) @binding(1) var<storage, read_write> xi: array<f32>;\n\
             @compute @workgroup_size(64)\n\
             fn main(@builtin(global_invocation_id) gid: vec3<u32>) {{\n    \
             if gid.x < arrayLength(&indices) {{\n        \
             xi[gid.x] = halton_digits(indices[gid.x], {dim}u, halton_seed({dim}u, {seed}u));\n    }}\n}}\n",
            warpscope::shaders::resolve_imports("samplers").unwrap()
        );
        let module = warpscope::gpu::compose::create_shader_module(gpu, "halton digits", &source).unwrap();
        let pipeline = warpscope::gpu::compute_pipeline(gpu, "halton digits", &module, "main").unwrap();
        let input = gpu.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: None,
            contents: bytemuck::cast_slice(&indices),
            usage: wgpu::BufferUsages::STORAGE,
        });
        let size = 4 * indices.len() as u64;
        let output = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: None,
            size,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        let groups = (indices.len() as u32).div_ceil(64);
        warpscope::gpu::encode_dispatch(
            gpu,
            &mut encoder,
            "halton digits",
            &pipeline,
            &[&input, &output],
            groups,
        );
        gpu.queue.submit([encoder.finish()]);
        let bytes = warpscope::gpu::readback::read_buffer(gpu, &output, size).unwrap();
        let got: &[f32] = bytemuck::cast_slice(&bytes);
        for (&index, &xi) in indices.iter().zip(got) {
            let want = halton(index, dim, seed);
            assert_eq!(xi.to_bits(), want.to_bits(), "dimension {dim}, index {index}: {xi} against {want}");
        }
    }
}

#[test]
fn the_64_bit_index_carries_across_the_word_boundary() {
    let Some(gpu) = gpu() else { return };
    let pipeline =
        SamplePipeline::new(gpu, SampleKernel::full(&uniform01(), Sampler::Independent)).expect("pipeline");
    // Across the boundary (the kernel's carrying loop), just below it, ending at it and
    // just past it (its loop that adds to the low word only).
    for first in [(1u64 << 32) - 100, (1 << 32) - 199, (1 << 32) - 200, (1 << 32) - 300, (1 << 32) + 7] {
        let samples =
            pipeline.generate(gpu, Batch { first, count: 200, total: u64::MAX, seed: 5 }).expect("samples");
        for (k, s) in samples.iter().enumerate() {
            let want = warpscope::sampling::rng::rng_xi(first + k as u64, 0, 5);
            assert_eq!(s[1].to_bits(), want.to_bits(), "index {}", first + k as u64);
        }
    }
}

/// The views' layout holds the full layout's x and y bit for bit (a 1D warp's y is its
/// canonical xi); warps of three dimensions keep the full layout.
#[test]
fn the_views_layout_stores_x_and_y_of_the_full_one() {
    use warpscope::gpu::sampling::SampleLayout;
    let Some(gpu) = gpu() else { return };
    let n = 5_000u32;
    for (warp, sampler) in [
        (Warp::Exponential(Exponential { lambda: 3.0 }), Sampler::Independent),
        (Warp::Linear(Linear { a: 2.0, b: 4.0, normalized: true }), Sampler::Sobol),
        (Warp::Discrete(Discrete { weights: vec![1.0, 2.0, 3.0], first: 1.0 }), Sampler::Stratified),
        (Warp::DiskConcentric(DiskConcentric), Sampler::Halton),
        (Warp::Sphere(Sphere), Sampler::Independent),
    ] {
        let views = SamplePipeline::new(gpu, SampleKernel::for_views(&warp, sampler)).expect("pipeline");
        let expected = if warp.dims() <= 2 { SampleLayout::Plane } else { SampleLayout::Full };
        assert_eq!(views.layout, expected, "{}", warp.describe());
        let full = SamplePipeline::new(gpu, SampleKernel::full(&warp, sampler)).expect("pipeline");
        let (a, b) = (
            views.generate(gpu, Batch::whole(n, 2)).unwrap(),
            full.generate(gpu, Batch::whole(n, 2)).unwrap(),
        );
        let kept = views.layout.floats() as usize;
        let bits = |s: &[f32; 4]| s[..kept].iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        for (i, (a, b)) in a.iter().zip(&b).enumerate() {
            assert_eq!(bits(a), bits(b), "{} sample {i}", warp.describe());
        }
    }
}

#[test]
fn samples_do_not_depend_on_the_batching() {
    let Some(gpu) = gpu() else { return };
    let warp = Warp::Exponential(Exponential { lambda: 3.0 });
    let pipeline = SamplePipeline::new(gpu, SampleKernel::full(&warp, Sampler::Sobol)).expect("pipeline");
    let n = 10_000u32;
    let whole = pipeline.generate(gpu, Batch::whole(n, 1)).expect("samples");
    let mut pieces =
        pipeline.generate(gpu, Batch { first: 0, count: 3_333, total: n as u64, seed: 1 }).expect("samples");
    pieces.extend(
        pipeline
            .generate(gpu, Batch { first: 3_333, count: n - 3_333, total: n as u64, seed: 1 })
            .expect("samples"),
    );
    assert_eq!(bytemuck::cast_slice::<_, u32>(&whole), bytemuck::cast_slice::<_, u32>(&pieces));
}

#[test]
fn every_warp_matches_the_cpu_mirror() {
    let Some(gpu) = gpu() else { return };
    let n = 1 << 16;
    let mut report = Vec::new();
    for case in default_cases() {
        let warp = &case.warp;
        let table = warp.table().unwrap_or_default();
        let pipeline =
            SamplePipeline::new(gpu, SampleKernel::full(warp, Sampler::Independent)).expect("pipeline");
        let samples = pipeline.generate(gpu, Batch::whole(n, 3)).expect("samples");
        let cpu =
            CpuSampler::new(Sampler::Independent, SamplerConfig::new(3, n as u64, warp.canonical_dims()));
        let mut worst = [0.0f32; 4];
        for (i, s) in samples.iter().enumerate() {
            let want = warps::sample(warp, &table, cpu.point(i as u64, warp.canonical_dims()));
            for c in 0..4 {
                let ulps = unit_ulps(s[c], want[c]);
                worst[c] = worst[c].max(ulps);
                if matches!(warp, Warp::Discrete(Discrete { .. })) {
                    assert_eq!(s[c], want[c], "{}: discrete outcomes are exact (sample {i})", case.label);
                }
            }
        }
        report.push(format!(
            "{:<28} x {:>5.1} y {:>5.1} z {:>5.1} pdf {:>5.1}",
            case.label, worst[0], worst[1], worst[2], worst[3]
        ));
        let allowed = match warp.domain() {
            Domain::Disk | Domain::Sphere | Domain::Hemisphere => TRIG_WARP_UNIT_ULPS,
            _ => WARP_UNIT_ULPS,
        };
        assert!(
            worst.iter().all(|w| *w <= allowed),
            "{} exceeds {allowed} unit ulps:\n{}",
            case.label,
            report.join("\n")
        );
    }
    eprintln!("worst GPU-CPU differences (f32 epsilons at max(1, |x|)):\n{}", report.join("\n"));
}

/// The window's histogram is binned on the GPU: its counts equal the same binning done on
/// the CPU, batch by batch or at once, and its chi-square test accepts the exponential and
/// rejects the lecture's unnormalised [2, 4] warp.
#[test]
fn gpu_histogram_counts_match_cpu_binning() {
    use warpscope::gpu::compose::Draw;
    use warpscope::gpu::histogram::GpuHistogram;
    use warpscope::gpu::sampling::{SampleBuffer, SampleLayout};
    let Some(gpu) = gpu() else { return };
    let n = 200_000u32;
    let cases = [
        (Warp::Exponential(Exponential { lambda: 2.0 }), true, SampleLayout::Full),
        (Warp::Exponential(Exponential { lambda: 2.0 }), true, SampleLayout::Plane),
        (Warp::Linear(Linear { a: 2.0, b: 4.0, normalized: false }), false, SampleLayout::Plane),
    ];
    for (warp, passes, layout) in cases {
        // The buffer binned is in `layout`; the CPU bins the full layout's x.
        let pipeline = SamplePipeline::new(
            gpu,
            SampleKernel::full(&warp, Sampler::Independent).drawing(Draw::PointSet).storing(layout),
        )
        .unwrap();
        let buffer = SampleBuffer::with_layout(gpu, n, layout);
        pipeline.run(gpu, &buffer, Batch::whole(n, 3));
        let full = SamplePipeline::new(gpu, SampleKernel::full(&warp, Sampler::Independent)).unwrap();
        let samples = full.generate(gpu, Batch::whole(n, 3)).unwrap();
        let (lo, hi) = warp.domain().display_range();
        let bins = 80u32;
        let mut histogram = GpuHistogram::new(gpu, lo as f32, hi as f32, bins).unwrap();
        let counts = histogram.count_all(gpu, &buffer, n).unwrap();

        let mut cpu = vec![0u32; bins as usize + 2];
        for s in &samples {
            let (x, lo, hi) = (s[0], lo as f32, hi as f32);
            let k = if x < lo {
                bins as usize
            } else if x <= hi {
                (((x - lo) / (hi - lo) * bins as f32) as usize).min(bins as usize - 1)
            } else {
                bins as usize + 1
            };
            cpu[k] += 1;
        }
        assert_eq!(counts.bins, cpu[..bins as usize], "{}", warp.describe());
        assert_eq!((counts.below, counts.above), (cpu[bins as usize], cpu[bins as usize + 1]));
        assert_eq!(counts.total(), n as u64);

        // Batches accumulate to the same counts.
        let mut batched = GpuHistogram::new(gpu, lo as f32, hi as f32, bins).unwrap();
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        for (first, count) in [(0, 1000), (1000, 99_000), (100_000, 100_000)] {
            batched.add(gpu, &mut encoder, &buffer, first, count);
        }
        assert!(batched.encode_read(&mut encoder));
        gpu.queue.submit([encoder.finish()]);
        batched.start_read();
        let read = loop {
            if let Some(read) = batched.try_read(gpu, false).unwrap() {
                break read;
            }
            std::thread::sleep(std::time::Duration::from_millis(1));
        };
        assert_eq!(read, (counts.clone(), n as u64));

        let scene = warpscope::scene::Scene::parse(
            "h.toml",
            &format!(
                "n = {n}\nviews = [\"histogram\"]\n[warp]\n{}",
                toml::to_string(&warp.to_table()).unwrap()
            ),
        )
        .unwrap();
        let (mut figure, _) = warpscope::figure::Figure::new(&scene, &samples[..1000], &Default::default());
        let chi2 = figure.use_gpu_histogram(&scene, &counts).expect("a continuous warp");
        let accepted = chi2.failure.is_none() && chi2.p_value >= 0.01;
        assert_eq!(accepted, passes, "{}: {chi2:?}", warp.describe());
    }
}
