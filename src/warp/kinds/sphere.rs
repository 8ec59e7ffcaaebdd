//! The unit sphere, uniform: z = 1 - 2 xi1, phi = 2 pi xi2. CPU twin of
//! shaders/warps/sphere.wgsl.

use crate::warp::kind::{Registration, WarpKind};
use crate::warp::trig::sincos_turns;
use crate::warp::warps::{INV_PI, angle_turns};
use crate::warp::{Domain, Warp};
use std::f64::consts::PI;

#[derive(Clone, Debug, PartialEq)]
pub struct Sphere;

pub const REGISTRATIONS: &[Registration] = &[Registration {
    name: "sphere",
    summary: "uniform unit sphere, p = 1/(4 pi)",
    params: &[],
    parse: |_| Ok(Warp::Sphere(Sphere)),
}];

/// Mirror of `sphere_point`: the point at height z and azimuth 2 pi t on the unit sphere,
/// sin(theta) as sqrt((1 - z)(1 + z)).
pub fn sphere_point(z: f32, t: f32) -> [f32; 3] {
    let r = ((1.0 - z) * (1.0 + z)).max(0.0).sqrt();
    let [c, s] = sincos_turns(t);
    [r * c, r * s, z]
}

impl WarpKind for Sphere {
    fn name(&self) -> &'static str {
        "sphere"
    }

    fn dims(&self) -> u32 {
        3
    }

    fn domain(&self) -> Domain {
        Domain::Sphere
    }

    fn wgsl_imports(&self) -> Vec<&'static str> {
        vec!["sphere"]
    }

    fn wgsl_body(&self) -> String {
        "    return vec4<f32>(sphere_sample(u.xy), sphere_pdf());\n".into()
    }

    fn sample(&self, _table: &[f32], u: [f32; 3]) -> [f32; 4] {
        let w = sphere_point(1.0 - 2.0 * u[0], u[1]);
        [w[0], w[1], w[2], 0.25 * INV_PI]
    }

    fn pdf(&self, _table: &[f32], _p: [f64; 3]) -> f64 {
        0.25 / PI
    }

    fn canonical_of(&self, _table: &[f32], p: [f64; 3]) -> Option<[f64; 2]> {
        Some([0.5 * (1.0 - p[2]), angle_turns(p)])
    }

    fn ladder(&self) -> Option<&'static str> {
        Some("sphere")
    }
}
