//! The expected value and variance of the warp's distribution against the sample mean and
//! variance of its samples.

use super::{Drawn, FigureView, Prepared, Samples};

pub(super) struct Moments;

impl FigureView for Moments {
    fn draw(&self, s: &Samples<'_>, _: &Prepared, out: &mut Drawn) {
        match crate::figure::lecture::moments_chart(&s.scene.warp, s.table, s.xs) {
            Ok(p) => out.panels.push(p),
            Err(e) => out.warnings.push(e),
        }
    }
}
