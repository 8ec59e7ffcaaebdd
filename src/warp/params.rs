//! Building a [`Warp`] from named parameters (command line or scene file), with the reason
//! for every rejection.

use super::Warp;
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

pub(crate) const fn param(name: &'static str, default: &'static str, range: &'static str) -> ParamSpec {
    ParamSpec { name, default, range }
}

/// Every distribution with its parameters and a one-line description.
pub fn distribution_specs() -> Vec<(&'static str, &'static str, Vec<ParamSpec>)> {
    super::registrations().map(|r| (r.name, r.summary, r.params.to_vec())).collect()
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

/// A warp's parameters as given, with the checks its registration's `parse` reads them by.
pub struct Params<'a> {
    distribution: &'a str,
    table: &'a Table,
}

impl Params<'_> {
    /// The value given for `name`, if any.
    pub fn get(&self, name: &str) -> Option<&Value> {
        self.table.get(name)
    }

    /// a < b, blamed on the end the user set (b unless only a was given).
    pub fn ordered(&self, a: f64, b: f64) -> Result<(), WarpError> {
        let blamed = if self.table.contains_key("a") && !self.table.contains_key("b") { "a" } else { "b" };
        if b > a { Ok(()) } else { Err(self.bad(blamed, format!("needs a < b, got a = {a}, b = {b}"))) }
    }

    pub fn bad(&self, name: &str, reason: impl Into<String>) -> WarpError {
        WarpError::BadParam {
            distribution: self.distribution.into(),
            name: name.into(),
            reason: reason.into(),
        }
    }

    pub fn number(&self, name: &str, default: f64) -> Result<f64, WarpError> {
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
    pub fn gpu_number(&self, name: &str, default: f64) -> Result<f64, WarpError> {
        let x = self.number(name, default)?;
        gpu_representable(x).map_err(|reason| self.bad(name, reason))?;
        Ok(x)
    }

    /// A derived quantity the kernel computes in f32 (b - a, 1/lambda, b^2 - a^2): it must be
    /// finite and normal there.
    pub fn derived(&self, name: &str, what: &str, value: f32) -> Result<(), WarpError> {
        if value.is_finite() && value.abs() >= f32::MIN_POSITIVE {
            Ok(())
        } else {
            Err(self.bad(name, format!("gives {what} = {value} in f32, where the GPU computes; it must be finite and nonzero (about 1.2e-38 to 3.4e38 in size)")))
        }
    }

    pub fn boolean(&self, name: &str, default: bool) -> Result<bool, WarpError> {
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
        let Some(registration) = super::registrations().find(|r| r.name == distribution) else {
            let valid: Vec<&str> = super::registrations().map(|r| r.name).collect();
            return Err(WarpError::UnknownDistribution {
                name: distribution.into(),
                valid: valid.join(", "),
            });
        };
        for key in table.keys() {
            if !registration.params.iter().any(|p| p.name == key) {
                let valid: Vec<&str> = registration.params.iter().map(|p| p.name).collect();
                return Err(WarpError::UnknownParam {
                    distribution: distribution.into(),
                    name: key.clone(),
                    valid: if valid.is_empty() { "none".into() } else { valid.join(", ") },
                });
            }
        }
        (registration.parse)(&Params { distribution, table })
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
        self.kind().write_params(&mut t);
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
    use crate::warp::{Cosine, Discrete, Exponential, Linear, Uniform};

    fn cli(d: &str, pairs: &[&str]) -> Result<Warp, WarpError> {
        let pairs: Vec<String> = pairs.iter().map(|s| s.to_string()).collect();
        Warp::from_cli(d, &pairs)
    }

    #[test]
    fn parses_the_lecture_examples() {
        assert_eq!(cli("exponential", &["lambda=2"]), Ok(Warp::Exponential(Exponential { lambda: 2.0 })));
        assert_eq!(
            cli("linear", &["a=2", "b=4"]),
            Ok(Warp::Linear(Linear { a: 2.0, b: 4.0, normalized: true }))
        );
        assert_eq!(
            cli("discrete", &["weights=1,1,1,1,1,5", "first=1"]),
            Ok(Warp::Discrete(Discrete { weights: vec![1.0, 1.0, 1.0, 1.0, 1.0, 5.0], first: 1.0 }))
        );
        assert_eq!(
            cli("product", &["x=uniform", "y=cosine"]),
            Ok(Warp::product(Warp::Uniform(Uniform { a: 0.0, b: 1.0 }), Warp::Cosine(Cosine)))
        );
        assert_eq!(
            cli("product", &["x=exponential", "x.lambda=3"]),
            Ok(Warp::product(
                Warp::Exponential(Exponential { lambda: 3.0 }),
                Warp::Uniform(Uniform { a: 0.0, b: 1.0 })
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
