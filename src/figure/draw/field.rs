//! A field panel: a hemisphere integrand from above, shaded by f, with sample directions.

use super::GAP;
use crate::figure::model::FieldPanel;
use crate::figure::plot::{Axes, PlotStyle, format_tick};
use crate::figure::textures::{Sprites, field_cells};
use egui::{Align2, Color32, FontId, Rect, Shape, Stroke, pos2};

/// The field's cells as one mesh, dark (0) to light (its largest value) through a
/// sequential palette, the horizon drawn, the sample directions on top.
pub(super) fn field_ui(painter: &egui::Painter, rect: Rect, f: &FieldPanel, style: &PlotStyle) {
    if f.axes.is_some() && f.diverging {
        color_bar(painter, rect, f.max, style);
    }
    if f.diverging {
        let shade = |v: f64| diverging(if f.max > 0.0 { (v / f.max).clamp(-1.0, 1.0) as f32 } else { 0.0 });
        field_cells(painter, rect, f, shade);
    } else {
        // A square-root scale, so a dim sky still shows beside a sun 20 times as bright.
        let shade =
            |v: f64| sequential(if f.max > 0.0 { (v / f.max).clamp(0.0, 1.0).sqrt() as f32 } else { 0.0 });
        field_cells(painter, rect, f, shade);
    }
    if let Some((x, y)) = &f.axes {
        Axes { rect, x: (0.0, 1.0), y: (0.0, 1.0) }.draw(painter, style, x, y);
    }
    if f.horizon {
        // The cells that the horizon cuts are squares: a ring of the background over what
        // lies beyond it leaves a round edge.
        let cell = rect.width() / f.resolution as f32;
        let ring = 2.0 * cell;
        painter.circle_stroke(
            rect.center(),
            rect.width() / 2.0 + ring / 2.0,
            Stroke::new(ring, style.background),
        );
        painter.circle_stroke(rect.center(), rect.width() / 2.0, Stroke::new(1.5, style.axis));
    }
    let to_screen = |p: [f64; 2]| {
        pos2(
            rect.center().x + p[0] as f32 * rect.width() / 2.0,
            rect.center().y - p[1] as f32 * rect.height() / 2.0,
        )
    };
    // The method's colour on a dark rim, seen on the palette's yellow and its dark blue alike.
    let dot = super::hue_color(f.marks_hue, style);
    let rim = Color32::from_rgb(20, 20, 20);
    // No larger than 3.3 pixels however large the type: at a large scale they would hide
    // the field they sample.
    let shrink = (1.5 / painter.pixels_per_point()).min(1.0);
    let mut sprites = Sprites::new(painter);
    for m in &f.marks {
        sprites.disc(to_screen(*m), 3.0 * shrink, rim);
        sprites.disc(to_screen(*m), 2.2 * shrink, dot);
    }
    sprites.paint(painter);
}

/// A colour-scale label: the sign always shown.
fn scale_label(v: f64) -> String {
    if v > 0.0 { format!("+{}", format_tick(v)) } else { format_tick(v) }
}

/// Where a field's cells go in `rect`: all of it, or for a chart on a diverging scale the
/// room left of its colour bar.
pub(super) fn cells_rect(painter: &egui::Painter, rect: Rect, f: &FieldPanel, style: &PlotStyle) -> Rect {
    if f.axes.is_none() || !f.diverging {
        return rect;
    }
    let font = FontId::proportional(style.tick_size);
    let widest = [-f.max, f.max]
        .iter()
        .map(|v| painter.layout_no_wrap(scale_label(*v), font.clone(), style.text).size().x)
        .fold(0.0, f32::max);
    let room = style.tick_size + widest + 3.0 * GAP;
    if rect.width() < 4.0 * room {
        return rect;
    }
    Rect::from_min_max(rect.min, pos2(rect.right() - room, rect.bottom()))
}

/// The diverging scale as a bar right of the cells at `cells`, labelled -max, 0 and +max.
fn color_bar(painter: &egui::Painter, cells: Rect, max: f64, style: &PlotStyle) {
    let font = FontId::proportional(style.tick_size);
    let (left, bar) = (cells.right() + 2.0 * GAP, style.tick_size);
    let strip = Rect::from_min_max(pos2(left, cells.top()), pos2(left + bar, cells.bottom()));
    let steps = 64;
    let mut mesh = egui::Mesh::default();
    for k in 0..steps {
        let (t0, t1) = (k as f32 / steps as f32, (k + 1) as f32 / steps as f32);
        let band = Rect::from_min_max(
            pos2(strip.left(), strip.bottom() - t1 * strip.height()),
            pos2(strip.right(), strip.bottom() - t0 * strip.height()),
        );
        mesh.add_colored_rect(band, diverging(t0 + t1 - 1.0));
    }
    painter.add(Shape::mesh(mesh));
    painter.rect_stroke(strip, 0.0, Stroke::new(1.0, style.axis), egui::StrokeKind::Middle);
    for (v, t) in [(-max, 0.0), (0.0, 0.5), (max, 1.0)] {
        painter.text(
            pos2(strip.right() + GAP / 2.0, strip.bottom() - t * strip.height()),
            Align2::LEFT_CENTER,
            scale_label(v),
            font.clone(),
            style.text,
        );
    }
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
