//! p(x) proportional to x on [a, b]: x = sqrt(a^2 + xi (b^2 - a^2)); `normalized = false`
//! is the lecture's failure, p = 2x and x = sqrt(xi) whatever [a, b] says. CPU twin of
//! shaders/warps/linear.wgsl.

use crate::warp::kind::{Registration, WarpKind};
use crate::warp::params::{ParamSpec, Params, param};
use crate::warp::warps::clamp_cdf;
use crate::warp::{Domain, Warp};
use bytemuck::{Pod, Zeroable};
use toml::{Table, Value};

#[derive(Clone, Debug, PartialEq)]
pub struct Linear {
    pub a: f64,
    pub b: f64,
    pub normalized: bool,
}

/// Laid out as the WGSL struct of the same name (checked by src/layout.rs); `normalized`
/// is 1 or 0 (WGSL uniforms hold no bool).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct LinearParams {
    pub a: f32,
    pub b: f32,
    pub normalized: f32,
    pub _pad: f32,
}

pub const REGISTRATIONS: &[Registration] = &[Registration {
    name: "linear",
    summary: "p proportional to x on [a, b], x = sqrt(a^2 + xi (b^2 - a^2))",
    params: &[
        param("a", "0", ">= 0"),
        param("b", "1", "> a"),
        param("normalized", "true", "false keeps p = 2x, x = sqrt(xi): the lecture's failure"),
    ] as &[ParamSpec],
    parse,
}];

fn parse(p: &Params) -> Result<Warp, crate::warp::WarpError> {
    let (a, b) = (p.gpu_number("a", 0.0)?, p.gpu_number("b", 1.0)?);
    if a < 0.0 {
        return Err(p.bad("a", format!("must be >= 0 (p = x would be negative), got {a}")));
    }
    p.ordered(a, b)?;
    let (a32, b32) = (a as f32, b as f32);
    p.derived("b", "b^2 - a^2", b32 * b32 - a32 * a32)?;
    Ok(Warp::Linear(Linear { a, b, normalized: p.boolean("normalized", true)? }))
}

impl WarpKind for Linear {
    fn name(&self) -> &'static str {
        "linear"
    }

    fn describe(&self) -> String {
        let unnormalized = if self.normalized { "" } else { ", unnormalized" };
        format!("linear(a={}, b={}{unnormalized})", self.a, self.b)
    }

    fn write_params(&self, table: &mut Table) {
        table.insert("a".into(), Value::Float(self.a));
        table.insert("b".into(), Value::Float(self.b));
        table.insert("normalized".into(), Value::Boolean(self.normalized));
    }

    fn param_text(&self, name: &str) -> Option<String> {
        match name {
            "a" => Some(self.a.to_string()),
            "b" => Some(self.b.to_string()),
            "normalized" => Some(self.normalized.to_string()),
            _ => None,
        }
    }

    fn domain(&self) -> Domain {
        Domain::Interval { lo: self.a, hi: self.b }
    }

    fn wgsl_imports(&self) -> Vec<&'static str> {
        vec!["linear"]
    }

    fn gpu_slot(&self) -> [f32; 4] {
        bytemuck::cast(LinearParams {
            a: self.a as f32,
            b: self.b as f32,
            normalized: if self.normalized { 1.0 } else { 0.0 },
            _pad: 0.0,
        })
    }

    fn wgsl_1d(&self, u: &str, slot: &str, var: &str) -> Option<(String, String)> {
        let p = format!("{var}_p");
        Some((
            format!(
                "    let {p} = linear_params({slot});\n    let {var} = linear_sample({u}, {p}.a, {p}.b, {p}.normalized);\n    \
                 let {var}_s = vec2<f32>({var}, linear_pdf({var}, {p}.a, {p}.b, {p}.normalized));\n"
            ),
            format!("{var}_s"),
        ))
    }

    fn sample_1d(&self, _table: &[f32], u: f32) -> (f32, f32) {
        let (a, b) = (self.a as f32, self.b as f32);
        if !self.normalized {
            let x = u.sqrt();
            return (x, 2.0 * x);
        }
        let x = (a * a + u * (b * b - a * a)).sqrt().clamp(a, b);
        (x, if x >= a && x <= b { 2.0 * x / (b * b - a * a) } else { 0.0 })
    }

    /// The unnormalised warp's density is the 2x it realises, wherever it lands.
    fn pdf_1d(&self, _table: &[f32], x: f64) -> f64 {
        let (a, b) = (self.a, self.b);
        if !self.normalized {
            2.0 * x
        } else if x < a || x > b {
            0.0
        } else {
            2.0 * x / (b * b - a * a)
        }
    }

    fn cdf(&self, _table: &[f32], x: f64) -> Option<f64> {
        let (a, b) = (self.a, self.b);
        if !self.normalized {
            return Some(x * x);
        }
        Some(clamp_cdf(&self.domain(), x, (x * x - a * a) / (b * b - a * a)))
    }

    fn inverse_cdf_f64(&self, _table: &[f32], u: f32) -> Option<f64> {
        let u = u as f64;
        if !self.normalized {
            return Some(u.sqrt());
        }
        let (a, b) = (self.a as f32 as f64, self.b as f32 as f64);
        Some((a * a + u * (b * b - a * a)).sqrt())
    }

    fn ladder(&self) -> Option<&'static str> {
        self.normalized.then_some("linear")
    }
}
