//! Headless figures: every built-in scene renders, the same scene, seed and size give the
//! same PNG bytes, the PNG carries its metadata, and the points drawn on the GPU show.

use crate::common::gpu;
use warpscope::figure::render::{scene_metadata, write_png};
use warpscope::gpu::sampling::SampleKernel;
use warpscope::scene::{BUILTIN_SCENES, Scene};
use warpscope::session::render_scene;
use warpscope::warp::DiskConcentric;

fn png_bytes(gpu: &warpscope::gpu::Gpu, scene: &Scene, w: u32, h: u32) -> Vec<u8> {
    let fig = render_scene(gpu, &scene.realised(gpu).expect("realises"), w, h).expect("renders");
    let dir = std::env::temp_dir().join(format!("warpscope-fig-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{}-{w}x{h}.png", scene.name));
    write_png(&path, fig.width, fig.height, &fig.rgba, &scene_metadata(scene, "test adapter"))
        .expect("writes");
    std::fs::read(&path).unwrap()
}

#[test]
fn every_builtin_scene_renders_something() {
    let Some(gpu) = gpu() else { return };
    for (name, _) in BUILTIN_SCENES {
        let scene = Scene::builtin(name).unwrap().realised(gpu).unwrap_or_else(|e| panic!("{name}: {e}"));
        let fig = render_scene(gpu, &scene, 480, 270).unwrap_or_else(|e| panic!("{name}: {e:#}"));
        assert_eq!(fig.rgba.len(), 480 * 270 * 4);
        let dark = fig.rgba.chunks(4).filter(|p| p[0] < 128 && p[1] < 128).count();
        assert!(dark > 500, "{name}: only {dark} dark pixels: the figure looks blank");
    }
}

#[test]
fn same_scene_seed_and_size_give_identical_png_bytes() {
    let Some(gpu) = gpu() else { return };
    let scene = Scene::builtin("asin-2d").unwrap();
    let a = png_bytes(gpu, &scene, 800, 450);
    let b = png_bytes(gpu, &scene, 800, 450);
    assert!(a == b, "two renders differ");
    let mut other = scene.clone();
    other.seed += 1;
    assert!(png_bytes(gpu, &other, 800, 450) != a, "a different seed drew the same figure");
}

#[test]
fn png_carries_seed_n_sampler_and_version() {
    let Some(gpu) = gpu() else { return };
    let scene = Scene::builtin("exponential").unwrap();
    let bytes = png_bytes(gpu, &scene, 640, 360);
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let reader = decoder.read_info().expect("valid PNG");
    let info = reader.info();
    assert_eq!((info.width, info.height), (640, 360));
    let text: std::collections::HashMap<String, String> =
        info.uncompressed_latin1_text.iter().map(|t| (t.keyword.clone(), t.text.clone())).collect();
    assert_eq!(text["warpscope:seed"], scene.seed.to_string());
    assert_eq!(text["warpscope:n"], scene.n.to_string());
    assert_eq!(text["warpscope:sampler"], "independent");
    assert_eq!(text["Software"], format!("warpscope {}", warpscope::VERSION));
}

/// The point cloud is drawn by the wgpu paint callback: the points panel of a 2D scene
/// must hold many pixels of the point colour, which nothing else in the figure uses.
#[test]
fn points_from_the_gpu_buffer_are_drawn() {
    let Some(gpu) = gpu() else { return };
    let scene = Scene::builtin("cosine-hemisphere").unwrap();
    let fig = render_scene(gpu, &scene, 640, 640).unwrap();
    let blue =
        fig.rgba.chunks(4).filter(|p| p[2] > 120 && p[0] < 110 && p[2] as i32 - p[0] as i32 > 60).count();
    assert!(blue > 5_000, "{blue} point-coloured pixels");
}

#[test]
fn the_figure_states_the_warnings_of_the_unnormalised_range() {
    let Some(gpu) = gpu() else { return };
    let scene = Scene::builtin("range-unnormalized").unwrap();
    let fig = render_scene(gpu, &scene, 640, 360).unwrap();
    assert!(
        fig.figure.warnings.iter().any(|w| w.contains("outside the domain")),
        "{:?}",
        fig.figure.warnings
    );
    let fixed = render_scene(gpu, &Scene::builtin("range-normalized").unwrap(), 640, 360).unwrap();
    assert!(fixed.figure.warnings.is_empty(), "{:?}", fixed.figure.warnings);
}

/// Dense clouds are splatted into counts per pixel on the GPU: the counts equal a CPU
/// projection of the same samples, and splatting in batches equals splatting at once.
#[test]
fn splatted_point_counts_match_the_cpu_projection() {
    use warpscope::figure::points::{LARGEST_DOT, PointCloudResources, PointStyle, dot_pixels, footprint};
    use warpscope::gpu::sampling::{Batch, SampleBuffer, SamplePipeline};
    use warpscope::sampling::Sampler;
    use warpscope::warp::Warp;
    let Some(gpu) = gpu() else { return };
    let n = 300_000u32;
    let full = SamplePipeline::new(
        gpu,
        SampleKernel::full(&Warp::DiskConcentric(DiskConcentric), Sampler::Independent),
    )
    .unwrap();
    let samples = full.generate(gpu, Batch::whole(n, 9)).unwrap();
    // The views' layout, (x, y) per sample, is what the window and figures splat.
    let pipeline = SamplePipeline::new(
        gpu,
        SampleKernel::for_views(&Warp::DiskConcentric(DiskConcentric), Sampler::Independent),
    )
    .unwrap();
    let buffer = SampleBuffer::with_layout(gpu, n, pipeline.layout);
    pipeline.run(gpu, &buffer, Batch::whole(n, 9));
    let full_buffer = SampleBuffer::new(gpu, n);
    full.run(gpu, &full_buffer, Batch::whole(n, 9));
    let mut points = PointCloudResources::new(gpu, wgpu::TextureFormat::Rgba8Unorm).unwrap();
    // Data [-1.1, 1.1]^2 onto a 300 x 200 view.
    let s = 2.0 / 2.2;
    let style = PointStyle {
        clip_from_data: [[s, 0.0, 0.0, 0.0], [0.0, s, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]],
        color: [0.1, 0.2, 0.5, 0.5],
        dims: 1,
    };
    let size = [300u32, 200u32];
    let splat = |points: &mut PointCloudResources, slot: usize, counts: &[u32]| {
        for &count in counts {
            let mut encoder = gpu.device.create_command_encoder(&Default::default());
            points.splat(&gpu.device, &gpu.queue, &mut encoder, slot, count, &style, size);
            gpu.queue.submit([encoder.finish()]);
        }
        points.read_density(gpu, slot).unwrap().unwrap()
    };
    // A dense cloud covers a pixel a sample; the first, sparse batches are larger dots,
    // splatted again once the cloud grows dense.
    let at_once = points.add_cloud(&buffer);
    let whole = splat(&mut points, at_once, &[n]);
    let in_batches = points.add_cloud(&buffer);
    let batched = splat(&mut points, in_batches, &[1000, 50_000, 200_001, 250_000, n]);
    assert_eq!(whole, batched, "splatting in batches changed the counts");
    let of_full = points.add_cloud(&full_buffer);
    assert_eq!(splat(&mut points, of_full, &[n]), whole, "the full layout splats as the views' one");
    let small = points.add_cloud(&buffer);
    let blocks = splat(&mut points, small, &[1000]);
    let pixels = (size[0] * size[1]) as u64;
    assert_eq!(footprint(1000, pixels), LARGEST_DOT, "a sparse cloud is drawn in the largest dots");
    assert_eq!(footprint(n, pixels), 1, "a dense cloud covers a pixel a sample");
    assert_eq!(
        blocks.iter().sum::<u32>(),
        1000 * dot_pixels(LARGEST_DOT),
        "a sparse cloud covers a round dot of the largest size a sample"
    );

    let mut cpu = vec![0u32; (size[0] * size[1]) as usize];
    for p in &samples {
        let (px, py) = ((p[0] * s * 0.5 + 0.5) * size[0] as f32, (0.5 - p[1] * s * 0.5) * size[1] as f32);
        if px >= 0.0 && py >= 0.0 && px < size[0] as f32 && py < size[1] as f32 {
            cpu[py as usize * size[0] as usize + px as usize] += 1;
        }
    }
    assert_eq!(whole.iter().sum::<u32>(), n, "every sample lands in the view");
    // Rounding of the projection (fused multiply-adds) may move a sample on a pixel edge.
    let moved: u32 = whole.iter().zip(&cpu).map(|(g, c)| g.abs_diff(*c)).sum();
    assert!(moved <= n / 10_000, "{moved} of {n} samples in other pixels than the CPU's");
}

/// egui's triangles drawn by warpscope's own pipelines (src/figure/meshes.rs, without the
/// branch that llvmpipe pays for at every pixel, and opaque fills without blending) give
/// egui-wgpu's pixels byte for byte, on every built-in scene: text, lines, fills, textures
/// (a hemisphere's cells, discs) and the points drawn beside them.
#[test]
fn own_mesh_pipeline_draws_the_pixels_egui_wgpu_draws() {
    use warpscope::figure::render::MeshPipeline;
    use warpscope::session::render::render_scene_with;
    let Some(gpu) = gpu() else { return };
    let (mut opaque_scenes, mut flat_scenes) = (Vec::new(), 0);
    let mut triangles = std::collections::HashMap::new();
    for (name, _) in BUILTIN_SCENES {
        let scene = Scene::builtin(name).unwrap().realised(gpu).unwrap_or_else(|e| panic!("{name}: {e}"));
        let theirs = render_scene_with(gpu, &scene, 800, 450, MeshPipeline::EguiWgpu).expect("renders");
        let ours = render_scene_with(gpu, &scene, 800, 450, MeshPipeline::Own).expect("renders");
        assert_eq!(theirs.own_triangles.total(), 0, "{name}");
        let drawn = ours.own_triangles;
        assert!(drawn.total() > 100, "{name}: only {drawn:?} triangles drawn by meshes.wgsl");
        assert!(drawn.textured > 0, "{name}: {drawn:?}");
        if drawn.opaque > 0 {
            opaque_scenes.push(*name);
        }
        flat_scenes += usize::from(drawn.flat > 0);
        triangles.insert(*name, drawn.total());
        let differing = theirs.rgba.chunks(4).zip(ours.rgba.chunks(4)).filter(|(a, b)| a != b).count();
        assert_eq!(differing, 0, "{name}: {differing} of 800 x 450 pixels differ");
    }
    // Histogram bars and grid cells are opaque fills; long lines are drawn flat.
    for name in ["exponential", "importance-1d", "range-normalized", "grid-linear"] {
        assert!(opaque_scenes.contains(&name), "{name} drew no opaque triangles: {opaque_scenes:?}");
    }
    // The hemisphere's 96 x 96 cells are one textured rectangle and its marks two triangles
    // each: the whole figure takes fewer triangles than the cells would alone.
    for name in ["importance", "hard-shadow"] {
        assert!(triangles[name] < 96 * 96, "{name}: {} triangles", triangles[name]);
    }
    assert!(flat_scenes >= BUILTIN_SCENES.len() / 2, "{flat_scenes} scenes drew flat triangles");
}

/// A figure's histogram of the warp's own samples holds every sample, binned on the GPU,
/// while the other statistics hold the CPU's copy of the first 65536: at N = 200000 its
/// bars and the samples outside them add up to N, and its bars are those of all N binned
/// on the CPU from the samples read back.
#[test]
fn a_figures_histogram_holds_every_sample_and_its_other_tests_the_first() {
    use warpscope::figure::Panel;
    use warpscope::gpu::sampling::{SampleLayout, SamplePipeline};
    let Some(gpu) = gpu() else { return };
    let n = 200_000u32;
    for view in [warpscope::scene::View::Histogram, warpscope::scene::View::Histograms] {
        let mut scene = Scene::builtin("exponential").unwrap();
        scene.n = n as u64;
        scene.views = vec![view];
        let session = warpscope::session::Session::settled(gpu, scene.clone()).expect("settles");
        let figure = session.figure();
        assert!(
            figure.footer.contains("chi-square of all N: p = ")
                && figure.footer.contains("other tests on the first 65536"),
            "{}: {}",
            view.name(),
            figure.footer
        );
        let pipeline = SamplePipeline::new(gpu, SampleKernel::for_views(&scene.warp, scene.sampler)).unwrap();
        assert_eq!(pipeline.layout, SampleLayout::Plane);
        let all = pipeline.generate(gpu, warpscope::gpu::sampling::Batch::whole(n, scene.seed)).unwrap();
        let mut checked = 0;
        for panel in &figure.panels {
            let Panel::Histogram(h) = panel else { continue };
            if !h.of_samples {
                continue;
            }
            let bins = h.bars.len();
            let width = (h.range.1 - h.range.0) / bins as f64;
            let mut counts = vec![0u64; bins];
            let mut outside = 0usize;
            // Bins as shaders/kernels/histogram.wgsl takes them, on [lo, hi] in f32.
            let (lo, hi) = (h.range.0 as f32, h.range.1 as f32);
            for s in &all {
                let x = s[0];
                if lo <= x && x <= hi {
                    let t = (x - lo) / (hi - lo) * bins as f32;
                    counts[(t as usize).min(bins - 1)] += 1;
                } else {
                    outside += 1;
                }
            }
            assert_eq!(h.outside, outside, "{}: samples outside the bars", h.title);
            for (k, (bar, count)) in h.bars.iter().zip(&counts).enumerate() {
                let expected = *count as f64 / (n as f64 * width);
                assert!(
                    (bar - expected).abs() <= 1e-9 * expected.max(1.0),
                    "bin {k}: {bar} against {expected}"
                );
            }
            checked += 1;
        }
        assert_eq!(checked, 1, "the {} view draws one histogram of the samples", view.name());
    }
}

/// One colour per thing across every built-in scene (every slide among them): a legend
/// label is drawn in one hue wherever it appears, a method's label in its kind's hue (the
/// rectangles and "midpoint", "uniform, independent" on every slide), the exact value in
/// the exact value's own style, which no guide shares, and two hues on one figure in
/// colours a hall tells apart.
#[test]
fn one_label_has_one_colour_across_every_scene() {
    use warpscope::figure::draw::hue_color;
    use warpscope::figure::model::{Hue, Panel};
    let Some(gpu) = gpu() else { return };
    let mut hues: std::collections::BTreeMap<String, (Hue, String)> = Default::default();
    let mut failures = Vec::new();
    let mut rectangles = Vec::new();
    let style = warpscope::figure::plot::PlotStyle::light();
    for (name, _) in BUILTIN_SCENES {
        let scene = Scene::builtin(name).unwrap().realised(gpu).unwrap_or_else(|e| panic!("{name}: {e}"));
        let figure = render_scene(gpu, &scene, 640, 360).expect("renders").figure;
        // Two things on one figure are told apart: their colours lie apart in RGB.
        let mut shown: Vec<Hue> = Vec::new();
        for panel in &figure.panels {
            if let Panel::Lines(chart) = panel {
                shown.extend(chart.series.iter().filter_map(|s| s.color));
            }
        }
        shown.sort_by_key(|h| format!("{h:?}"));
        shown.dedup();
        for (i, a) in shown.iter().enumerate() {
            for b in &shown[i + 1..] {
                let (ca, cb) = (hue_color(*a, &style), hue_color(*b, &style));
                let d = [
                    ca.r() as f32 - cb.r() as f32,
                    ca.g() as f32 - cb.g() as f32,
                    ca.b() as f32 - cb.b() as f32,
                ];
                let distance = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                if distance < 60.0 {
                    failures.push(format!(
                        "{name}: {a:?} and {b:?} are {distance:.0} apart in RGB ({ca:?}, {cb:?})"
                    ));
                }
            }
        }
        for panel in &figure.panels {
            let Panel::Lines(chart) = panel else { continue };
            for s in &chart.series {
                if chart.title.contains("rectangles") && !s.band.is_empty() {
                    rectangles.push((name, s.name.clone(), s.color));
                }
                let exact = s.name.starts_with("exact ");
                if exact != (s.color == Some(Hue::Exact)) {
                    failures.push(format!("{name}: '{}' is drawn as {:?}", s.name, s.color));
                }
                let Some(hue) = s.color else { continue };
                match hues.get(&s.name) {
                    Some((seen, there)) if *seen != hue => {
                        failures.push(format!("'{}' is {hue:?} in {name} but {seen:?} in {there}", s.name))
                    }
                    _ => {
                        hues.insert(s.name.clone(), (hue, name.to_string()));
                    }
                }
            }
        }
    }
    let method = |label: &str| hues.get(label).map(|(h, _)| *h);
    use warpscope::figure::model::MethodKind;
    for (label, kind) in [("uniform, independent", MethodKind::Uniform), ("midpoint", MethodKind::Midpoint)] {
        assert_eq!(method(label), Some(Hue::Method(kind, 0)), "{label}");
    }
    // The rectangles are the midpoint rule's, by name and colour: the legend lists the rule once.
    assert!(!rectangles.is_empty());
    for (scene, label, hue) in &rectangles {
        assert_eq!(
            (label.as_str(), *hue),
            ("midpoint", Some(Hue::Method(MethodKind::Midpoint, 0))),
            "{scene}: the rectangles are the midpoint rule's"
        );
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The noisy-image slide's pixels are honest estimates: pooled over the pixels, each warp's
/// sits within 4 standard errors of the closed-form irradiance; the RMS error measured
/// against the exact image is the one the pixels' variance predicts at every N of the chart
/// (within 10%, over 4096 pixels); cosine-weighted directions are less noisy than uniform ones.
#[test]
fn the_noisy_images_converge_to_the_irradiance_with_the_noise_their_variance_predicts() {
    use warpscope::figure::views::{HALF, Ladders, Preparation, exact_irradiance, ground_point, noisy_image};
    let Some(gpu) = gpu() else { return };
    let scene = Scene::builtin("noisy-image").expect("the scene");
    let (ladders, stop) = (Ladders::default(), std::sync::atomic::AtomicBool::new(false));
    let p = Preparation { gpu, ladders: &ladders, stop: &stop };
    let image = gpu.block_on(noisy_image(&p, &scene)).expect("the images");
    let side = (image.means[0].len() as f64).sqrt() as usize;
    let exact: Vec<f64> =
        (0..side * side).map(|k| exact_irradiance(ground_point(k % side, k / side))).collect();
    for w in 0..2 {
        let error: f64 = exact.iter().enumerate().map(|(k, e)| image.means[w][k] - e).sum();
        let sigma = image.variances[w].iter().map(|v| v / (2 * HALF) as f64).sum::<f64>().sqrt();
        let z = error / sigma;
        eprintln!(
            "warp {w}: mean error {:.3e}, z = {z:.2}; RMS error {:.4} (predicted {:.4})",
            error / exact.len() as f64,
            image.rmse[w],
            image.predicted[w]
        );
        assert!(z.abs() < 4.0, "warp {w}: the pixels miss the closed form by {z:.1} standard errors");
        for [n, measured, predicted] in &image.errors[w] {
            assert!(
                (measured / predicted - 1.0).abs() < 0.1,
                "warp {w}, N = {n}: measured noise {measured} against predicted {predicted}"
            );
        }
    }
    // The ball is in view of most pixels: 0.56 seen.
    assert!(
        image.rmse[1] < 0.65 * image.rmse[0],
        "cosine-weighted {} against uniform {}",
        image.rmse[1],
        image.rmse[0]
    );
    // The images' titles say their RMS errors, `rmse`, which is the chart's measured point at
    // the scene's N; and the image drawn has about that error against the exact image drawn
    // beside it (one of the two images `rmse` pools: within 10% over 4096 pixels).
    use warpscope::figure::Panel;
    let spp = (scene.n as usize).min(HALF);
    let fields: Vec<&warpscope::figure::model::FieldPanel> =
        image.panels.iter().filter_map(|p| if let Panel::Field(f) = p { Some(f) } else { None }).collect();
    let exact_drawn =
        fields.iter().find(|f| f.title.starts_with("the exact irradiance")).expect("the exact image");
    for (w, field) in fields.iter().take(2).enumerate() {
        let title = &field.title;
        assert!(
            title.ends_with(&format!("N = {spp}: RMS error {:.2}", image.rmse[w])),
            "{title}: rmse {}",
            image.rmse[w]
        );
        let at_spp = image.errors[w].iter().find(|e| e[0] == spp as f64).expect("the chart's point at N");
        assert_eq!(at_spp[1], image.rmse[w], "warp {w}: the chart's point at N = {spp}");
        let drawn =
            (fields[w].values.iter().zip(&exact_drawn.values).map(|(v, e)| (v - e).powi(2)).sum::<f64>()
                / exact.len() as f64)
                .sqrt();
        assert!(
            (drawn / image.rmse[w] - 1.0).abs() < 0.1,
            "warp {w}: the image drawn is {drawn} off, its title says {}",
            image.rmse[w]
        );
    }
    let chart = image.panels.iter().find(|p| p.title().starts_with("RMS error")).expect("the chart");
    assert_eq!(chart.title(), format!("RMS error: {:.1} times less noise", image.rmse[0] / image.rmse[1]));
}

/// The intervals slide's experiments: independent points' 95% intervals hold the integral
/// in 95% of 400 runs (within 4 binomial standard deviations, 17 runs); stratified and
/// Sobol points' independent-sample intervals overstate their error and hold it in at
/// least 99%.
#[test]
fn independent_intervals_cover_95_percent_and_stratified_ones_more() {
    use warpscope::figure::views::{Ladders, Preparation, interval_runs};
    let Some(gpu) = gpu() else { return };
    let scene = Scene::builtin("intervals").expect("the scene");
    let (ladders, stop) = (Ladders::default(), std::sync::atomic::AtomicBool::new(false));
    let p = Preparation { gpu, ladders: &ladders, stop: &stop };
    let runs = gpu.block_on(interval_runs(&p, &scene)).expect("the runs");
    assert_eq!(runs.methods.len(), 3);
    for m in &runs.methods {
        let (covering, total) = (m.covering(runs.reference) as f64, m.runs.len() as f64);
        eprintln!("{}: {covering} of {total}", m.label);
        if m.label.ends_with("independent") {
            let sigma = (total * 0.05 * 0.95).sqrt();
            assert!(
                (covering - 0.95 * total).abs() < 4.0 * sigma,
                "{}: {covering} of {total} cover",
                m.label
            );
        } else {
            assert!(covering >= 0.99 * total, "{}: only {covering} of {total} cover", m.label);
        }
    }
    // The chart draws each method's first 40 runs a row each, in the miss colour exactly
    // where the interval drawn leaves out the integral, and its title says each method's
    // share, counted here from the runs.
    use warpscope::figure::Panel;
    use warpscope::figure::model::Hue;
    let Panel::Lines(chart) = warpscope::figure::views::intervals_chart(&runs) else {
        panic!("a line chart")
    };
    for m in &runs.methods {
        let (mut covers, mut misses) = (0, 0);
        for series in
            chart.series.iter().filter(|s| s.name == m.label || s.name == format!("{}: misses", m.label))
        {
            let missing = series.name.ends_with(": misses");
            assert_eq!(series.color == Some(Hue::Miss), missing, "{}: its colour", series.name);
            for ends in series.points.chunks(2) {
                let (low, high) = (ends[0][0], ends[1][0]);
                let holds = low <= runs.reference && runs.reference <= high;
                assert_eq!(
                    holds, !missing,
                    "{}: row {} [{low}, {high}] is drawn as it is not",
                    series.name, ends[0][1]
                );
                if missing { misses += 1 } else { covers += 1 }
            }
        }
        assert_eq!(covers + misses, m.runs.len().min(40), "{}: rows drawn", m.label);
        let holding = m
            .runs
            .iter()
            .filter(|(mean, half)| mean - half <= runs.reference && runs.reference <= mean + half)
            .count();
        let name = m.label.rsplit(", ").next().unwrap();
        let share = format!(
            "{name} {holding}/{} ({:.0}%)",
            m.runs.len(),
            100.0 * holding as f64 / m.runs.len() as f64
        );
        assert!(chart.title.contains(&share), "{}: the title says {}", share, chart.title);
    }
}

/// The residual map of the disk with its Jacobian forgotten (r = xi1, still claiming
/// p = 1/pi): every drawn value is its cell's (O - E) / sqrt(E), the cells of smallest r^2
/// hold far more samples than claimed (mean residual above 4) and those at the rim fewer
/// (below -1); the correct disk's residuals are noise, mean square within 0.15 of 1 and none
/// beyond 5.5 over its 961 cells.
#[test]
fn the_residual_map_shows_where_a_forgotten_jacobian_crowds_the_samples() {
    use warpscope::figure::Panel;
    use warpscope::warp::{DiskPolar, Warp};
    let Some(gpu) = gpu() else { return };
    for jacobian in [false, true] {
        let mut scene = Scene::builtin("residuals").expect("the scene");
        scene.warp = Warp::DiskPolar(DiskPolar { jacobian });
        let session = warpscope::session::Session::settled(gpu, scene).expect("it settles");
        let field = session
            .figure()
            .panels
            .iter()
            .find_map(|p| match p {
                Panel::Field(f) if f.diverging => Some(f.clone()),
                _ => None,
            })
            .expect("the residual map");
        let (side, cells) = (field.resolution, &session.report().cells);
        assert_eq!(cells.len(), side * side);
        for (v, (o, e)) in field.values.iter().zip(cells) {
            assert!((v - (o - e) / e.sqrt()).abs() < 1e-9, "{v} for O = {o}, E = {e}");
        }
        // The title says the largest |z| and its cell, as the values have them.
        let (at, largest) = field
            .values
            .iter()
            .enumerate()
            .fold((0, 0.0f64), |(k, m), (i, v)| if v.abs() > m { (i, v.abs()) } else { (k, m) });
        let centre = |k: usize| (k as f64 + 0.5) / side as f64;
        let said = format!(
            "largest |z| = {largest:.1} at r^2 = {:.2}, phi / 2 pi = {:.2}",
            centre(at % side),
            centre(at / side)
        );
        assert!(field.title.contains(&said), "{}: not '{said}'", field.title);
        let column = |i: usize| (0..side).map(|j| field.values[j * side + i]).sum::<f64>() / side as f64;
        if jacobian {
            let largest = field.values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let mean_square = field.values.iter().map(|v| v * v).sum::<f64>() / field.values.len() as f64;
            assert!(
                largest < 5.5 && (mean_square - 1.0).abs() < 0.15,
                "largest {largest}, mean square {mean_square}"
            );
        } else {
            assert!(
                column(0) > 4.0 && column(side - 1) < -1.0,
                "centre {}, rim {}",
                column(0),
                column(side - 1)
            );
        }
    }
}
