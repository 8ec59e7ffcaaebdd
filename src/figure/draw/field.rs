//! A field panel: a hemisphere integrand from above, shaded by f, with sample directions.

use crate::figure::model::FieldPanel;
use crate::figure::plot::PlotStyle;
use crate::figure::textures::{Sprites, field_cells};
use egui::{Color32, Rect, Stroke, pos2};

/// The field's cells as one mesh, dark (0) to light (its largest value) through a
/// sequential palette, the horizon drawn, the sample directions on top.
pub(super) fn field_ui(painter: &egui::Painter, rect: Rect, f: &FieldPanel, style: &PlotStyle) {
    if f.diverging {
        let shade = |v: f64| diverging(if f.max > 0.0 { (v / f.max).clamp(-1.0, 1.0) as f32 } else { 0.0 });
        field_cells(painter, rect, f, shade);
    } else {
        // A square-root scale, so a dim sky still shows beside a sun 20 times as bright.
        let shade =
            |v: f64| sequential(if f.max > 0.0 { (v / f.max).clamp(0.0, 1.0).sqrt() as f32 } else { 0.0 });
        field_cells(painter, rect, f, shade);
    }
    if f.horizon {
        painter.circle_stroke(rect.center(), rect.width() / 2.0, Stroke::new(1.5, style.axis));
    }
    let to_screen = |p: [f64; 2]| {
        pos2(
            rect.center().x + p[0] as f32 * rect.width() / 2.0,
            rect.center().y - p[1] as f32 * rect.height() / 2.0,
        )
    };
    let dot = Color32::from_rgb(230, 40, 90);
    let mut sprites = Sprites::new(painter);
    for m in &f.marks {
        sprites.disc(to_screen(*m), 2.0, dot);
    }
    sprites.paint(painter);
}

/// A diverging palette for t in [-1, 1]: brown (fewer than expected), white (as expected),
/// teal (more).
pub(super) fn diverging(t: f32) -> Color32 {
    let (end, u) = if t < 0.0 { ((140.0, 81.0, 10.0), -t) } else { ((1.0, 102.0, 94.0), t) };
    let mix = |x: f32| (250.0 + (x - 250.0) * u) as u8;
    Color32::from_rgb(mix(end.0), mix(end.1), mix(end.2))
}

/// A dark-to-light sequential palette (dark blue, teal, yellow).
pub(super) fn sequential(t: f32) -> Color32 {
    let stops = [(20.0, 25.0, 70.0), (30.0, 130.0, 140.0), (250.0, 230.0, 80.0)];
    let (a, b, u) = if t < 0.5 { (stops[0], stops[1], t * 2.0) } else { (stops[1], stops[2], t * 2.0 - 1.0) };
    let mix = |x: f32, y: f32| (x + (y - x) * u) as u8;
    Color32::from_rgb(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}
