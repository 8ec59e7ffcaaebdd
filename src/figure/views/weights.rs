//! An integration's 1D integrand with samples of its pdf marked at (x, f(x)), coloured by
//! their weight 1/p: why an estimate divides by p.

use super::{Drawn, FigureView, Prepared, Samples};
use crate::figure::model::binning::pad;
use crate::figure::model::{Panel, WeightPanel};
use crate::figure::simplify::simplify_curve;
use crate::integrate::integrands::{Integrand, IntegrationDomain};
use crate::warp::{Warp, warps};

/// Marks this many samples on the integrand.
const WEIGHT_MARKS: usize = 400;

pub(super) struct Weights;

impl FigureView for Weights {
    fn draw(&self, s: &Samples<'_>, _: &Prepared, out: &mut Drawn) {
        if let Some(spec) = &s.scene.integration {
            out.panels.push(Panel::Weights(weight_panel(&spec.integrand, &s.scene.warp, s.table, s.samples)));
        }
    }
}

fn weight_panel(integrand: &Integrand, warp: &Warp, table: &[f32], samples: &[[f32; 4]]) -> WeightPanel {
    let (a, b) = match integrand.domain() {
        IntegrationDomain::Interval { a, b } => (a, b),
        _ => (0.0, 1.0),
    };
    let curve: Vec<[f64; 2]> =
        (0..=400).map(|i| a + (b - a) * i as f64 / 400.0).map(|x| [x, integrand.eval(&[x])]).collect();
    let marks: Vec<[f64; 3]> = samples
        .iter()
        .take(WEIGHT_MARKS)
        .map(|s| {
            let x = s[0] as f64;
            let p = warps::pdf(warp, table, [x, 0.0, 0.0]);
            [x, integrand.eval(&[x]), if p > 0.0 { 1.0 / p } else { f64::INFINITY }]
        })
        .collect();
    let top = curve.iter().map(|c| c[1]).fold(0.0f64, f64::max).max(1e-9);
    let curve = simplify_curve(&curve);
    WeightPanel {
        title: "f(x) with samples of p, coloured by their weight 1/p".into(),
        x: pad((a, b)),
        y: pad((0.0, top)),
        curve,
        marks,
    }
}
