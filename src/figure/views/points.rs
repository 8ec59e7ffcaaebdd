//! The samples as points: (X, xi) on the CDF for a 1D warp (the inversion diagram),
//! (X, Y) for 2D, directions projected for 3D. Drawn from the GPU's buffer.

use super::{Drawn, FigureView, Prepared, Samples};
use crate::figure::model::binning::{axis_name, pad, union};
use crate::figure::model::{Panel, PointPanel, sphere_view};
use crate::warp::Discrete;
use crate::warp::{Domain, Warp, warps};

pub(super) struct Points;

impl FigureView for Points {
    fn draw(&self, s: &Samples<'_>, _: &Prepared, out: &mut Drawn) {
        out.panels.push(Panel::Points(point_panel(&s.scene.warp, s.samples)));
    }
}

/// Samples the inversion diagram follows from xi to X: few enough to tell apart.
pub const MAPPED_SAMPLES: usize = 24;

/// The CDF of a 1D warp across the panel's x range `(lo, hi)` (a staircase for discrete
/// warps), so that it reaches every sample drawn.
fn cdf_curve(warp: &Warp, (lo, hi): (f64, f64)) -> Vec<[f64; 2]> {
    let table = warp.table().unwrap_or_default();
    if let Warp::Discrete(Discrete { first, .. }) = warp {
        let mut curve = vec![[lo, 0.0]];
        for (k, c) in table.iter().enumerate() {
            let x = first + k as f64;
            let before = curve.last().map_or(0.0, |p| p[1]);
            curve.push([x, before]);
            curve.push([x, *c as f64]);
        }
        curve.push([hi, 1.0]);
        return curve;
    }
    (0..=400)
        .filter_map(|i| {
            let x = lo + (hi - lo) * i as f64 / 400.0;
            warps::cdf(warp, &table, x).map(|c| [x, c])
        })
        .collect()
}

/// The point panel of `samples`; it draws as many as the session has drawn.
fn point_panel(warp: &Warp, samples: &[[f32; 4]]) -> PointPanel {
    let domain = warp.domain();
    let count = samples.len() as u32;
    match warp.dims() {
        1 => {
            let x = pad(union(domain.display_range(), samples.iter().map(|s| s[0] as f64)));
            PointPanel {
                title: format!(
                    "(X, xi) on the CDF: xi across to the CDF and down to X = P^-1(xi), the first {}",
                    samples.len().min(MAPPED_SAMPLES)
                ),
                x_label: axis_name(warp),
                y_label: "xi".into(),
                x,
                y: pad((0.0, 1.0)),
                count,
                dims: 2,
                view_from_world: None,
                cdf: cdf_curve(warp, x),
                mappings: samples
                    .iter()
                    .take(MAPPED_SAMPLES)
                    .map(|s| [s[0] as f64, s[1] as f64])
                    .filter(|p| p[0].is_finite() && p[1].is_finite())
                    .collect(),
                outcomes: match domain {
                    Domain::Discrete { first, count } => (0..count).map(|k| first + k as f64).collect(),
                    _ => Vec::new(),
                },
            }
        }
        2 => {
            let (x, y) = match &domain {
                Domain::Rect(dx, dy) => (dx.display_range(), dy.display_range()),
                _ => ((-1.0, 1.0), (-1.0, 1.0)),
            };
            // Include where the samples really went: the unnormalised range lands outside.
            let (x0, x1) = union(x, samples.iter().map(|s| s[0] as f64));
            let (y0, y1) = union(y, samples.iter().map(|s| s[1] as f64));
            let (x, y) = if matches!(domain, Domain::Rect(..)) && (x0 < x.0 || y0 < y.0) {
                ((x0.min(0.0), x1), (y0.min(0.0), y1))
            } else {
                ((x0, x1), (y0, y1))
            };
            PointPanel {
                title: "samples (X, Y)".into(),
                x_label: "x".into(),
                y_label: "y".into(),
                x: pad(x),
                y: pad(y),
                count,
                dims: 2,
                view_from_world: None,
                cdf: Vec::new(),
                mappings: Vec::new(),
                outcomes: Vec::new(),
            }
        }
        _ => PointPanel {
            title: "directions on the unit sphere (orthographic view)".into(),
            x_label: String::new(),
            y_label: String::new(),
            x: (-1.0, 1.0),
            y: (-1.0, 1.0),
            count,
            dims: 3,
            view_from_world: Some(sphere_view()),
            cdf: Vec::new(),
            mappings: Vec::new(),
            outcomes: Vec::new(),
        },
    }
}
