//! Drawing a [`Figure`] into an egui `Ui`: the one drawing path for the window, the PNG
//! figures and the projector.

use super::model::{Figure, GridView, Histogram, LineChart, Panel, PointView, WeightView};
use super::plot::{Axes, PlotStyle};
use super::points::{PointCloudCallback, PointStyle};
use egui::{Align2, Color32, FontId, Pos2, Rect, Shape, Stroke, pos2, vec2};

/// Where the points of the i-th point panel live in the point-cloud resources.
pub type PointSlots = Vec<usize>;

/// Draws the whole figure into `rect`. Returns how far the pointer dragged across a 3D
/// point view this frame (the window orbits its camera with it).
pub fn figure_ui(
    ui: &mut egui::Ui,
    rect: Rect,
    figure: &Figure,
    style: &PlotStyle,
    point_slots: &PointSlots,
) -> egui::Vec2 {
    let mut orbit = egui::Vec2::ZERO;
    // The background is the render pass's clear colour (`style.background`): a filled rect
    // would shade every pixel once more, the largest cost of a frame on a software rasteriser.
    let painter = ui.painter_at(rect);
    let margin = 24.0;
    let mut top = rect.top() + margin;
    let title = painter.text(
        pos2(rect.left() + margin, top),
        Align2::LEFT_TOP,
        &figure.title,
        FontId::proportional(style.title_size),
        style.text,
    );
    top = title.bottom() + 6.0;
    if !figure.caption.is_empty() {
        let caption = painter.text(
            pos2(rect.left() + margin, top),
            Align2::LEFT_TOP,
            &figure.caption,
            FontId::proportional(style.label_size + 1.0),
            style.text,
        );
        top = caption.bottom();
    }
    let mut bottom = rect.bottom() - margin;
    let footer = painter.text(
        pos2(rect.left() + margin, bottom),
        Align2::LEFT_BOTTOM,
        &figure.footer,
        FontId::proportional(style.tick_size),
        style.axis,
    );
    bottom = footer.top() - 6.0;
    for warning in figure.warnings.iter().rev() {
        let w = painter.text(
            pos2(rect.left() + margin, bottom),
            Align2::LEFT_BOTTOM,
            format!("warning: {warning}"),
            FontId::proportional(style.label_size),
            style.warning,
        );
        bottom = w.top() - 4.0;
    }

    let area =
        Rect::from_min_max(pos2(rect.left() + margin, top + 16.0), pos2(rect.right() - margin, bottom - 8.0));
    let count = figure.panels.len().max(1);
    let rows = if count > 3 { 2 } else { 1 };
    let cols = count.div_ceil(rows);
    let gap = 28.0;
    let width = (area.width() - gap * (cols as f32 - 1.0)) / cols as f32;
    let height = (area.height() - gap * (rows as f32 - 1.0)) / rows as f32;
    let mut point_index = 0;
    for (i, panel) in figure.panels.iter().enumerate() {
        let (row, col) = (i / cols, i % cols);
        let origin = pos2(area.left() + col as f32 * (width + gap), area.top() + row as f32 * (height + gap));
        let cell = Rect::from_min_size(origin, vec2(width, height));
        let title = match panel {
            Panel::Histogram(h) => &h.title,
            Panel::Points(p) => &p.title,
            Panel::Grid(g) => &g.title,
            Panel::Lines(l) => &l.title,
            Panel::Weights(w) => &w.title,
        };
        // Titles are cut with an ellipsis at their cell's width rather than run into the next.
        let mut job = egui::text::LayoutJob::single_section(
            title.to_string(),
            egui::TextFormat::simple(FontId::proportional(style.label_size + 1.0), style.text),
        );
        job.wrap = egui::text::TextWrapping::truncate_at_width(cell.width());
        painter.galley(cell.left_top(), painter.layout_job(job), style.text);
        let plot = Rect::from_min_max(
            pos2(cell.left() + 52.0, cell.top() + style.label_size + 30.0),
            pos2(cell.right() - 8.0, cell.bottom() - 2.0 * style.tick_size - 20.0),
        );
        let plot = square_if(plot, matches!(panel, Panel::Points(_) | Panel::Grid(_)));
        // egui_plot lays out its own axes inside its rect.
        let plot = match panel {
            Panel::Lines(_) => {
                Rect::from_min_max(pos2(cell.left(), cell.top() + style.label_size + 14.0), cell.max)
            }
            _ => plot,
        };
        match panel {
            Panel::Lines(l) => lines_ui(ui, plot, l, style, i),
            Panel::Weights(w) => weights_ui(&painter, plot, w, style),
            Panel::Histogram(h) => histogram_ui(&painter, plot, h, style),
            Panel::Grid(g) => grid_ui(&painter, plot, g, style),
            Panel::Points(p) => {
                let slot = point_slots.get(point_index).copied();
                point_index += 1;
                if p.dims == 3 {
                    let id = ui.scope_id().with(("orbit", i));
                    orbit += ui.interact(plot, id, egui::Sense::drag()).drag_delta();
                }
                points_ui(&painter, plot, p, style, slot);
            }
        }
    }
    orbit
}

fn square_if(rect: Rect, square: bool) -> Rect {
    if !square {
        return rect;
    }
    let side = rect.width().min(rect.height());
    Rect::from_center_size(rect.center(), vec2(side, side))
}

fn histogram_ui(painter: &egui::Painter, rect: Rect, h: &Histogram, style: &PlotStyle) {
    let axes = Axes { rect, x: h.range, y: (0.0, h.y_max) };
    let clip = axes.painter(painter);
    match &h.centers {
        None => {
            let width = (h.range.1 - h.range.0) / h.bars.len() as f64;
            for (i, bar) in h.bars.iter().enumerate() {
                let x0 = h.range.0 + i as f64 * width;
                let r = Rect::from_two_pos(axes.to_screen(x0, 0.0), axes.to_screen(x0 + width, *bar));
                clip.rect_filled(r, 0.0, style.bar);
            }
            let line: Vec<Pos2> = h.curve.iter().map(|[x, y]| axes.to_screen(*x, *y)).collect();
            clip.add(Shape::line(line, Stroke::new(2.5, style.curve)));
        }
        Some(centers) => {
            for (c, bar) in centers.iter().zip(&h.bars) {
                let r = Rect::from_two_pos(axes.to_screen(c - 0.35, 0.0), axes.to_screen(c + 0.35, *bar));
                clip.rect_filled(r, 0.0, style.bar);
            }
            for [x, p] in &h.curve {
                let (a, b) = (axes.to_screen(x - 0.4, *p), axes.to_screen(x + 0.4, *p));
                clip.line_segment([a, b], Stroke::new(3.0, style.curve));
            }
        }
    }
    let y_label = if h.centers.is_some() { "probability" } else { "density" };
    axes.draw(painter, style, &h.x_label, y_label);
    if h.outside > 0 {
        painter.text(
            rect.right_top() + vec2(-6.0, 6.0),
            Align2::RIGHT_TOP,
            format!("{} samples beyond the axis", h.outside),
            FontId::proportional(style.tick_size),
            style.text,
        );
    }
}

fn grid_ui(painter: &egui::Painter, rect: Rect, g: &GridView, style: &PlotStyle) {
    let axes = Axes { rect, x: g.x, y: g.y };
    let clip = axes.painter(painter);
    let logs: Vec<f64> = g.inverse_pdf.iter().map(|a| a.max(1e-12).ln()).filter(|a| a.is_finite()).collect();
    let (lo, hi) = logs.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(*v), h.max(*v)));
    for (cell, area) in g.cells.iter().zip(&g.inverse_pdf) {
        let t = if hi > lo { ((area.max(1e-12).ln() - lo) / (hi - lo)).clamp(0.0, 1.0) } else { 0.5 };
        let fill = lerp_color(Color32::from_rgb(40, 75, 150), Color32::from_rgb(225, 235, 250), t as f32);
        let outline: Vec<Pos2> = cell.iter().map(|[x, y]| axes.to_screen(*x, *y)).collect();
        clip.add(Shape::convex_polygon(outline.clone(), fill, Stroke::NONE));
        clip.add(Shape::closed_line(outline, Stroke::new(1.0, style.axis)));
    }
    axes.draw(painter, style, &g.x_label, &g.y_label);
}

fn lerp_color(a: Color32, b: Color32, t: f32) -> Color32 {
    let mix = |x: u8, y: u8| (x as f32 + (y as f32 - x as f32) * t).round() as u8;
    Color32::from_rgb(mix(a.r(), b.r()), mix(a.g(), b.g()), mix(a.b(), b.b()))
}

fn points_ui(painter: &egui::Painter, rect: Rect, p: &PointView, style: &PlotStyle, slot: Option<usize>) {
    let axes = Axes { rect, x: p.x, y: p.y };
    let clip_from_data = match p.view_from_world {
        Some(m) => m.to_cols_array_2d(),
        None => axes.clip_from_data(),
    };
    if let Some(m) = p.view_from_world {
        // Outline of the unit sphere's equator and the z axis, for orientation.
        let to_screen = |v: glam::Vec3| {
            let c = m.project_point3(v);
            pos2(rect.center().x + c.x * rect.width() / 2.0, rect.center().y - c.y * rect.height() / 2.0)
        };
        let equator: Vec<Pos2> = (0..=96)
            .map(|i| {
                let a = i as f32 / 96.0 * std::f32::consts::TAU;
                to_screen(glam::Vec3::new(a.cos(), a.sin(), 0.0))
            })
            .collect();
        painter.add(Shape::line(equator, Stroke::new(1.5, style.axis)));
        painter.line_segment(
            [to_screen(glam::Vec3::ZERO), to_screen(glam::Vec3::Z * 1.15)],
            Stroke::new(1.5, style.axis),
        );
        painter.text(
            to_screen(glam::Vec3::Z * 1.2),
            Align2::CENTER_BOTTOM,
            "z",
            FontId::proportional(style.label_size),
            style.text,
        );
    } else {
        axes.draw(painter, style, &p.x_label, &p.y_label);
    }
    if p.cdf.len() > 1 {
        let line: Vec<Pos2> = p.cdf.iter().map(|[x, y]| axes.to_screen(*x, *y)).collect();
        axes.painter(painter).add(Shape::line(line, Stroke::new(2.0, style.curve)));
    }
    if let Some(slot) = slot {
        // Premultiplied and gamma-encoded, as egui writes into a non-sRGB target.
        let color = style.points.to_array().map(|v| v as f32 / 255.0);
        let point_style = PointStyle { clip_from_data, color, dims: if p.dims == 3 { 3 } else { 1 } };
        axes.painter(painter).add(egui_wgpu::Callback::new_paint_callback(
            rect,
            PointCloudCallback { slot, count: p.count, style: point_style, rect },
        ));
    }
}

/// Distinct colours for chart series, readable on white and on a projector.
pub const PALETTE: [Color32; 6] = [
    Color32::from_rgb(31, 90, 180),
    Color32::from_rgb(210, 80, 20),
    Color32::from_rgb(30, 140, 60),
    Color32::from_rgb(150, 40, 160),
    Color32::from_rgb(200, 30, 60),
    Color32::from_rgb(20, 150, 160),
];

/// A line chart drawn with egui_plot (the window can zoom, pan and hover it; figures draw it
/// the same way headless). Logarithmic axes plot log10 values, labelled at powers of ten.
fn lines_ui(ui: &mut egui::Ui, rect: Rect, chart: &LineChart, style: &PlotStyle, index: usize) {
    use egui_plot::{
        ColorConflictHandling, Corner, FilledArea, Legend, Line, LineStyle, Plot, PlotPoints, Points,
    };
    let (log_x, log_y) = (chart.log_x, chart.log_y);
    let tx = move |x: f64| if log_x { x.log10() } else { x };
    let ty = move |y: f64| if log_y { y.log10() } else { y };
    let usable =
        |x: f64, y: f64| x.is_finite() && y.is_finite() && (!log_x || x > 0.0) && (!log_y || y > 0.0);
    let tick = |v: f64, log: bool| {
        if !log {
            super::plot::format_tick(v)
        } else if (v - v.round()).abs() < 1e-9 {
            format!("1e{}", v.round() as i64)
        } else {
            String::new()
        }
    };
    let mut child = ui.new_child(egui::UiBuilder::new().max_rect(rect));
    // A legend wider than the plot is cut at its edge, not drawn over the next panel.
    child.set_clip_rect(rect.expand(2.0));
    let light = style.background.r() as u32 + style.background.g() as u32 + style.background.b() as u32 > 384;
    let mut visuals = if light { egui::Visuals::light() } else { egui::Visuals::dark() };
    visuals.override_text_color = Some(style.text);
    *child.visuals_mut() = visuals;
    for text_style in [egui::TextStyle::Body, egui::TextStyle::Small, egui::TextStyle::Button] {
        child.style_mut().text_styles.insert(text_style, FontId::proportional(style.tick_size));
    }
    let x_label = chart.x_label.clone();
    let y_label = chart.y_label.clone();
    let mut plot = Plot::new(("line-chart", index));
    if log_x {
        plot = plot.x_grid_spacer(|input| decades(input, 4.0));
    }
    if log_y {
        plot = plot.y_grid_spacer(|input| decades(input, 8.0));
    }
    plot.width(rect.width())
        .height(rect.height())
        .show_background(false)
        .grid_color(style.axis.gamma_multiply(0.35))
        .legend(
            Legend::default()
                .position(Corner::RightTop)
                .color_conflict_handling(ColorConflictHandling::PickFirst),
        )
        .x_axis_label(chart.x_label.clone())
        .y_axis_label(chart.y_label.clone())
        .x_axis_formatter(move |mark, _| tick(mark.value, log_x))
        .y_axis_formatter(move |mark, _| tick(mark.value, log_y))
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
                let color = s.color.map_or(style.axis, |i| PALETTE[i % PALETTE.len()]);
                let band: Vec<[f64; 3]> =
                    s.band.iter().filter(|b| usable(b[0], b[1]) && usable(b[0], b[2])).copied().collect();
                let points: Vec<[f64; 2]> =
                    s.points.iter().filter(|p| usable(p[0], p[1])).map(|p| [tx(p[0]), ty(p[1])]).collect();
                // The line first: the legend takes the colour of a name's first item.
                if s.color.is_none() {
                    let line = Line::new(s.name.clone(), PlotPoints::from(points)).color(color).width(1.5);
                    plot.line(line.style(LineStyle::dashed_loose()));
                } else {
                    plot.line(
                        Line::new(s.name.clone(), PlotPoints::from(points.clone())).color(color).width(2.0),
                    );
                    plot.points(
                        Points::new(s.name.clone(), PlotPoints::from(points)).radius(3.0).color(color),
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
}

/// Grid marks of a logarithmic axis (log10 values): whole decades, every k-th of them when
/// more than `most` would show, so every mark keeps its label in a narrow plot (egui_plot
/// drops x labels closer than 60 points).
fn decades(input: egui_plot::GridInput, most: f64) -> Vec<egui_plot::GridMark> {
    let (lo, hi) = input.bounds;
    if !(lo.is_finite() && hi.is_finite() && hi > lo) {
        return Vec::new();
    }
    let step = ((hi - lo) / most).ceil().max(1.0);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| egui_plot::GridMark { value: k as f64 * step, step_size: step }).collect()
}

/// Marks coloured from light (small weight 1/p: where p is high) to dark red (large weight).
fn weights_ui(painter: &egui::Painter, rect: Rect, w: &WeightView, style: &PlotStyle) {
    let axes = Axes { rect, x: w.x, y: w.y };
    let clip = axes.painter(painter);
    let line: Vec<Pos2> = w.curve.iter().map(|[x, y]| axes.to_screen(*x, *y)).collect();
    clip.add(Shape::line(line, Stroke::new(2.0, style.axis)));
    let finite: Vec<f64> = w.marks.iter().map(|m| m[2]).filter(|v| v.is_finite() && *v > 0.0).collect();
    let (lo, hi) = finite.iter().fold((f64::INFINITY, 0.0f64), |(l, h), v| (l.min(v.ln()), h.max(v.ln())));
    for m in &w.marks {
        let t = match (m[2].is_finite(), hi > lo) {
            (false, _) => 1.0,
            (true, true) => ((m[2].ln() - lo) / (hi - lo)) as f32,
            (true, false) => 0.5,
        };
        let color = lerp_color(Color32::from_rgb(250, 200, 90), Color32::from_rgb(170, 20, 40), t);
        let base = axes.to_screen(m[0], 0.0);
        let top = axes.to_screen(m[0], m[1]);
        clip.line_segment([base, top], Stroke::new(1.0, color.gamma_multiply(0.5)));
        clip.circle_filled(top, 2.5 + 3.0 * t, color);
    }
    axes.draw(painter, style, "x", "f(x)");
    painter.text(
        rect.right_top() + vec2(-6.0, 6.0),
        Align2::RIGHT_TOP,
        format!("1/p from {:.3} (light) to {:.3} (dark)", lo.exp(), hi.exp()),
        FontId::proportional(style.tick_size),
        style.text,
    );
}
