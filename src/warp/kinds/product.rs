//! Independent X and Y: the joint pdf p(x) p(y), each axis a 1D continuous warp of its
//! own canonical coordinate. Composed from its axes' WGSL and CPU twins.

use crate::warp::kind::{Registration, WarpKind};
use crate::warp::params::{ParamSpec, Params, param};
use crate::warp::{Domain, Warp, WarpError, gpu_params::WarpParams};
use toml::{Table, Value};

#[derive(Clone, Debug, PartialEq)]
pub struct Product {
    pub x: Box<Warp>,
    pub y: Box<Warp>,
}

pub const REGISTRATIONS: &[Registration] = &[Registration {
    name: "product",
    summary: "independent X and Y, joint pdf p(x) p(y)",
    params: &[
        param("x", "uniform", "a 1D continuous distribution (table: distribution + parameters)"),
        param("y", "uniform", "a 1D continuous distribution"),
    ] as &[ParamSpec],
    parse,
}];

fn parse(p: &Params) -> Result<Warp, WarpError> {
    let axis = |name: &str| -> Result<Warp, WarpError> {
        // An axis that names no distribution is the axis's error.
        let named = |e: WarpError| match e {
            WarpError::UnknownDistribution { name: d, valid } => {
                p.bad(name, format!("names no distribution '{d}'; valid distributions: {valid}"))
            }
            other => other,
        };
        let warp = match p.get(name) {
            None => Warp::Uniform(super::uniform::Uniform { a: 0.0, b: 1.0 }),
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
                    WarpError::UnknownParam { name: inner, valid, .. } => WarpError::UnknownParam {
                        distribution: format!("product ({name} = {d})"),
                        name: format!("{name}.{inner}"),
                        valid,
                    },
                    other => named(other),
                })?
            }
            Some(other) => return Err(p.bad(name, format!("must name a distribution, not {other}"))),
        };
        // An axis draws from its own coordinate of a closed form: no table, no second axis.
        if warp.is_1d() && !warp.kind().searches_table() {
            Ok(warp)
        } else {
            Err(p.bad(name, format!("must be uniform, exponential, linear or cosine, not {}", warp.name())))
        }
    };
    Ok(Warp::Product(Product { x: Box::new(axis("x")?), y: Box::new(axis("y")?) }))
}

impl Product {
    fn axes(&self) -> [&Warp; 2] {
        [&self.x, &self.y]
    }
}

impl WarpKind for Product {
    fn name(&self) -> &'static str {
        "product"
    }

    fn describe(&self) -> String {
        format!("product(x={}, y={})", self.x.describe(), self.y.describe())
    }

    fn write_params(&self, table: &mut Table) {
        table.insert("x".into(), Value::Table(self.x.to_table()));
        table.insert("y".into(), Value::Table(self.y.to_table()));
    }

    fn param_text(&self, name: &str) -> Option<String> {
        match name {
            "x" => Some(self.x.name().to_string()),
            "y" => Some(self.y.name().to_string()),
            _ => None,
        }
    }

    fn dims(&self) -> u32 {
        2
    }

    fn domain(&self) -> Domain {
        Domain::Rect(Box::new(self.x.domain()), Box::new(self.y.domain()))
    }

    fn untabulated(&self) -> Option<&crate::snippet::Snippet> {
        self.x.untabulated().or_else(|| self.y.untabulated())
    }

    fn wgsl_imports(&self) -> Vec<&'static str> {
        self.axes().iter().flat_map(|w| w.kind().wgsl_imports()).collect()
    }

    fn gpu_params(&self) -> WarpParams {
        WarpParams { x: self.x.kind().gpu_slot(), y: self.y.kind().gpu_slot() }
    }

    fn wgsl_body(&self) -> String {
        let one_d = "a product's axes are 1D";
        let (sx, vx) = self.x.kind().wgsl_1d("u.x", "warp_params.x", "wx").expect(one_d);
        let (sy, vy) = self.y.kind().wgsl_1d("u.y", "warp_params.y", "wy").expect(one_d);
        format!("{sx}{sy}    return vec4<f32>({vx}.x, {vy}.x, 0.0, {vx}.y * {vy}.y);\n")
    }

    fn sample(&self, table: &[f32], u: [f32; 3]) -> [f32; 4] {
        let (sx, px) = self.x.kind().sample_1d(table, u[0]);
        let (sy, py) = self.y.kind().sample_1d(table, u[1]);
        [sx, sy, 0.0, px * py]
    }

    fn pdf(&self, table: &[f32], p: [f64; 3]) -> f64 {
        self.x.kind().pdf_1d(table, p[0]) * self.y.kind().pdf_1d(table, p[1])
    }

    fn canonical_of(&self, table: &[f32], p: [f64; 3]) -> Option<[f64; 2]> {
        Some([self.x.kind().cdf(table, p[0])?, self.y.kind().cdf(table, p[1])?])
    }
}
