//! Segments of width 0.01: how many samples of p fall in each (N p dx), and the weight 1/p
//! that turns their count back into the segment's width.

use super::{Drawn, FigureView, Prepared, Samples};

pub(super) struct Segments;

impl FigureView for Segments {
    fn draw(&self, s: &Samples<'_>, _: &Prepared, out: &mut Drawn) {
        out.panels.extend(crate::figure::lecture::segments(&s.scene.warp, s.table, s.xs, s.scene.interval));
    }
}
