//! What a scene's views need from the GPU besides its samples, computed as the session
//! starts: the stability ladder, the dimensions chart, the estimator's runs, the check of
//! a typed inverse.

use crate::figure::FigureError;
use crate::figure::lecture::{ESTIMATOR_NS, ESTIMATOR_SEEDS, EstimatorRuns};
use crate::figure::model::GpuInputs;
use crate::gpu::Gpu;
use crate::integrate::estimate::ErrorModel;
use crate::integrate::kernel::{IntegrationPipeline, Integrator, Plan};
use crate::integrate::method::Method;
use crate::scene::{Scene, View};
use crate::stability::LadderReport;
use crate::warp::{Density, Warp};
use std::collections::HashMap;

/// Stability ladders measured so far, by warp: a ladder depends on the warp alone, so a
/// window measures each once however often its slide is shown.
pub type Ladders = HashMap<&'static str, LadderReport>;

/// The budget and seeds of the dimensions view: small enough to draw as a slide loads.
const DIMENSION_BUDGET: u64 = 1 << 18;
const DIMENSION_SEEDS: u32 = 8;

/// What `scene`'s views need that does not change as it samples (ladders from `ladders`
/// where measured before, and kept there).
pub fn fixed_inputs(gpu: &Gpu, scene: &Scene, ladders: &mut Ladders) -> Result<GpuInputs, FigureError> {
    let ladder = match crate::stability::ladder_for(&scene.warp) {
        Some(l) if scene.views.contains(&View::Stability) => match ladders.get(l.warp) {
            Some(measured) => Some(measured.clone()),
            None => {
                let measured = crate::stability::measure_ladder(gpu, &l)?;
                ladders.insert(l.warp, measured.clone());
                Some(measured)
            }
        },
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
    Ok(GpuInputs { ladder, dimensions, estimator, inverse })
}

/// F_N of `method` over [`ESTIMATOR_SEEDS`] independent runs at each of [`ESTIMATOR_NS`]:
/// one integration whose replicates are the runs.
fn estimator_runs(gpu: &Gpu, method: &Method, seed: u32) -> Result<EstimatorRuns, FigureError> {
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
            model: ErrorModel::Replicates { replicates: r },
            notes: Vec::new(),
        };
        let mut it = Integrator::with_pipeline(gpu, pipeline.clone(), plan, seed.wrapping_add(i as u32))?;
        it.run_to_end(gpu, n * r as u64, |_, _| {})?;
        variance = it.acc.variance();
        runs.push((n, it.acc.replicate_means()));
    }
    Ok(EstimatorRuns { method: method.label(), reference: method.integrand.reference(), runs, variance })
}
