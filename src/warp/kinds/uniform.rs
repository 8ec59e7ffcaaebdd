//! Uniform on [a, b): x = a + (b - a) xi. CPU twin of shaders/warps/uniform.wgsl.

use crate::warp::kind::{Registration, WarpKind};
use crate::warp::params::{ParamSpec, Params, param};
use crate::warp::warps::clamp_cdf;
use crate::warp::{Domain, Warp};
use bytemuck::{Pod, Zeroable};
use toml::{Table, Value};

#[derive(Clone, Debug, PartialEq)]
pub struct Uniform {
    pub a: f64,
    pub b: f64,
}

/// Laid out as the WGSL struct of the same name (checked by src/layout.rs).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct UniformParams {
    pub a: f32,
    pub b: f32,
    pub _pad: [f32; 2],
}

pub const REGISTRATIONS: &[Registration] = &[Registration {
    name: "uniform",
    summary: "p = 1/(b-a) on [a, b)",
    params: &[param("a", "0", "finite"), param("b", "1", "finite, > a")] as &[ParamSpec],
    parse,
}];

fn parse(p: &Params) -> Result<Warp, crate::warp::WarpError> {
    let (a, b) = (p.gpu_number("a", 0.0)?, p.gpu_number("b", 1.0)?);
    p.ordered(a, b)?;
    p.derived("b", "b - a", b as f32 - a as f32)?;
    Ok(Warp::Uniform(Uniform { a, b }))
}

impl WarpKind for Uniform {
    fn name(&self) -> &'static str {
        "uniform"
    }

    fn describe(&self) -> String {
        format!("uniform(a={}, b={})", self.a, self.b)
    }

    fn write_params(&self, table: &mut Table) {
        table.insert("a".into(), Value::Float(self.a));
        table.insert("b".into(), Value::Float(self.b));
    }

    fn param_text(&self, name: &str) -> Option<String> {
        match name {
            "a" => Some(self.a.to_string()),
            "b" => Some(self.b.to_string()),
            _ => None,
        }
    }

    fn domain(&self) -> Domain {
        Domain::Interval { lo: self.a, hi: self.b }
    }

    fn wgsl_imports(&self) -> Vec<&'static str> {
        vec!["uniform"]
    }

    fn gpu_slot(&self) -> [f32; 4] {
        bytemuck::cast(UniformParams { a: self.a as f32, b: self.b as f32, _pad: [0.0; 2] })
    }

    fn wgsl_1d(&self, u: &str, slot: &str, var: &str) -> Option<(String, String)> {
        Some((
            format!(
                "    let {var}_p = uniform_params({slot});\n    let {var} = uniform_sample({u}, {var}_p.a, {var}_p.b);\n    \
                 let {var}_s = vec2<f32>({var}, uniform_pdf({var}, {var}_p.a, {var}_p.b));\n"
            ),
            format!("{var}_s"),
        ))
    }

    fn sample_1d(&self, _table: &[f32], u: f32) -> (f32, f32) {
        let (a, b) = (self.a as f32, self.b as f32);
        let x = (a + (b - a) * u).clamp(a, b);
        (x, if x >= a && x <= b { 1.0 / (b - a) } else { 0.0 })
    }

    fn pdf_1d(&self, _table: &[f32], x: f64) -> f64 {
        if x < self.a || x > self.b { 0.0 } else { 1.0 / (self.b - self.a) }
    }

    fn cdf(&self, _table: &[f32], x: f64) -> Option<f64> {
        Some(clamp_cdf(&self.domain(), x, (x - self.a) / (self.b - self.a)))
    }

    fn inverse_cdf_f64(&self, _table: &[f32], u: f32) -> Option<f64> {
        let (a, b) = (self.a as f32 as f64, self.b as f32 as f64);
        Some(a + (b - a) * u as f64)
    }

    fn moments(&self) -> Option<(f64, f64)> {
        let (a, b) = (self.a, self.b);
        Some((0.5 * (a + b), (b - a) * (b - a) / 12.0))
    }
}
