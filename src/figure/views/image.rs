//! The lecture's motivation, a noisy image: a ground plane under a sky of radiance 1 with
//! a ball above it, each pixel the hemisphere estimator of the irradiance
//! E = integral of L V cos(theta) dw at its ground point (V = 0 where the ball blocks the
//! direction), from the same xi warped two ways: uniformly over the hemisphere, and by the
//! scene's warp (cosine-weighted). The directions are the GPU's warps; the ball and the
//! sums are the CPU's. E has a closed form, so each image sits beside the exact one and a
//! chart of the pixels' RMS error against directions a pixel: measured against the exact
//! image, and predicted as sqrt(Var[f/p] / N) from the pixels' own variance, so that the
//! noise on screen is the variance on the chart.

use super::{Drawn, FigureView, Preparation, Prepared, Preparing, Samples};
use crate::figure::FigureError;
use crate::figure::model::{FieldPanel, Hue, LineChart, MethodKind, Panel, Series};
use crate::gpu::sampling::{Batch, SampleKernel, SamplePipeline};
use crate::integrate::integrands::{Integrand, SKY_RADIANCE, cap_projected_solid_angle};
use crate::sampling::Sampler;
use crate::scene::Scene;
use crate::warp::{Hemisphere, Warp};
use std::f64::consts::PI;
use std::sync::Arc;

/// Pixels a side, over the ground's [-1, 1]^2.
pub const SIDE: usize = 64;
/// Directions each pixel draws with each warp, in two independent images of this many.
pub const HALF: usize = 128;
/// The ball above the ground.
const BALL_CENTRE: [f64; 3] = [0.0, 0.0, 0.5];
const BALL_RADIUS: f64 = 0.45;

pub(super) struct Image;

/// The images and the chart, made as the session starts.
#[derive(Clone, Debug)]
pub struct NoisyImage {
    pub panels: Vec<Panel>,
    /// Each warp's pixel RMS error at the scene's directions a pixel, measured.
    pub rmse: [f64; 2],
    /// Each warp's pixel RMS error there, predicted from the pixels' variance.
    pub predicted: [f64; 2],
    /// Each warp's chart: N (1, 2, 4, .. HALF directions a pixel), measured, predicted.
    pub errors: [Vec<[f64; 3]>; 2],
    /// Per warp, per pixel (row by row from y = -1 up): the mean of f/p over all 2 HALF
    /// directions, and their sample variance.
    pub means: [Vec<f64>; 2],
    pub variances: [Vec<f64>; 2],
}

impl FigureView for Image {
    fn draws_samples(&self) -> bool {
        false
    }

    fn preparing(&self) -> Option<&'static str> {
        Some("rendering the noisy images")
    }

    fn prepare<'a>(&'a self, scene: &'a Scene, p: &'a Preparation<'a>) -> Preparing<'a> {
        Box::pin(async move { Ok(Prepared::Image(Arc::new(noisy_image(p, scene).await?))) })
    }

    fn draw(&self, _: &Samples<'_>, prepared: &Prepared, out: &mut Drawn) {
        match prepared {
            Prepared::Image(image) => {
                out.panels.extend(image.panels.iter().cloned());
            }
            Prepared::Pending => {}
            _ => out.warnings.push("the image view: the images have not been rendered".into()),
        }
    }
}

/// The ground point at the centre of pixel (i, j), row j counted from y = -1 up.
pub fn ground_point(i: usize, j: usize) -> [f64; 3] {
    let at = |k: usize| -1.0 + 2.0 * (k as f64 + 0.5) / SIDE as f64;
    [at(i), at(j), 0.0]
}

/// Whether the ball blocks direction w from ground point p (which lies outside it): the
/// ray p + t w meets the sphere at some t > 0.
pub fn blocked(p: [f64; 3], w: [f64; 3]) -> bool {
    let oc = [p[0] - BALL_CENTRE[0], p[1] - BALL_CENTRE[1], p[2] - BALL_CENTRE[2]];
    let b = oc[0] * w[0] + oc[1] * w[1] + oc[2] * w[2];
    let c = oc[0] * oc[0] + oc[1] * oc[1] + oc[2] * oc[2] - BALL_RADIUS * BALL_RADIUS;
    // Both roots share the sign of -b when c > 0.
    b < 0.0 && b * b - c >= 0.0
}

/// The irradiance at ground point p: the sky's pi, less what the ball hides, a cap of
/// half-angle asin(r / d) around the direction to its centre, wholly above the horizon (the
/// centre is higher than the radius), whose projected solid angle is pi sin^2(alpha) cos(beta).
pub fn exact_irradiance(p: [f64; 3]) -> f64 {
    let to = [BALL_CENTRE[0] - p[0], BALL_CENTRE[1] - p[1], BALL_CENTRE[2] - p[2]];
    let d = (to[0] * to[0] + to[1] * to[1] + to[2] * to[2]).sqrt();
    let (sin_alpha, cos_beta) = (BALL_RADIUS / d, to[2] / d);
    let hidden = cap_projected_solid_angle((1.0 - sin_alpha * sin_alpha).sqrt(), cos_beta.acos());
    SKY_RADIANCE * (PI - hidden)
}

/// f/p of one direction at ground point p: L V cos(theta) over the density it was drawn with.
fn weight(p: [f64; 3], s: [f32; 4]) -> f64 {
    let w = [s[0] as f64, s[1] as f64, s[2] as f64];
    let f = Integrand::ConstantSky.eval(&w);
    if f == 0.0 || s[3] <= 0.0 || blocked(p, w) { 0.0 } else { f / s[3] as f64 }
}

/// One warp's images: per pixel, the 2 x HALF weights f/p of its directions.
struct Weights {
    label: String,
    hue: Hue,
    per_pixel: Vec<[f64; 2 * HALF]>,
}

impl Weights {
    /// Image `h` (0 or 1) of n directions a pixel: the mean of its first n weights.
    fn image(&self, h: usize, n: usize) -> Vec<f64> {
        self.per_pixel.iter().map(|w| w[h * HALF..h * HALF + n].iter().sum::<f64>() / n as f64).collect()
    }

    /// RMS over the pixels of both n-direction images' error against the exact image.
    fn rmse(&self, n: usize, exact: &[f64]) -> f64 {
        let squares: f64 = (0..2)
            .flat_map(|h| self.image(h, n).into_iter().zip(exact).map(|(v, e)| (v - e) * (v - e)))
            .sum();
        (squares / (2 * exact.len()) as f64).sqrt()
    }

    /// Each pixel's mean and sample variance of f/p over all its directions.
    fn moments(&self) -> (Vec<f64>, Vec<f64>) {
        let m = (2 * HALF) as f64;
        self.per_pixel
            .iter()
            .map(|w| {
                let mean = w.iter().sum::<f64>() / m;
                (mean, w.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (m - 1.0))
            })
            .unzip()
    }

    /// sqrt(mean over the pixels of Var[f/p] / n): the RMS error independent directions give.
    fn predicted_rmse(&self, n: usize) -> f64 {
        let (_, v) = self.moments();
        (v.iter().sum::<f64>() / v.len() as f64 / n as f64).sqrt()
    }
}

/// The image view's images and chart for `scene` (a hemisphere warp, n directions a pixel).
pub async fn noisy_image(p: &Preparation<'_>, scene: &Scene) -> Result<NoisyImage, FigureError> {
    let spp = (scene.n as usize).clamp(1, HALF);
    let pixels = SIDE * SIDE;
    let uniform = Warp::Hemisphere(Hemisphere);
    let mut both = Vec::new();
    for (warp, label, hue) in [
        (&uniform, "uniform".to_string(), Hue::Method(MethodKind::Uniform, 0)),
        (&scene.warp, scene.warp.name().to_string(), Hue::Method(MethodKind::Importance, 0)),
    ] {
        if p.is_stopped() {
            return Err(FigureError::Stopped);
        }
        // Independent directions whatever the scene's sampler: the chart's sqrt(Var / N)
        // holds for them only.
        let pipeline = SamplePipeline::new(p.gpu, SampleKernel::full(warp, Sampler::Independent))?;
        // The same xi for both warps: pixel k takes directions k 2 HALF .. (k + 1) 2 HALF.
        let total = (pixels * 2 * HALF) as u32;
        let samples = pipeline.generate_async(p.gpu, Batch::whole(total, scene.seed)).await?;
        let per_pixel = (0..pixels)
            .map(|k| {
                let at = ground_point(k % SIDE, k / SIDE);
                std::array::from_fn(|d| weight(at, samples[k * 2 * HALF + d]))
            })
            .collect();
        both.push(Weights { label, hue, per_pixel });
    }
    let exact: Vec<f64> = (0..pixels).map(|k| exact_irradiance(ground_point(k % SIDE, k / SIDE))).collect();
    let rmse = [both[0].rmse(spp, &exact), both[1].rmse(spp, &exact)];
    let predicted = [both[0].predicted_rmse(spp), both[1].predicted_rmse(spp)];
    let field = |title: String, values: Vec<f64>, legend: String| {
        Panel::Field(FieldPanel {
            title,
            resolution: SIDE,
            values,
            max: PI,
            marks: Vec::new(),
            marks_hue: Hue::Method(MethodKind::Uniform, 0),
            legend,
            horizon: false,
            diverging: false,
            axes: None,
        })
    };
    let mut panels: Vec<Panel> = both
        .iter()
        .zip(rmse)
        .map(|(w, e)| {
            field(
                format!("{} directions, N = {spp}: RMS error {e:.2}", w.label),
                w.image(0, spp),
                String::new(),
            )
        })
        .collect();
    let independent = if scene.sampler == Sampler::Independent {
        String::new()
    } else {
        format!("; the images draw independent directions, not {}", scene.sampler.name())
    };
    panels.push(field(
        "the exact irradiance E".into(),
        exact.clone(),
        format!(
            "shade: E at each ground point, square-root scale, 0 (dark) to pi (light, and above); \
             the ball hangs over the centre{independent}"
        ),
    ));
    let levels: Vec<usize> = (0..).map(|k| 1 << k).take_while(|n| *n <= HALF).collect();
    let errors = [0, 1].map(|k| {
        levels
            .iter()
            .map(|&n| [n as f64, both[k].rmse(n, &exact), both[k].predicted_rmse(n)])
            .collect::<Vec<_>>()
    });
    let mut series = Vec::new();
    for (w, errors) in both.iter().zip(&errors) {
        let measured = errors.iter().map(|e| [e[0], e[1]]).collect();
        series.push(Series::measured(format!("{}: measured", w.label), measured, w.hue));
        let predicted = errors.iter().map(|e| [e[0], e[2]]).collect();
        series.push(Series::curve(format!("{}: sqrt(Var[f/p] / N)", w.label), predicted, w.hue));
    }
    panels.push(Panel::Lines(LineChart {
        title: format!("RMS error: {:.1} times less noise", rmse[0] / rmse[1]),
        x_label: "N, directions a pixel".into(),
        y_label: "a pixel's RMS error".into(),
        log_x: true,
        log_y: true,
        series,
        y_marks: Vec::new(),
    }));
    let (m0, v0) = both[0].moments();
    let (m1, v1) = both[1].moments();
    Ok(NoisyImage { panels, rmse, predicted, errors, means: [m0, m1], variances: [v0, v1] })
}
#[cfg(test)]
mod tests {
    use super::*;

    /// Straight up from under the ball is blocked, straight up beside it, sideways and down
    /// are not; a slanted direction toward the ball is, the same direction mirrored is not.
    #[test]
    fn the_ball_blocks_what_it_should() {
        assert!(blocked([0.0, 0.0, 0.0], [0.0, 0.0, 1.0]));
        assert!(!blocked([0.5, 0.0, 0.0], [0.0, 0.0, 1.0]));
        assert!(!blocked([0.0, 0.0, 0.0], [1.0, 0.0, 0.0]));
        assert!(!blocked([0.0, 0.0, 0.0], [0.0, 0.0, -1.0]));
        let slant = [0.6f64.sin(), 0.0, 0.6f64.cos()];
        let below = [-BALL_CENTRE[2] * slant[0] / slant[2], 0.0, 0.0];
        assert!(blocked(below, slant));
        assert!(!blocked([-below[0], 0.0, 0.0], slant));
    }

    /// The closed form against a quadrature of V over the projected hemisphere (s = sin^2
    /// theta and phi on a 1000^2 midpoint grid, where cos(theta) dw = ds dphi / 2): under
    /// the ball, beside it and at a corner.
    #[test]
    fn the_irradiance_is_the_sky_less_the_ball() {
        let m = 1000;
        for p in [[0.0, 0.0, 0.0], [0.4, -0.2, 0.0], [-1.0, 1.0, 0.0]] {
            let mut visible = 0usize;
            for i in 0..m {
                let s = (i as f64 + 0.5) / m as f64;
                for j in 0..m {
                    let phi = 2.0 * PI * (j as f64 + 0.5) / m as f64;
                    let (r, z) = (s.sqrt(), (1.0 - s).sqrt());
                    visible += usize::from(!blocked(p, [r * phi.cos(), r * phi.sin(), z]));
                }
            }
            let quadrature = PI * visible as f64 / (m * m) as f64;
            let exact = exact_irradiance(p);
            assert!(
                (quadrature - exact).abs() < 2e-3,
                "at {p:?}: quadrature {quadrature}, closed form {exact}"
            );
            assert!(exact < PI - 0.05, "at {p:?} the ball hides almost nothing: {exact}");
        }
    }
}
