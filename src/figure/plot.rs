//! Axes for the figure panels: data-to-screen mapping, frame, ticks and labels, drawn with
//! egui's painter so the window, figures and projection share them.

use egui::{Align2, Color32, FontId, Painter, Pos2, Rect, Stroke, pos2};

/// A rectangle of data space shown in a screen rectangle (y up).
#[derive(Clone, Copy, Debug)]
pub struct Axes {
    pub rect: Rect,
    pub x: (f64, f64),
    pub y: (f64, f64),
}

impl Axes {
    pub fn to_screen(&self, x: f64, y: f64) -> Pos2 {
        let tx = (x - self.x.0) / (self.x.1 - self.x.0);
        let ty = (y - self.y.0) / (self.y.1 - self.y.0);
        pos2(
            self.rect.left() + tx as f32 * self.rect.width(),
            self.rect.bottom() - ty as f32 * self.rect.height(),
        )
    }

    /// Column-major matrix taking data (x, y) to the clip space of `self.rect`.
    pub fn clip_from_data(&self) -> [[f32; 4]; 4] {
        let sx = 2.0 / (self.x.1 - self.x.0);
        let sy = 2.0 / (self.y.1 - self.y.0);
        glam::Mat4::from_cols_array_2d(&[
            [sx as f32, 0.0, 0.0, 0.0],
            [0.0, sy as f32, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
            [(-1.0 - self.x.0 * sx) as f32, (-1.0 - self.y.0 * sy) as f32, 0.0, 1.0],
        ])
        .to_cols_array_2d()
    }

    /// Ticks an axis of this many points can label without their labels touching.
    fn tick_count(length: f32, label: f32) -> usize {
        ((length / label) as usize).clamp(2, 6)
    }

    /// The widest y tick label, in points: the room the labels need left of the frame.
    pub fn y_label_width(painter: &Painter, y: (f64, f64), height: f32, style: &PlotStyle) -> f32 {
        let font = FontId::proportional(style.tick_size);
        nice_ticks(y.0, y.1, Self::tick_count(height, 2.5 * style.tick_size))
            .iter()
            .map(|t| painter.layout_no_wrap(format_tick(*t), font.clone(), style.text).size().x)
            .fold(0.0, f32::max)
    }

    /// Frame, ticks and tick labels: the x labels below the frame (tick, then axis name),
    /// the y labels left of it and the y axis name above it, as few ticks as fit.
    pub fn draw(&self, painter: &Painter, style: &PlotStyle, x_label: &str, y_label: &str) {
        self.draw_with_x_ticks(painter, style, x_label, y_label, None);
    }

    /// [`Axes::draw`], the x ticks at `x_ticks` where given (a die's six outcomes).
    pub fn draw_with_x_ticks(
        &self,
        painter: &Painter,
        style: &PlotStyle,
        x_label: &str,
        y_label: &str,
        x_ticks: Option<&[f64]>,
    ) {
        let stroke = Stroke::new(1.0, style.axis);
        painter.rect_stroke(self.rect, 0.0, stroke, egui::StrokeKind::Middle);
        let font = FontId::proportional(style.tick_size);
        let count = Self::tick_count(self.rect.width(), 5.0 * style.tick_size);
        let x_ticks = x_ticks.map_or_else(|| nice_ticks(self.x.0, self.x.1, count), <[f64]>::to_vec);
        for t in x_ticks {
            let p = self.to_screen(t, self.y.0);
            painter.line_segment([p, p + egui::vec2(0.0, 5.0)], stroke);
            painter.text(
                p + egui::vec2(0.0, 7.0),
                Align2::CENTER_TOP,
                format_tick(t),
                font.clone(),
                style.text,
            );
        }
        for t in nice_ticks(self.y.0, self.y.1, Self::tick_count(self.rect.height(), 2.5 * style.tick_size)) {
            let p = self.to_screen(self.x.0, t);
            painter.line_segment([p, p - egui::vec2(5.0, 0.0)], stroke);
            painter.text(
                p - egui::vec2(7.0, 0.0),
                Align2::RIGHT_CENTER,
                format_tick(t),
                font.clone(),
                style.text,
            );
        }
        let label = FontId::proportional(style.label_size);
        painter.text(
            pos2(self.rect.center().x, self.rect.bottom() + style.tick_size + 12.0),
            Align2::CENTER_TOP,
            super::notation::notation(x_label),
            label.clone(),
            style.text,
        );
        painter.text(
            pos2(self.rect.left(), self.rect.top() - 6.0),
            Align2::LEFT_BOTTOM,
            super::notation::notation(y_label),
            label,
            style.text,
        );
    }

    /// Clips a screen-space painter to the plot area.
    pub fn painter(&self, painter: &Painter) -> Painter {
        painter.with_clip_rect(self.rect)
    }
}

/// Colours and type sizes of a figure. Sizes are in points; a figure is 1280 points wide
/// (a PNG of 1920 pixels is drawn at 1.5 pixels a point). Every text colour has a contrast
/// of at least 4.5:1 with the background.
#[derive(Clone, Debug)]
pub struct PlotStyle {
    pub background: Color32,
    pub text: Color32,
    pub axis: Color32,
    pub bar: Color32,
    pub curve: Color32,
    pub points: Color32,
    pub warning: Color32,
    pub title_size: f32,
    pub caption_size: f32,
    pub label_size: f32,
    pub tick_size: f32,
    /// Charts answer the pointer (hover values, crosshair): off for figures and screenshots.
    pub interactive: bool,
    /// Width kept free right of the title and caption (the lecture's marks sit there).
    pub header_inset: f32,
    /// The sizes are kept whatever the figure holds (a slide's type is the hall's, not
    /// what fits): a figure's own style shrinks them until the panels keep half the room.
    pub fixed_type: bool,
}

/// The height of a slide in points at every resolution: the projector's pixels a point are
/// its height over this, times the deck's scale, so that type is the same share of the
/// screen at 720, 1080 and 2160 pixels.
pub const SLIDE_POINTS_HIGH: f32 = 720.0;

/// Type sizes of a slide in points, at [`SLIDE_POINTS_HIGH`]: on a 1080-pixel projector
/// (1.5 pixels a point) a caption is 51 pixels and nothing is under 39, so that what OCR
/// reads back of them (hOCR's line height, some 4% under the font's) is at least 48 and 36:
/// 36 is 18 pt on a 1080-pixel screen, the usual floor for projection; 48 (24 pt) a large
/// hall's body text.
pub const SLIDE_TITLE: f32 = 42.0;
pub const SLIDE_CAPTION: f32 = 34.0;
pub const SLIDE_SMALLEST: f32 = 26.0;

impl PlotStyle {
    /// Whether its background is light (dark text and colours on it).
    pub fn is_light(&self) -> bool {
        let b = self.background;
        b.r() as u32 + b.g() as u32 + b.b() as u32 > 384
    }

    /// High-contrast light style for printed figures and projectors.
    pub fn light() -> PlotStyle {
        PlotStyle {
            background: Color32::WHITE,
            text: Color32::from_gray(20),
            axis: Color32::from_gray(60),
            bar: Color32::from_rgb(120, 160, 215),
            curve: Color32::from_rgb(200, 40, 30),
            points: Color32::from_rgba_unmultiplied(25, 70, 150, 140),
            warning: Color32::from_rgb(190, 20, 20),
            title_size: 30.0,
            caption_size: 20.0,
            label_size: 19.0,
            tick_size: 18.0,
            interactive: true,
            header_inset: 0.0,
            fixed_type: false,
        }
    }
}

impl PlotStyle {
    /// Dark style for the window and dim rooms.
    pub fn dark() -> PlotStyle {
        PlotStyle {
            background: Color32::from_gray(18),
            text: Color32::from_gray(230),
            axis: Color32::from_gray(170),
            bar: Color32::from_rgb(70, 110, 170),
            curve: Color32::from_rgb(255, 120, 90),
            points: Color32::from_rgba_unmultiplied(120, 190, 255, 150),
            warning: Color32::from_rgb(255, 110, 110),
            title_size: 30.0,
            caption_size: 20.0,
            label_size: 19.0,
            tick_size: 18.0,
            interactive: true,
            header_inset: 0.0,
            fixed_type: false,
        }
    }
}

impl PlotStyle {
    /// A slide's style for a hall: `light` or `dark` with the slide's type sizes, kept.
    pub fn slide(dark: bool) -> PlotStyle {
        let base = if dark { PlotStyle::dark() } else { PlotStyle::light() };
        PlotStyle {
            title_size: SLIDE_TITLE,
            caption_size: SLIDE_CAPTION,
            label_size: SLIDE_SMALLEST,
            tick_size: SLIDE_SMALLEST,
            fixed_type: true,
            ..base
        }
    }
}

/// About `count` round tick positions covering [lo, hi].
pub fn nice_ticks(lo: f64, hi: f64, count: usize) -> Vec<f64> {
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0) {
        return vec![lo];
    }
    let raw = span / count.max(1) as f64;
    let magnitude = 10f64.powf(raw.log10().floor());
    let ticks = |step: f64| -> Vec<f64> {
        let first = (lo / step).ceil() as i64;
        let last = (hi / step + 1e-9).floor() as i64;
        (first..=last).map(|k| k as f64 * step).collect()
    };
    // The round steps near the one `count` asks for, smallest first.
    let steps: Vec<f64> =
        [0.1, 1.0, 10.0].iter().flat_map(|e| [1.0, 2.0, 2.5, 5.0].map(|m| m * e * magnitude)).collect();
    let step = steps.iter().copied().find(|s| *s >= raw).unwrap_or(magnitude * 10.0);
    // A round step that leaves fewer than MIN_TICKS labelled ticks gives way to the next
    // smaller one that leaves them.
    match ticks(step) {
        t if t.len() >= MIN_TICKS => t,
        t => steps
            .iter()
            .rev()
            .filter(|s| **s < step)
            .map(|s| ticks(*s))
            .find(|t| t.len() >= MIN_TICKS)
            .unwrap_or(t),
    }
}

/// Outcomes of a discrete warp up to which each is labelled on its axis.
pub const MAX_LABELLED_OUTCOMES: usize = 12;

/// A discrete warp's outcomes as an axis's ticks: each labelled while they are few and
/// their labels fit the axis's `width`; None for a continuous axis.
pub fn outcome_ticks<'a>(outcomes: &'a [f64], width: f32, style: &PlotStyle) -> Option<&'a [f64]> {
    let fit = outcomes.len() as f32 * 2.5 * style.tick_size <= width;
    (!outcomes.is_empty() && outcomes.len() <= MAX_LABELLED_OUTCOMES && fit).then_some(outcomes)
}

/// Labelled ticks every axis has at least, so that its scale can be read.
pub const MIN_TICKS: usize = 3;

pub fn format_tick(t: f64) -> String {
    let t = if t.abs() < 1e-12 { 0.0 } else { t };
    let s = format!("{t:.4}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_inside() {
        assert_eq!(nice_ticks(0.0, 1.0, 5), vec![0.0, 0.2, 0.4, 0.6000000000000001, 0.8, 1.0]);
        let t = nice_ticks(2.0, 4.0, 5);
        assert!(t.first() == Some(&2.0) && t.last() == Some(&4.0));
        assert_eq!(format_tick(0.6000000000000001), "0.6");
        // An axis asking for 3 ticks on [-0.1, 3.9] got a step of 2: 0 and 2 alone.
        assert_eq!(nice_ticks(-0.1, 3.9, 3), vec![0.0, 1.0, 2.0, 3.0]);
        // Two ticks are asked for where the axis is short; three are given.
        assert!(nice_ticks(0.0, 1.5, 2).len() >= MIN_TICKS);
    }
}
