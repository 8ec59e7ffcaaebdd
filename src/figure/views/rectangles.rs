//! The area under a 1D integrand by midpoint rectangles, against F(b) - F(a).

use super::{Drawn, FigureView, Prepared, Samples};
use crate::figure::lecture::{pieces, rectangles};

pub(super) struct Rectangles;

impl FigureView for Rectangles {
    fn draws_samples(&self) -> bool {
        false
    }

    fn draw(&self, s: &Samples<'_>, _: &Prepared, out: &mut Drawn) {
        let integrand = s.scene.integration.as_ref().map(|spec| &spec.integrand);
        match integrand.and_then(|f| rectangles(f, pieces(s.scene.n), s.scene.interval)) {
            Some(p) => out.panels.push(p),
            None => out.warnings.push("the rectangles view needs a 1D integrand".into()),
        }
    }
}
