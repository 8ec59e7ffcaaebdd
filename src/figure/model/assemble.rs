//! A scene's figure put together from its views' panels, and its histograms redrawn
//! from the GPU's counts.

use super::{FIGURE_ALPHA, Figure, Histogram, Panel};
use crate::figure::views::{self, Drawn, GpuInputs, Samples};
use crate::sampling::samplers::CpuSampler;
use crate::sampling::{Sampler, SamplerConfig};
use crate::scene::Scene;
use crate::stats::suite::{Report, evaluate};
use crate::warp::warps;

/// The title and caption of a scene edited away from its file: derived from what it now
/// draws, since the file's may claim what no longer holds (a range, a constant, a map).
pub fn edited_heading(scene: &Scene) -> (String, String) {
    let warp = &scene.warp;
    let summary = crate::warp::registrations().find(|r| r.name == warp.name()).map_or("", |r| r.summary);
    let mut caption = vec![format!("{}: {summary}", warp.name())];
    let title = match &scene.integration {
        Some(spec) => {
            let methods: Vec<String> = spec.methods.iter().map(|m| m.label()).collect();
            caption.insert(0, format!("methods: {}", methods.join("; ")));
            format!("Edited: the integral of {}", spec.integrand.formula())
        }
        None => format!("Edited: {}", warp.describe()),
    };
    caption.push(format!("N = {}, seed {}, {} sampler", scene.n, scene.seed, scene.sampler.name()));
    (title, caption.join("  ·  "))
}

/// The canonical points behind the samples, recomputed on the CPU.
pub fn canonical_points(sampler: Sampler, seed: u32, n: u64, dims: u32) -> Vec<[f32; 3]> {
    let cpu = CpuSampler::new(sampler, SamplerConfig::new(seed, n, dims));
    (0..n).map(|i| cpu.point(i, dims)).collect()
}

impl Figure {
    /// Builds the figure of `scene` from its samples (as the GPU wrote them) and what the
    /// GPU computed for its views; a session adds the integrations' charts and what the GPU
    /// reduced (src/session/).
    pub fn new(scene: &Scene, samples: &[[f32; 4]], gpu: &GpuInputs) -> (Figure, Report) {
        let warp = &scene.warp;
        let table = warp.table().unwrap_or_default();
        let xi = canonical_points(scene.sampler, scene.seed, samples.len() as u64, warp.canonical_dims());
        let independent = scene.sampler.is_independent();
        let report = evaluate(
            warp,
            &table,
            samples,
            &xi,
            &crate::stats::suite::Expected::of(warp, &table, [None, None]),
            FIGURE_ALPHA,
            independent,
        );
        let xs: Vec<f64> = samples.iter().map(|s| s[0] as f64).collect();
        let mut warnings = if views::draw_samples(scene) { report.problems.clone() } else { Vec::new() };
        // Given a scene that was not realised, say so rather than draw NaN or flat lines.
        let unscanned = scene.integration.as_ref().and_then(|s| s.integrand.unscanned());
        if let Some(f) = warp.untabulated().or(unscanned) {
            warnings.insert(0, crate::gpu::GpuError::unrealised(f).to_string());
        }
        let cpu = Samples { scene, table: &table, samples, xi: &xi, xs: &xs, report: &report };
        let mut drawn = Drawn::default();
        for view in &scene.views {
            views::of(*view).draw(&cpu, gpu.of(*view), &mut drawn);
        }
        let Drawn { panels, warnings: from_views, caption_notes } = drawn;
        warnings.extend(from_views);
        let caption = std::iter::once(scene.caption.as_str())
            .chain(caption_notes.iter().map(String::as_str))
            .collect::<Vec<_>>()
            .join("  ")
            .trim()
            .to_string();
        let chi2 = chi_square_text(&report, scene.sampler, samples.len());
        let footer = format!(
            "{}  ·  N = {}  ·  seed {}  ·  sampler {}  ·  {}  ·  warpscope {}",
            warp.describe(),
            samples.len(),
            scene.seed,
            scene.sampler.name(),
            chi2,
            crate::VERSION,
        );
        let figure = Figure { title: scene.title.clone(), caption, footer, warnings, panels };
        (figure, report)
    }
}

/// The footer's chi-square: the test of `report` over its `samples`, or why it does not apply.
pub fn chi_square_text(report: &Report, sampler: Sampler, samples: usize) -> String {
    if let Some(f) = &report.chi2.failure {
        format!("chi-square: {f}")
    } else if !sampler.is_independent() {
        format!("chi-square not applied: {} points are not independent", sampler.name())
    } else if report.chi2.dof == 0 {
        format!("chi-square not applied: {samples} samples are too few")
    } else {
        format!("chi-square {}", p_text(report.chi2.p_value, report.chi2.dof))
    }
}

/// A chi-square p with its degrees of freedom and the level below which a figure rejects
/// the pdf: a right pdf's p is uniform on [0, 1], so 0.03 is no verdict, and the footer says so.
pub fn p_text(p: f64, dof: usize) -> String {
    format!("p = {p:.3} ({dof} dof; rejected below {FIGURE_ALPHA:e})")
}

impl Figure {
    /// Redraws the histograms of the warp's samples from counts of every sample binned on
    /// the GPU (on `scene`'s display range), with their chi-square test against the pdf.
    /// Returns the test, None for warps without a closed-form CDF.
    pub fn use_gpu_histogram(
        &mut self,
        scene: &Scene,
        counts: &crate::gpu::histogram::HistogramCounts,
    ) -> Option<crate::stats::chi2::ChiSquare> {
        let warp = &scene.warp;
        let table = warp.table().unwrap_or_default();
        let range = warp.domain().display_range();
        let cdf = |x: f64| warps::cdf(warp, &table, x);
        let total = counts.total();
        let wide: Vec<u64> = counts.bins.iter().map(|&c| c as u64).collect();
        let outside = (counts.below + counts.above) as usize;
        for panel in &mut self.panels {
            if let Panel::Histogram(h) = panel
                && h.of_samples
            {
                let mut fresh =
                    Histogram::from_counts(&h.title, &wide, outside, total as usize, range, &|x| {
                        warps::pdf(warp, &table, [x, 0.0, 0.0])
                    });
                fresh.x_label = h.x_label.clone();
                fresh.of_samples = true;
                *h = fresh;
            }
        }
        // Expected counts per bin from the CDF, plus below and above the range.
        let bins = counts.bins.len();
        let edge = |k: usize| range.0 + (range.1 - range.0) * k as f64 / bins as f64;
        let mut expected: Vec<f64> =
            (0..bins).map(|k| Some(cdf(edge(k + 1))? - cdf(edge(k))?)).collect::<Option<Vec<f64>>>()?;
        expected.push(cdf(range.0)?);
        expected.push(1.0 - cdf(range.1)?);
        let expected: Vec<f64> = expected.iter().map(|p| p.max(0.0) * total as f64).collect();
        let mut observed: Vec<f64> = counts.bins.iter().map(|&c| c as f64).collect();
        observed.push(counts.below as f64);
        observed.push(counts.above as f64);
        Some(crate::stats::chi2::chi_square(&observed, &expected))
    }
}
