//! Warps: the distributions warpscope samples by inversion, their parameters, domains,
//! and the WGSL that draws them. Formulas live in `shaders/lib/warps.wgsl`; `warps` is their
//! CPU twin for tests and statistics.

pub mod functions;
pub mod gpu_params;
mod params;
pub mod warps;

pub use functions::Function;
pub use params::{
    DEFAULT_TYPED_BINS, DEFAULT_TYPED_F, ParamSpec, WGSL_PARAMS, WarpError, distribution_specs,
    gpu_representable,
};

use crate::snippet::Snippet;
use std::f64::consts::PI;
use std::sync::Arc;

/// A validated warp with its parameters.
#[derive(Clone, Debug, PartialEq)]
pub enum Warp {
    Uniform {
        a: f64,
        b: f64,
    },
    Exponential {
        lambda: f64,
    },
    /// p(x) proportional to x on [a, b]; `normalized = false` is the lecture's failure.
    Linear {
        a: f64,
        b: f64,
        normalized: bool,
    },
    Cosine,
    Discrete {
        weights: Vec<f64>,
        first: f64,
    },
    Tabulated {
        density: Density,
        a: f64,
        b: f64,
        bins: u32,
    },
    Product(Box<Warp>, Box<Warp>),
    DiskPolar,
    DiskConcentric,
    Sphere,
    Hemisphere,
    CosineHemisphere,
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

/// Where a warp's samples live, and how the statistical tests chart it into cells.
#[derive(Clone, Debug, PartialEq)]
pub enum Domain {
    Interval {
        lo: f64,
        hi: f64,
    },
    /// [lo, inf): charted by u = t / (1 + t), t = (x - lo) / scale.
    HalfLine {
        lo: f64,
        scale: f64,
    },
    /// Outcomes first, first + 1, ..., first + count - 1.
    Discrete {
        first: f64,
        count: usize,
    },
    Rect(Box<Domain>, Box<Domain>),
    Disk,
    Sphere,
    Hemisphere,
}

impl Domain {
    /// The 1D range drawn in figures (half-lines cut where the tail is negligible).
    pub fn display_range(&self) -> (f64, f64) {
        match self {
            Domain::Interval { lo, hi } => (*lo, *hi),
            Domain::HalfLine { lo, scale } => (*lo, lo + 5.0 * scale),
            Domain::Discrete { first, count } => (first - 0.5, first + *count as f64 - 0.5),
            Domain::Rect(x, _) => x.display_range(),
            Domain::Disk | Domain::Sphere | Domain::Hemisphere => (-1.0, 1.0),
        }
    }

    /// Closed bounds of a 1D domain.
    pub fn bounds(&self) -> (f64, f64) {
        match self {
            Domain::Interval { lo, hi } => (*lo, *hi),
            Domain::HalfLine { lo, .. } => (*lo, f64::INFINITY),
            Domain::Discrete { first, count } => (*first, first + *count as f64 - 1.0),
            _ => (f64::NEG_INFINITY, f64::INFINITY),
        }
    }
}

impl Warp {
    pub fn name(&self) -> &'static str {
        match self {
            Warp::Uniform { .. } => "uniform",
            Warp::Exponential { .. } => "exponential",
            Warp::Linear { .. } => "linear",
            Warp::Cosine => "cosine",
            Warp::Discrete { .. } => "discrete",
            Warp::Tabulated { density: Density::Typed(_), .. } => "typed",
            Warp::Tabulated { .. } => "tabulated",
            Warp::Product(..) => "product",
            Warp::DiskPolar => "disk-polar",
            Warp::DiskConcentric => "disk-concentric",
            Warp::Sphere => "sphere",
            Warp::Hemisphere => "hemisphere",
            Warp::CosineHemisphere => "cosine-hemisphere",
        }
    }

    /// Parameters as a user would type them back, e.g. `lambda=2`.
    pub fn describe(&self) -> String {
        let num = |x: f64| format!("{x}");
        match self {
            Warp::Uniform { a, b } => format!("uniform(a={}, b={})", num(*a), num(*b)),
            Warp::Exponential { lambda } => format!("exponential(lambda={})", num(*lambda)),
            Warp::Linear { a, b, normalized } => format!(
                "linear(a={}, b={}{})",
                num(*a),
                num(*b),
                if *normalized { "" } else { ", unnormalized" }
            ),
            Warp::Cosine => "cosine".into(),
            Warp::Discrete { weights, first } => {
                let w: Vec<String> = weights.iter().map(|w| num(*w)).collect();
                format!("discrete(weights=[{}], first={})", w.join(","), num(*first))
            }
            Warp::Tabulated { density: Density::Typed(t), a, b, bins } => format!(
                "typed({} on [{}, {}], {} bins{})",
                crate::snippet::one_line(&t.f.source, 60),
                num(*a),
                num(*b),
                bins,
                t.tabulation.as_ref().map(|t| format!(", c = {:.6}", t.c)).unwrap_or_default()
            ),
            Warp::Tabulated { density, a, b, bins } => {
                format!("tabulated({} on [{}, {}], {} bins)", density.formula(), num(*a), num(*b), bins)
            }
            Warp::Product(x, y) => format!("product(x={}, y={})", x.describe(), y.describe()),
            other => other.name().into(),
        }
    }

    /// A short form for chart legends: [`Warp::describe`], with a typed f cut short.
    pub fn label(&self) -> String {
        match self {
            Warp::Tabulated { density: Density::Typed(t), a, b, .. } => {
                format!("typed({} on [{a}, {b}])", crate::snippet::short_form(&t.f.source))
            }
            other => other.describe(),
        }
    }

    /// Dimension of the samples (1, 2 or 3).
    pub fn dims(&self) -> u32 {
        match self {
            Warp::Product(..) | Warp::DiskPolar | Warp::DiskConcentric => 2,
            Warp::Sphere | Warp::Hemisphere | Warp::CosineHemisphere => 3,
            _ => 1,
        }
    }

    /// Dimension of the canonical points it consumes.
    pub fn canonical_dims(&self) -> u32 {
        if self.dims() == 1 { 1 } else { 2 }
    }

    pub fn is_1d(&self) -> bool {
        self.dims() == 1
    }

    pub fn domain(&self) -> Domain {
        match self {
            Warp::Uniform { a, b } => Domain::Interval { lo: *a, hi: *b },
            Warp::Exponential { lambda } => Domain::HalfLine { lo: 0.0, scale: 1.0 / lambda },
            Warp::Linear { a, b, .. } => Domain::Interval { lo: *a, hi: *b },
            Warp::Cosine => Domain::Interval { lo: 0.0, hi: PI / 2.0 },
            Warp::Discrete { weights, first } => Domain::Discrete { first: *first, count: weights.len() },
            Warp::Tabulated { a, b, .. } => Domain::Interval { lo: *a, hi: *b },
            Warp::Product(x, y) => Domain::Rect(Box::new(x.domain()), Box::new(y.domain())),
            Warp::DiskPolar | Warp::DiskConcentric => Domain::Disk,
            Warp::Sphere => Domain::Sphere,
            Warp::Hemisphere | Warp::CosineHemisphere => Domain::Hemisphere,
        }
    }

    /// A typed density of this warp (or of a component) that is not tabulated yet: its
    /// source, for the message that says so.
    pub fn untabulated(&self) -> Option<&Snippet> {
        match self {
            Warp::Tabulated { density: Density::Typed(t), .. } if t.tabulation.is_none() => Some(&t.f),
            Warp::Product(x, y) => x.untabulated().or_else(|| y.untabulated()),
            _ => None,
        }
    }

    /// The CDF table a discrete or tabulated warp searches (f32, last entry exactly 1); None
    /// for other warps and for a typed density not tabulated yet.
    pub fn table(&self) -> Option<Vec<f32>> {
        let masses: Vec<f64> = match self {
            Warp::Discrete { weights, .. } => weights.clone(),
            Warp::Tabulated { density: Density::Builtin(f), a, b, bins } => {
                tabulate(*f, *a, *b, *bins).ok()?
            }
            Warp::Tabulated { density: Density::Typed(t), .. } => t.tabulation.as_ref()?.masses.clone(),
            _ => return None,
        };
        let total: f64 = masses.iter().sum();
        let mut running = 0.0;
        let mut cdf: Vec<f32> = masses
            .iter()
            .map(|m| {
                running += m;
                (running / total) as f32
            })
            .collect();
        // Entries after the last non-zero mass, and the last one, are exactly 1.
        let last_nonzero = masses.iter().rposition(|m| *m > 0.0).unwrap_or(0);
        for c in &mut cdf[last_nonzero..] {
            *c = 1.0;
        }
        Some(cdf)
    }

    /// The generated `fn warp(u: vec3<f32>) -> vec4<f32>` returning (x, y, z, pdf).
    pub fn wgsl_warp_fn(&self) -> String {
        let body = match self {
            Warp::Product(x, y) => {
                let (sx, vx) = x.wgsl_1d("u.x", "warp_params.x", "wx");
                let (sy, vy) = y.wgsl_1d("u.y", "warp_params.y", "wy");
                format!("{sx}{sy}    return vec4<f32>({vx}.x, {vy}.x, 0.0, {vx}.y * {vy}.y);\n")
            }
            Warp::DiskPolar => "    let d = disk_polar_sample(u.xy);\n    return vec4<f32>(d, 0.0, disk_pdf(d));\n".into(),
            Warp::DiskConcentric => {
                "    let d = disk_concentric_sample(u.xy);\n    return vec4<f32>(d, 0.0, disk_pdf(d));\n".into()
            }
            Warp::Sphere => "    return vec4<f32>(sphere_sample(u.xy), sphere_pdf());\n".into(),
            Warp::Hemisphere => "    let w = hemisphere_sample(u.xy);\n    return vec4<f32>(w, hemisphere_pdf(w));\n".into(),
            Warp::CosineHemisphere => {
                "    let w = cosine_hemisphere_sample(u.xy);\n    return vec4<f32>(w, cosine_hemisphere_pdf(w));\n".into()
            }
            one_d => {
                let (s, v) = one_d.wgsl_1d("u.x", "warp_params.x", "wx");
                format!("{s}    return vec4<f32>({v}.x, u.x, 0.0, {v}.y);\n")
            }
        };
        format!("fn warp(u: vec3<f32>) -> vec4<f32> {{\n{body}}}\n")
    }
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
