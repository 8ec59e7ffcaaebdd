//! A point panel: the GPU's splatted cloud in its axes, a 1D warp's CDF under it.

use crate::figure::model::PointPanel;
use crate::figure::plot::{Axes, PlotStyle};
use crate::figure::points::{PointCloudCallback, PointStyle};
use egui::{Pos2, Rect, Shape, Stroke, pos2};

pub(super) fn points_ui(
    painter: &egui::Painter,
    rect: Rect,
    p: &PointPanel,
    style: &PlotStyle,
    slot: Option<usize>,
) {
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
        let outcomes = crate::figure::plot::outcome_ticks(&p.outcomes, rect.width(), style);
        axes.draw_with_x_ticks(painter, style, &p.x_label, &p.y_label, outcomes);
    }
    // The method, sample by sample: xi on the vertical axis, across to the CDF, down to X.
    let clipped = axes.painter(painter);
    let faint = style.text.gamma_multiply(0.45);
    for &[x, xi] in &p.mappings {
        let (left, bottom) = (axes.to_screen(p.x.0, xi), axes.to_screen(x, p.y.0));
        let at = axes.to_screen(x, xi);
        clipped.line_segment([left, at], Stroke::new(1.0, faint));
        clipped.line_segment([at, bottom], Stroke::new(1.0, faint));
        clipped.circle_filled(left, 3.5, style.text);
        // An arrowhead on the x axis: where X lands.
        let head = 6.0;
        clipped.add(Shape::convex_polygon(
            vec![bottom, bottom + egui::vec2(-head / 2.0, -head), bottom + egui::vec2(head / 2.0, -head)],
            style.text,
            Stroke::NONE,
        ));
    }
    if p.cdf.len() > 1 {
        let line: Vec<Pos2> = p.cdf.iter().map(|[x, y]| axes.to_screen(*x, *y)).collect();
        // The CDF in its colour on every slide (the probability chart's too).
        let cdf = crate::figure::draw::hue_color(crate::figure::model::Hue::Cdf, style);
        clipped.add(Shape::line(line, Stroke::new(2.0, cdf)));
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
