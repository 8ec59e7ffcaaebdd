//! A piecewise-constant pdf on [a, b], bins of equal width, inverted by searching their
//! CDF: from a built-in f (`tabulated`) or from f typed as WGSL (`typed`, tabulated on the
//! GPU first). CPU twin of shaders/warps/tabulated.wgsl.

use crate::snippet::{Role, Snippet};
use crate::warp::kind::{Registration, WarpKind};
use crate::warp::params::{DEFAULT_TYPED_BINS, DEFAULT_TYPED_F, ParamSpec, Params, gpu_representable, param};
use crate::warp::warps::{cdf_before, cdf_search, clamp_cdf};
use crate::warp::{Domain, Function, Warp, WarpError};
use bytemuck::{Pod, Zeroable};
use std::sync::Arc;
use toml::{Table, Value};

#[derive(Clone, Debug, PartialEq)]
pub struct Tabulated {
    pub density: Density,
    pub a: f64,
    pub b: f64,
    pub bins: u32,
}

/// What a tabulated warp normalises: a built-in f, or one the user typed as WGSL.
#[derive(Clone, Debug, PartialEq)]
pub enum Density {
    Builtin(Function),
    Typed(TypedDensity),
}

/// A density typed as WGSL. Parsing checks it with naga; its bin masses are computed on a
/// GPU, by `typed::pdf::tabulate` (the step `Scene::realise` takes), never while parsing.
#[derive(Clone, Debug, PartialEq)]
pub struct TypedDensity {
    pub f: Snippet,
    /// The masses of f's bins, once tabulated.
    pub tabulation: Option<Arc<Tabulation>>,
}

/// A typed f tabulated on [a, b]: the integral of f over each bin (unnormalised) and their
/// sum c, the normalising constant.
#[derive(Clone, Debug, PartialEq)]
pub struct Tabulation {
    pub masses: Vec<f64>,
    pub c: f64,
    /// Where f jumps (or bends too sharply for the bins' Gauss-Legendre nodes): the points
    /// its adaptive integration could not resolve below 2^-20 of a bin.
    pub jumps: Vec<f64>,
}

impl Density {
    pub fn formula(&self) -> String {
        match self {
            Density::Builtin(f) => f.formula().into(),
            Density::Typed(t) => crate::snippet::one_line(&t.f.source, 60),
        }
    }
}

/// Laid out as the WGSL struct of the same name (checked by src/layout.rs): the range the
/// table's bins cover.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct TabulatedParams {
    pub a: f32,
    pub b: f32,
    pub _pad: [f32; 2],
}

pub const REGISTRATIONS: &[Registration] = &[
    Registration {
        name: "tabulated",
        summary: "piecewise-constant pdf from a built-in f on [a, b], by CDF search",
        params: &[
            param("function", "gaussian", "gaussian, quarter-circle, cos, sin, sin2, x, x2, exp, step"),
            param("a", "-3", "finite"),
            param("b", "3", "> a"),
            param("bins", "1024", "1 to 1048576"),
        ] as &[ParamSpec],
        parse: parse_builtin,
    },
    Registration {
        name: "typed",
        summary: "your own f as WGSL, tabulated on the GPU, normalised by c = int_a^b f, by CDF search",
        params: &[
            param("f", DEFAULT_TYPED_F, "WGSL defining fn f(x: f32) -> f32, >= 0"),
            param("range", "[-3, 3]", "[a, b], finite, a < b"),
            param("bins", "4096", "1 to 1048576"),
        ] as &[ParamSpec],
        parse: parse_typed,
    },
];

fn bins(p: &Params, default: u32) -> Result<u32, WarpError> {
    let bins = p.number("bins", default as f64)?;
    if bins.fract() != 0.0 || !(1.0..=1_048_576.0).contains(&bins) {
        return Err(p.bad("bins", format!("must be a whole number from 1 to 1048576, got {bins}")));
    }
    Ok(bins as u32)
}

fn parse_builtin(p: &Params) -> Result<Warp, WarpError> {
    let name = match p.get("function") {
        None => "gaussian",
        Some(Value::String(s)) => s.as_str(),
        Some(other) => return Err(p.bad("function", format!("must be a name, not {other}"))),
    };
    let function = Function::from_name(name).ok_or_else(|| {
        let valid: Vec<&str> = Function::ALL.iter().map(|f| f.name()).collect();
        p.bad("function", format!("'{name}' is unknown; valid: {}", valid.join(", ")))
    })?;
    let (a, b) = (p.gpu_number("a", -3.0)?, p.gpu_number("b", 3.0)?);
    p.ordered(a, b)?;
    p.derived("b", "b - a", b as f32 - a as f32)?;
    let bins = bins(p, 1024)?;
    tabulate(function, a, b, bins)?;
    Ok(Warp::Tabulated(Tabulated { density: Density::Builtin(function), a, b, bins }))
}

fn parse_typed(p: &Params) -> Result<Warp, WarpError> {
    let f = match p.get("f") {
        None => DEFAULT_TYPED_F,
        Some(Value::String(s)) => s.as_str(),
        Some(other) => return Err(p.bad("f", format!("must be WGSL text, not {other}"))),
    };
    let (a, b) = match p.get("range") {
        None => (-3.0, 3.0),
        Some(Value::Array(items)) if items.len() == 2 => {
            let end = |v: &Value| match v {
                Value::Float(x) => Ok(*x),
                Value::Integer(i) => Ok(*i as f64),
                other => Err(p.bad("range", format!("must hold numbers, not {other}"))),
            };
            (end(&items[0])?, end(&items[1])?)
        }
        Some(other) => return Err(p.bad("range", format!("must be [a, b], not {other}"))),
    };
    for end in [a, b] {
        if !end.is_finite() {
            return Err(p.bad("range", format!("must be finite, not {end}")));
        }
        gpu_representable(end).map_err(|reason| p.bad("range", reason))?;
    }
    if b <= a {
        return Err(p.bad("range", format!("[{a:?}, {b:?}] is empty: it needs a < b")));
    }
    p.derived("range", "b - a", b as f32 - a as f32)?;
    let bins = bins(p, DEFAULT_TYPED_BINS)?;
    let f = Snippet::new(Role::Density, f)?;
    Ok(Warp::Tabulated(Tabulated { density: Density::Typed(TypedDensity { f, tabulation: None }), a, b, bins }))
}

/// Masses of `bins` equal bins of f on [a, b] (Gauss-Legendre per bin), checked: f must be
/// finite and >= 0 everywhere it is evaluated, and not all zero.
pub fn tabulate(function: Function, a: f64, b: f64, bins: u32) -> Result<Vec<f64>, WarpError> {
    let width = (b - a) / bins as f64;
    let mut masses = Vec::with_capacity(bins as usize);
    for k in 0..bins {
        let lo = a + k as f64 * width;
        let mut mass = 0.0;
        for (node, weight) in crate::numeric::GAUSS_LEGENDRE_8 {
            let x = lo + 0.5 * width * (1.0 + node);
            let f = function.eval(x);
            if !f.is_finite() || f < 0.0 {
                return Err(WarpError::BadFunction { function: function.formula().into(), x, value: f });
            }
            mass += 0.5 * width * weight * f;
        }
        masses.push(mass);
    }
    if masses.iter().all(|m| *m == 0.0) {
        return Err(WarpError::ZeroFunction { function: function.formula().into(), a, b });
    }
    Ok(masses)
}

impl WarpKind for Tabulated {
    fn name(&self) -> &'static str {
        match self.density {
            Density::Typed(_) => "typed",
            Density::Builtin(_) => "tabulated",
        }
    }

    fn describe(&self) -> String {
        let Tabulated { density, a, b, bins } = self;
        match density {
            Density::Typed(t) => format!(
                "typed({} on [{a}, {b}], {bins} bins{})",
                crate::snippet::formula(&t.f.source).unwrap_or_else(|| crate::snippet::one_line(&t.f.source, 60)),
                t.tabulation.as_ref().map(|t| format!(", c = {:.6}", t.c)).unwrap_or_default()
            ),
            Density::Builtin(_) => format!("tabulated({} on [{a}, {b}], {bins} bins)", density.formula()),
        }
    }

    fn label(&self) -> String {
        match &self.density {
            Density::Typed(t) => {
                format!("typed({} on [{}, {}])", crate::snippet::short_form(&t.f.source), self.a, self.b)
            }
            Density::Builtin(_) => self.describe(),
        }
    }

    fn write_params(&self, table: &mut Table) {
        let (a, b) = (Value::Float(self.a), Value::Float(self.b));
        match &self.density {
            Density::Builtin(f) => {
                table.insert("function".into(), Value::String(f.name().into()));
                table.insert("a".into(), a);
                table.insert("b".into(), b);
            }
            Density::Typed(t) => {
                table.insert("f".into(), Value::String(t.f.source.clone()));
                table.insert("range".into(), Value::Array(vec![a, b]));
            }
        }
        table.insert("bins".into(), Value::Integer(self.bins as i64));
    }

    fn param_text(&self, name: &str) -> Option<String> {
        match (&self.density, name) {
            (_, "a") => Some(self.a.to_string()),
            (_, "b") => Some(self.b.to_string()),
            (_, "range") => Some(format!("{},{}", self.a, self.b)),
            (_, "bins") => Some(self.bins.to_string()),
            (Density::Builtin(f), "function") => Some(f.name().to_string()),
            (Density::Typed(t), "f") => Some(t.f.source.clone()),
            _ => None,
        }
    }

    fn domain(&self) -> Domain {
        Domain::Interval { lo: self.a, hi: self.b }
    }

    fn searches_table(&self) -> bool {
        true
    }

    fn masses(&self) -> Option<Vec<f64>> {
        match &self.density {
            Density::Builtin(f) => tabulate(*f, self.a, self.b, self.bins).ok(),
            Density::Typed(t) => Some(t.tabulation.as_ref()?.masses.clone()),
        }
    }

    fn untabulated(&self) -> Option<&Snippet> {
        match &self.density {
            Density::Typed(t) if t.tabulation.is_none() => Some(&t.f),
            _ => None,
        }
    }

    fn wgsl_imports(&self) -> Vec<&'static str> {
        vec!["tabulated"]
    }

    fn gpu_slot(&self) -> [f32; 4] {
        bytemuck::cast(TabulatedParams { a: self.a as f32, b: self.b as f32, _pad: [0.0; 2] })
    }

    fn wgsl_1d(&self, u: &str, slot: &str, var: &str) -> Option<(String, String)> {
        Some((
            format!(
                "    let {var}_p = tabulated_params({slot});\n    \
                 let {var}_s = tabulated_sample({u}, {var}_p.a, {var}_p.b, params.table_len);\n"
            ),
            format!("{var}_s"),
        ))
    }

    fn sample_1d(&self, table: &[f32], u: f32) -> (f32, f32) {
        let (a, b) = (self.a as f32, self.b as f32);
        let count = table.len();
        let k = cdf_search(table, u);
        let lo = cdf_before(table, k);
        let mass = table[k] - lo;
        let width = (b - a) / count as f32;
        let t = ((u - lo) / mass).clamp(0.0, 1.0);
        let x = (a + (k as f32 + t) * width).clamp(a, b);
        (x, mass / width)
    }

    /// The density its f32 CDF realises.
    fn pdf_1d(&self, table: &[f32], x: f64) -> f64 {
        let (a, b) = (self.a, self.b);
        if x < a || x > b {
            return 0.0;
        }
        let width = (b - a) / table.len() as f64;
        let k = (((x - a) / width) as usize).min(table.len() - 1);
        (table[k] as f64 - cdf_before(table, k) as f64) / width
    }

    fn cdf(&self, table: &[f32], x: f64) -> Option<f64> {
        let width = (self.b - self.a) / table.len() as f64;
        let t = ((x - self.a) / width).clamp(0.0, table.len() as f64);
        let k = (t as usize).min(table.len() - 1);
        let before = cdf_before(table, k) as f64;
        Some(clamp_cdf(&self.domain(), x, before + (table[k] as f64 - before) * (t - k as f64)))
    }

    fn inverse_cdf_f64(&self, table: &[f32], u: f32) -> Option<f64> {
        let (a, b) = (self.a as f32 as f64, self.b as f32 as f64);
        let k = cdf_search(table, u);
        let lo = cdf_before(table, k) as f64;
        let mass = table[k] as f64 - lo;
        let t = ((u as f64 - lo) / mass).clamp(0.0, 1.0);
        Some(a + (k as f64 + t) * (b - a) / table.len() as f64)
    }
}
