//! The lecture's comparison: histograms of the canonical xi, of the standard library's own
//! sampler (where it has one) and of the warped X = P^-1(xi).

use super::{Drawn, FigureView, Prepared, Samples};
use crate::figure::model::Panel;
use crate::figure::model::binning::histogram;
use crate::scene::Scene;
use crate::warp::{Discrete, Exponential, Uniform};
use crate::warp::{Warp, warps};
use rand::SeedableRng;
use rand_distr::Distribution;

pub(super) struct Histograms;

impl FigureView for Histograms {
    fn bins_samples(&self, scene: &Scene) -> bool {
        !matches!(scene.warp, Warp::Discrete(Discrete { .. }))
    }

    fn draw(&self, s: &Samples<'_>, _: &Prepared, out: &mut Drawn) {
        let warp = &s.scene.warp;
        let range = warp.domain().display_range();
        let pdf = |x: f64| warps::pdf(warp, s.table, [x, 0.0, 0.0]);
        let us: Vec<f64> = s.xi.iter().map(|u| u[0] as f64).collect();
        let mut hx = histogram("xi: canonical uniform", &us, (0.0, 1.0), &|_| 1.0);
        hx.x_label = "xi".into();
        out.panels.push(Panel::Histogram(hx));
        if let Some(reference) = standard_library_samples(warp, s.samples.len(), s.scene.seed) {
            out.panels.push(Panel::Histogram(histogram(
                "R: rand_distr's own sampler",
                &reference,
                range,
                &pdf,
            )));
        }
        let mut h = histogram("X = P^-1(xi): warped", s.xs, range, &pdf);
        h.of_samples = true;
        out.panels.push(Panel::Histogram(h));
    }
}

/// Samples of the same distribution from the `rand_distr` crate, where it has one.
fn standard_library_samples(warp: &Warp, n: usize, seed: u32) -> Option<Vec<f64>> {
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed as u64 ^ 0xcaffe);
    match warp {
        Warp::Exponential(Exponential { lambda }) => {
            let d = rand_distr::Exp::new(*lambda).ok()?;
            Some((0..n).map(|_| d.sample(&mut rng)).collect())
        }
        Warp::Uniform(Uniform { a, b }) => {
            let d = rand_distr::Uniform::new(*a, *b).ok()?;
            Some((0..n).map(|_| d.sample(&mut rng)).collect())
        }
        _ => None,
    }
}
