//! Snapshots of the panel and of two scenes' figures, rendered headless by egui_kittest on
//! wgpu (tolerances in kittest.toml). `UPDATE_SNAPSHOTS=1 cargo test` regenerates them.
//! The figures use samples from the CPU warps, so they need no GPU sampling pipeline.

use egui_kittest::Harness;
use warpscope::app::controls::{Controls, controls_ui};
use warpscope::figure::Figure;
use warpscope::figure::draw::figure_ui;
use warpscope::figure::plot::PlotStyle;
use warpscope::sampling::SamplerConfig;
use warpscope::sampling::samplers::CpuSampler;
use warpscope::scene::Scene;
use warpscope::warp::warps;

fn mirror_samples(scene: &Scene) -> Vec<[f32; 4]> {
    let dims = scene.warp.canonical_dims();
    let cpu = CpuSampler::new(scene.sampler, SamplerConfig::new(scene.seed, scene.n, dims));
    let table = scene.warp.table().unwrap_or_default();
    (0..scene.n).map(|i| warps::sample(&scene.warp, &table, cpu.point(i, dims))).collect()
}

#[test]
fn panel_snapshot() {
    if crate::common::gpu().is_none() {
        return;
    }
    let scene = Scene::builtin("exponential").unwrap();
    let mut harness = Harness::builder().with_size(egui::vec2(280.0, 480.0)).build_ui_state(
        |ui, c: &mut Controls| {
            controls_ui(ui, c, None);
        },
        Controls::from_scene(&scene, "exponential"),
    );
    harness.run();
    harness.snapshot("panel_exponential");
}

fn figure_snapshot(name: &str) {
    if crate::common::gpu().is_none() {
        return;
    }
    let scene = Scene::builtin(name).unwrap();
    let (figure, _) = Figure::new(&scene, &mirror_samples(&scene), &Default::default());
    let builder = Harness::builder().with_size(egui::vec2(960.0, 540.0));
    let mut harness = builder.with_context_setup(warpscope::figure::fonts::install).build_ui(|ui| {
        let rect = ui.max_rect();
        // The window and `render` clear to the background; the harness does not.
        ui.painter().rect_filled(rect, 0.0, PlotStyle::light().background);
        figure_ui(ui, rect, &figure, &PlotStyle::light(), &Vec::new());
    });
    harness.run();
    harness.snapshot(format!("figure_{name}"));
}

#[test]
fn exponential_figure_snapshot() {
    figure_snapshot("exponential");
}

#[test]
fn warped_grid_figure_snapshot() {
    figure_snapshot("grid-linear-2d");
}
