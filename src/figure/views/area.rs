//! The area under a 1D integrand by pieces, against F(b) - F(a): midpoint rectangles or
//! trapezoids, one view each.

use super::{Drawn, FigureView, Prepared, Samples};
use crate::figure::lecture::{pieces, rectangles, trapezoids};
use crate::figure::model::Panel;
use crate::integrate::integrands::Integrand;

/// A rule's panel: its pieces of an integrand, drawn over an optional window.
type Rule = fn(&Integrand, usize, Option<(f64, f64)>) -> Option<Panel>;

/// A view of the area by one rule.
pub(super) struct Area {
    name: &'static str,
    rule: Rule,
}

pub(super) const RECTANGLES: Area = Area { name: "rectangles", rule: rectangles };
pub(super) const TRAPEZOIDS: Area = Area { name: "trapezoids", rule: trapezoids };

impl FigureView for Area {
    fn draws_samples(&self) -> bool {
        false
    }

    fn draw(&self, s: &Samples<'_>, _: &Prepared, out: &mut Drawn) {
        let integrand = s.scene.integration.as_ref().map(|spec| &spec.integrand);
        match integrand.and_then(|f| (self.rule)(f, pieces(s.scene.n), s.scene.interval)) {
            Some(p) => out.panels.push(p),
            None => out.warnings.push(format!("the {} view needs a 1D integrand", self.name)),
        }
    }
}
