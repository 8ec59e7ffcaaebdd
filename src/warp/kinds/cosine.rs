//! p(x) = cos x on [0, pi/2): x = asin(xi). CPU twin of shaders/warps/cosine.wgsl.

use crate::warp::kind::{Registration, WarpKind};
use crate::warp::trig::sincos;
use crate::warp::warps::{HALF_PI_BELOW, clamp_cdf};
use crate::warp::{Domain, Warp};
use std::f64::consts::PI;

#[derive(Clone, Debug, PartialEq)]
pub struct Cosine;

pub const REGISTRATIONS: &[Registration] = &[Registration {
    name: "cosine",
    summary: "p = cos x on [0, pi/2), x = asin(xi)",
    params: &[],
    parse: |_| Ok(Warp::Cosine(Cosine)),
}];

/// Mirror of `asin_unit`: Cephes' asinf polynomial, through 1 - u above 1/2.
pub fn asin_unit(u: f32) -> f32 {
    let a = u.clamp(0.0, 1.0);
    let (mut x, mut z) = (a, a * a);
    let high = a > 0.5;
    if high {
        z = 0.5 * (1.0 - a);
        x = z.sqrt();
    }
    let mut r = ((((0.042_163_2 * z + 0.024_181_31) * z + 0.045_470_025) * z + 0.074_953_005) * z
        + 0.166_667_52)
        * z
        * x
        + x;
    if high {
        r = 1.570_796_4 - (r + r);
    }
    r
}

impl WarpKind for Cosine {
    fn name(&self) -> &'static str {
        "cosine"
    }

    fn domain(&self) -> Domain {
        Domain::Interval { lo: 0.0, hi: PI / 2.0 }
    }

    fn wgsl_imports(&self) -> Vec<&'static str> {
        vec!["cosine"]
    }

    fn wgsl_1d(&self, u: &str, _slot: &str, var: &str) -> Option<(String, String)> {
        Some((
            format!("    let {var} = cosine_sample({u});\n    let {var}_s = vec2<f32>({var}, cosine_pdf({var}));\n"),
            format!("{var}_s"),
        ))
    }

    fn sample_1d(&self, _table: &[f32], u: f32) -> (f32, f32) {
        let x = asin_unit(u).min(HALF_PI_BELOW);
        (x, if (0.0..=HALF_PI_BELOW).contains(&x) { sincos(x)[0].max(0.0) } else { 0.0 })
    }

    fn pdf_1d(&self, _table: &[f32], x: f64) -> f64 {
        if !(0.0..=PI / 2.0).contains(&x) { 0.0 } else { x.cos().max(0.0) }
    }

    fn cdf(&self, _table: &[f32], x: f64) -> Option<f64> {
        Some(clamp_cdf(&self.domain(), x, x.clamp(0.0, PI / 2.0).sin()))
    }

    fn inverse_cdf_f64(&self, _table: &[f32], u: f32) -> Option<f64> {
        Some((u as f64).asin())
    }

    fn ladder(&self) -> Option<&'static str> {
        Some("cosine")
    }
}
