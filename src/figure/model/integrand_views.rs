//! Views of an integrand with the samples drawn for it: the weights 1/p on its curve,
//! and a hemisphere integrand's radiance seen from above.

use super::binning::pad;
use super::{FieldPanel, WeightPanel};
use crate::figure::simplify::simplify_curve;
use crate::warp::{Warp, warps};

/// Marks this many samples on the integrand in the weights view.
const WEIGHT_MARKS: usize = 400;

/// Sample directions a field view marks.
const FIELD_MARKS: usize = 600;

/// A hemisphere integrand from above, cells shaded by f, with the scene's samples.
pub(super) fn radiance_view(
    integrand: &crate::integrate::integrands::Integrand,
    warp: &Warp,
    samples: &[[f32; 4]],
) -> FieldPanel {
    let resolution = 96;
    let mut values = Vec::with_capacity(resolution * resolution);
    for j in 0..resolution {
        for i in 0..resolution {
            let x = -1.0 + 2.0 * (i as f64 + 0.5) / resolution as f64;
            let y = -1.0 + 2.0 * (j as f64 + 0.5) / resolution as f64;
            let r2 = x * x + y * y;
            values.push(if r2 < 1.0 { integrand.eval(&[x, y, (1.0 - r2).sqrt()]) } else { f64::NAN });
        }
    }
    let max = values.iter().copied().filter(|v| v.is_finite()).fold(0.0f64, f64::max);
    let marks = if warp.dims() == 3 {
        samples.iter().filter(|s| s[2] >= 0.0).take(FIELD_MARKS).map(|s| [s[0] as f64, s[1] as f64]).collect()
    } else {
        Vec::new()
    };
    FieldPanel {
        title: "what is integrated: L cos(theta) over the hemisphere, from above".into(),
        resolution,
        values,
        max,
        marks,
        legend: format!(
            "shade: L cos(theta), square-root scale, 0 (dark) to {max:.1} (light); x right, y up; dots: {} directions",
            warp.name()
        ),
    }
}

pub(super) fn weight_view(
    integrand: &crate::integrate::integrands::Integrand,
    warp: &Warp,
    table: &[f32],
    samples: &[[f32; 4]],
) -> WeightPanel {
    let (a, b) = match integrand.domain() {
        crate::integrate::integrands::IntegrationDomain::Interval { a, b } => (a, b),
        _ => (0.0, 1.0),
    };
    let curve: Vec<[f64; 2]> =
        (0..=400).map(|i| a + (b - a) * i as f64 / 400.0).map(|x| [x, integrand.eval(&[x])]).collect();
    let marks: Vec<[f64; 3]> = samples
        .iter()
        .take(WEIGHT_MARKS)
        .map(|s| {
            let x = s[0] as f64;
            let p = warps::pdf(warp, table, [x, 0.0, 0.0]);
            [x, integrand.eval(&[x]), if p > 0.0 { 1.0 / p } else { f64::INFINITY }]
        })
        .collect();
    let top = curve.iter().map(|c| c[1]).fold(0.0f64, f64::max).max(1e-9);
    let curve = simplify_curve(&curve);
    WeightPanel {
        title: "f(x) with samples of p, coloured by their weight 1/p".into(),
        x: pad((a, b)),
        y: pad((0.0, top)),
        curve,
        marks,
    }
}
