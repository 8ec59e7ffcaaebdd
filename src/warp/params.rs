//! Building a [`Warp`] from named parameters (command line or scene file), with the reason
//! for every rejection.

use super::{Density, Function, TypedDensity, Warp};
use crate::snippet::{Role, Snippet};
use thiserror::Error;
use toml::{Table, Value};

#[derive(Debug, Error, PartialEq)]
pub enum WarpError {
    #[error("unknown distribution '{name}'; valid distributions: {valid}")]
    UnknownDistribution { name: String, valid: String },
    #[error("{distribution} has no parameter '{name}'; its parameters: {valid}")]
    UnknownParam { distribution: String, name: String, valid: String },
    #[error("{distribution}: parameter '{name}' {reason}")]
    BadParam { distribution: String, name: String, reason: String },
    #[error("tabulated: f(x) = {function} is {value:?} at x = {x:?}: a pdf must be finite and >= 0")]
    BadFunction { function: String, x: f64, value: f64 },
    #[error(
        "tabulated: f(x) = {function} is zero at every node of its bins on [a, b] = [{}, {}]: nothing to normalise",
        crate::numeric::shortest(*.a),
        crate::numeric::shortest(*.b)
    )]
    ZeroFunction { function: String, a: f64, b: f64 },
    #[error("typed: {0}")]
    Snippet(#[from] crate::snippet::SnippetError),
}

/// Bins of a typed density when none are given: fine enough for a smooth f to pass
/// chi-square at 10^6 samples.
pub const DEFAULT_TYPED_BINS: u32 = 4096;

/// The density a `typed` warp starts from when none is given.
pub const DEFAULT_TYPED_F: &str = "fn f(x: f32) -> f32 { return exp(-x * x); }";

/// One parameter of a distribution, as `warpscope list` shows it.
#[derive(Clone, Debug)]
pub struct ParamSpec {
    pub name: &'static str,
    pub default: &'static str,
    pub range: &'static str,
}

const fn param(name: &'static str, default: &'static str, range: &'static str) -> ParamSpec {
    ParamSpec { name, default, range }
}

/// Every distribution with its parameters and a one-line description.
pub fn distribution_specs() -> Vec<(&'static str, &'static str, Vec<ParamSpec>)> {
    vec![
        ("uniform", "p = 1/(b-a) on [a, b)", vec![param("a", "0", "finite"), param("b", "1", "finite, > a")]),
        (
            "exponential",
            "p = lambda exp(-lambda x), x = -log(1-xi)/lambda",
            vec![param("lambda", "1", "> 0")],
        ),
        (
            "linear",
            "p proportional to x on [a, b], x = sqrt(a^2 + xi (b^2 - a^2))",
            vec![
                param("a", "0", ">= 0"),
                param("b", "1", "> a"),
                param("normalized", "true", "false keeps p = 2x, x = sqrt(xi): the lecture's failure"),
            ],
        ),
        ("cosine", "p = cos x on [0, pi/2), x = asin(xi)", vec![]),
        (
            "discrete",
            "outcome k with probability w_k / sum w, by CDF search",
            vec![
                param("weights", "[1,1,1,1,1,1]", ">= 0, finite, not all zero, at most 65536"),
                param("first", "0", "value of the first outcome (1 for a die)"),
            ],
        ),
        (
            "tabulated",
            "piecewise-constant pdf from a built-in f on [a, b], by CDF search",
            vec![
                param("function", "gaussian", "gaussian, quarter-circle, cos, sin, sin2, x, x2, exp, step"),
                param("a", "-3", "finite"),
                param("b", "3", "> a"),
                param("bins", "1024", "1 to 1048576"),
            ],
        ),
        (
            "typed",
            "your own f as WGSL, tabulated on the GPU, normalised by c = int_a^b f, by CDF search",
            vec![
                param("f", DEFAULT_TYPED_F, "WGSL defining fn f(x: f32) -> f32, >= 0"),
                param("range", "[-3, 3]", "[a, b], finite, a < b"),
                param("bins", "4096", "1 to 1048576"),
            ],
        ),
        (
            "product",
            "independent X and Y, joint pdf p(x) p(y)",
            vec![
                param("x", "uniform", "a 1D continuous distribution (table: distribution + parameters)"),
                param("y", "uniform", "a 1D continuous distribution"),
            ],
        ),
        ("disk-polar", "uniform unit disk, r = sqrt(xi1), phi = 2 pi xi2", vec![]),
        ("disk-concentric", "uniform unit disk, Shirley-Chiu concentric map", vec![]),
        ("sphere", "uniform unit sphere, p = 1/(4 pi)", vec![]),
        ("hemisphere", "uniform hemisphere z >= 0, p = 1/(2 pi)", vec![]),
        ("cosine-hemisphere", "cosine-weighted hemisphere, p = cos(theta)/pi", vec![]),
    ]
}

/// Whether the GPU can hold `x` as it is meant: finite in f32, and zero or normal.
pub fn gpu_representable(x: f64) -> Result<(), String> {
    let y = x as f32;
    if !y.is_finite() {
        Err(format!("is {x:?}, beyond f32, where the GPU computes (largest about 3.4e38)"))
    } else if y != 0.0 && y.abs() < f32::MIN_POSITIVE || y == 0.0 && x != 0.0 {
        Err(format!("is {x:?}, below f32's normal range, where the GPU computes (smallest about 1.2e-38)"))
    } else {
        Ok(())
    }
}

struct Params<'a> {
    distribution: &'a str,
    table: &'a Table,
}

impl Params<'_> {
    fn bad(&self, name: &str, reason: impl Into<String>) -> WarpError {
        WarpError::BadParam {
            distribution: self.distribution.into(),
            name: name.into(),
            reason: reason.into(),
        }
    }

    fn number(&self, name: &str, default: f64) -> Result<f64, WarpError> {
        let x = match self.table.get(name) {
            None => default,
            Some(Value::Float(x)) => *x,
            Some(Value::Integer(i)) => *i as f64,
            Some(other) => return Err(self.bad(name, format!("must be a number, not {other}"))),
        };
        if !x.is_finite() {
            return Err(self.bad(name, format!("must be finite, not {x}")));
        }
        Ok(x)
    }

    /// A number the GPU holds as f32: finite there, and zero or normal (a subnormal
    /// lambda = 1e-45 would make 1/lambda infinite).
    fn gpu_number(&self, name: &str, default: f64) -> Result<f64, WarpError> {
        let x = self.number(name, default)?;
        gpu_representable(x).map_err(|reason| self.bad(name, reason))?;
        Ok(x)
    }

    /// A derived quantity the kernel computes in f32 (b - a, 1/lambda, b^2 - a^2): it must be
    /// finite and normal there.
    fn derived(&self, name: &str, what: &str, value: f32) -> Result<(), WarpError> {
        if value.is_finite() && value.abs() >= f32::MIN_POSITIVE {
            Ok(())
        } else {
            Err(self.bad(name, format!("gives {what} = {value} in f32, where the GPU computes; it must be finite and nonzero (about 1.2e-38 to 3.4e38 in size)")))
        }
    }

    fn boolean(&self, name: &str, default: bool) -> Result<bool, WarpError> {
        match self.table.get(name) {
            None => Ok(default),
            Some(Value::Boolean(b)) => Ok(*b),
            Some(Value::Integer(0)) => Ok(false),
            Some(Value::Integer(1)) => Ok(true),
            Some(other) => Err(self.bad(name, format!("must be true or false, not {other}"))),
        }
    }
}

impl Warp {
    /// Builds a warp from its distribution name and a table of parameters.
    pub fn from_params(distribution: &str, table: &Table) -> Result<Warp, WarpError> {
        let specs = distribution_specs();
        let Some((_, _, spec)) = specs.iter().find(|(name, _, _)| *name == distribution) else {
            let valid: Vec<&str> = specs.iter().map(|(n, _, _)| *n).collect();
            return Err(WarpError::UnknownDistribution {
                name: distribution.into(),
                valid: valid.join(", "),
            });
        };
        for key in table.keys() {
            if !spec.iter().any(|p| p.name == key) {
                let valid: Vec<&str> = spec.iter().map(|p| p.name).collect();
                return Err(WarpError::UnknownParam {
                    distribution: distribution.into(),
                    name: key.clone(),
                    valid: if valid.is_empty() { "none".into() } else { valid.join(", ") },
                });
            }
        }
        let p = Params { distribution, table };
        // Blamed on the end the user set, b unless only a was given.
        let ordered = |a: f64, b: f64| {
            let blamed = if table.contains_key("a") && !table.contains_key("b") { "a" } else { "b" };
            if b > a { Ok(()) } else { Err(p.bad(blamed, format!("needs a < b, got a = {a}, b = {b}"))) }
        };
        Ok(match distribution {
            "uniform" => {
                let (a, b) = (p.gpu_number("a", 0.0)?, p.gpu_number("b", 1.0)?);
                ordered(a, b)?;
                p.derived("b", "b - a", b as f32 - a as f32)?;
                Warp::Uniform { a, b }
            }
            "exponential" => {
                let lambda = p.gpu_number("lambda", 1.0)?;
                if lambda <= 0.0 {
                    return Err(p.bad("lambda", format!("must be > 0, got {lambda}")));
                }
                p.derived("lambda", "1/lambda", 1.0 / lambda as f32)?;
                // Figures draw out to 5/lambda.
                p.derived("lambda", "5/lambda", 5.0 / lambda as f32)?;
                Warp::Exponential { lambda }
            }
            "linear" => {
                let (a, b) = (p.gpu_number("a", 0.0)?, p.gpu_number("b", 1.0)?);
                if a < 0.0 {
                    return Err(p.bad("a", format!("must be >= 0 (p = x would be negative), got {a}")));
                }
                ordered(a, b)?;
                let (a32, b32) = (a as f32, b as f32);
                p.derived("b", "b^2 - a^2", b32 * b32 - a32 * a32)?;
                Warp::Linear { a, b, normalized: p.boolean("normalized", true)? }
            }
            "cosine" => Warp::Cosine,
            "discrete" => {
                let weights = match table.get("weights") {
                    None => vec![1.0; 6],
                    Some(Value::Array(items)) => items
                        .iter()
                        .map(|v| match v {
                            Value::Float(x) => Ok(*x),
                            Value::Integer(i) => Ok(*i as f64),
                            other => Err(p.bad("weights", format!("must hold numbers, not {other}"))),
                        })
                        .collect::<Result<Vec<f64>, _>>()?,
                    Some(other) => {
                        return Err(p.bad("weights", format!("must be a list of numbers, not {other}")));
                    }
                };
                if weights.is_empty() || weights.len() > 65536 {
                    return Err(
                        p.bad("weights", format!("must have 1 to 65536 entries, got {}", weights.len()))
                    );
                }
                if let Some((k, w)) = weights.iter().enumerate().find(|(_, w)| !w.is_finite() || **w < 0.0) {
                    return Err(
                        p.bad("weights", format!("entry {k} is {w}: weights must be finite and >= 0"))
                    );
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
                Warp::Discrete { weights, first }
            }
            "tabulated" => {
                let name = match table.get("function") {
                    None => "gaussian",
                    Some(Value::String(s)) => s.as_str(),
                    Some(other) => {
                        return Err(p.bad("function", format!("must be a name, not {other}")));
                    }
                };
                let function = Function::from_name(name).ok_or_else(|| {
                    let valid: Vec<&str> = Function::ALL.iter().map(|f| f.name()).collect();
                    p.bad("function", format!("'{name}' is unknown; valid: {}", valid.join(", ")))
                })?;
                let (a, b) = (p.gpu_number("a", -3.0)?, p.gpu_number("b", 3.0)?);
                ordered(a, b)?;
                p.derived("b", "b - a", b as f32 - a as f32)?;
                let bins = p.number("bins", 1024.0)?;
                if bins.fract() != 0.0 || !(1.0..=1_048_576.0).contains(&bins) {
                    return Err(
                        p.bad("bins", format!("must be a whole number from 1 to 1048576, got {bins}"))
                    );
                }
                super::tabulate(function, a, b, bins as u32)?;
                Warp::Tabulated { density: Density::Builtin(function), a, b, bins: bins as u32 }
            }
            "typed" => {
                let f = match table.get("f") {
                    None => DEFAULT_TYPED_F,
                    Some(Value::String(s)) => s.as_str(),
                    Some(other) => {
                        return Err(p.bad("f", format!("must be WGSL text, not {other}")));
                    }
                };
                let (a, b) = match table.get("range") {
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
                let bins = p.number("bins", DEFAULT_TYPED_BINS as f64)?;
                if bins.fract() != 0.0 || !(1.0..=1_048_576.0).contains(&bins) {
                    return Err(
                        p.bad("bins", format!("must be a whole number from 1 to 1048576, got {bins}"))
                    );
                }
                let f = Snippet::new(Role::Density, f)?;
                Warp::Tabulated {
                    density: Density::Typed(TypedDensity { f, tabulation: None }),
                    a,
                    b,
                    bins: bins as u32,
                }
            }
            "product" => {
                let axis = |name: &str| -> Result<Warp, WarpError> {
                    // An axis that names no distribution is the axis's error.
                    let named = |e: WarpError| match e {
                        WarpError::UnknownDistribution { name: d, valid } => {
                            p.bad(name, format!("names no distribution '{d}'; valid distributions: {valid}"))
                        }
                        other => other,
                    };
                    let warp = match table.get(name) {
                        None => Warp::Uniform { a: 0.0, b: 1.0 },
                        Some(Value::String(d)) => Warp::from_params(d, &Table::new()).map_err(named)?,
                        Some(Value::Table(t)) => {
                            let mut t = t.clone();
                            let d = match t.remove("distribution") {
                                Some(Value::String(d)) => d,
                                _ => return Err(p.bad(name, "needs distribution = \"...\"")),
                            };
                            // A component's error names it: x.lambda, not lambda.
                            Warp::from_params(&d, &t).map_err(|e| match e {
                                WarpError::BadParam { name: inner, reason, .. } => WarpError::BadParam {
                                    distribution: format!("product ({name} = {d})"),
                                    name: format!("{name}.{inner}"),
                                    reason,
                                },
                                WarpError::UnknownParam { name: inner, valid, .. } => {
                                    WarpError::UnknownParam {
                                        distribution: format!("product ({name} = {d})"),
                                        name: format!("{name}.{inner}"),
                                        valid,
                                    }
                                }
                                other => named(other),
                            })?
                        }
                        Some(other) => {
                            return Err(p.bad(name, format!("must name a distribution, not {other}")));
                        }
                    };
                    match warp {
                        Warp::Uniform { .. }
                        | Warp::Exponential { .. }
                        | Warp::Linear { .. }
                        | Warp::Cosine => Ok(warp),
                        other => Err(p.bad(
                            name,
                            format!("must be uniform, exponential, linear or cosine, not {}", other.name()),
                        )),
                    }
                };
                Warp::Product(Box::new(axis("x")?), Box::new(axis("y")?))
            }
            "disk-polar" => Warp::DiskPolar,
            "disk-concentric" => Warp::DiskConcentric,
            "sphere" => Warp::Sphere,
            "hemisphere" => Warp::Hemisphere,
            "cosine-hemisphere" => Warp::CosineHemisphere,
            _ => unreachable!("every listed distribution is handled"),
        })
    }

    /// Builds a warp from `name=value` pairs as typed on the command line. Values parse as
    /// TOML (numbers, booleans, lists such as `[1,1,5]`), or as bare words and comma lists;
    /// dotted names (`x.lambda=2`) reach a product's axes.
    ///
    /// ```
    /// use warpscope::warp::{Warp, warps};
    /// let warp = Warp::from_cli("linear", &["a=2".into(), "b=4".into()]).unwrap();
    /// // The lecture's normalised inverse on [2, 4]: 2 sqrt(3 xi + 1).
    /// let x = warps::sample(&warp, &[], [0.5, 0.0, 0.0])[0];
    /// assert!((x - 2.0 * (3.0f32 * 0.5 + 1.0).sqrt()).abs() < 1e-6);
    /// assert!(Warp::from_cli("exponential", &["lambda=-1".into()]).is_err());
    /// ```
    pub fn from_cli(distribution: &str, pairs: &[String]) -> Result<Warp, WarpError> {
        let mut table = Table::new();
        for pair in pairs {
            let named = |(name, _): &(&str, &str)| {
                let name = name.trim();
                !name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric() || "_.-".contains(c))
            };
            let Some((name, text)) = pair.split_once('=').filter(named) else {
                return Err(WarpError::BadParam {
                    distribution: distribution.into(),
                    name: pair.clone(),
                    reason: "must be written name=value, the name of letters, digits, _, - and .".into(),
                });
            };
            // WGSL is taken verbatim (its commas are not list separators).
            let value = if WGSL_PARAMS.contains(&name.trim().rsplit('.').next().unwrap_or_default()) {
                Value::String(text.to_string())
            } else {
                parse_cli_value(text.trim())
            };
            let mut path: Vec<&str> = name.trim().split('.').collect();
            let last = path.pop().unwrap_or_default();
            let mut slot = &mut table;
            for key in path {
                let entry = slot.entry(key.to_string()).or_insert_with(|| Value::Table(Table::new()));
                if let Value::String(d) = entry {
                    let mut t = Table::new();
                    t.insert("distribution".into(), Value::String(d.clone()));
                    *entry = Value::Table(t);
                }
                let Value::Table(t) = entry else {
                    return Err(WarpError::BadParam {
                        distribution: distribution.into(),
                        name: name.trim().into(),
                        reason: format!(
                            "cannot be set: '{key}' holds a value, not a distribution with parameters"
                        ),
                    });
                };
                slot = t;
            }
            match (slot.get_mut(last), value) {
                (Some(Value::Table(t)), Value::String(d)) => {
                    t.insert("distribution".into(), Value::String(d));
                }
                (_, value) => {
                    slot.insert(last.to_string(), value);
                }
            }
        }
        // An error about the head of a dotted name (x of x.a) names the pair as typed.
        let dotted = |head: &str| {
            pairs.iter().find(|p| p.split_once('.').is_some_and(|(h, _)| h.trim() == head)).cloned()
        };
        Warp::from_params(distribution, &table).map_err(|e| match e {
            WarpError::UnknownParam { distribution, name, valid } => {
                let name = dotted(&name)
                    .and_then(|p| p.split_once('=').map(|(k, _)| k.trim().to_string()))
                    .unwrap_or(name);
                WarpError::UnknownParam { distribution, name, valid }
            }
            WarpError::BadParam { distribution, name, reason } if dotted(&name).is_some() => {
                let given = dotted(&name).unwrap_or_default();
                WarpError::BadParam { distribution, name, reason: format!("{reason} (given '{given}')") }
            }
            other => other,
        })
    }
}

impl Warp {
    /// The warp as a scene file's [warp] table, which [`Warp::from_params`] reads back.
    pub fn to_table(&self) -> Table {
        let mut t = Table::new();
        t.insert("distribution".into(), Value::String(self.name().into()));
        let mut put = |k: &str, v: Value| {
            t.insert(k.into(), v);
        };
        match self {
            Warp::Uniform { a, b } => {
                put("a", Value::Float(*a));
                put("b", Value::Float(*b));
            }
            Warp::Exponential { lambda } => put("lambda", Value::Float(*lambda)),
            Warp::Linear { a, b, normalized } => {
                put("a", Value::Float(*a));
                put("b", Value::Float(*b));
                put("normalized", Value::Boolean(*normalized));
            }
            Warp::Discrete { weights, first } => {
                put("weights", Value::Array(weights.iter().map(|w| Value::Float(*w)).collect()));
                put("first", Value::Float(*first));
            }
            Warp::Tabulated { density: Density::Builtin(f), a, b, bins } => {
                put("function", Value::String(f.name().into()));
                put("a", Value::Float(*a));
                put("b", Value::Float(*b));
                put("bins", Value::Integer(*bins as i64));
            }
            Warp::Tabulated { density: Density::Typed(pdf), a, b, bins } => {
                put("f", Value::String(pdf.f.source.clone()));
                put("range", Value::Array(vec![Value::Float(*a), Value::Float(*b)]));
                put("bins", Value::Integer(*bins as i64));
            }
            Warp::Product(x, y) => {
                put("x", Value::Table(x.to_table()));
                put("y", Value::Table(y.to_table()));
            }
            Warp::Cosine
            | Warp::DiskPolar
            | Warp::DiskConcentric
            | Warp::Sphere
            | Warp::Hemisphere
            | Warp::CosineHemisphere => {}
        }
        t
    }
}

/// Parameters whose values are WGSL text.
pub const WGSL_PARAMS: &[&str] = &["f"];

fn parse_cli_value(text: &str) -> Value {
    if let Ok(t) = format!("v = {text}").parse::<Table>()
        && let Some(v) = t.get("v")
    {
        return v.clone();
    }
    if text.contains(',') {
        let items: Vec<Value> = text.split(',').map(|s| parse_cli_value(s.trim())).collect();
        return Value::Array(items);
    }
    match text.to_ascii_lowercase().as_str() {
        "nan" => Value::Float(f64::NAN),
        "inf" | "+inf" => Value::Float(f64::INFINITY),
        "-inf" => Value::Float(f64::NEG_INFINITY),
        _ => Value::String(text.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cli(d: &str, pairs: &[&str]) -> Result<Warp, WarpError> {
        let pairs: Vec<String> = pairs.iter().map(|s| s.to_string()).collect();
        Warp::from_cli(d, &pairs)
    }

    #[test]
    fn parses_the_lecture_examples() {
        assert_eq!(cli("exponential", &["lambda=2"]), Ok(Warp::Exponential { lambda: 2.0 }));
        assert_eq!(cli("linear", &["a=2", "b=4"]), Ok(Warp::Linear { a: 2.0, b: 4.0, normalized: true }));
        assert_eq!(
            cli("discrete", &["weights=1,1,1,1,1,5", "first=1"]),
            Ok(Warp::Discrete { weights: vec![1.0, 1.0, 1.0, 1.0, 1.0, 5.0], first: 1.0 })
        );
        assert_eq!(
            cli("product", &["x=uniform", "y=cosine"]),
            Ok(Warp::Product(Box::new(Warp::Uniform { a: 0.0, b: 1.0 }), Box::new(Warp::Cosine)))
        );
        assert_eq!(
            cli("product", &["x=exponential", "x.lambda=3"]),
            Ok(Warp::Product(
                Box::new(Warp::Exponential { lambda: 3.0 }),
                Box::new(Warp::Uniform { a: 0.0, b: 1.0 })
            ))
        );
    }

    #[test]
    fn rejects_bad_values_with_reasons() {
        let err = |d, p: &[&str]| cli(d, p).unwrap_err().to_string();
        assert!(err("exponential", &["lambda=0"]).contains("must be > 0"));
        assert!(err("exponential", &["lambda=-1"]).contains("must be > 0"));
        assert!(err("exponential", &["lambda=nan"]).contains("finite"));
        assert!(err("exponential", &["rate=2"]).contains("its parameters: lambda"));
        assert!(err("uniform", &["a=2", "b=1"]).contains("needs a < b"));
        assert!(err("linear", &["a=3", "b=3"]).contains("needs a < b"));
        assert!(err("discrete", &["weights=1,-1"]).contains("entry 1 is -1"));
        assert!(err("discrete", &["weights=0,0,0"]).contains("all zero"));
        assert!(err("gamma", &[]).contains("valid distributions: uniform, exponential"));
        assert!(err("tabulated", &["function=x", "a=-1", "b=1"]).contains("at x = -"));
        assert!(err("product", &["x=sphere"]).contains("must be uniform"));
    }
}
