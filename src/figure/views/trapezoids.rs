//! The area under a 1D integrand by trapezoids, against F(b) - F(a).

use super::{Drawn, FigureView, Prepared, Samples};
use crate::figure::lecture::{pieces, trapezoids};

pub(super) struct Trapezoids;

impl FigureView for Trapezoids {
    fn draws_samples(&self) -> bool {
        false
    }

    fn draw(&self, s: &Samples<'_>, _: &Prepared, out: &mut Drawn) {
        let integrand = s.scene.integration.as_ref().map(|spec| &spec.integrand);
        match integrand.and_then(|f| trapezoids(f, pieces(s.scene.n), s.scene.interval)) {
            Some(p) => out.panels.push(p),
            None => out.warnings.push("the trapezoids view needs a 1D integrand".into()),
        }
    }
}
