//! A warped grid panel: cells shaded by their area change, the grid's lines.

use crate::figure::model::GridPanel;
use crate::figure::plot::{Axes, PlotStyle};
use egui::{Color32, Pos2, Rect, Shape, Stroke};

pub(super) fn grid_ui(painter: &egui::Painter, rect: Rect, g: &GridPanel, style: &PlotStyle) {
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
        // Unchanged area (the regular grid's cells) is the middle shade on every panel:
        // larger cells lighter, smaller darker, on a scale symmetric in log(area).
        let reach = lo.abs().max(hi.abs()).max(std::f64::consts::LN_2);
        let t = (0.5 + 0.5 * area.max(1e-12).ln() / reach).clamp(0.0, 1.0);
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
pub(super) const OUTLINE_TOLERANCE: f32 = 0.2;

/// A cell's outline on screen with the points within [`OUTLINE_TOLERANCE`] of what is kept
/// left out: llvmpipe pays per triangle, and a grid of straight cells drew 32 segments a
/// cell, filled and stroked.
pub(super) fn simplify_outline(points: &[Pos2]) -> Vec<Pos2> {
    let points: Vec<[f64; 2]> = points.iter().map(|p| [p.x as f64, p.y as f64]).collect();
    crate::figure::simplify::simplify_closed(&points, OUTLINE_TOLERANCE as f64)
        .into_iter()
        .map(|[x, y]| Pos2::new(x as f32, y as f32))
        .collect()
}

pub(super) fn lerp_color(a: Color32, b: Color32, t: f32) -> Color32 {
    let mix = |x: u8, y: u8| (x as f32 + (y as f32 - x as f32) * t).round() as u8;
    Color32::from_rgb(mix(a.r(), b.r()), mix(a.g(), b.g()), mix(a.b(), b.b()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use egui::pos2;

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
