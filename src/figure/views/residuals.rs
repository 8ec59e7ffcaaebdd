//! The residual map: each chi-square cell's (O - E) / sqrt(E), observed samples against the
//! count the warp's claimed pdf expects, on a diverging scale over the chart the test bins
//! in, so that a wrong warp shows where it is wrong (the disk with its Jacobian forgotten
//! crowds the centre).

use super::{Drawn, FigureView, Prepared, Samples};
use crate::figure::model::{FieldPanel, Hue, MethodKind, Panel};
use crate::sampling::Sampler;
use crate::stats::suite::Report;
use crate::warp::Domain;

/// |residual| drawn in full colour: beyond it a cell is as dark as it gets.
pub const RESIDUAL_SCALE: f64 = 4.0;

pub(super) struct Residuals;

impl FigureView for Residuals {
    fn draw(&self, cpu: &Samples<'_>, _: &Prepared, out: &mut Drawn) {
        match residual_panel(cpu.report, &cpu.scene.warp.domain(), cpu.scene.sampler) {
            Some(panel) => out.panels.push(panel),
            None => {
                out.warnings.push("the residuals view: the chi-square cells are not a square grid".into())
            }
        }
    }
}

/// The names of the chart's axes, each on [0, 1].
fn axis_names(domain: &Domain) -> (String, String) {
    let (x, y) = match domain {
        Domain::Disk => ("r^2", "phi / 2 pi"),
        Domain::Sphere => ("(1 - z) / 2", "phi / 2 pi"),
        Domain::Hemisphere => ("1 - z", "phi / 2 pi"),
        _ => ("x, scaled to [0, 1]", "y, scaled to [0, 1]"),
    };
    (x.into(), y.into())
}

/// The residual of every cell: (O - E) / sqrt(E); 0 where nothing is expected nor seen, 1e9
/// where samples land that the pdf gives no chance.
pub fn residuals(report: &Report) -> Vec<f64> {
    report
        .cells
        .iter()
        .map(|&(o, e)| {
            if e > 0.0 {
                (o - e) / e.sqrt()
            } else if o > 0.0 {
                1e9
            } else {
                0.0
            }
        })
        .collect()
}

/// The map of `report`'s cells (row by row from the chart's v = 0 up), None where they are
/// not a square grid.
pub fn residual_panel(report: &Report, domain: &Domain, sampler: Sampler) -> Option<Panel> {
    let values = residuals(report);
    let side = (values.len() as f64).sqrt().round() as usize;
    if side < 2 || side * side != values.len() {
        return None;
    }
    let (at, largest) = values
        .iter()
        .enumerate()
        .fold((0, 0.0f64), |(k, m), (i, r)| if r.abs() > m { (i, r.abs()) } else { (k, m) });
    let cell = |k: usize| ((k % side) as f64 + 0.5) / side as f64;
    let (x, y) = axis_names(domain);
    let where_ = format!("{x} = {:.2}, {y} = {:.2}", cell(at), ((at / side) as f64 + 0.5) / side as f64);
    let dependent = if sampler == Sampler::Independent {
        String::new()
    } else {
        format!("; {} points are not independent, so residuals are not N(0, 1) noise", sampler.name())
    };
    Some(Panel::Field(FieldPanel {
        title: format!(
            "z = (O - E) / sqrt(E) in each of {side} x {side} cells: largest |z| = {largest:.1} at {where_}; noise alone \
             seldom passes 4"
        ),
        resolution: side,
        values,
        max: RESIDUAL_SCALE,
        marks: Vec::new(),
        marks_hue: Hue::Method(MethodKind::Uniform, 0),
        legend: format!(
            "teal: more samples than the pdf claims, brown: fewer, white: as claimed (full colour at |z| >= 4){dependent}"
        ),
        horizon: false,
        diverging: true,
        axes: Some((x, y)),
    }))
}
