//! Exponential with rate lambda: x = -log(1 - xi) / lambda. CPU twin of
//! shaders/warps/exponential.wgsl.

use crate::warp::kind::{Registration, WarpKind};
use crate::warp::params::{ParamSpec, Params, param};
use crate::warp::warps::clamp_cdf;
use crate::warp::{Domain, Warp};
use bytemuck::{Pod, Zeroable};
use toml::{Table, Value};

#[derive(Clone, Debug, PartialEq)]
pub struct Exponential {
    pub lambda: f64,
}

/// Laid out as the WGSL struct of the same name (checked by src/layout.rs).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct ExponentialParams {
    pub lambda: f32,
    pub _pad: [f32; 3],
}

pub const REGISTRATIONS: &[Registration] = &[Registration {
    name: "exponential",
    summary: "p = lambda exp(-lambda x), x = -log(1-xi)/lambda",
    params: &[param("lambda", "1", "> 0")] as &[ParamSpec],
    parse,
}];

fn parse(p: &Params) -> Result<Warp, crate::warp::WarpError> {
    let lambda = p.gpu_number("lambda", 1.0)?;
    if lambda <= 0.0 {
        return Err(p.bad("lambda", format!("must be > 0, got {lambda}")));
    }
    p.derived("lambda", "1/lambda", 1.0 / lambda as f32)?;
    // Figures draw out to 5/lambda.
    p.derived("lambda", "5/lambda", 5.0 / lambda as f32)?;
    Ok(Warp::Exponential(Exponential { lambda }))
}

/// Mirror of `neg_log1m`: -log(1 - u), by the atanh series below 1/2.
pub fn neg_log1m(u: f32) -> f32 {
    if u < 0.5 {
        let z = u / (2.0 - u);
        let z2 = z * z;
        let s = 1.0
            + z2 * (0.333_333_34
                + z2 * (0.2
                    + z2 * (0.142_857_15
                        + z2 * (0.111_111_11
                            + z2 * (0.090_909_09 + z2 * (0.076_923_08 + z2 * 0.066_666_67))))));
        return 2.0 * z * s;
    }
    -(1.0 - u).ln()
}

impl WarpKind for Exponential {
    fn name(&self) -> &'static str {
        "exponential"
    }

    fn describe(&self) -> String {
        format!("exponential(lambda={})", self.lambda)
    }

    fn write_params(&self, table: &mut Table) {
        table.insert("lambda".into(), Value::Float(self.lambda));
    }

    fn param_text(&self, name: &str) -> Option<String> {
        (name == "lambda").then(|| self.lambda.to_string())
    }

    fn domain(&self) -> Domain {
        Domain::HalfLine { lo: 0.0, scale: 1.0 / self.lambda }
    }

    fn wgsl_imports(&self) -> Vec<&'static str> {
        vec!["exponential"]
    }

    fn gpu_slot(&self) -> [f32; 4] {
        bytemuck::cast(ExponentialParams { lambda: self.lambda as f32, _pad: [0.0; 3] })
    }

    fn wgsl_1d(&self, u: &str, slot: &str, var: &str) -> Option<(String, String)> {
        Some((
            format!(
                "    let {var}_p = exponential_params({slot});\n    let {var} = exponential_sample({u}, {var}_p.lambda);\n    \
                 let {var}_s = vec2<f32>({var}, exponential_pdf({var}, {var}_p.lambda));\n"
            ),
            format!("{var}_s"),
        ))
    }

    fn sample_1d(&self, _table: &[f32], u: f32) -> (f32, f32) {
        let l = self.lambda as f32;
        let x = (neg_log1m(u) / l).max(0.0);
        (x, if x >= 0.0 { l * (-l * x).exp() } else { 0.0 })
    }

    fn pdf_1d(&self, _table: &[f32], x: f64) -> f64 {
        if x < 0.0 { 0.0 } else { self.lambda * (-self.lambda * x).exp() }
    }

    fn cdf(&self, _table: &[f32], x: f64) -> Option<f64> {
        Some(clamp_cdf(&self.domain(), x, -(-self.lambda * x.max(0.0)).exp_m1()))
    }

    fn inverse_cdf_f64(&self, _table: &[f32], u: f32) -> Option<f64> {
        Some(-(-(u as f64)).ln_1p() / (self.lambda as f32 as f64))
    }

    fn moments(&self) -> Option<(f64, f64)> {
        Some((1.0 / self.lambda, 1.0 / (self.lambda * self.lambda)))
    }

    fn ladder(&self) -> Option<&'static str> {
        Some("exponential")
    }
}
