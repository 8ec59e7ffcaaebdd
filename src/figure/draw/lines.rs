//! A line chart panel: series over N (log axes where asked), their intervals and marks.

use crate::figure::model::{Hue, LineChart, MethodKind};
use crate::figure::plot::{MIN_TICKS, PlotStyle};
use crate::figure::textures::Sprites;
use egui::{Color32, FontId, Rect};

/// The colour of what a series shows, the same on every slide and in the window, readable
/// on white and on a projector: a method kind keeps its colour wherever it is drawn (a
/// second one of a kind in one chart a darker, a third a lighter shade of it), the function
/// is the style's curve (the red of the histograms' pdf curves), the exact value the text's
/// colour; on a dark background every other colour is lightened.
pub fn hue_color(hue: Hue, style: &PlotStyle) -> Color32 {
    match hue {
        Hue::Function => style.curve,
        Hue::Exact => style.text,
        Hue::Miss => style.warning,
        _ if style.is_light() => light_hue(hue),
        _ => toward(light_hue(hue), Color32::WHITE, 0.35),
    }
}

/// `c` moved the share `t` of the way to `to`.
fn toward(c: Color32, to: Color32, t: f32) -> Color32 {
    let mix = |a: u8, b: u8| (a as f32 + t * (b as f32 - a as f32)).round() as u8;
    Color32::from_rgb(mix(c.r(), to.r()), mix(c.g(), to.g()), mix(c.b(), to.b()))
}

/// The colour of a hue on a light background.
fn light_hue(hue: Hue) -> Color32 {
    let rgb = |r, g, b| Color32::from_rgb(r, g, b);
    let base = match hue {
        Hue::Function => return rgb(200, 40, 30),
        Hue::Cdf => return rgb(110, 30, 90),
        Hue::Exact => return rgb(30, 30, 30),
        Hue::Miss => return rgb(190, 20, 20),
        Hue::Area => return rgb(230, 150, 40),
        Hue::Mean => return rgb(31, 90, 180),
        Hue::Variance => return rgb(30, 140, 60),
        Hue::Counted => return rgb(110, 110, 110),
        Hue::Weighted => return rgb(225, 120, 0),
        Hue::Ordinal(i) => return ORDINALS[i as usize % ORDINALS.len()],
        Hue::Method(kind, rank) => (
            match kind {
                MethodKind::Uniform => rgb(31, 90, 180),
                MethodKind::Importance => rgb(225, 120, 0),
                MethodKind::Naive => rgb(140, 140, 140),
                MethodKind::Stratified => rgb(30, 140, 60),
                MethodKind::LatinHypercube => rgb(120, 130, 20),
                MethodKind::Halton => rgb(20, 150, 190),
                MethodKind::Sobol => rgb(120, 50, 190),
                MethodKind::Grid => rgb(90, 100, 120),
                MethodKind::Left => rgb(70, 60, 150),
                MethodKind::Midpoint => rgb(210, 50, 130),
                MethodKind::Trapezoid => rgb(20, 120, 110),
            },
            rank,
        ),
    };
    let (color, rank) = base;
    // Importance sampling's densities, up to four on a slide: orange, brown, yellow and
    // salmon, told apart from the back of a hall (a plain shade of orange is not).
    if let Hue::Method(MethodKind::Importance, _) = hue {
        return [rgb(225, 120, 0), rgb(140, 70, 10), rgb(200, 180, 0), rgb(235, 120, 120)][rank as usize % 4];
    }
    match rank % 3 {
        0 => color,
        1 => toward(color, Color32::BLACK, 0.4),
        _ => toward(color, Color32::WHITE, 0.45),
    }
}

/// egui_plot's spacing (in points) below which it hides tick labels and up to which it
/// fades them: none, as `marks` spaces them and egui_plot still drops a label that would
/// not fit beside the next.
const FULL_STRENGTH: std::ops::RangeInclusive<f32> = 0.0..=0.5;

/// Curves of one quantity, told apart in order (reddish purple, sky, gold, grey, bluish
/// green, vermillion): the slides that draw them (the ladder, the estimator, an inverse's
/// check) draw no method in the first four.
const ORDINALS: [Color32; 6] = [
    Color32::from_rgb(204, 121, 167),
    Color32::from_rgb(86, 180, 233),
    Color32::from_rgb(200, 160, 0),
    Color32::from_rgb(110, 110, 110),
    Color32::from_rgb(0, 158, 115),
    Color32::from_rgb(213, 94, 0),
];

/// A line chart drawn with egui_plot (the window can zoom, pan and hover it; figures draw it
/// the same way headless). Logarithmic axes plot log10 values, labelled at powers of ten.
/// Its legend is the figure's, under the panels. Returns the data area's rect.
pub(super) fn lines_ui(
    ui: &mut egui::Ui,
    rect: Rect,
    chart: &LineChart,
    style: &PlotStyle,
    index: usize,
) -> Rect {
    use egui_plot::{FilledArea, Line, LineStyle, Plot, PlotPoints};
    let (log_x, log_y) = (chart.log_x, chart.log_y);
    let tx = move |x: f64| if log_x { x.log10() } else { x };
    let ty = move |y: f64| if log_y { y.log10() } else { y };
    let usable =
        |x: f64, y: f64| x.is_finite() && y.is_finite() && (!log_x || x > 0.0) && (!log_y || y > 0.0);
    let tick = |v: f64, step: f64, log: bool| {
        if !log {
            // As many decimals as the step between marks needs, so no two marks read alike.
            let decimals = (-step.log10().floor()).clamp(0.0, 12.0) as usize;
            if decimals > 4 { format!("{v:.decimals$}") } else { crate::figure::plot::format_tick(v) }
        } else {
            log_tick(v)
        }
    };
    let mut child = ui.new_child(egui::UiBuilder::new().max_rect(rect));
    // Room past the rect for the half of an end tick's label that is centred on its edge (the
    // gap between panels is two ticks wide).
    child.set_clip_rect(rect.expand(style.tick_size));
    let light = style.is_light();
    let mut visuals = if light { egui::Visuals::light() } else { egui::Visuals::dark() };
    visuals.override_text_color = Some(style.text);
    *child.visuals_mut() = visuals;
    for text_style in [egui::TextStyle::Body, egui::TextStyle::Small, egui::TextStyle::Button] {
        child.style_mut().text_styles.insert(text_style, FontId::proportional(style.tick_size));
    }
    let x_label = crate::figure::notation::notation(&chart.x_label);
    let y_label = crate::figure::notation::notation(&chart.y_label);
    // Marks far enough apart for their labels: an x label is about three ticks wide, a y
    // label one tick high (egui_plot draws them all at full strength, FULL_STRENGTH).
    // A log axis's labels ("10⁴") are shorter: about two and a half ticks.
    let x_spacing = if log_x { 2.6 } else { 3.5 } * style.tick_size;
    let y_spacing = 2.0 * style.tick_size;
    let text_color = style.text;
    // Named marks replace the y axis's numbers where it has them.
    let named: Vec<(f64, String)> =
        chart.y_marks.iter().map(|(at, n)| (*at, crate::figure::notation::notation(n))).collect();
    let named_ticks = named.clone();
    let y_name = move |v: f64| named.iter().find(|(at, _)| (at - v).abs() < 1e-9).map(|(_, n)| n.clone());
    let mut markers: Vec<([f64; 2], Color32)> = Vec::new();
    let response = Plot::new(("line-chart", index))
        .x_grid_spacer(move |input| marks(input, log_x, x_spacing))
        .y_grid_spacer(move |input| {
            if named_ticks.is_empty() {
                marks(input, log_y, y_spacing)
            } else {
                // egui_plot fades a mark by its step against the axis's span: the span itself.
                let (lo, hi) = input.bounds;
                named_ticks
                    .iter()
                    .map(|(value, _)| egui_plot::GridMark { value: *value, step_size: hi - lo })
                    .collect()
            }
        })
        .custom_x_axes(vec![
            egui_plot::AxisHints::new_x()
                .label(x_label.clone())
                .tick_label_color(text_color)
                .label_spacing(FULL_STRENGTH),
        ])
        .custom_y_axes(vec![
            egui_plot::AxisHints::new_y()
                .label(y_label.clone())
                .tick_label_color(text_color)
                .label_spacing(FULL_STRENGTH),
        ])
        .width(rect.width())
        .height(rect.height())
        .show_background(false)
        .grid_color(style.axis.gamma_multiply(0.35))
        .show_x(style.interactive)
        .show_y(style.interactive)
        .show_crosshair(style.interactive)
        .x_axis_formatter(move |mark, _| tick(mark.value, mark.step_size, log_x))
        .y_axis_formatter(move |mark, _| {
            y_name(mark.value).unwrap_or_else(|| tick(mark.value, mark.step_size, log_y))
        })
        .label_formatter(move |hover| {
            let (name, p) = match hover {
                egui_plot::HoverPosition::NearDataPoint { plot_name, position, .. } => {
                    (*plot_name, *position)
                }
                egui_plot::HoverPosition::Elsewhere { position } => ("", *position),
            };
            let x = if log_x { 10f64.powf(p.x) } else { p.x };
            let y = if log_y { 10f64.powf(p.y) } else { p.y };
            Some(format!("{name}\n{x_label} = {x:.4e}\n{y_label} = {y:.4e}").trim_start().to_string())
        })
        .show(&mut child, |plot| {
            for s in &chart.series {
                let color = s.color.map_or(style.axis, |h| hue_color(h, style));
                let band: Vec<[f64; 3]> =
                    s.band.iter().filter(|b| usable(b[0], b[1]) && usable(b[0], b[2])).copied().collect();
                let points: Vec<[f64; 2]> =
                    s.points.iter().filter(|p| usable(p[0], p[1])).map(|p| [tx(p[0]), ty(p[1])]).collect();
                if s.segments {
                    // Each pair its own line, one name: the legend has it once.
                    for pair in points.chunks_exact(2) {
                        plot.line(
                            Line::new(s.name.clone(), PlotPoints::from(pair.to_vec()))
                                .color(color)
                                .width(2.0),
                        );
                        if s.markers {
                            markers.push((
                                [(pair[0][0] + pair[1][0]) / 2.0, (pair[0][1] + pair[1][1]) / 2.0],
                                color,
                            ));
                        }
                    }
                    continue;
                }
                // A densely sampled curve is drawn through the points its line needs, as
                // the figures' own curves are (llvmpipe pays per triangle).
                let dense = points.len() > MARKED_POINTS;
                let line = if dense { crate::figure::simplify::simplify_curve(&points) } else { points };
                // The line first: the legend takes the colour of a name's first item.
                if s.color.is_none() {
                    let line = Line::new(s.name.clone(), PlotPoints::from(line))
                        .color(color)
                        .width(1.5)
                        .allow_band(false);
                    let pattern =
                        if s.dotted { LineStyle::dotted_dense() } else { LineStyle::dashed_loose() };
                    plot.line(line.style(pattern));
                } else {
                    // Measurements show their points (drawn over the plot below); a densely
                    // sampled curve is a line.
                    if s.markers && !dense {
                        markers.extend(line.iter().map(|p| (*p, color)));
                    }
                    if s.points_only {
                        continue;
                    }
                    plot.line(
                        Line::new(s.name.clone(), PlotPoints::from(line))
                            .color(color)
                            .width(2.0)
                            .allow_band(false),
                    );
                }
                if !band.is_empty() {
                    let xs: Vec<f64> = band.iter().map(|b| tx(b[0])).collect();
                    let lo: Vec<f64> = band.iter().map(|b| ty(b[1])).collect();
                    let hi: Vec<f64> = band.iter().map(|b| ty(b[2])).collect();
                    let fill = Color32::from_rgba_unmultiplied(color.r(), color.g(), color.b(), 50);
                    plot.add(FilledArea::new(s.name.clone(), &xs, &lo, &hi).fill_color(fill));
                }
            }
        });
    // The markers as sprites, two triangles each, where egui_plot's circles took 25 to 49
    // in the window; they are drawn over the plot's lines and bands.
    let frame = *response.transform.frame();
    let painter = child.painter_at(frame);
    let mut sprites = Sprites::new(&painter);
    for ([x, y], color) in markers {
        sprites.disc(response.transform.position_from_point(&egui_plot::PlotPoint::new(x, y)), 3.0, color);
    }
    sprites.paint(&painter);
    frame
}

/// The marks of a log axis that spans few decades: 1, 2 and 5 times a power of ten, or
/// where those would crowd (large type), 1 and 3 times it.
const LOG_MANTISSAS: [f64; 3] = [1.0, 2.0, 5.0];
const LOG_THIRDS: [f64; 2] = [1.0, 3.0];

/// A log axis's label at log10 value v: "10⁻¹", "2·10⁻¹", "1", "10", "10³", or nothing between marks.
fn log_tick(v: f64) -> String {
    let k = v.floor();
    let mark = LOG_MANTISSAS
        .iter()
        .chain(&LOG_THIRDS)
        .find(|m| (v - k - m.log10()).abs() < 1e-9)
        .map(|m| (*m, k as i32))
        .or_else(|| ((v - v.round()).abs() < 1e-9).then(|| (1.0, v.round() as i32)));
    let Some((mantissa, exponent)) = mark else { return String::new() };
    // 1, 10 and 100 (and 2, 50, ...) as numbers; other decades as powers: 10⁻³, 2·10⁶.
    if (0..=2).contains(&exponent) {
        return crate::figure::plot::format_tick(mantissa * 10f64.powi(exponent));
    }
    let power = format!("10{}", superscript(exponent));
    if mantissa == 1.0 { power } else { format!("{mantissa}·{power}") }
}

/// `n` in superscript digits: -3 is ⁻³.
pub fn superscript(n: i32) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    n.to_string().chars().map(|c| c.to_digit(10).map_or('⁻', |d| DIGITS[d as usize])).collect()
}

/// A coloured series of at most this many points marks each point.
pub(super) const MARKED_POINTS: usize = 64;

/// Grid marks at least `spacing` points apart (egui_plot fades labels closer than 80
/// points on x and 30 on y), at round values: whole decades on a log axis (log10 values),
/// 1, 2 or 5 times a power of ten on a linear one.
pub(super) fn marks(input: egui_plot::GridInput, log: bool, spacing: f32) -> Vec<egui_plot::GridMark> {
    let (lo, hi) = input.bounds;
    if !(lo.is_finite() && hi.is_finite() && hi > lo) {
        return Vec::new();
    }
    // base_step_size is the value of egui_plot's 8-point minimum grid spacing.
    let least = (input.base_step_size / 8.0 * spacing as f64).max(f64::MIN_POSITIVE);
    let at = |step: f64| -> Vec<egui_plot::GridMark> {
        let first = (lo / step).ceil() as i64;
        let last = (hi / step).floor() as i64;
        (first..=last).map(|k| egui_plot::GridMark { value: k as f64 * step, step_size: step }).collect()
    };
    if log {
        // Labels are whole powers of ten, or on an axis that spans too few decades for
        // three, 1, 2 and 5 times them, or 1 and 3 times them (where those are far enough
        // apart).
        let decades = at(least.ceil().max(1.0));
        let mantissas: &[f64] = match least {
            _ if decades.len() >= MIN_TICKS => return decades,
            l if l <= 2f64.log10() => &LOG_MANTISSAS,
            l if l <= 3f64.log10() => &LOG_THIRDS,
            _ => return decades,
        };
        let (first, last) = (lo.floor() as i64, hi.ceil() as i64);
        return (first..=last)
            .flat_map(|k| mantissas.iter().map(move |m| k as f64 + m.log10()))
            .filter(|v| (lo..=hi).contains(v))
            .map(|value| egui_plot::GridMark { value, step_size: 1.0 })
            .collect();
    }
    let magnitude = 10f64.powf(least.log10().floor());
    let steps: Vec<f64> =
        [0.1, 1.0, 10.0].iter().flat_map(|e| [1.0, 2.0, 5.0].map(|m| m * e * magnitude)).collect();
    let step = steps.iter().copied().find(|s| *s >= least).unwrap_or(10.0 * magnitude);
    // Too few marks for the axis to be read: the next smaller round step that gives enough.
    match at(step) {
        m if m.len() >= MIN_TICKS => m,
        m => steps
            .iter()
            .rev()
            .filter(|s| **s < step)
            .map(|s| at(*s))
            .find(|m| m.len() >= MIN_TICKS)
            .unwrap_or(m),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels(bounds: (f64, f64), least: f64) -> Vec<String> {
        let input = egui_plot::GridInput { bounds, base_step_size: least * 8.0 / 10.0 };
        marks(input, true, 10.0).iter().map(|m| log_tick(m.value)).collect()
    }

    /// A log axis of many decades is labelled at powers of ten; one of a decade and a half
    /// also at 2 and 5 times them, so that it has three labels to be read by.
    #[test]
    fn a_short_log_axis_is_labelled_at_one_two_and_five_or_one_and_three() {
        assert_eq!(labels((-3.2, 1.1), 0.5), ["10⁻³", "10⁻²", "10⁻¹", "1", "10"]);
        assert_eq!(labels((-1.1, 0.4), 0.2), ["10⁻¹", "2·10⁻¹", "5·10⁻¹", "1", "2"]);
        // Too little room for 1, 2, 5 apart: 1 and 3; for those too, the decades alone.
        assert_eq!(labels((-1.1, 0.4), 0.35), ["10⁻¹", "3·10⁻¹", "1"]);
        assert_eq!(labels((-1.1, 0.4), 0.5), ["10⁻¹", "1"]);
        assert_eq!(labels((1.9, 6.1), 1.5), ["100", "10⁴", "10⁶"]);
        assert_eq!(log_tick(0.5), "");
    }
}
