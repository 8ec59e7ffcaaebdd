//! What a figure shows, computed from a scene and its samples: histograms, point views,
//! warped grids, and the labels and warnings around them.

use crate::sampling::sampler::CpuSampler;
use crate::sampling::{Sampler, SamplerConfig};
use crate::scene::{Scene, View};
use crate::stats::suite::{Report, evaluate};
use crate::warp::{Density, Domain, Warp, mirror};
use rand::SeedableRng;
use rand_distr::Distribution;

/// One panel of a figure.
#[derive(Clone, Debug)]
pub enum Panel {
    Histogram(Histogram),
    Points(PointView),
    Grid(GridView),
    Lines(LineChart),
    Weights(WeightView),
    Field(FieldView),
}

/// A hemisphere integrand seen from above: each direction (x, y, z >= 0) drawn at (x, y)
/// and shaded by f there (radiance times cos theta), with sample directions marked.
#[derive(Clone, Debug)]
pub struct FieldView {
    pub title: String,
    /// Cells per side over [-1, 1]^2.
    pub resolution: usize,
    /// f per cell, row by row from y = -1 up; NaN outside the unit disk.
    pub values: Vec<f64>,
    pub max: f64,
    /// (x, y) of the first sample directions.
    pub marks: Vec<[f64; 2]>,
    /// What the shades mean, for the line under the view.
    pub legend: String,
}

impl Panel {
    pub fn title(&self) -> &str {
        match self {
            Panel::Histogram(h) => &h.title,
            Panel::Points(p) => &p.title,
            Panel::Grid(g) => &g.title,
            Panel::Lines(l) => &l.title,
            Panel::Weights(w) => &w.title,
            Panel::Field(f) => &f.title,
        }
    }
}

/// Samples of a pdf on the curve of the integrand, coloured by their weight 1/p.
#[derive(Clone, Debug)]
pub struct WeightView {
    pub title: String,
    pub x: (f64, f64),
    pub y: (f64, f64),
    pub curve: Vec<[f64; 2]>,
    /// (x, f(x), 1/p(x)) of the first samples.
    pub marks: Vec<[f64; 3]>,
}

/// Curves against a common x axis, either axis optionally logarithmic.
#[derive(Clone, Debug)]
pub struct LineChart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub log_x: bool,
    pub log_y: bool,
    pub series: Vec<Series>,
}

#[derive(Clone, Debug)]
pub struct Series {
    pub name: String,
    pub points: Vec<[f64; 2]>,
    /// Index into the chart palette; reference lines use `None` (drawn grey and dashed).
    pub color: Option<usize>,
    /// (x, low, high) of a shaded band, such as a 95% interval.
    pub band: Vec<[f64; 3]>,
    /// A reference line drawn dotted rather than dashed (a second guide).
    pub dotted: bool,
    /// Whether each point is marked (measurements); shapes and curves are lines only.
    pub markers: bool,
}

impl Series {
    /// Measured points in palette colour `color`, each marked.
    pub fn measured(name: impl Into<String>, points: Vec<[f64; 2]>, color: usize) -> Series {
        Series {
            name: name.into(),
            points,
            color: Some(color),
            band: Vec::new(),
            dotted: false,
            markers: true,
        }
    }

    /// A densely sampled curve or a shape's outline in palette colour `color`: a line only.
    pub fn curve(name: impl Into<String>, points: Vec<[f64; 2]>, color: usize) -> Series {
        Series { markers: false, ..Series::measured(name, points, color) }
    }

    /// A grey reference line: dashed, or dotted for a second one.
    pub fn guide(name: impl Into<String>, points: Vec<[f64; 2]>, dotted: bool) -> Series {
        Series { name: name.into(), points, color: None, band: Vec::new(), dotted, markers: true }
    }
}

#[derive(Clone, Debug)]
pub struct Histogram {
    pub title: String,
    pub x_label: String,
    pub range: (f64, f64),
    /// Bar heights: density for continuous warps, probability for discrete ones.
    pub bars: Vec<f64>,
    /// Bar centres for discrete warps (None: equal bins across the range).
    pub centers: Option<Vec<f64>>,
    /// The analytic pdf (or probabilities) to draw over the bars.
    pub curve: Vec<[f64; 2]>,
    pub y_max: f64,
    /// Samples outside the drawn range.
    pub outside: usize,
    /// Whether the bars count the warp's own samples (which the window bins on the GPU).
    pub of_samples: bool,
}

impl Histogram {
    /// A histogram of `total` values from its counts on equal bins of `range`.
    pub fn from_counts(
        title: &str,
        counts: &[u64],
        outside: usize,
        total: usize,
        range: (f64, f64),
        density: &dyn Fn(f64) -> f64,
    ) -> Histogram {
        let width = (range.1 - range.0) / counts.len() as f64;
        let bars: Vec<f64> = counts.iter().map(|c| *c as f64 / (total.max(1) as f64 * width)).collect();
        let curve: Vec<[f64; 2]> = (0..=400)
            .map(|i| {
                let x = range.0 + (range.1 - range.0) * i as f64 / 400.0;
                [x, density(x)]
            })
            .collect();
        let y_max = bars.iter().chain(curve.iter().map(|c| &c[1])).fold(0.0f64, |m, v| m.max(*v)) * 1.1;
        let curve = simplify_curve(&curve);
        Histogram {
            title: title.into(),
            x_label: "x".into(),
            range,
            bars,
            centers: None,
            curve,
            y_max: if y_max > 0.0 { y_max } else { 1.0 },
            outside,
            of_samples: false,
        }
    }
}

#[derive(Clone, Debug)]
pub struct PointView {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub x: (f64, f64),
    pub y: (f64, f64),
    pub count: u32,
    /// 2: draw (x, y); 3: project (x, y, z) with `view_from_world`.
    pub dims: u32,
    pub view_from_world: Option<glam::Mat4>,
    /// The CDF drawn over the (X, xi) points of a 1D warp: the inversion diagram.
    pub cdf: Vec<[f64; 2]>,
}

#[derive(Clone, Debug)]
pub struct GridView {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub x: (f64, f64),
    pub y: (f64, f64),
    /// Outline of each cell, as a closed polyline in data space (the fills).
    pub cells: Vec<Vec<[f64; 2]>>,
    /// The grid's lines, xi1 = const then xi2 = const, as open polylines in data space
    /// (`simplify_curve`d): the cells' edges, each drawn once.
    pub lines: Vec<Vec<[f64; 2]>>,
    /// Area change 1/p at each cell's centre.
    pub inverse_pdf: Vec<f64>,
}

/// Everything drawn in a figure.
#[derive(Clone, Debug)]
pub struct Figure {
    pub title: String,
    pub caption: String,
    pub footer: String,
    pub warnings: Vec<String>,
    pub panels: Vec<Panel>,
}

/// Default orbit of sphere and hemisphere point clouds: azimuth and elevation in radians.
pub const DEFAULT_ORBIT: (f32, f32) = (0.43, 0.43);

/// Orthographic view used for sphere and hemisphere point clouds.
pub fn sphere_view() -> glam::Mat4 {
    sphere_view_at(DEFAULT_ORBIT.0, DEFAULT_ORBIT.1)
}

/// Orthographic view from azimuth `yaw` and elevation `pitch` (radians), z up.
pub fn sphere_view_at(yaw: f32, pitch: f32) -> glam::Mat4 {
    let pitch = pitch.clamp(-1.5, 1.5);
    let eye = 3.0 * glam::Vec3::new(pitch.cos() * yaw.cos(), pitch.cos() * yaw.sin(), pitch.sin());
    let view = glam::Mat4::look_at_rh(eye, glam::Vec3::ZERO, glam::Vec3::Z);
    glam::Mat4::orthographic_rh(-1.3, 1.3, -1.3, 1.3, 0.1, 10.0) * view
}

const GRID_CELLS: usize = 12;
const GRID_EDGE_STEPS: usize = 8;

fn union(a: (f64, f64), samples: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = a;
    for s in samples.filter(|s| s.is_finite()) {
        lo = lo.min(s);
        hi = hi.max(s);
    }
    (lo, hi)
}

fn pad(r: (f64, f64)) -> (f64, f64) {
    let m = 0.03 * (r.1 - r.0).max(1e-9);
    (r.0 - m, r.1 + m)
}

fn axis_name(warp: &Warp) -> String {
    match warp {
        Warp::Discrete { .. } => "outcome".into(),
        _ => "x".into(),
    }
}

/// Histogram of 1D values with an overlaid density.
/// Bins of a histogram of `n` values: about sqrt(n), from 20 to [`MAX_HISTOGRAM_BINS`].
fn histogram_bins(n: usize) -> usize {
    ((n as f64).sqrt() as usize).clamp(20, MAX_HISTOGRAM_BINS)
}
pub const MAX_HISTOGRAM_BINS: usize = 80;

fn histogram(title: &str, values: &[f64], range: (f64, f64), density: &dyn Fn(f64) -> f64) -> Histogram {
    let bins = histogram_bins(values.len());
    let width = (range.1 - range.0) / bins as f64;
    let mut counts = vec![0u64; bins];
    let mut outside = 0;
    for &v in values {
        let t = (v - range.0) / width;
        if t >= 0.0 && t < bins as f64 {
            counts[t as usize] += 1;
        } else if v == range.1 {
            counts[bins - 1] += 1;
        } else {
            outside += 1;
        }
    }
    Histogram::from_counts(title, &counts, outside, values.len(), range, density)
}

fn discrete_histogram(warp: &Warp, table: &[f32], values: &[f64]) -> Histogram {
    let Domain::Discrete { first, count } = warp.domain() else { unreachable!("discrete warps only") };
    let mut counts = vec![0usize; count];
    let mut outside = 0;
    for &v in values {
        let k = (v - first).round();
        if k >= 0.0 && (k as usize) < count {
            counts[k as usize] += 1;
        } else {
            outside += 1;
        }
    }
    let centers: Vec<f64> = (0..count).map(|k| first + k as f64).collect();
    let bars: Vec<f64> = counts.iter().map(|c| *c as f64 / values.len() as f64).collect();
    let curve: Vec<[f64; 2]> =
        centers.iter().map(|&x| [x, mirror::pdf(warp, table, [x, 0.0, 0.0])]).collect();
    let y_max = bars.iter().chain(curve.iter().map(|c| &c[1])).fold(0.0f64, |m, v| m.max(*v)) * 1.15;
    Histogram {
        title: "histogram of outcomes, probabilities in red".into(),
        x_label: "outcome".into(),
        range: warp.domain().display_range(),
        bars,
        centers: Some(centers),
        curve,
        y_max,
        outside,
        of_samples: true,
    }
}

/// A regular grid in xi mapped through `map` (x, y, z, pdf).
struct MappedGrid {
    cells: Vec<Vec<[f64; 2]>>,
    /// 1/p at each cell's centre.
    inverse_pdf: Vec<f64>,
    lines: Vec<Vec<[f64; 2]>>,
}

fn grid_cells(map: &dyn Fn([f32; 2]) -> [f32; 4]) -> MappedGrid {
    let mut cells = Vec::new();
    let mut inverse_pdf = Vec::new();
    let h = 1.0 / GRID_CELLS as f32;
    // Keep the last edge just inside [0, 1), where every warp is defined.
    let at = |t: f32| t.min(crate::sampling::rng::ONE_MINUS_EPSILON);
    let point = |u: f32, v: f32| {
        let p = map([at(u), at(v)]);
        [p[0] as f64, p[1] as f64]
    };
    let steps = GRID_CELLS * GRID_EDGE_STEPS;
    let along = |k: usize| k as f32 / steps as f32;
    let line =
        |p: &dyn Fn(f32) -> [f64; 2]| simplify_curve(&(0..=steps).map(|k| p(along(k))).collect::<Vec<_>>());
    let lines = (0..=GRID_CELLS)
        .map(|i| line(&|t| point(i as f32 * h, t)))
        .chain((0..=GRID_CELLS).map(|j| line(&|t| point(t, j as f32 * h))))
        .collect();
    for j in 0..GRID_CELLS {
        for i in 0..GRID_CELLS {
            let (u0, v0) = (i as f32 * h, j as f32 * h);
            let mut outline = Vec::with_capacity(4 * GRID_EDGE_STEPS);
            let corners = [(u0, v0), (u0 + h, v0), (u0 + h, v0 + h), (u0, v0 + h)];
            for e in 0..4 {
                let (a, b) = (corners[e], corners[(e + 1) % 4]);
                for s in 0..GRID_EDGE_STEPS {
                    let t = s as f32 / GRID_EDGE_STEPS as f32;
                    outline.push(point(a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t));
                }
            }
            let centre = map([u0 + 0.5 * h, v0 + 0.5 * h]);
            cells.push(outline);
            inverse_pdf.push(1.0 / centre[3] as f64);
        }
    }
    MappedGrid { cells, inverse_pdf, lines }
}

/// Samples of the same distribution from the `rand_distr` crate, where it has one.
fn standard_library_samples(warp: &Warp, n: usize, seed: u32) -> Option<Vec<f64>> {
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed as u64 ^ 0xcaffe);
    match warp {
        Warp::Exponential { lambda } => {
            let d = rand_distr::Exp::new(*lambda).ok()?;
            Some((0..n).map(|_| d.sample(&mut rng)).collect())
        }
        Warp::Uniform { a, b } => {
            let d = rand_distr::Uniform::new(*a, *b).ok()?;
            Some((0..n).map(|_| d.sample(&mut rng)).collect())
        }
        _ => None,
    }
}

/// The canonical points behind the samples, recomputed on the CPU.
pub fn canonical_points(sampler: Sampler, seed: u32, n: u64, dims: u32) -> Vec<[f32; 3]> {
    let cpu = CpuSampler::new(sampler, SamplerConfig::new(seed, n, dims));
    (0..n).map(|i| cpu.point(i, dims)).collect()
}

/// A figure warns of a statistical rejection only at this significance: a decisive one,
/// so a correct warp is flagged about once in 10^4 figures and a warning on a slide is true
/// (and stays put as samples arrive). `check` runs the suite at 0.01.
pub const FIGURE_ALPHA: f64 = 1e-4;

/// What the GPU computes for a figure besides its samples: the stability ladder of the
/// stability view, and an integration scene's traces.
#[derive(Clone, Debug, Default)]
pub struct GpuViews {
    pub ladder: Option<crate::stability::LadderReport>,
    /// The dimensions view's chart: error against dimension at the scene's budget.
    pub dimensions: Option<Panel>,
    pub traces: Vec<crate::integrate::trace::Trace>,
    /// The estimator view's F_N over many seeds.
    pub estimator: Option<super::lecture::EstimatorRuns>,
    /// The inverse view's check of the scene's hand-derived inverse (or why it failed).
    pub inverse: Option<Result<std::sync::Arc<crate::typed::inverse::InverseCheck>, String>>,
}

/// The budget and seeds of the dimensions view: small enough to draw as a slide loads.
const DIMENSION_BUDGET: u64 = 1 << 18;
const DIMENSION_SEEDS: u32 = 8;

impl GpuViews {
    /// What the scene's views need that does not change as it samples: the ladder and the
    /// dimensions chart (the window computes these as a scene starts).
    pub fn fixed(gpu: &crate::gpu::Gpu, scene: &Scene) -> Result<GpuViews, super::FigureError> {
        let ladder = match crate::stability::ladder_for(&scene.warp) {
            Some(l) if scene.views.contains(&View::Stability) => {
                Some(crate::stability::measure_ladder(gpu, &l)?)
            }
            _ => None,
        };
        let dimensions = match &scene.integration {
            Some(spec) if scene.views.contains(&View::Dimensions) => {
                let budget = spec.samples.min(DIMENSION_BUDGET);
                let seeds = spec.seeds.clamp(1, DIMENSION_SEEDS);
                let runs = crate::figure::chart::dimension_runs(
                    gpu,
                    |dim| crate::integrate::integrand::Integrand::ProductCos { dim },
                    crate::integrate::integrand::MAX_DIM,
                    budget,
                    seeds,
                    |_| {},
                )?;
                let figure =
                    crate::figure::chart::dimensions_figure(spec.integrand.clone(), budget, seeds, &runs);
                figure.panels.into_iter().next()
            }
            _ => None,
        };
        let estimator = match &scene.integration {
            Some(spec) if scene.views.contains(&View::Estimator) => {
                Some(estimator_runs(gpu, &spec.methods[0], scene.seed)?)
            }
            _ => None,
        };
        let inverse = match (&scene.inverse, &scene.warp) {
            (Some(inverse), Warp::Tabulated { density: Density::Typed(t), a, b, .. })
                if scene.views.contains(&View::Inverse) =>
            {
                let n = scene.n.clamp(1000, 1_000_000) as usize;
                Some(match &t.tabulation {
                    Some(table) => {
                        let pdf = crate::typed::inverse::Tabulated { f: &t.f, table, a: *a, b: *b };
                        crate::typed::inverse::check_inverse_cached(gpu, pdf, inverse, n, scene.seed)
                            .map_err(|e| e.to_string())
                    }
                    None => Err(crate::gpu::GpuError::unrealised(&t.f).to_string()),
                })
            }
            _ => None,
        };
        Ok(GpuViews { ladder, dimensions, traces: Vec::new(), estimator, inverse })
    }

    /// Everything the scene's views need, its integrations run to their end (`render`).
    pub fn compute(gpu: &crate::gpu::Gpu, scene: &Scene) -> Result<GpuViews, super::FigureError> {
        let mut views = Self::fixed(gpu, scene)?;
        if let Some(spec) = &scene.integration {
            views.traces = crate::integrate::trace::run_traces(gpu, &spec.methods, spec.samples, scene.seed)?;
        }
        Ok(views)
    }
}

/// F_N of `method` over [`ESTIMATOR_SEEDS`] independent runs at each of [`ESTIMATOR_NS`]:
/// one integration whose replicates are the runs.
fn estimator_runs(
    gpu: &crate::gpu::Gpu,
    method: &crate::integrate::method::Method,
    seed: u32,
) -> Result<super::lecture::EstimatorRuns, super::FigureError> {
    use super::lecture::{ESTIMATOR_NS, ESTIMATOR_SEEDS};
    use crate::integrate::kernel::{IntegrationPipeline, Integrator, Plan};
    if method.estimator.is_quadrature() {
        return Err(super::FigureError::FixedRule(method.label()));
    }
    let pipeline = std::sync::Arc::new(IntegrationPipeline::new(gpu, method)?);
    let mut runs = Vec::new();
    let mut variance = f64::NAN;
    for (i, &n) in ESTIMATOR_NS.iter().enumerate() {
        let r = ESTIMATOR_SEEDS;
        let plan = Plan {
            total: n * r as u64,
            replicates: r,
            nodes_per_axis: 0,
            model: crate::integrate::estimate::ErrorModel::Replicates { replicates: r },
            notes: Vec::new(),
        };
        let mut it = Integrator::with_pipeline(gpu, pipeline.clone(), plan, seed.wrapping_add(i as u32))?;
        it.run_to_end(gpu, n * r as u64, |_, _| {})?;
        variance = it.acc.variance();
        runs.push((n, it.acc.replicate_means()));
    }
    Ok(super::lecture::EstimatorRuns {
        method: method.label(),
        reference: method.integrand.reference(),
        runs,
        variance,
    })
}

/// An integration's charts: each method's estimate with its 95% interval against N, and
/// |error| against N with the N^-1/2 and N^-1 guides, every point a complete estimate.
pub fn integration_panels(reference: f64, traces: &[crate::integrate::trace::Trace]) -> Vec<Panel> {
    let mut estimates = Vec::new();
    let mut errors = Vec::new();
    for (i, t) in traces.iter().enumerate() {
        let xs = |f: &dyn Fn(&crate::integrate::trace::TracePoint) -> f64| -> Vec<[f64; 2]> {
            t.points.iter().map(|p| [p.samples as f64, f(p)]).collect()
        };
        estimates.push(Series {
            name: t.label.clone(),
            points: xs(&|p| p.estimate),
            color: Some(i),
            band: t
                .points
                .iter()
                .filter(|p| p.half_width > 0.0)
                .map(|p| [p.samples as f64, p.estimate - p.half_width, p.estimate + p.half_width])
                .collect(),
            dotted: false,
            markers: true,
        });
        errors.push(Series {
            name: t.label.clone(),
            points: xs(&|p| (p.estimate - reference).abs()),
            color: Some(i),
            band: Vec::new(),
            dotted: false,
            markers: true,
        });
    }
    let ns: Vec<f64> = traces.iter().flat_map(|t| t.points.iter().map(|p| p.samples as f64)).collect();
    let (lo, hi) = ns.iter().fold((f64::INFINITY, 0.0f64), |(l, h), x| (l.min(*x), h.max(*x)));
    if hi > lo {
        estimates.push(Series {
            name: format!("exact {reference:.6}"),
            points: vec![[lo, reference], [hi, reference]],
            color: None,
            band: Vec::new(),
            dotted: false,
            markers: true,
        });
        // Guides through the first method's first error, as the convergence chart draws them;
        // rules alone get their own orders, N^-1 and N^-2.
        let rules_only =
            traces.iter().all(|t| t.model == crate::integrate::estimate::ErrorModel::Deterministic);
        let guides =
            if rules_only { [("N^-1", -1.0), ("N^-2", -2.0)] } else { [("N^-1/2", -0.5), ("N^-1", -1.0)] };
        if let Some(first) = errors.iter().find_map(|s| s.points.first().copied()).filter(|p| p[1] > 0.0) {
            for (i, (name, power)) in guides.into_iter().enumerate() {
                errors.push(Series {
                    name: name.into(),
                    points: [lo, hi].iter().map(|&n| [n, first[1] * (n / first[0]).powf(power)]).collect(),
                    color: None,
                    band: Vec::new(),
                    dotted: i == 1,
                    markers: true,
                });
            }
        }
    }
    let note = crate::integrate::estimate::interval_note(traces.iter().map(|t| t.model));
    let error_chart = Panel::Lines(LineChart {
        title: "|error| against N".into(),
        x_label: "N".into(),
        y_label: "|error|".into(),
        log_x: true,
        log_y: true,
        series: errors,
    });
    // Rules alone have no interval: their error says everything.
    if traces.iter().all(|t| t.model == crate::integrate::estimate::ErrorModel::Deterministic) {
        return vec![error_chart];
    }
    vec![
        Panel::Lines(LineChart {
            title: format!("estimate and its 95% interval (error from {note})"),
            x_label: "N".into(),
            y_label: "estimate".into(),
            log_x: true,
            log_y: false,
            series: estimates,
        }),
        error_chart,
    ]
}

/// Each trace's warnings, named by its method.
pub fn trace_warnings(traces: &[crate::integrate::trace::Trace]) -> Vec<String> {
    traces.iter().flat_map(|t| t.warnings.iter().map(move |w| format!("{}: {w}", t.label))).collect()
}

impl Figure {
    /// Builds the figure of `scene` from its samples (as the GPU wrote them) and what the
    /// GPU computed for its views: the figure `render` draws and the window shows.
    pub fn new(scene: &Scene, samples: &[[f32; 4]], gpu: &GpuViews) -> (Figure, Report) {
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
                                panels.extend(super::reports::inverse_check_figure(check).panels);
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
                        mirror::pdf(warp, &table, [x, 0.0, 0.0])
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
                            &|x| mirror::pdf(warp, &table, [x, 0.0, 0.0]),
                        );
                        panels.push(Panel::Histogram(h));
                    }
                    let mut h = histogram("X = P^-1(xi): warped", &xs, domain.display_range(), &|x| {
                        mirror::pdf(warp, &table, [x, 0.0, 0.0])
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
                    Some(report) => panels.extend(super::reports::ladder_panels(report)),
                    None => warnings.push("the stability view: the ladder has not been measured".into()),
                },
                View::Rectangles | View::Trapezoids => {
                    let integrand = scene.integration.as_ref().map(|spec| &spec.integrand);
                    let n = super::lecture::pieces(scene.n);
                    let panel = integrand.and_then(|f| match view {
                        View::Rectangles => super::lecture::rectangles(f, n, scene.interval),
                        _ => super::lecture::trapezoids(f, n, scene.interval),
                    });
                    match panel {
                        Some(p) => panels.push(p),
                        None => warnings.push(format!("the {} view needs a 1D integrand", view.name())),
                    }
                }
                View::Probability => match scene.interval {
                    Some(interval) => match super::lecture::probability(warp, &table, interval, &xs) {
                        Ok(p) => panels.extend(p),
                        Err(e) => warnings.push(e),
                    },
                    None => warnings.push("the probability view needs interval = [a, b]".into()),
                },
                View::Moments => match super::lecture::moments_chart(warp, &table, &xs) {
                    Ok(p) => panels.push(p),
                    Err(e) => warnings.push(e),
                },
                View::Segments => panels.extend(super::lecture::segments(warp, &table, &xs, scene.interval)),
                View::Estimator => match &gpu.estimator {
                    Some(runs) => panels.push(super::lecture::estimator_chart(runs)),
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
                            let s = mirror::sample(warp, &table, [u[0], 0.0, 0.0]);
                            [s[0], u[1], 0.0, s[3]]
                        } else {
                            mirror::sample(warp, &table, [u[0], u[1], 0.0])
                        }
                    };
                    let plain = grid_cells(&|u| [u[0], u[1], 0.0, 1.0]);
                    panels.push(Panel::Grid(GridView {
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
                    panels.push(Panel::Grid(GridView {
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
        let chi2 = if let Some(f) = &report.chi2.failure {
            format!("chi-square: {f}")
        } else if !independent {
            format!("chi-square not applied: {} points are not independent", scene.sampler.name())
        } else if report.chi2.dof == 0 {
            format!("chi-square not applied: {} samples are too few", samples.len())
        } else {
            format!("chi-square p = {:.3} ({} dof)", report.chi2.p_value, report.chi2.dof)
        };
        let footer = format!(
            "{}  ·  N = {}  ·  seed {}  ·  sampler {}  ·  {}  ·  warpscope {}",
            warp.describe(),
            samples.len(),
            scene.seed,
            scene.sampler.name(),
            chi2,
            crate::VERSION,
        );
        if let Some(spec) = &scene.integration {
            panels.extend(integration_panels(spec.integrand.reference(), &gpu.traces));
            warnings.extend(trace_warnings(&gpu.traces));
        }
        let figure = Figure { title: scene.title.clone(), caption, footer, warnings, panels };
        (figure, report)
    }
}

impl Figure {
    /// Redraws the histograms of the warp's samples from counts of every sample binned on
    /// the GPU (on `scene`'s display range), with their chi-square test against the pdf.
    /// Returns the test, None for warps without a closed-form CDF (they keep CPU bins).
    pub fn use_gpu_histogram(
        &mut self,
        scene: &Scene,
        counts: &crate::gpu::histogram::HistogramCounts,
    ) -> Option<crate::stats::chi2::ChiSquare> {
        let warp = &scene.warp;
        let table = warp.table().unwrap_or_default();
        let range = warp.domain().display_range();
        let cdf = |x: f64| mirror::cdf(warp, &table, x);
        cdf(range.0)?;
        let total = counts.total();
        let wide: Vec<u64> = counts.bins.iter().map(|&c| c as u64).collect();
        let outside = (counts.below + counts.above) as usize;
        for panel in &mut self.panels {
            if let Panel::Histogram(h) = panel
                && h.of_samples
            {
                let mut fresh =
                    Histogram::from_counts(&h.title, &wide, outside, total as usize, range, &|x| {
                        mirror::pdf(warp, &table, [x, 0.0, 0.0])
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

/// Marks this many samples on the integrand in the weights view.
const WEIGHT_MARKS: usize = 400;

/// Sample directions a field view marks.
const FIELD_MARKS: usize = 600;

/// A hemisphere integrand from above, cells shaded by f, with the scene's samples.
fn radiance_view(
    integrand: &crate::integrate::integrand::Integrand,
    warp: &Warp,
    samples: &[[f32; 4]],
) -> FieldView {
    let resolution = 96;
    let mut values = Vec::with_capacity(resolution * resolution);
    for j in 0..resolution {
        for i in 0..resolution {
            let x = -1.0 + 2.0 * (i as f64 + 0.5) / resolution as f64;
            let y = -1.0 + 2.0 * (j as f64 + 0.5) / resolution as f64;
            let r2 = x * x + y * y;
            values.push(if r2 < 1.0 { integrand.eval(&[x, y, (1.0 - r2).sqrt()]) } else { f64::NAN });
        }
    }
    let max = values.iter().copied().filter(|v| v.is_finite()).fold(0.0f64, f64::max);
    let marks = if warp.dims() == 3 {
        samples.iter().filter(|s| s[2] >= 0.0).take(FIELD_MARKS).map(|s| [s[0] as f64, s[1] as f64]).collect()
    } else {
        Vec::new()
    };
    FieldView {
        title: "what is integrated: L cos(theta) over the hemisphere, from above".into(),
        resolution,
        values,
        max,
        marks,
        legend: format!(
            "shade: L cos(theta), square-root scale, 0 (dark) to {max:.1} (light); x right, y up; dots: {} directions",
            warp.name()
        ),
    }
}

fn weight_view(
    integrand: &crate::integrate::integrand::Integrand,
    warp: &Warp,
    table: &[f32],
    samples: &[[f32; 4]],
) -> WeightView {
    let (a, b) = match integrand.domain() {
        crate::integrate::integrand::IntegrationDomain::Interval { a, b } => (a, b),
        _ => (0.0, 1.0),
    };
    let curve: Vec<[f64; 2]> =
        (0..=400).map(|i| a + (b - a) * i as f64 / 400.0).map(|x| [x, integrand.eval(&[x])]).collect();
    let marks: Vec<[f64; 3]> = samples
        .iter()
        .take(WEIGHT_MARKS)
        .map(|s| {
            let x = s[0] as f64;
            let p = mirror::pdf(warp, table, [x, 0.0, 0.0]);
            [x, integrand.eval(&[x]), if p > 0.0 { 1.0 / p } else { f64::INFINITY }]
        })
        .collect();
    let top = curve.iter().map(|c| c[1]).fold(0.0f64, f64::max).max(1e-9);
    let curve = simplify_curve(&curve);
    WeightView {
        title: "f(x) with samples of p, coloured by their weight 1/p".into(),
        x: pad((a, b)),
        y: pad((0.0, top)),
        curve,
        marks,
    }
}

/// Deviation a simplified curve may have, as a fraction of its extent on each axis: a
/// quarter of a pixel where it spans a whole figure of the largest size (8192 pixels).
pub const CURVE_TOLERANCE: f64 = 1.0 / 32768.0;

/// `points` less those that the line through the points kept passes within
/// [`CURVE_TOLERANCE`] of (Douglas and Peucker's method, distances measured with both axes
/// scaled to the curve's extent). Non-finite points are kept, as the breaks they draw.
/// A line is drawn as some triangles per point on the CPU rasteriser: a sampled curve keeps
/// tens of its 4097 points where it is smooth.
pub fn simplify_curve(points: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let finite = |p: &&[f64; 2]| p[0].is_finite() && p[1].is_finite();
    let extent = |axis: usize| {
        let (lo, hi) = points
            .iter()
            .filter(finite)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p[axis]), hi.max(p[axis])));
        if (hi - lo).is_finite() && hi > lo { hi - lo } else { 1.0 }
    };
    let scale = [extent(0), extent(1)];
    let mut kept = Vec::with_capacity(points.len().min(256));
    let mut start = 0;
    while start < points.len() {
        if !finite(&&points[start]) {
            kept.push(points[start]);
            start += 1;
            continue;
        }
        let end = points[start..].iter().position(|p| !finite(&p)).map_or(points.len(), |k| start + k);
        simplify_run(&points[start..end], scale, &mut kept);
        start = end;
    }
    kept
}

/// Douglas-Peucker on a run of finite points, appending what it keeps.
fn simplify_run(run: &[[f64; 2]], scale: [f64; 2], kept: &mut Vec<[f64; 2]>) {
    let at = |p: [f64; 2]| [p[0] / scale[0], p[1] / scale[1]];
    let mut keep = vec![false; run.len()];
    keep[0] = true;
    keep[run.len() - 1] = true;
    let mut spans = vec![(0, run.len() - 1)];
    while let Some((first, last)) = spans.pop() {
        if last <= first + 1 {
            continue;
        }
        let (a, b) = (at(run[first]), at(run[last]));
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let length2 = dx * dx + dy * dy;
        let (mut farthest, mut distance) = (first, 0.0);
        for (k, p) in run.iter().enumerate().take(last).skip(first + 1) {
            // To the segment, not its line: a path may turn back.
            let p = at(*p);
            let t = if length2 > 0.0 {
                (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / length2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let d = (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy);
            if d > distance {
                (farthest, distance) = (k, d);
            }
        }
        if distance > CURVE_TOLERANCE {
            keep[farthest] = true;
            spans.push((first, farthest));
            spans.push((farthest, last));
        }
    }
    kept.extend(run.iter().zip(keep).filter(|(_, k)| *k).map(|(p, _)| *p));
}

/// The CDF of a 1D warp over its display range (a staircase for discrete warps).
fn cdf_curve(warp: &Warp) -> Vec<[f64; 2]> {
    let table = warp.table().unwrap_or_default();
    let (lo, hi) = warp.domain().display_range();
    if let Warp::Discrete { first, .. } = warp {
        let mut curve = vec![[lo, 0.0]];
        for (k, c) in table.iter().enumerate() {
            let x = first + k as f64;
            let before = curve.last().map_or(0.0, |p| p[1]);
            curve.push([x, before]);
            curve.push([x, *c as f64]);
        }
        curve.push([hi, 1.0]);
        return curve;
    }
    (0..=400)
        .filter_map(|i| {
            let x = lo + (hi - lo) * i as f64 / 400.0;
            mirror::cdf(warp, &table, x).map(|c| [x, c])
        })
        .collect()
}

fn point_view(warp: &Warp, samples: &[[f32; 4]]) -> PointView {
    let domain = warp.domain();
    let count = samples.len() as u32;
    match warp.dims() {
        1 => PointView {
            title: "(X, xi) on the CDF: each xi maps to X = P^-1(xi)".into(),
            x_label: axis_name(warp),
            y_label: "xi".into(),
            x: pad(union(domain.display_range(), samples.iter().map(|s| s[0] as f64))),
            y: pad((0.0, 1.0)),
            count,
            dims: 2,
            view_from_world: None,
            cdf: cdf_curve(warp),
        },
        2 => {
            let (x, y) = match &domain {
                Domain::Rect(dx, dy) => (dx.display_range(), dy.display_range()),
                _ => ((-1.0, 1.0), (-1.0, 1.0)),
            };
            // Include where the samples really went: the unnormalised range lands outside.
            let (x0, x1) = union(x, samples.iter().map(|s| s[0] as f64));
            let (y0, y1) = union(y, samples.iter().map(|s| s[1] as f64));
            let (x, y) = if matches!(domain, Domain::Rect(..)) && (x0 < x.0 || y0 < y.0) {
                ((x0.min(0.0), x1), (y0.min(0.0), y1))
            } else {
                ((x0, x1), (y0, y1))
            };
            PointView {
                title: "samples (X, Y)".into(),
                x_label: "x".into(),
                y_label: "y".into(),
                x: pad(x),
                y: pad(y),
                count,
                dims: 2,
                view_from_world: None,
                cdf: Vec::new(),
            }
        }
        _ => PointView {
            title: "directions on the unit sphere (orthographic view)".into(),
            x_label: String::new(),
            y_label: String::new(),
            x: (-1.0, 1.0),
            y: (-1.0, 1.0),
            count,
            dims: 3,
            view_from_world: Some(sphere_view()),
            cdf: Vec::new(),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sampled(f: impl Fn(f64) -> f64, a: f64, b: f64) -> Vec<[f64; 2]> {
        (0..=4096).map(|i| a + (b - a) * i as f64 / 4096.0).map(|x| [x, f(x)]).collect()
    }

    #[test]
    fn the_grid_lines_pass_through_every_cell_edge() {
        // A curved map: polar, as the disk warps bend the grid.
        let polar = |u: [f32; 2]| {
            let (r, phi) = (u[0].sqrt(), std::f32::consts::TAU * u[1]);
            [r * phi.cos(), r * phi.sin(), 0.0, 1.0]
        };
        for map in [&polar as &dyn Fn([f32; 2]) -> [f32; 4], &|u| [u[0], u[1], 0.0, 1.0]] {
            let grid = grid_cells(map);
            assert_eq!(grid.lines.len(), 2 * (GRID_CELLS + 1));
            let drawn: usize = grid.lines.iter().map(Vec::len).sum();
            let outlines: usize = grid.cells.iter().map(Vec::len).sum();
            assert!(drawn < outlines / 2, "{drawn} line points for {outlines} outline points");
            for p in grid.cells.iter().flatten() {
                let near = grid
                    .lines
                    .iter()
                    .flat_map(|l| l.windows(2))
                    .map(|w| to_segment(*p, w[0], w[1], [1.0, 1.0]));
                let d = near.fold(f64::INFINITY, f64::min);
                assert!(d < 1e-4, "cell edge point {p:?} is {d} from every grid line");
            }
        }
    }

    /// Distance from p to the segment ab, both axes scaled.
    fn to_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2], scale: [f64; 2]) -> f64 {
        let s = |q: [f64; 2]| [q[0] / scale[0], q[1] / scale[1]];
        let (p, a, b) = (s(p), s(a), s(b));
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let t = (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
        (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy)
    }

    /// Every sampled point lies within the tolerance of the simplified line (of the piece
    /// over its x), the ends are kept, and smooth curves keep few points.
    #[test]
    fn simplified_curves_stay_within_a_fraction_of_a_pixel() {
        let high = |x: f64| (2.0 * std::f64::consts::PI * 128.0 * x).sin() * (1.0 - x);
        for (name, points, most) in [
            ("cos", sampled(f64::cos, 0.0, std::f64::consts::FRAC_PI_2), 150),
            ("exp", sampled(|x| (-5.0 * x).exp() * 5.0, 0.0, 3.0), 300),
            ("128 periods", sampled(high, 0.0, 1.0), 4097),
        ] {
            let kept = simplify_curve(&points);
            assert!(kept.len() <= most, "{name}: {} points kept", kept.len());
            assert_eq!((kept[0], kept[kept.len() - 1]), (points[0], points[4096]), "{name}");
            let extent = |k: usize| {
                let v = points.iter().map(|p| p[k]);
                v.clone().fold(f64::MIN, f64::max) - v.fold(f64::MAX, f64::min)
            };
            let scale = [extent(0), extent(1)];
            for p in &points {
                let piece =
                    kept.windows(2).find(|w| w[0][0] <= p[0] && p[0] <= w[1][0]).expect("x is covered");
                let d = to_segment(*p, piece[0], piece[1], scale);
                assert!(d <= CURVE_TOLERANCE * 1.000001, "{name}: {p:?} is {d:e} from the line");
            }
        }
    }

    /// A non-finite point stays where it was, between the runs it breaks.
    #[test]
    fn simplified_curves_keep_their_breaks() {
        let mut points = sampled(|x| x, 0.0, 1.0);
        points[2000][1] = f64::NAN;
        let kept = simplify_curve(&points);
        let nan = kept.iter().position(|p| p[1].is_nan()).expect("the break is kept");
        assert_eq!(kept[nan - 1], points[1999]);
        assert_eq!(kept[nan + 1], points[2001]);
        assert_eq!(kept.len(), 5, "a straight line keeps its ends and the break's neighbours: {kept:?}");
    }
}
