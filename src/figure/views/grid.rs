//! The warped grid: a regular grid of the unit square in (xi1, xi2) beside its image
//! through the warp, cell by cell, each cell shaded by its area change 1/p.

use super::{Drawn, FigureView, Prepared, Samples};
use crate::figure::model::binning::{pad, union};
use crate::figure::model::{GridPanel, Panel};
use crate::figure::simplify::simplify_curve;
use crate::warp::{Domain, warps};

pub(super) struct Grid;

impl FigureView for Grid {
    fn draws_samples(&self) -> bool {
        false
    }

    fn draw(&self, s: &Samples<'_>, _: &Prepared, out: &mut Drawn) {
        let warp = &s.scene.warp;
        let map = |u: [f32; 2]| -> [f32; 4] {
            if warp.is_1d() {
                let p = warps::sample(warp, s.table, [u[0], 0.0, 0.0]);
                [p[0], u[1], 0.0, p[3]]
            } else {
                warps::sample(warp, s.table, [u[0], u[1], 0.0])
            }
        };
        let plain = grid_cells(&|u| [u[0], u[1], 0.0, 1.0]);
        out.panels.push(Panel::Grid(GridPanel {
            title: "regular grid in (xi1, xi2)".into(),
            x_label: "xi1".into(),
            y_label: "xi2".into(),
            x: pad((0.0, 1.0)),
            y: pad((0.0, 1.0)),
            inverse_pdf: vec![1.0; plain.cells.len()],
            cells: plain.cells,
            lines: plain.lines,
        }));
        let MappedGrid { cells, inverse_pdf, lines } = grid_cells(&map);
        let all = || cells.iter().flatten();
        let (x, y) = match &warp.domain() {
            Domain::Rect(dx, dy) => (
                union(dx.display_range(), all().map(|p| p[0])),
                union(dy.display_range(), all().map(|p| p[1])),
            ),
            Domain::Disk => ((-1.0, 1.0), (-1.0, 1.0)),
            d => (union(d.display_range(), all().map(|p| p[0])), (0.0, 1.0)),
        };
        out.panels.push(Panel::Grid(GridPanel {
            title: "warped: areas scaled by 1/p, lighter is larger".into(),
            x_label: "x".into(),
            y_label: if warp.is_1d() { "xi2".into() } else { "y".into() },
            x: pad(x),
            y: pad(y),
            cells,
            inverse_pdf,
            lines,
        }));
    }
}

const GRID_CELLS: usize = 12;
const GRID_EDGE_STEPS: usize = 8;

/// A regular grid in xi mapped through `map` (x, y, z, pdf).
struct MappedGrid {
    cells: Vec<Vec<[f64; 2]>>,
    /// 1/p at each cell's centre.
    inverse_pdf: Vec<f64>,
    lines: Vec<Vec<[f64; 2]>>,
}

fn grid_cells(map: &dyn Fn([f32; 2]) -> [f32; 4]) -> MappedGrid {
    let mut cells = Vec::new();
    let mut inverse_pdf = Vec::new();
    let h = 1.0 / GRID_CELLS as f32;
    // Keep the last edge just inside [0, 1), where every warp is defined.
    let at = |t: f32| t.min(crate::sampling::rng::ONE_MINUS_EPSILON);
    let point = |u: f32, v: f32| {
        let p = map([at(u), at(v)]);
        [p[0] as f64, p[1] as f64]
    };
    let steps = GRID_CELLS * GRID_EDGE_STEPS;
    let along = |k: usize| k as f32 / steps as f32;
    let line =
        |p: &dyn Fn(f32) -> [f64; 2]| simplify_curve(&(0..=steps).map(|k| p(along(k))).collect::<Vec<_>>());
    let lines = (0..=GRID_CELLS)
        .map(|i| line(&|t| point(i as f32 * h, t)))
        .chain((0..=GRID_CELLS).map(|j| line(&|t| point(t, j as f32 * h))))
        .collect();
    for j in 0..GRID_CELLS {
        for i in 0..GRID_CELLS {
            let (u0, v0) = (i as f32 * h, j as f32 * h);
            let mut outline = Vec::with_capacity(4 * GRID_EDGE_STEPS);
            let corners = [(u0, v0), (u0 + h, v0), (u0 + h, v0 + h), (u0, v0 + h)];
            for e in 0..4 {
                let (a, b) = (corners[e], corners[(e + 1) % 4]);
                for s in 0..GRID_EDGE_STEPS {
                    let t = s as f32 / GRID_EDGE_STEPS as f32;
                    outline.push(point(a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t));
                }
            }
            let centre = map([u0 + 0.5 * h, v0 + 0.5 * h]);
            cells.push(outline);
            inverse_pdf.push(1.0 / centre[3] as f64);
        }
    }
    MappedGrid { cells, inverse_pdf, lines }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_lines_pass_through_every_cell_edge() {
        // A curved map: polar, as the disk warps bend the grid.
        let polar = |u: [f32; 2]| {
            let (r, phi) = (u[0].sqrt(), std::f32::consts::TAU * u[1]);
            [r * phi.cos(), r * phi.sin(), 0.0, 1.0]
        };
        for map in [&polar as &dyn Fn([f32; 2]) -> [f32; 4], &|u| [u[0], u[1], 0.0, 1.0]] {
            let grid = grid_cells(map);
            assert_eq!(grid.lines.len(), 2 * (GRID_CELLS + 1));
            let drawn: usize = grid.lines.iter().map(Vec::len).sum();
            let outlines: usize = grid.cells.iter().map(Vec::len).sum();
            assert!(drawn < outlines / 2, "{drawn} line points for {outlines} outline points");
            for p in grid.cells.iter().flatten() {
                let near = grid
                    .lines
                    .iter()
                    .flat_map(|l| l.windows(2))
                    .map(|w| crate::figure::simplify::tests::to_segment(*p, w[0], w[1], [1.0, 1.0]));
                let d = near.fold(f64::INFINITY, f64::min);
                assert!(d < 1e-4, "cell edge point {p:?} is {d} from every grid line");
            }
        }
    }
}
