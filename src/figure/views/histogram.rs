//! The histogram of a 1D warp's samples with its pdf over it; a discrete warp's bars are
//! one per outcome, with the probabilities.

use super::{Drawn, FigureView, Prepared, Samples};
use crate::figure::model::Panel;
use crate::figure::model::binning::{axis_name, discrete_histogram, histogram};
use crate::scene::Scene;
use crate::warp::Discrete;
use crate::warp::{Warp, warps};

pub(super) struct HistogramView;

impl FigureView for HistogramView {
    fn bins_samples(&self, scene: &Scene) -> bool {
        !matches!(scene.warp, Warp::Discrete(Discrete { .. }))
    }

    fn draw(&self, s: &Samples<'_>, _: &Prepared, out: &mut Drawn) {
        let warp = &s.scene.warp;
        if matches!(warp, Warp::Discrete(Discrete { .. })) {
            out.panels.push(Panel::Histogram(discrete_histogram(warp, s.table, s.xs)));
            return;
        }
        let range = warp.domain().display_range();
        let mut h = histogram("histogram of X, pdf in red", s.xs, range, &|x| {
            warps::pdf(warp, s.table, [x, 0.0, 0.0])
        });
        h.x_label = axis_name(warp);
        h.of_samples = true;
        out.panels.push(Panel::Histogram(h));
    }
}
