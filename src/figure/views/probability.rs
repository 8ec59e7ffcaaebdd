//! P(a <= X <= b) = P(b) - P(a): the pdf shaded over the scene's interval, the CDF beside
//! it, and the share of samples that fell there.

use super::{Drawn, FigureView, Prepared, Samples};

pub(super) struct Probability;

impl FigureView for Probability {
    fn draw(&self, s: &Samples<'_>, _: &Prepared, out: &mut Drawn) {
        let Some(interval) = s.scene.interval else {
            out.warnings.push("the probability view needs interval = [a, b]".into());
            return;
        };
        match crate::figure::lecture::probability(&s.scene.warp, s.table, interval, s.xs) {
            Ok(p) => out.panels.extend(p),
            Err(e) => out.warnings.push(e),
        }
    }
}
