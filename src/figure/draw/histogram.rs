//! A histogram panel: bars, the density over them, the axes.

use crate::figure::model::Histogram;
use crate::figure::plot::{Axes, PlotStyle, outcome_ticks};
use egui::{Pos2, Rect, Shape, Stroke};

pub(super) fn histogram_ui(painter: &egui::Painter, rect: Rect, h: &Histogram, style: &PlotStyle) {
    let axes = Axes { rect, x: h.range, y: (0.0, h.y_max) };
    let clip = axes.painter(painter);
    // The bars are one mesh of two triangles each, without the anti-aliased fringe that
    // a filled rectangle adds (eight triangles more).
    let mut bars = egui::Mesh::default();
    match &h.centers {
        None => {
            let width = (h.range.1 - h.range.0) / h.bars.len() as f64;
            for (i, bar) in h.bars.iter().enumerate() {
                let x0 = h.range.0 + i as f64 * width;
                let r = Rect::from_two_pos(axes.to_screen(x0, 0.0), axes.to_screen(x0 + width, *bar));
                bars.add_colored_rect(r, style.bar);
            }
            clip.add(Shape::mesh(bars));
            let line: Vec<Pos2> = h.curve.iter().map(|[x, y]| axes.to_screen(*x, *y)).collect();
            clip.add(Shape::line(line, Stroke::new(2.5, style.curve)));
        }
        Some(centers) => {
            for (c, bar) in centers.iter().zip(&h.bars) {
                let r = Rect::from_two_pos(axes.to_screen(c - 0.35, 0.0), axes.to_screen(c + 0.35, *bar));
                bars.add_colored_rect(r, style.bar);
            }
            clip.add(Shape::mesh(bars));
            for [x, p] in &h.curve {
                let (a, b) = (axes.to_screen(x - 0.4, *p), axes.to_screen(x + 0.4, *p));
                clip.line_segment([a, b], Stroke::new(3.0, style.curve));
            }
        }
    }
    let y_label = if h.centers.is_some() { "probability" } else { "density" };
    // Every outcome labelled while there are few (a die's six), if their labels fit.
    let outcomes = h.centers.as_deref().and_then(|c| outcome_ticks(c, rect.width(), style));
    axes.draw_with_x_ticks(painter, style, &h.x_label, y_label, outcomes);
}
