//! The hemisphere z >= 0, cosine-weighted, by Malley's method: the concentric disk
//! projected up. CPU twin of shaders/warps/cosine_hemisphere.wgsl.

use super::disk_concentric::{concentric_inverse, concentric_point, concentric_radius};
use crate::warp::kind::{Registration, WarpKind};
use crate::warp::warps::INV_PI;
use crate::warp::{Domain, Warp};
use std::f64::consts::PI;

#[derive(Clone, Debug, PartialEq)]
pub struct CosineHemisphere;

pub const REGISTRATIONS: &[Registration] = &[Registration {
    name: "cosine-hemisphere",
    summary: "cosine-weighted hemisphere, p = cos(theta)/pi",
    params: &[],
    parse: |_| Ok(Warp::CosineHemisphere(CosineHemisphere)),
}];

impl WarpKind for CosineHemisphere {
    fn name(&self) -> &'static str {
        "cosine-hemisphere"
    }

    fn dims(&self) -> u32 {
        3
    }

    fn domain(&self) -> Domain {
        Domain::Hemisphere
    }

    fn wgsl_imports(&self) -> Vec<&'static str> {
        vec!["cosine_hemisphere"]
    }

    fn wgsl_body(&self) -> String {
        "    let w = cosine_hemisphere_sample(u.xy);\n    return vec4<f32>(w, cosine_hemisphere_pdf(w));\n".into()
    }

    fn sample(&self, _table: &[f32], u: [f32; 3]) -> [f32; 4] {
        let r = concentric_radius([u[0], u[1]]);
        let d = concentric_point([u[0], u[1]]);
        let z = ((1.0 - r) * (1.0 + r)).max(0.0).sqrt();
        [d[0], d[1], z, z.max(0.0) * INV_PI]
    }

    fn pdf(&self, _table: &[f32], p: [f64; 3]) -> f64 {
        p[2].max(0.0) / PI
    }

    fn canonical_of(&self, _table: &[f32], p: [f64; 3]) -> Option<[f64; 2]> {
        Some(concentric_inverse(p[0], p[1]))
    }
}
