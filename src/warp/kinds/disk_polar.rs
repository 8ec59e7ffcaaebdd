//! The unit disk, uniform, in polar coordinates: r = sqrt(xi1), phi = 2 pi xi2; with
//! `jacobian = false` the classic mistake, r = xi1 (the area element r dr dphi forgotten),
//! which still claims p = 1/pi and crowds the centre. CPU twin of
//! shaders/warps/disk_polar.wgsl.

use crate::warp::kind::{Registration, WarpKind};
use crate::warp::params::{ParamSpec, param};
use crate::warp::trig::sincos_turns;
use crate::warp::warps::{INV_PI, angle_turns};
use crate::warp::{Domain, Warp};

#[derive(Clone, Debug, PartialEq)]
pub struct DiskPolar {
    /// r = sqrt(xi1), uniform; false: r = xi1, the Jacobian forgotten (a deliberate mistake).
    pub jacobian: bool,
}

impl DiskPolar {
    /// The uniform disk.
    pub const UNIFORM: DiskPolar = DiskPolar { jacobian: true };
}

pub const REGISTRATIONS: &[Registration] = &[Registration {
    name: "disk-polar",
    summary: "uniform unit disk, r = sqrt(xi1), phi = 2 pi xi2",
    params: &[param(
        "jacobian",
        "true",
        "false: r = xi1, the area element forgotten, still claiming p = 1/pi (a deliberate mistake)",
    )] as &[ParamSpec],
    parse: |p| Ok(Warp::DiskPolar(DiskPolar { jacobian: p.boolean("jacobian", true)? })),
}];

/// The disks' density, 1/pi inside (with the rounding of a point on the rim).
pub fn disk_pdf(d: [f32; 2]) -> f32 {
    if d[0] * d[0] + d[1] * d[1] <= 1.0 + 1e-6 { INV_PI } else { 0.0 }
}

/// The disks' density in f64.
pub fn disk_pdf_f64(p: [f64; 3]) -> f64 {
    if p[0] * p[0] + p[1] * p[1] <= 1.0 { std::f64::consts::FRAC_1_PI } else { 0.0 }
}

impl WarpKind for DiskPolar {
    fn name(&self) -> &'static str {
        "disk-polar"
    }

    fn describe(&self) -> String {
        if self.jacobian { "disk-polar".into() } else { "disk-polar(r = xi1, no Jacobian)".into() }
    }

    fn write_params(&self, table: &mut toml::Table) {
        if !self.jacobian {
            table.insert("jacobian".into(), toml::Value::Boolean(false));
        }
    }

    fn param_text(&self, name: &str) -> Option<String> {
        (name == "jacobian").then(|| self.jacobian.to_string())
    }

    fn dims(&self) -> u32 {
        2
    }

    fn domain(&self) -> Domain {
        Domain::Disk
    }

    fn wgsl_imports(&self) -> Vec<&'static str> {
        vec!["disk_polar"]
    }

    fn wgsl_body(&self) -> String {
        let sample = if self.jacobian { "disk_polar_sample" } else { "disk_polar_without_jacobian" };
        format!("    let d = {sample}(u.xy);\n    return vec4<f32>(d, 0.0, disk_pdf(d));\n")
    }

    fn sample(&self, _table: &[f32], u: [f32; 3]) -> [f32; 4] {
        let r = if self.jacobian { u[0].sqrt() } else { u[0] };
        let [c, s] = sincos_turns(u[1]);
        let d = [r * c, r * s];
        [d[0], d[1], 0.0, disk_pdf(d)]
    }

    fn pdf(&self, _table: &[f32], p: [f64; 3]) -> f64 {
        disk_pdf_f64(p)
    }

    fn canonical_of(&self, _table: &[f32], p: [f64; 3]) -> Option<[f64; 2]> {
        let r2 = p[0] * p[0] + p[1] * p[1];
        Some([if self.jacobian { r2 } else { r2.sqrt() }, angle_turns(p)])
    }
}
