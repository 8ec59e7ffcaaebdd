//! The unit disk, uniform, by Shirley and Chiu's concentric map, which keeps strata
//! compact. CPU twin of shaders/warps/disk_concentric.wgsl.

use super::disk_polar::{disk_pdf, disk_pdf_f64};
use crate::warp::kind::{Registration, WarpKind};
use crate::warp::trig::{QUARTER_PI, sincos_octant};
use crate::warp::{Domain, Warp};
use std::f64::consts::PI;

#[derive(Clone, Debug, PartialEq)]
pub struct DiskConcentric;

pub const REGISTRATIONS: &[Registration] = &[Registration {
    name: "disk-concentric",
    summary: "uniform unit disk, Shirley-Chiu concentric map",
    params: &[],
    parse: |_| Ok(Warp::DiskConcentric(DiskConcentric)),
}];

/// Mirror of `disk_concentric_radius`: max(|o.x|, |o.y|) for o = 2 xi - 1, exact.
pub fn concentric_radius(u: [f32; 2]) -> f32 {
    (2.0 * u[0] - 1.0).abs().max((2.0 * u[1] - 1.0).abs())
}

/// Mirror of `disk_concentric_sample`: the angle's cosine and sine within its triangle's
/// octant, turned by the sign of o.x (left and right) or o.y (above and below).
pub fn concentric_point(u: [f32; 2]) -> [f32; 2] {
    let o = [2.0 * u[0] - 1.0, 2.0 * u[1] - 1.0];
    if o[0] == 0.0 && o[1] == 0.0 {
        return [0.0, 0.0];
    }
    if o[0].abs() > o[1].abs() {
        let [c, s] = sincos_octant(QUARTER_PI * (o[1] / o[0]));
        [o[0] * c, o[0] * s]
    } else {
        let [c, s] = sincos_octant(QUARTER_PI * (o[0] / o[1]));
        [o[1] * s, o[1] * c]
    }
}

/// The canonical point the concentric map takes to (x, y) on the disk: the angle, turned
/// to [-pi/4, 7pi/4), says which of the square's four triangles it came from.
pub fn concentric_inverse(x: f64, y: f64) -> [f64; 2] {
    let r = x.hypot(y);
    let mut theta = y.atan2(x);
    if theta < -PI / 4.0 {
        theta += 2.0 * PI;
    }
    let slope = 4.0 / PI;
    let o = if theta < PI / 4.0 {
        [r, theta * slope * r]
    } else if theta < 3.0 * PI / 4.0 {
        [(PI / 2.0 - theta) * slope * r, r]
    } else if theta < 5.0 * PI / 4.0 {
        [-r, -(theta - PI) * slope * r]
    } else {
        [-(1.5 * PI - theta) * slope * r, -r]
    };
    [0.5 * (o[0] + 1.0), 0.5 * (o[1] + 1.0)]
}

impl WarpKind for DiskConcentric {
    fn name(&self) -> &'static str {
        "disk-concentric"
    }

    fn dims(&self) -> u32 {
        2
    }

    fn domain(&self) -> Domain {
        Domain::Disk
    }

    fn wgsl_imports(&self) -> Vec<&'static str> {
        vec!["disk_concentric"]
    }

    fn wgsl_body(&self) -> String {
        "    let d = disk_concentric_sample(u.xy);\n    return vec4<f32>(d, 0.0, disk_pdf(d));\n".into()
    }

    fn sample(&self, _table: &[f32], u: [f32; 3]) -> [f32; 4] {
        let d = concentric_point([u[0], u[1]]);
        [d[0], d[1], 0.0, disk_pdf(d)]
    }

    fn pdf(&self, _table: &[f32], p: [f64; 3]) -> f64 {
        disk_pdf_f64(p)
    }

    fn canonical_of(&self, _table: &[f32], p: [f64; 3]) -> Option<[f64; 2]> {
        Some(concentric_inverse(p[0], p[1]))
    }
}
