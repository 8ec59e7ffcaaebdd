//! The estimator as a random variable: F_N over many seeds at three N, run as the session
//! starts, centred on the integral and narrowing like sqrt(Var[f/p] / N).

use super::{Drawn, FigureView, Preparation, Prepared, Preparing, Samples};
use crate::figure::FigureError;
use crate::figure::lecture::{ESTIMATOR_NS, ESTIMATOR_SEEDS, EstimatorRuns, estimator_chart};
use crate::integrate::estimate::ErrorModel;
use crate::integrate::kernel::{IntegrationPipeline, Integrator, Plan};
use crate::integrate::method::Method;
use crate::scene::Scene;

pub(super) struct Estimator;

impl FigureView for Estimator {
    fn draws_samples(&self) -> bool {
        false
    }

    fn preparing(&self) -> Option<&'static str> {
        Some("running the estimator's seeds")
    }

    fn prepare<'a>(&'a self, scene: &'a Scene, p: &'a Preparation<'a>) -> Preparing<'a> {
        Box::pin(async move {
            match &scene.integration {
                Some(spec) => Ok(Prepared::Estimator(estimator_runs(p, &spec.methods[0], scene.seed).await?)),
                None => Ok(Prepared::Nothing),
            }
        })
    }

    fn draw(&self, _: &Samples<'_>, prepared: &Prepared, out: &mut Drawn) {
        match prepared {
            Prepared::Estimator(runs) => out.panels.push(estimator_chart(runs)),
            Prepared::Pending => {}
            _ => out.warnings.push("the estimator view: the runs have not been made".into()),
        }
    }
}

/// F_N of `method` over [`ESTIMATOR_SEEDS`] independent runs at each of [`ESTIMATOR_NS`]:
/// one integration whose replicates are the runs.
async fn estimator_runs(
    p: &Preparation<'_>,
    method: &Method,
    seed: u32,
) -> Result<EstimatorRuns, FigureError> {
    let gpu = p.gpu;
    if method.estimator.is_quadrature() {
        return Err(FigureError::FixedRule(method.label()));
    }
    let pipeline = std::sync::Arc::new(IntegrationPipeline::new(gpu, method)?);
    let mut runs = Vec::new();
    let mut variance = f64::NAN;
    for (i, &n) in ESTIMATOR_NS.iter().enumerate() {
        if p.is_stopped() {
            return Err(FigureError::Stopped);
        }
        let r = ESTIMATOR_SEEDS;
        let plan = Plan {
            total: n * r as u64,
            replicates: r,
            nodes_per_axis: 0,
            model: ErrorModel::Replicates { replicates: r },
            notes: Vec::new(),
        };
        let seed = seed.wrapping_add(i as u32);
        let mut it = Integrator::with_pipeline_async(gpu, pipeline.clone(), plan, seed).await?;
        it.run(gpu, n * r as u64, |_, _| {}).await?;
        variance = it.acc.variance();
        runs.push((n, it.acc.replicate_means()));
    }
    Ok(EstimatorRuns { method: method.label(), reference: method.integrand.reference(), runs, variance })
}
