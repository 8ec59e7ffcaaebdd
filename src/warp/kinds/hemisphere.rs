//! The hemisphere z >= 0, uniform: z = 1 - xi1, phi = 2 pi xi2. CPU twin of
//! shaders/warps/hemisphere.wgsl.

use super::sphere::sphere_point;
use crate::warp::kind::{Registration, WarpKind};
use crate::warp::warps::{INV_PI, angle_turns};
use crate::warp::{Domain, Warp};
use std::f64::consts::PI;

#[derive(Clone, Debug, PartialEq)]
pub struct Hemisphere;

pub const REGISTRATIONS: &[Registration] = &[Registration {
    name: "hemisphere",
    summary: "uniform hemisphere z >= 0, p = 1/(2 pi)",
    params: &[],
    parse: |_| Ok(Warp::Hemisphere(Hemisphere)),
}];

impl WarpKind for Hemisphere {
    fn name(&self) -> &'static str {
        "hemisphere"
    }

    fn dims(&self) -> u32 {
        3
    }

    fn domain(&self) -> Domain {
        Domain::Hemisphere
    }

    fn wgsl_imports(&self) -> Vec<&'static str> {
        vec!["hemisphere"]
    }

    fn wgsl_body(&self) -> String {
        "    let w = hemisphere_sample(u.xy);\n    return vec4<f32>(w, hemisphere_pdf(w));\n".into()
    }

    fn sample(&self, _table: &[f32], u: [f32; 3]) -> [f32; 4] {
        let w = sphere_point(1.0 - u[0], u[1]);
        [w[0], w[1], w[2], if w[2] >= 0.0 { 0.5 * INV_PI } else { 0.0 }]
    }

    fn pdf(&self, _table: &[f32], p: [f64; 3]) -> f64 {
        if p[2] >= 0.0 { 0.5 / PI } else { 0.0 }
    }

    fn canonical_of(&self, _table: &[f32], p: [f64; 3]) -> Option<[f64; 2]> {
        Some([1.0 - p[2], angle_turns(p)])
    }

    fn ladder(&self) -> Option<&'static str> {
        Some("hemisphere")
    }
}
