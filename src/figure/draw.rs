//! Drawing a [`Figure`] into an egui `Ui`: the one drawing path for the window, the PNG
//! figures and the projector.

use super::model::{FieldPanel, Figure, GridPanel, Histogram, LineChart, Panel, PointPanel, WeightPanel};
use super::plot::{Axes, PlotStyle};
use super::points::{PointCloudCallback, PointStyle};
use super::textures::{Sprites, field_cells};
use egui::{Color32, FontId, Pos2, Rect, Shape, Stroke, pos2, vec2};

/// Where the points of the i-th point panel live in the point-cloud resources.
pub type PointSlots = Vec<usize>;

/// Where a figure was drawn: every panel's data area (tests check that no text covers one).
#[derive(Clone, Debug, Default)]
pub struct FigureLayout {
    pub plots: Vec<Rect>,
}

/// The key under which `figure_ui` leaves the last frame's [`FigureLayout`] in egui's
/// temporary data.
pub fn layout_id() -> egui::Id {
    egui::Id::unique("warpscope figure layout")
}

/// Space between blocks of a figure, in points.
const GAP: f32 = 8.0;

/// Text laid out to a width, wrapping.
fn wrapped(
    painter: &egui::Painter,
    text: &str,
    size: f32,
    color: Color32,
    width: f32,
) -> std::sync::Arc<egui::Galley> {
    painter.layout(text.to_string(), FontId::proportional(size), color, width.max(10.0))
}

/// One entry of a figure's legend: a series' name and how it is drawn.
struct LegendEntry {
    name: String,
    color: Color32,
    dashed: bool,
    dotted: bool,
}

/// The legend of every line chart of a figure, each name once, in order.
fn legend_entries(figure: &Figure, style: &PlotStyle) -> Vec<LegendEntry> {
    let mut out: Vec<LegendEntry> = Vec::new();
    for panel in &figure.panels {
        if let Panel::Lines(chart) = panel {
            for s in &chart.series {
                if !out.iter().any(|e| e.name == s.name) {
                    let color = s.color.map_or(style.axis, |i| PALETTE[i % PALETTE.len()]);
                    out.push(LegendEntry {
                        name: s.name.clone(),
                        color,
                        dashed: s.color.is_none(),
                        dotted: s.dotted,
                    });
                }
            }
        }
    }
    out
}

/// Lays the legend out in rows across `width` (a swatch, then the name); returns each
/// entry's galley and offset from the block's top left, and the block's height.
fn layout_legend(
    painter: &egui::Painter,
    entries: &[LegendEntry],
    style: &PlotStyle,
    width: f32,
) -> (Vec<(std::sync::Arc<egui::Galley>, egui::Vec2)>, f32) {
    let swatch = 2.0 * style.tick_size;
    let mut placed = Vec::new();
    let (mut x, mut y, mut row) = (0.0f32, 0.0f32, 0.0f32);
    for e in entries {
        let galley = wrapped(painter, &e.name, style.tick_size, style.text, width - swatch - GAP);
        let w = swatch + GAP + galley.size().x + 3.0 * GAP;
        if x > 0.0 && x + w > width {
            x = 0.0;
            y += row + GAP / 2.0;
            row = 0.0;
        }
        row = row.max(galley.size().y);
        placed.push((galley, vec2(x, y)));
        x += w;
    }
    (placed, if entries.is_empty() { 0.0 } else { y + row })
}

/// Draws the whole figure into `rect`: title and caption on top; footer, warnings and the
/// legend of its line charts at the bottom; the panels between. All text is wrapped to
/// its room, so nothing is clipped or overlaps at any scale. Returns how far the pointer
/// dragged across a 3D point view this frame (the window orbits its camera with it).
pub fn figure_ui(
    ui: &mut egui::Ui,
    rect: Rect,
    figure: &Figure,
    style: &PlotStyle,
    point_slots: &PointSlots,
) -> egui::Vec2 {
    let mut orbit = egui::Vec2::ZERO;
    let mut layout = FigureLayout::default();
    // The background is the render pass's clear colour (`style.background`): a filled rect
    // would shade every pixel once more, the largest cost of a frame on a software rasteriser.
    let painter = ui.painter_at(rect);
    let margin = 24.0;
    let inner = rect.shrink(margin);
    let width = inner.width();
    // Type as large as the style asks, unless the title, caption, legend and footer would
    // then leave the panels less than half the figure (a large scale on a small screen):
    // then all of it smaller, in proportion, so nothing overlaps.
    let style = &fitted(&painter, figure, style, inner);
    let mut top = inner.top();
    let header = (width - style.header_inset).max(width / 2.0);
    let title = wrapped(&painter, &figure.title, style.title_size, style.text, header);
    top += title.size().y;
    painter.galley(inner.left_top(), title, style.text);
    if !figure.caption.is_empty() {
        let caption = wrapped(&painter, &figure.caption, style.caption_size, style.text, header);
        painter.galley(pos2(inner.left(), top + GAP / 2.0), caption.clone(), style.text);
        top += GAP / 2.0 + caption.size().y;
    }
    let mut bottom = inner.bottom();
    let footer = wrapped(&painter, &figure.footer, style.tick_size, style.axis, width);
    bottom -= footer.size().y;
    painter.galley(pos2(inner.left(), bottom), footer, style.axis);
    for warning in figure.warnings.iter().rev() {
        let w = wrapped(&painter, &format!("warning: {warning}"), style.tick_size, style.warning, width);
        bottom -= w.size().y + GAP / 2.0;
        painter.galley(pos2(inner.left(), bottom), w, style.warning);
    }
    let entries = legend_entries(figure, style);
    if !entries.is_empty() {
        let (placed, height) = layout_legend(&painter, &entries, style, width);
        bottom -= height + GAP;
        let origin = pos2(inner.left(), bottom);
        for ((galley, offset), e) in placed.into_iter().zip(&entries) {
            let at = origin + offset;
            let y = at.y + galley.size().y / 2.0;
            let swatch = 2.0 * style.tick_size;
            let stroke = Stroke::new(3.0, e.color);
            if e.dotted {
                painter.add(Shape::dotted_line(&[pos2(at.x, y), pos2(at.x + swatch, y)], e.color, 5.0, 1.5));
            } else if e.dashed {
                painter.add(Shape::dashed_line(&[pos2(at.x, y), pos2(at.x + swatch, y)], stroke, 5.0, 4.0));
            } else {
                painter.line_segment([pos2(at.x, y), pos2(at.x + swatch, y)], stroke);
                painter.circle_filled(pos2(at.x + swatch / 2.0, y), 4.0, e.color);
            }
            painter.galley(pos2(at.x + swatch + GAP, at.y), galley, style.text);
        }
    }

    let area = Rect::from_min_max(pos2(inner.left(), top + 2.0 * GAP), pos2(inner.right(), bottom - GAP));
    let count = figure.panels.len().max(1);
    let rows = if count > 3 { 2 } else { 1 };
    let cols = count.div_ceil(rows);
    let gap = 2.0 * style.tick_size;
    let cell_width = (area.width() - gap * (cols as f32 - 1.0)) / cols as f32;
    let cell_height = (area.height() - gap * (rows as f32 - 1.0)) / rows as f32;
    let mut point_index = 0;
    for (i, panel) in figure.panels.iter().enumerate() {
        let (row, col) = (i / cols, i % cols);
        let origin = pos2(
            area.left() + col as f32 * (cell_width + gap),
            area.top() + row as f32 * (cell_height + gap),
        );
        let cell = Rect::from_min_size(origin, vec2(cell_width, cell_height));
        let title = wrapped(&painter, panel.title(), style.label_size, style.text, cell.width());
        let mut plot_top = cell.top() + title.size().y + GAP;
        painter.galley(cell.left_top(), title, style.text);
        // A note under the plot (what the shades mean, samples beyond the axis).
        let mut plot_bottom = cell.bottom();
        if let Some(note) = panel_note(panel) {
            let galley = wrapped(&painter, &note, style.tick_size, style.text, cell.width());
            plot_bottom -= galley.size().y;
            painter.galley(pos2(cell.left(), plot_bottom), galley, style.text);
            plot_bottom -= GAP;
        }
        if plot_bottom - plot_top < 4.0 * style.tick_size {
            // No room for a plot at all: the title says what is missing.
            continue;
        }
        if let Panel::Lines(l) = panel {
            // egui_plot lays out its own axes inside its rect; the top y label is centred on
            // the frame's edge, so half a label of room above it.
            let plot = Rect::from_min_max(
                pos2(cell.left(), plot_top + style.tick_size / 2.0),
                pos2(cell.right(), plot_bottom),
            );
            layout.plots.push(lines_ui(ui, plot, l, style, i));
            continue;
        }
        // Room for the axes drawn around the frame: y labels left, the y name above, x
        // ticks and the x name below.
        let axes_y = panel_y_range(panel);
        if axes_y.is_some() {
            plot_top += style.label_size + GAP;
            plot_bottom -= style.tick_size + style.label_size + 3.0 * GAP;
        }
        let left = match axes_y {
            Some(y) => Axes::y_label_width(&painter, y, plot_bottom - plot_top, style) + 2.0 * GAP,
            None => 0.0,
        };
        let plot =
            Rect::from_min_max(pos2(cell.left() + left, plot_top), pos2(cell.right() - GAP, plot_bottom));
        let plot = square_if(plot, matches!(panel, Panel::Points(_) | Panel::Grid(_) | Panel::Field(_)));
        if plot.height() < 2.0 * style.tick_size || plot.width() < 2.0 * style.tick_size {
            continue;
        }
        layout.plots.push(plot);
        match panel {
            Panel::Lines(_) => unreachable!("drawn above"),
            Panel::Weights(w) => weights_ui(&painter, plot, w, style),
            Panel::Histogram(h) => histogram_ui(&painter, plot, h, style),
            Panel::Grid(g) => grid_ui(&painter, plot, g, style),
            Panel::Field(f) => field_ui(&painter, plot, f, style),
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
    ui.ctx().data_mut(|d| d.insert_temp(layout_id(), layout));
    orbit
}

/// The style's type scaled down so the text around the panels takes at most half of
/// `inner`, and each panel keeps room for its title, axes and a plot.
fn fitted(painter: &egui::Painter, figure: &Figure, style: &PlotStyle, inner: Rect) -> PlotStyle {
    let scaled = |t: f32| {
        let mut s = style.clone();
        for size in [&mut s.title_size, &mut s.caption_size, &mut s.label_size, &mut s.tick_size] {
            *size *= t;
        }
        s
    };
    let chrome = |s: &PlotStyle| {
        let w = inner.width();
        let header = (w - s.header_inset).max(w / 2.0);
        let mut h = wrapped(painter, &figure.title, s.title_size, s.text, header).size().y;
        if !figure.caption.is_empty() {
            h += wrapped(painter, &figure.caption, s.caption_size, s.text, header).size().y + GAP / 2.0;
        }
        h += wrapped(painter, &figure.footer, s.tick_size, s.axis, w).size().y;
        for warning in &figure.warnings {
            h += wrapped(painter, &format!("warning: {warning}"), s.tick_size, s.warning, w).size().y
                + GAP / 2.0;
        }
        let entries = legend_entries(figure, s);
        if !entries.is_empty() {
            h += layout_legend(painter, &entries, s, w).1 + GAP;
        }
        // Each row of panels: the tallest of its panels' title, note and axes around a plot
        // four ticks tall.
        let count = figure.panels.len().max(1);
        let rows = if count > 3 { 2 } else { 1 };
        let cols = count.div_ceil(rows);
        let gap = 2.0 * s.tick_size;
        let cell_width = (w - gap * (cols as f32 - 1.0)) / cols as f32;
        let mut panels = 0.0;
        for row in figure.panels.chunks(cols) {
            panels += row
                .iter()
                .map(|panel| {
                    let title = wrapped(painter, panel.title(), s.label_size, s.text, cell_width).size().y;
                    let note = panel_note(panel).map_or(0.0, |n| {
                        wrapped(painter, &n, s.tick_size, s.text, cell_width).size().y + GAP
                    });
                    let axes = s.label_size + s.tick_size + s.label_size + 4.0 * GAP;
                    title + GAP + note + axes + 4.0 * s.tick_size
                })
                .fold(0.0, f32::max);
        }
        h + 3.0 * GAP + panels + gap * (rows as f32 - 1.0)
    };
    let mut t = 1.0f32;
    for _ in 0..6 {
        let need = chrome(&scaled(t));
        if need <= inner.height() {
            break;
        }
        t *= (inner.height() / need).clamp(0.5, 0.95);
    }
    scaled(t.max(0.3))
}

/// The y range of a panel drawn with [`Axes`], None for panels without axes.
fn panel_y_range(panel: &Panel) -> Option<(f64, f64)> {
    match panel {
        Panel::Histogram(h) => Some((0.0, h.y_max)),
        Panel::Grid(g) => Some(g.y),
        Panel::Weights(w) => Some(w.y),
        Panel::Points(p) if p.view_from_world.is_none() => Some(p.y),
        _ => None,
    }
}

/// What a panel says under its plot.
fn panel_note(panel: &Panel) -> Option<String> {
    match panel {
        Panel::Histogram(h) if h.outside > 0 => Some(format!("{} samples beyond the axis", h.outside)),
        Panel::Weights(w) => Some(weights_note(w)),
        Panel::Field(f) => Some(f.legend.clone()),
        _ => None,
    }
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
    axes.draw(painter, style, &h.x_label, y_label);
}

fn grid_ui(painter: &egui::Painter, rect: Rect, g: &GridPanel, style: &PlotStyle) {
    let axes = Axes { rect, x: g.x, y: g.y };
    let clip = axes.painter(painter);
    let logs: Vec<f64> = g.inverse_pdf.iter().map(|a| a.max(1e-12).ln()).filter(|a| a.is_finite()).collect();
    let (lo, hi) = logs.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(*v), h.max(*v)));
    // The fills tile the grid, so they go without anti-aliased fringes (the lines cover
    // the seams), all in one mesh, each cell a fan from the mean of its outline (a ring
    // sector's inner arc bends into the cell: a fan from a corner would spill over it); the
    // grid's lines follow, each edge stroked once.
    let mut fills = egui::Mesh::default();
    for (cell, area) in g.cells.iter().zip(&g.inverse_pdf) {
        let t = if hi > lo { ((area.max(1e-12).ln() - lo) / (hi - lo)).clamp(0.0, 1.0) } else { 0.5 };
        let fill = lerp_color(Color32::from_rgb(40, 75, 150), Color32::from_rgb(225, 235, 250), t as f32);
        let outline: Vec<Pos2> = cell.iter().map(|[x, y]| axes.to_screen(*x, *y)).collect();
        let centre = outline.iter().fold(Pos2::ZERO, |c, p| c + p.to_vec2() / outline.len() as f32);
        let outline = simplify_outline(&outline);
        let first = fills.vertices.len() as u32;
        fills.colored_vertex(centre, fill);
        for p in &outline {
            fills.colored_vertex(*p, fill);
        }
        let n = outline.len() as u32;
        for k in 0..n {
            fills.add_triangle(first, first + 1 + k, first + 1 + (k + 1) % n);
        }
    }
    clip.add(Shape::mesh(fills));
    for line in &g.lines {
        let line: Vec<Pos2> = line.iter().map(|[x, y]| axes.to_screen(*x, *y)).collect();
        clip.add(Shape::line(line, Stroke::new(1.0, style.axis)));
    }
    axes.draw(painter, style, &g.x_label, &g.y_label);
}

/// Pixels a simplified cell outline may stray from the warped one.
const OUTLINE_TOLERANCE: f32 = 0.2;

/// A cell's outline on screen with the points within [`OUTLINE_TOLERANCE`] of what is kept
/// left out: llvmpipe pays per triangle, and a grid of straight cells drew 32 segments a
/// cell, filled and stroked.
fn simplify_outline(points: &[Pos2]) -> Vec<Pos2> {
    let points: Vec<[f64; 2]> = points.iter().map(|p| [p.x as f64, p.y as f64]).collect();
    super::simplify::simplify_closed(&points, OUTLINE_TOLERANCE as f64)
        .into_iter()
        .map(|[x, y]| Pos2::new(x as f32, y as f32))
        .collect()
}

fn lerp_color(a: Color32, b: Color32, t: f32) -> Color32 {
    let mix = |x: u8, y: u8| (x as f32 + (y as f32 - x as f32) * t).round() as u8;
    Color32::from_rgb(mix(a.r(), b.r()), mix(a.g(), b.g()), mix(a.b(), b.b()))
}

fn points_ui(painter: &egui::Painter, rect: Rect, p: &PointPanel, style: &PlotStyle, slot: Option<usize>) {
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
/// Its legend is the figure's, under the panels. Returns the data area's rect.
fn lines_ui(ui: &mut egui::Ui, rect: Rect, chart: &LineChart, style: &PlotStyle, index: usize) -> Rect {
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
            if decimals > 4 { format!("{v:.decimals$}") } else { super::plot::format_tick(v) }
        } else if (v - v.round()).abs() < 1e-9 {
            format!("1e{}", v.round() as i64)
        } else {
            String::new()
        }
    };
    let mut child = ui.new_child(egui::UiBuilder::new().max_rect(rect));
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
    // Marks far enough apart that egui_plot draws every label at full strength: x labels
    // need 80 points, y labels 30 (and each its own size).
    let x_spacing = (5.0 * style.tick_size).max(84.0);
    let y_spacing = (2.0 * style.tick_size).max(32.0);
    let text_color = style.text;
    let mut markers: Vec<([f64; 2], Color32)> = Vec::new();
    let response = Plot::new(("line-chart", index))
        .x_grid_spacer(move |input| marks(input, log_x, x_spacing))
        .y_grid_spacer(move |input| marks(input, log_y, y_spacing))
        .custom_x_axes(vec![
            egui_plot::AxisHints::new_x().label(chart.x_label.clone()).tick_label_color(text_color),
        ])
        .custom_y_axes(vec![
            egui_plot::AxisHints::new_y().label(chart.y_label.clone()).tick_label_color(text_color),
        ])
        .width(rect.width())
        .height(rect.height())
        .show_background(false)
        .grid_color(style.axis.gamma_multiply(0.35))
        .show_x(style.interactive)
        .show_y(style.interactive)
        .show_crosshair(style.interactive)
        .x_axis_formatter(move |mark, _| tick(mark.value, mark.step_size, log_x))
        .y_axis_formatter(move |mark, _| tick(mark.value, mark.step_size, log_y))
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
                // A densely sampled curve is drawn through the points its line needs, as
                // the figures' own curves are (llvmpipe pays per triangle).
                let dense = points.len() > MARKED_POINTS;
                let line = if dense { super::simplify::simplify_curve(&points) } else { points };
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

/// A coloured series of at most this many points marks each point.
const MARKED_POINTS: usize = 64;

/// Grid marks at least `spacing` points apart (egui_plot fades labels closer than 80
/// points on x and 30 on y), at round values: whole decades on a log axis (log10 values),
/// 1, 2 or 5 times a power of ten on a linear one.
fn marks(input: egui_plot::GridInput, log: bool, spacing: f32) -> Vec<egui_plot::GridMark> {
    let (lo, hi) = input.bounds;
    if !(lo.is_finite() && hi.is_finite() && hi > lo) {
        return Vec::new();
    }
    // base_step_size is the value of egui_plot's 8-point minimum grid spacing.
    let least = (input.base_step_size / 8.0 * spacing as f64).max(f64::MIN_POSITIVE);
    let step = if log {
        least.ceil().max(1.0)
    } else {
        let magnitude = 10f64.powf(least.log10().floor());
        [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * magnitude).find(|s| *s >= least).unwrap_or(10.0 * magnitude)
    };
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| egui_plot::GridMark { value: k as f64 * step, step_size: step }).collect()
}

/// The field's cells as one mesh, dark (0) to light (its largest value) through a
/// sequential palette, the horizon drawn, the sample directions on top.
fn field_ui(painter: &egui::Painter, rect: Rect, f: &FieldPanel, style: &PlotStyle) {
    // A square-root scale, so a dim sky still shows beside a sun 20 times as bright.
    let shade =
        |v: f64| sequential(if f.max > 0.0 { (v / f.max).clamp(0.0, 1.0).sqrt() as f32 } else { 0.0 });
    field_cells(painter, rect, f, shade);
    painter.circle_stroke(rect.center(), rect.width() / 2.0, Stroke::new(1.5, style.axis));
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

/// A dark-to-light sequential palette (dark blue, teal, yellow).
fn sequential(t: f32) -> Color32 {
    let stops = [(20.0, 25.0, 70.0), (30.0, 130.0, 140.0), (250.0, 230.0, 80.0)];
    let (a, b, u) = if t < 0.5 { (stops[0], stops[1], t * 2.0) } else { (stops[1], stops[2], t * 2.0 - 1.0) };
    let mix = |x: f32, y: f32| (x + (y - x) * u) as u8;
    Color32::from_rgb(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Marks coloured from light (small weight 1/p: where p is high) to dark red (large weight).
fn weights_ui(painter: &egui::Painter, rect: Rect, w: &WeightPanel, style: &PlotStyle) {
    let axes = Axes { rect, x: w.x, y: w.y };
    let clip = axes.painter(painter);
    let line: Vec<Pos2> = w.curve.iter().map(|[x, y]| axes.to_screen(*x, *y)).collect();
    clip.add(Shape::line(line, Stroke::new(2.0, style.axis)));
    let finite: Vec<f64> = w.marks.iter().map(|m| m[2]).filter(|v| v.is_finite() && *v > 0.0).collect();
    let (lo, hi) = finite.iter().fold((f64::INFINITY, 0.0f64), |(l, h), v| (l.min(v.ln()), h.max(v.ln())));
    let mut sprites = Sprites::new(painter);
    for m in &w.marks {
        let t = match (m[2].is_finite(), hi > lo) {
            (false, _) => 1.0,
            (true, true) => ((m[2].ln() - lo) / (hi - lo)) as f32,
            (true, false) => 0.5,
        };
        let color = lerp_color(Color32::from_rgb(250, 200, 90), Color32::from_rgb(170, 20, 40), t);
        let base = axes.to_screen(m[0], 0.0);
        let top = axes.to_screen(m[0], m[1]);
        sprites.stem(top, base.y, color.gamma_multiply(0.5));
        sprites.disc(top, 2.5 + 3.0 * t, color);
    }
    sprites.paint(&clip);
    axes.draw(painter, style, "x", "f(x)");
}

/// The range of a weights view's 1/p, for the line under it.
fn weights_note(w: &WeightPanel) -> String {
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A warped cell's outline: four edges of eight segments, corners included once.
    fn outline(edge: impl Fn(usize, f32) -> Pos2) -> Vec<Pos2> {
        (0..4).flat_map(|e| (0..8).map(move |s| (e, s as f32 / 8.0))).map(|(e, t)| edge(e, t)).collect()
    }

    #[test]
    fn straight_cells_keep_their_corners_and_curved_ones_their_curve() {
        let corners = [pos2(10.0, 10.0), pos2(60.0, 12.0), pos2(58.0, 70.0), pos2(8.0, 66.0)];
        let quad = outline(|e, t| corners[e] + (corners[(e + 1) % 4] - corners[e]) * t);
        assert_eq!(simplify_outline(&quad), corners.to_vec());

        // A disk cell's arcs: every point dropped lies within the tolerance of what is kept.
        let arc = |r: f32, a: f32| pos2(200.0 + r * a.cos(), 200.0 + r * a.sin());
        let (r0, r1, a0, a1) = (100.0, 150.0, 0.2, 0.9);
        let cell = outline(|e, t| match e {
            0 => arc(r0 + (r1 - r0) * t, a0),
            1 => arc(r1, a0 + (a1 - a0) * t),
            2 => arc(r1 - (r1 - r0) * t, a1),
            _ => arc(r0, a1 - (a1 - a0) * t),
        });
        let kept = simplify_outline(&cell);
        assert!(kept.len() > 4 && kept.len() < cell.len(), "{} of {} points kept", kept.len(), cell.len());
        for p in &cell {
            let nearest = (0..kept.len())
                .map(|i| {
                    let (a, b) = (kept[i], kept[(i + 1) % kept.len()]);
                    let t = ((*p - a).dot(b - a) / (b - a).length_sq()).clamp(0.0, 1.0);
                    p.distance(a + (b - a) * t)
                })
                .fold(f32::INFINITY, f32::min);
            assert!(nearest <= OUTLINE_TOLERANCE + 1e-4, "{p:?} is {nearest} px from the outline");
        }
    }
}
