//! A hemisphere integrand seen from above: each direction (x, y, z >= 0) drawn at (x, y),
//! shaded by f there (radiance times cos theta), with sample directions marked.

use super::{Drawn, FigureView, Prepared, Samples};
use crate::figure::model::{FieldPanel, Hue, MethodKind, Panel};
use crate::integrate::integrands::Integrand;
use crate::warp::Warp;

/// Sample directions a field view marks.
const FIELD_MARKS: usize = 600;

pub(super) struct Radiance;

impl FigureView for Radiance {
    fn draw(&self, s: &Samples<'_>, _: &Prepared, out: &mut Drawn) {
        match &s.scene.integration {
            Some(spec) => {
                out.panels.push(Panel::Field(radiance_panel(&spec.integrand, &s.scene.warp, s.samples)))
            }
            None => out.warnings.push("the radiance view needs an [integrate] section".into()),
        }
    }
}

/// A hemisphere integrand from above, cells shaded by f, with the scene's samples.
fn radiance_panel(integrand: &Integrand, warp: &Warp, samples: &[[f32; 4]]) -> FieldPanel {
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
        // Directions from a uniform density are uniform sampling's; any other is importance
        // sampling's (what the integration beside it calls the same warp).
        marks_hue: match warp.name() {
            "hemisphere" | "sphere" => Hue::Method(MethodKind::Uniform, 0),
            _ => Hue::Method(MethodKind::Importance, 0),
        },
        legend: format!(
            "shade: L cos(theta), square-root scale, 0 (dark) to {max:.1} (light); x right, y up; dots: {} directions",
            warp.name()
        ),
        horizon: true,
        diverging: false,
        axes: None,
    }
}
