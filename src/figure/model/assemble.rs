//! A scene's figure put together from its views' panels, and its histograms redrawn
//! from the GPU's counts.

use super::binning::{axis_name, discrete_histogram, histogram, pad, union};
use super::grid::{MappedGrid, grid_cells};
use super::integrand_views::{radiance_view, weight_view};
use super::samples::{canonical_points, point_view, standard_library_samples};
use super::{FIGURE_ALPHA, Figure, GpuInputs, GridPanel, Histogram, Panel};
use crate::scene::{Scene, View};
use crate::stats::suite::{Report, evaluate};
use crate::warp::{Density, Domain, Warp, warps};

impl Figure {
    /// Builds the figure of `scene` from its samples (as the GPU wrote them) and what the
    /// GPU computed for its views; a session adds the integrations' charts and what the GPU
    /// reduced (src/session/).
    pub fn new(scene: &Scene, samples: &[[f32; 4]], gpu: &GpuInputs) -> (Figure, Report) {
        let ladder = gpu.ladder.as_ref();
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
        let domain = warp.domain();
        let mut panels = Vec::new();
        let mut warnings = report.problems.clone();
        // Given a scene that was not realised, say so rather than draw NaN or flat lines.
        let unscanned = scene.integration.as_ref().and_then(|s| s.integrand.unscanned());
        if let Some(f) = warp.untabulated().or(unscanned) {
            warnings.insert(0, crate::gpu::GpuError::unrealised(f).to_string());
        }
        let mut caption = scene.caption.clone();
        for view in &scene.views {
            match view {
                View::Inverse => match (&scene.inverse, warp) {
                    (Some(_), Warp::Tabulated { density: Density::Typed(_), .. }) => {
                        let Some(result) = &gpu.inverse else { continue };
                        match result {
                            Ok(check) => {
                                panels.extend(crate::figure::reports::inverse_check_figure(check).panels);
                                if check.passed {
                                    caption =
                                        format!("{caption}  Your inverse is correct.").trim().to_string();
                                } else {
                                    warnings.extend(check.findings.iter().map(|f| format!("inverse: {f}")));
                                }
                            }
                            Err(e) => warnings.push(format!("inverse: {e}")),
                        }
                    }
                    _ => warnings.push("the inverse view needs a typed warp with an inverse".into()),
                },
                View::Histogram if matches!(warp, Warp::Discrete { .. }) => {
                    panels.push(Panel::Histogram(discrete_histogram(warp, &table, &xs)))
                }
                View::Histogram => {
                    let mut h = histogram("histogram of X, pdf in red", &xs, domain.display_range(), &|x| {
                        warps::pdf(warp, &table, [x, 0.0, 0.0])
                    });
                    h.x_label = axis_name(warp);
                    h.of_samples = true;
                    panels.push(Panel::Histogram(h));
                }
                View::Histograms => {
                    let us: Vec<f64> = xi.iter().map(|u| u[0] as f64).collect();
                    let mut hx = histogram("xi: canonical uniform", &us, (0.0, 1.0), &|_| 1.0);
                    hx.x_label = "xi".into();
                    panels.push(Panel::Histogram(hx));
                    if let Some(reference) = standard_library_samples(warp, samples.len(), scene.seed) {
                        let h = histogram(
                            "R: rand_distr's own sampler",
                            &reference,
                            domain.display_range(),
                            &|x| warps::pdf(warp, &table, [x, 0.0, 0.0]),
                        );
                        panels.push(Panel::Histogram(h));
                    }
                    let mut h = histogram("X = P^-1(xi): warped", &xs, domain.display_range(), &|x| {
                        warps::pdf(warp, &table, [x, 0.0, 0.0])
                    });
                    h.of_samples = true;
                    panels.push(Panel::Histogram(h));
                }
                View::Points => panels.push(Panel::Points(point_view(warp, samples))),
                View::Radiance => match &scene.integration {
                    Some(spec) => panels.push(Panel::Field(radiance_view(&spec.integrand, warp, samples))),
                    None => warnings.push("the radiance view needs an [integrate] section".into()),
                },
                View::Dimensions => match &gpu.dimensions {
                    Some(panel) => panels.push(panel.clone()),
                    None => warnings.push("the dimensions view: the chart has not been run".into()),
                },
                View::Stability => match ladder {
                    Some(report) => panels.extend(crate::figure::reports::ladder_panels(report)),
                    None => warnings.push("the stability view: the ladder has not been measured".into()),
                },
                View::Rectangles | View::Trapezoids => {
                    let integrand = scene.integration.as_ref().map(|spec| &spec.integrand);
                    let n = crate::figure::lecture::pieces(scene.n);
                    let panel = integrand.and_then(|f| match view {
                        View::Rectangles => crate::figure::lecture::rectangles(f, n, scene.interval),
                        _ => crate::figure::lecture::trapezoids(f, n, scene.interval),
                    });
                    match panel {
                        Some(p) => panels.push(p),
                        None => warnings.push(format!("the {} view needs a 1D integrand", view.name())),
                    }
                }
                View::Probability => match scene.interval {
                    Some(interval) => {
                        match crate::figure::lecture::probability(warp, &table, interval, &xs) {
                            Ok(p) => panels.extend(p),
                            Err(e) => warnings.push(e),
                        }
                    }
                    None => warnings.push("the probability view needs interval = [a, b]".into()),
                },
                View::Moments => match crate::figure::lecture::moments_chart(warp, &table, &xs) {
                    Ok(p) => panels.push(p),
                    Err(e) => warnings.push(e),
                },
                View::Segments => {
                    panels.extend(crate::figure::lecture::segments(warp, &table, &xs, scene.interval))
                }
                View::Estimator => match &gpu.estimator {
                    Some(runs) => panels.push(crate::figure::lecture::estimator_chart(runs)),
                    None => warnings.push("the estimator view: the runs have not been made".into()),
                },
                View::Weights => {
                    if let Some(spec) = &scene.integration {
                        panels.push(Panel::Weights(weight_view(&spec.integrand, warp, &table, samples)));
                    }
                }
                View::Grid => {
                    let map = |u: [f32; 2]| -> [f32; 4] {
                        if warp.is_1d() {
                            let s = warps::sample(warp, &table, [u[0], 0.0, 0.0]);
                            [s[0], u[1], 0.0, s[3]]
                        } else {
                            warps::sample(warp, &table, [u[0], u[1], 0.0])
                        }
                    };
                    let plain = grid_cells(&|u| [u[0], u[1], 0.0, 1.0]);
                    panels.push(Panel::Grid(GridPanel {
                        title: "regular grid in (xi1, xi2)".into(),
                        x_label: "xi1".into(),
                        y_label: "xi2".into(),
                        x: pad((0.0, 1.0)),
                        y: pad((0.0, 1.0)),
                        inverse_pdf: vec![1.0; plain.cells.len()],
                        cells: plain.cells,
                        lines: plain.lines,
                    }));
                    let MappedGrid { cells, inverse_pdf, lines } = grid_cells(&map);
                    let all = || cells.iter().flatten();
                    let (x, y) = match &domain {
                        Domain::Rect(dx, dy) => (
                            union(dx.display_range(), all().map(|p| p[0])),
                            union(dy.display_range(), all().map(|p| p[1])),
                        ),
                        Domain::Disk => ((-1.0, 1.0), (-1.0, 1.0)),
                        d => (union(d.display_range(), all().map(|p| p[0])), (0.0, 1.0)),
                    };
                    panels.push(Panel::Grid(GridPanel {
                        title: "warped: cell area = 1/p, lighter is larger".into(),
                        x_label: "x".into(),
                        y_label: if warp.is_1d() { "xi2".into() } else { "y".into() },
                        x: pad(x),
                        y: pad(y),
                        cells,
                        inverse_pdf,
                        lines,
                    }));
                }
            }
        }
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
pub fn chi_square_text(report: &Report, sampler: crate::sampling::Sampler, samples: usize) -> String {
    if let Some(f) = &report.chi2.failure {
        format!("chi-square: {f}")
    } else if !sampler.is_independent() {
        format!("chi-square not applied: {} points are not independent", sampler.name())
    } else if report.chi2.dof == 0 {
        format!("chi-square not applied: {samples} samples are too few")
    } else {
        format!("chi-square p = {:.3} ({} dof)", report.chi2.p_value, report.chi2.dof)
    }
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
