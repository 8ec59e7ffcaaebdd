//! The curse of dimensionality: error against dimension at a fixed budget for a grid,
//! Monte Carlo and quasi-Monte Carlo on product-cos integrands, run as the session starts.

use super::{Drawn, FigureView, Preparation, Prepared, Preparing, Samples};
use crate::figure::chart::{dimension_runs, dimensions_figure};
use crate::integrate::integrands::{Integrand, MAX_DIM};
use crate::scene::Scene;
use std::ops::ControlFlow;

/// The budget and seeds of the chart: small enough to draw as a slide loads.
const DIMENSION_BUDGET: u64 = 1 << 18;
const DIMENSION_SEEDS: u32 = 8;

pub(super) struct Dimensions;

impl FigureView for Dimensions {
    fn draws_samples(&self) -> bool {
        false
    }

    fn preparing(&self) -> Option<&'static str> {
        Some("running the dimensions chart")
    }

    fn prepare<'a>(&'a self, scene: &'a Scene, p: &'a Preparation<'a>) -> Preparing<'a> {
        Box::pin(async move {
            let Some(spec) = &scene.integration else { return Ok(Prepared::Nothing) };
            let budget = spec.samples.min(DIMENSION_BUDGET);
            let seeds = spec.seeds.clamp(1, DIMENSION_SEEDS);
            let go_on = |_| if p.is_stopped() { ControlFlow::Break(()) } else { ControlFlow::Continue(()) };
            let product_cos = |dim| Integrand::ProductCos { dim };
            let runs = dimension_runs(p.gpu, product_cos, MAX_DIM, budget, seeds, go_on).await?;
            let figure = dimensions_figure(spec.integrand.clone(), budget, seeds, &runs);
            Ok(figure.panels.into_iter().next().map_or(Prepared::Nothing, Prepared::Dimensions))
        })
    }

    fn draw(&self, _: &Samples<'_>, prepared: &Prepared, out: &mut Drawn) {
        match prepared {
            Prepared::Dimensions(panel) => out.panels.push(panel.clone()),
            Prepared::Pending => {}
            _ => out.warnings.push("the dimensions view: the chart has not been run".into()),
        }
    }
}
