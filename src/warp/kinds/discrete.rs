//! Outcome k (plus `first`, 1 for a die) with probability w_k / sum w, by searching the
//! outcomes' CDF. CPU twin of shaders/warps/discrete.wgsl.

use crate::warp::kind::{Registration, WarpKind};
use crate::warp::params::{ParamSpec, Params, param};
use crate::warp::warps::{cdf_before, cdf_search};
use crate::warp::{Domain, Warp};
use bytemuck::{Pod, Zeroable};
use toml::{Table, Value};

#[derive(Clone, Debug, PartialEq)]
pub struct Discrete {
    pub weights: Vec<f64>,
    pub first: f64,
}

/// Laid out as the WGSL struct of the same name (checked by src/layout.rs): the value of
/// the first outcome; the outcomes' CDF is the table.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct DiscreteParams {
    pub first: f32,
    pub _pad: [f32; 3],
}

pub const REGISTRATIONS: &[Registration] = &[Registration {
    name: "discrete",
    summary: "outcome k with probability w_k / sum w, by CDF search",
    params: &[
        param("weights", "[1,1,1,1,1,1]", ">= 0, finite, not all zero, at most 65536"),
        param("first", "0", "value of the first outcome (1 for a die)"),
    ] as &[ParamSpec],
    parse,
}];

fn parse(p: &Params) -> Result<Warp, crate::warp::WarpError> {
    let weights = match p.get("weights") {
        None => vec![1.0; 6],
        Some(Value::Array(items)) => items
            .iter()
            .map(|v| match v {
                Value::Float(x) => Ok(*x),
                Value::Integer(i) => Ok(*i as f64),
                other => Err(p.bad("weights", format!("must hold numbers, not {other}"))),
            })
            .collect::<Result<Vec<f64>, _>>()?,
        Some(other) => return Err(p.bad("weights", format!("must be a list of numbers, not {other}"))),
    };
    if weights.is_empty() || weights.len() > 65536 {
        return Err(p.bad("weights", format!("must have 1 to 65536 entries, got {}", weights.len())));
    }
    if let Some((k, w)) = weights.iter().enumerate().find(|(_, w)| !w.is_finite() || **w < 0.0) {
        return Err(p.bad("weights", format!("entry {k} is {w}: weights must be finite and >= 0")));
    }
    if weights.iter().all(|w| *w == 0.0) {
        return Err(p.bad("weights", "are all zero: no outcome can be drawn"));
    }
    let first = p.number("first", 0.0)?;
    // Outcomes first, first + 1, ... must be exact in f32.
    if first.fract() != 0.0 || first.abs() + weights.len() as f64 > 16_777_216.0 {
        return Err(p.bad(
            "first",
            format!("must be a whole number with |first| + outcomes <= 2^24 (exact in f32), got {first:?}"),
        ));
    }
    Ok(Warp::Discrete(Discrete { weights, first }))
}

impl WarpKind for Discrete {
    fn name(&self) -> &'static str {
        "discrete"
    }

    fn describe(&self) -> String {
        let w: Vec<String> = self.weights.iter().map(|w| w.to_string()).collect();
        format!("discrete(weights=[{}], first={})", w.join(","), self.first)
    }

    fn write_params(&self, table: &mut Table) {
        table.insert("weights".into(), Value::Array(self.weights.iter().map(|w| Value::Float(*w)).collect()));
        table.insert("first".into(), Value::Float(self.first));
    }

    fn param_text(&self, name: &str) -> Option<String> {
        match name {
            "weights" => Some(self.weights.iter().map(|w| w.to_string()).collect::<Vec<_>>().join(",")),
            "first" => Some(self.first.to_string()),
            _ => None,
        }
    }

    fn domain(&self) -> Domain {
        Domain::Discrete { first: self.first, count: self.weights.len() }
    }

    fn searches_table(&self) -> bool {
        true
    }

    fn masses(&self) -> Option<Vec<f64>> {
        Some(self.weights.clone())
    }

    fn wgsl_imports(&self) -> Vec<&'static str> {
        vec!["discrete"]
    }

    fn gpu_slot(&self) -> [f32; 4] {
        bytemuck::cast(DiscreteParams { first: self.first as f32, _pad: [0.0; 3] })
    }

    fn wgsl_1d(&self, u: &str, slot: &str, var: &str) -> Option<(String, String)> {
        Some((
            format!(
                "    let {var}_p = discrete_params({slot});\n    \
                 let {var}_s = discrete_sample({u}, params.table_len, {var}_p.first);\n"
            ),
            format!("{var}_s"),
        ))
    }

    fn sample_1d(&self, table: &[f32], u: f32) -> (f32, f32) {
        let k = cdf_search(table, u);
        (k as f32 + self.first as f32, table[k] - cdf_before(table, k))
    }

    fn pdf_1d(&self, table: &[f32], x: f64) -> f64 {
        let (lo, hi) = self.domain().bounds();
        let k = (x - self.first).round();
        if x < lo || x > hi || (x - self.first - k).abs() > 1e-9 {
            return 0.0;
        }
        let k = k as usize;
        table[k] as f64 - cdf_before(table, k) as f64
    }

    fn inverse_cdf_f64(&self, table: &[f32], u: f32) -> Option<f64> {
        Some(cdf_search(table, u) as f64 + self.first as f32 as f64)
    }

    fn canonical_of(&self, _table: &[f32], _p: [f64; 3]) -> Option<[f64; 2]> {
        None
    }
}
