//! What the GPU computes for a figure besides its samples.

use super::Panel;
use crate::figure::FigureError;
use crate::figure::lecture::EstimatorRuns;
use crate::scene::{Scene, View};
use crate::warp::{Density, Warp};

/// What the GPU computes for a figure besides its samples: the stability ladder of the
/// stability view, and an integration scene's traces.
#[derive(Clone, Debug, Default)]
pub struct GpuInputs {
    pub ladder: Option<crate::stability::LadderReport>,
    /// The dimensions view's chart: error against dimension at the scene's budget.
    pub dimensions: Option<Panel>,
    pub traces: Vec<crate::integrate::trace::Trace>,
    /// The estimator view's F_N over many seeds.
    pub estimator: Option<EstimatorRuns>,
    /// The inverse view's check of the scene's hand-derived inverse (or why it failed).
    pub inverse: Option<Result<std::sync::Arc<crate::typed::inverse::InverseCheck>, String>>,
}

/// The budget and seeds of the dimensions view: small enough to draw as a slide loads.
const DIMENSION_BUDGET: u64 = 1 << 18;
const DIMENSION_SEEDS: u32 = 8;

impl GpuInputs {
    /// What the scene's views need that does not change as it samples: the ladder and the
    /// dimensions chart (the window computes these as a scene starts).
    pub fn fixed(gpu: &crate::gpu::Gpu, scene: &Scene) -> Result<GpuInputs, FigureError> {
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
                    |dim| crate::integrate::integrands::Integrand::ProductCos { dim },
                    crate::integrate::integrands::MAX_DIM,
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
        Ok(GpuInputs { ladder, dimensions, traces: Vec::new(), estimator, inverse })
    }

    /// Everything the scene's views need, its integrations run to their end (`render`).
    pub fn compute(gpu: &crate::gpu::Gpu, scene: &Scene) -> Result<GpuInputs, FigureError> {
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
) -> Result<EstimatorRuns, FigureError> {
    use crate::figure::lecture::{ESTIMATOR_NS, ESTIMATOR_SEEDS};
    use crate::integrate::kernel::{IntegrationPipeline, Integrator, Plan};
    if method.estimator.is_quadrature() {
        return Err(FigureError::FixedRule(method.label()));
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
    Ok(EstimatorRuns { method: method.label(), reference: method.integrand.reference(), runs, variance })
}
