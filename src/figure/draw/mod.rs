//! Drawing a [`Figure`] into an egui `Ui`: the one drawing path for the window, the PNG
//! figures and the projector.

mod field;
mod grid;
mod histogram;
mod lines;
mod points;
mod weights;

pub use lines::hue_color;

use field::field_ui;
use grid::grid_ui;
use histogram::histogram_ui;
use lines::lines_ui;
use points::points_ui;
use weights::{weights_note, weights_ui};

use super::model::{Figure, Panel, TextPanel};
use super::plot::{Axes, PlotStyle};
use egui::{Color32, FontId, Rect, Shape, Stroke, pos2, vec2};

/// Where the points of the i-th point panel live in the point-cloud resources.
pub type PointSlots = Vec<usize>;

/// Where a figure was drawn: every panel's data area (tests check that no text covers one).
#[derive(Clone, Debug, Default)]
pub struct FigureLayout {
    pub plots: Vec<Rect>,
    /// The plots among them drawn with numbered axes (not a sphere's or a field's view).
    pub with_axes: Vec<Rect>,
    /// The plots among those whose y axis names its marks (a block of rows a method), and
    /// how many it names.
    pub named_y: Vec<(Rect, usize)>,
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
    // Every text a figure draws is in the lecture's notation (ξ, λ, P⁻¹), whatever the
    // file typed.
    painter.layout(super::notation::notation(text), FontId::proportional(size), color, width.max(10.0))
}

/// One entry of a figure's legend: a series' name and how it is drawn.
struct LegendEntry {
    name: String,
    color: Color32,
    dashed: bool,
    dotted: bool,
    /// Whether its points are marked (measurements), drawn as a disc on the swatch.
    marked: bool,
    /// Marks alone: the swatch is the disc without a line.
    points_only: bool,
}

/// The legend of every line chart of a figure, each name once, in order.
fn legend_entries(figure: &Figure, style: &PlotStyle) -> Vec<LegendEntry> {
    let mut out: Vec<LegendEntry> = Vec::new();
    for panel in &figure.panels {
        if let Panel::Lines(chart) = panel {
            for s in &chart.series {
                let name = super::notation::legend(&s.name);
                if !out.iter().any(|e| e.name == name) {
                    let color = s.color.map_or(style.axis, |h| hue_color(h, style));
                    out.push(LegendEntry {
                        name,
                        color,
                        dashed: s.color.is_none(),
                        dotted: s.dotted,
                        marked: s.markers,
                        points_only: s.points_only,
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
                if !e.points_only {
                    painter.line_segment([pos2(at.x, y), pos2(at.x + swatch, y)], stroke);
                }
                if e.marked {
                    painter.circle_filled(pos2(at.x + swatch / 2.0, y), 4.0, e.color);
                }
            }
            painter.galley(pos2(at.x + swatch + GAP, at.y), galley, style.text);
        }
    }

    let area = Rect::from_min_max(pos2(inner.left(), top + 2.0 * GAP), pos2(inner.right(), bottom - GAP));
    let count = figure.panels.len().max(1);
    let rows = rows_for(&figure.panels, area.width(), style, &|t| text_width(&painter, t, style.label_size));
    let cols = count.div_ceil(rows);
    let gap = 2.0 * style.tick_size;
    let cell_height = (area.height() - gap * (rows as f32 - 1.0)) / rows as f32;
    let cells: Vec<(f32, f32)> = figure
        .panels
        .chunks(cols)
        .flat_map(|row| {
            row_cells(row, cols, area.width(), gap, rows == 1, &|t| text_width(&painter, t, style.label_size))
        })
        .collect();
    let mut point_index = 0;
    for (i, panel) in figure.panels.iter().enumerate() {
        let row = i / cols;
        let (x, cell_width) = cells[i];
        let origin = pos2(area.left() + x, area.top() + row as f32 * (cell_height + gap));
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
        if let Panel::Text(t) = panel {
            text_ui(
                &painter,
                Rect::from_min_max(pos2(cell.left(), plot_top), pos2(cell.right(), plot_bottom)),
                t,
                style,
            );
            continue;
        }
        if let Panel::Lines(l) = panel {
            // egui_plot lays out its own axes inside its rect; the top y label is centred on
            // the frame's edge, so half a label of room above it.
            let plot = Rect::from_min_max(
                pos2(cell.left(), plot_top + style.tick_size / 2.0),
                pos2(cell.right(), plot_bottom),
            );
            let drawn = lines_ui(ui, plot, l, style, i);
            layout.plots.push(drawn);
            layout.with_axes.push(drawn);
            if !l.y_marks.is_empty() {
                layout.named_y.push((drawn, l.y_marks.len()));
            }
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
        let plot = match panel {
            Panel::Field(f) => field::cells_rect(&painter, plot, f, style),
            _ => plot,
        };
        if plot.height() < 2.0 * style.tick_size || plot.width() < 2.0 * style.tick_size {
            continue;
        }
        layout.plots.push(plot);
        if axes_y.is_some() {
            layout.with_axes.push(plot);
        }
        match panel {
            Panel::Lines(_) | Panel::Text(_) => unreachable!("drawn above"),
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

/// A text panel's lines in type of one width, at the label size or smaller so that the
/// longest line and all the lines fit `rect` (at most halved; beyond that a line wraps).
fn text_ui(painter: &egui::Painter, rect: Rect, t: &TextPanel, style: &PlotStyle) {
    let layout = |size: f32, wrap: f32| {
        let mut job = egui::text::LayoutJob::simple(
            super::notation::notation(&t.text),
            FontId::monospace(size),
            style.text,
            wrap,
        );
        job.wrap.break_anywhere = false;
        painter.layout_job(job)
    };
    let mut size = style.label_size;
    let mut galley = layout(size, f32::INFINITY);
    // A slide's type is kept: its lines wrap instead.
    let least = if style.fixed_type { style.label_size } else { style.label_size / 2.0 };
    while size > least && (galley.size().x > rect.width() || galley.size().y > rect.height()) {
        let fit = (rect.width() / galley.size().x).min(rect.height() / galley.size().y);
        size = (size * fit.clamp(0.5, 0.97)).max(least);
        galley = layout(size, f32::INFINITY);
    }
    if galley.size().x > rect.width() {
        galley = layout(size, rect.width());
    }
    let shade = if style.is_light() { Color32::from_gray(240) } else { Color32::from_gray(36) };
    let behind = Rect::from_min_size(rect.left_top(), galley.size().min(rect.size()) + vec2(0.0, 0.0));
    painter.rect_filled(
        Rect::from_min_max(behind.min, pos2(rect.right(), behind.bottom())).expand(GAP / 2.0),
        4.0,
        shade,
    );
    painter.galley(rect.left_top(), galley, style.text);
}

/// The style's type scaled down so the text around the panels takes at most half of
/// `inner`, and each panel keeps room for its title, axes and a plot.
fn fitted(painter: &egui::Painter, figure: &Figure, style: &PlotStyle, inner: Rect) -> PlotStyle {
    if style.fixed_type {
        return style.clone();
    }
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
        let rows = rows_for(&figure.panels, w, s, &|t| text_width(painter, t, s.label_size));
        let cols = count.div_ceil(rows);
        let gap = 2.0 * s.tick_size;
        let mut panels = 0.0;
        for row in figure.panels.chunks(cols) {
            panels += row
                .iter()
                .zip(row_cells(row, cols, w, gap, rows == 1, &|t| text_width(painter, t, s.label_size)))
                .map(|(panel, (_, cell_width))| {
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
        Panel::Field(f) if f.axes.is_some() => Some((0.0, 1.0)),
        _ => None,
    }
}

/// What a panel says under its plot.
fn panel_note(panel: &Panel) -> Option<String> {
    match panel {
        Panel::Histogram(h) if h.outside > 0 => Some(format!("{} samples beyond the axis", h.outside)),
        Panel::Weights(w) => Some(weights_note(w)),
        Panel::Field(f) if !f.legend.is_empty() => Some(f.legend.clone()),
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

/// Each panel of a row's left edge and width across `width`: equal shares, or with `weighted`
/// a text panel's wide enough for its longest line at the label size (`text_width`), from
/// one share up to two and a half (a row of plots keeps equal cells but for a chart with
/// named y marks, which takes 1.4 shares). A short last row
/// keeps the full rows' cells.
fn row_cells(
    row: &[Panel],
    cols: usize,
    width: f32,
    gap: f32,
    weighted: bool,
    text_width: &dyn Fn(&TextPanel) -> f32,
) -> Vec<(f32, f32)> {
    let room = (width - gap * (cols as f32 - 1.0)).max(0.0);
    let others = cols as f32 - 1.0;
    // Text of width w in a cell of k shares, the others one each: k room / (others + k) = w.
    let weight = |p: &Panel| match p {
        Panel::Text(t) if weighted => {
            let w = text_width(t);
            if w >= room { 2.5 } else { (w * others / (room - w)).clamp(1.0, 2.5) }
        }
        // A chart whose y axis names its marks: room for the names beside its plot.
        Panel::Lines(l) if !l.y_marks.is_empty() => 1.4,
        _ => 1.0,
    };
    let empty = cols.saturating_sub(row.len()) as f32;
    let total: f32 = row.iter().map(weight).sum::<f32>() + empty;
    let unit = room / total.max(1.0);
    let mut x = 0.0;
    row.iter()
        .map(|p| {
            let cell = (x, unit * weight(p));
            x += cell.1 + gap;
            cell
        })
        .collect()
}

/// The width of a text panel's longest line at `size`, in type of one width.
fn text_width(painter: &egui::Painter, t: &TextPanel, size: f32) -> f32 {
    painter
        .layout_no_wrap(super::notation::notation(&t.text), FontId::monospace(size), Color32::WHITE)
        .size()
        .x
}

/// Rows of panels: one for up to four, side by side (each keeps the height a hall reads
/// from the back), two beyond, or where a text panel beside two or three others would
/// leave a chart over N too narrow for its decades' labels (about fourteen ticks).
fn rows_for(
    panels: &[Panel],
    width: f32,
    style: &PlotStyle,
    text_width: &dyn Fn(&TextPanel) -> f32,
) -> usize {
    let count = panels.len().max(1);
    if count > 4 {
        return 2;
    }
    let gap = 2.0 * style.tick_size;
    let narrow = row_cells(panels, count, width, gap, true, text_width)
        .iter()
        .zip(panels)
        .any(|((_, w), p)| matches!(p, Panel::Lines(l) if l.log_x) && *w < 14.0 * style.tick_size);
    let has_text = panels.iter().any(|p| matches!(p, Panel::Text(_)));
    if count >= 3 && has_text && narrow { 2 } else { 1 }
}
