//! A weights panel: samples on the integrand's curve, coloured by their weight 1/p.

use super::grid::lerp_color;
use super::hue_color;
use crate::figure::model::{Hue, MethodKind, WeightPanel};
use crate::figure::plot::{Axes, PlotStyle};
use crate::figure::textures::Sprites;
use egui::{Color32, Pos2, Rect, Shape, Stroke};

/// The ends of the weight scale: small 1/p (where p is high) light, large 1/p dark red.
const WEIGHT_LIGHT: Color32 = Color32::from_rgb(250, 200, 90);
const WEIGHT_DARK: Color32 = Color32::from_rgb(170, 20, 40);

/// Marks coloured from light (small weight 1/p: where p is high) to dark red (large weight).
pub(super) fn weights_ui(painter: &egui::Painter, rect: Rect, w: &WeightPanel, style: &PlotStyle) {
    let axes = Axes { rect, x: w.x, y: w.y };
    let clip = axes.painter(painter);
    let line: Vec<Pos2> = w.curve.iter().map(|[x, y]| axes.to_screen(*x, *y)).collect();
    clip.add(Shape::line(line, Stroke::new(2.0, style.axis)));
    let finite: Vec<f64> = w.marks.iter().map(|m| m[2]).filter(|v| v.is_finite() && *v > 0.0).collect();
    let (lo, hi) = finite.iter().fold((f64::INFINITY, 0.0f64), |(l, h), v| (l.min(v.ln()), h.max(v.ln())));
    let mut sprites = Sprites::new(painter);
    for m in &w.marks {
        let (t, color) = match (m[2].is_finite(), hi > lo) {
            (false, _) => (1.0, WEIGHT_DARK),
            (true, true) => {
                let t = ((m[2].ln() - lo) / (hi - lo)) as f32;
                (t, lerp_color(WEIGHT_LIGHT, WEIGHT_DARK, t))
            }
            // Equal weights are uniform sampling's: its colour, not a weight's.
            (true, false) => (0.5, hue_color(Hue::Method(MethodKind::Uniform, 0), style)),
        };
        let base = axes.to_screen(m[0], 0.0);
        let top = axes.to_screen(m[0], m[1]);
        sprites.stem(top, base.y, color.gamma_multiply(0.5));
        sprites.disc(top, 2.5 + 3.0 * t, color);
    }
    sprites.paint(&clip);
    axes.draw(painter, style, "x", "f(x)");
}

/// The range of a weights view's 1/p, for the line under it.
pub(super) fn weights_note(w: &WeightPanel) -> String {
    let finite: Vec<f64> = w.marks.iter().map(|m| m[2]).filter(|v| v.is_finite() && *v > 0.0).collect();
    let (lo, hi) = finite.iter().fold((f64::INFINITY, 0.0f64), |(l, h), v| (l.min(*v), h.max(*v)));
    if finite.is_empty() {
        return "no samples with p > 0".into();
    }
    if hi - lo <= 1e-6 * hi {
        return format!("1/p = {lo:.3} for every sample: uniform samples weigh alike");
    }
    format!("1/p from {lo:.3} (light) to {hi:.3} (dark)")
}
