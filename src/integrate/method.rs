//! Integration methods: an estimator (uniform or importance-sampled Monte Carlo, or a
//! quadrature rule), the pdf it samples, and the sampler behind it; and the WGSL
//! `point_value` each one generates.

use super::integrands::{Integrand, IntegrationDomain};
use crate::sampling::Sampler;
use crate::warp::{Discrete, Hemisphere, Uniform};
use crate::warp::{Domain, Warp};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// The body of `point_value` for a rule on [0, 1]: node `index` of a 1D rule (64-bit).
fn rule_on_the_unit_interval(f: &str) -> String {
    format!(
        "    let q = quadrature_node_1d(index);\n    var out: PointValue;\n    out.value = {f}(q.x);\n    \
         out.weight = q.y;\n    return out;\n"
    )
}

/// Where a kernel for an integrand on a cube takes the cube's dimension from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CubeDimension {
    /// Written into the kernel, which the driver can fold: one pipeline a dimension.
    Compiled,
    /// Read from the kernel's parameters: one pipeline for every dimension (a chart of
    /// error against dimension compiles one kernel a method, not one a dimension).
    Parameter,
}

impl CubeDimension {
    /// Dimensions a kernel is written out for; past them it reads its dimension. Written
    /// out, a kernel's body grows with d (four samples a trip, each d coordinates), and
    /// SwiftShader's compiler, a browser's software WebGPU, takes superlinearly long for it:
    /// the midpoint rule's kernel compiled in 0.5 s in 2D, 2.5 s in 3D and not within 40 s in
    /// 4D; independent samples' in 1.7 s in 4D, 20 s in 5D, and in 6D not before the
    /// browser's GPU process, past 5 GB, lost the device. On llvmpipe the kernel written out
    /// runs 1.5 to 7 times as fast as the one that reads d.
    pub const MOST_WRITTEN_OUT: u32 = 3;

    /// Where `method`'s kernel takes its cube's dimension from.
    pub fn of(method: &Method) -> CubeDimension {
        if method.has_any_dimension() && method.dims() > Self::MOST_WRITTEN_OUT {
            CubeDimension::Parameter
        } else {
            CubeDimension::Compiled
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Estimator {
    /// Vol(D)/N sum f(X_i), X uniform on D.
    Uniform,
    /// 1/N sum f(X_i)/p(X_i), X drawn from a warp's pdf.
    Importance,
    /// Vol(D)/N sum f(X_i) with X drawn from a warp's pdf that is not uniform: the
    /// lecture's mistake, biased, kept to show it (its figure says so).
    Naive,
    /// Left Riemann sum on a regular grid, N^d points.
    Left,
    /// Midpoint rule on a regular grid.
    Midpoint,
    /// Trapezoid rule on a regular grid (N nodes per axis, ends included).
    Trapezoid,
}

impl Estimator {
    pub fn name(self) -> &'static str {
        match self {
            Estimator::Uniform => "uniform",
            Estimator::Importance => "importance",
            Estimator::Naive => "naive",
            Estimator::Left => "left",
            Estimator::Midpoint => "midpoint",
            Estimator::Trapezoid => "trapezoid",
        }
    }

    pub fn is_quadrature(self) -> bool {
        matches!(self, Estimator::Left | Estimator::Midpoint | Estimator::Trapezoid)
    }

    /// The `rule` the kernel's quadrature_node reads.
    pub fn rule(self) -> u32 {
        match self {
            Estimator::Left => 0,
            Estimator::Trapezoid => 2,
            _ => 1,
        }
    }
}

/// A fully specified way to estimate an integral.
#[derive(Clone, Debug, PartialEq)]
pub struct Method {
    pub integrand: Integrand,
    pub estimator: Estimator,
    /// The density sampled (Monte Carlo); None for quadrature and uniform cubes.
    pub pdf: Option<Warp>,
    /// Deliberate mistakes: the pdf the estimator divides by is `pdf_scale` times the true one.
    pub pdf_scale: f64,
    pub sampler: Sampler,
}

/// Why the pieces of a method do not fit, in the words of the domain (the command line
/// and the panel add their flag or field names).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MethodError {
    #[error("the pdf scale must be finite and > 0, got {0}")]
    PdfScale(f64),
    #[error("the pdf scale {0:?} is outside 1e-6 to 1e6, where (f/p / scale)^2 stays within f32")]
    PdfScaleRange(f64),
    #[error("the {0} rule samples a grid and takes no pdf")]
    RuleTakesNoPdf(&'static str),
    #[error("the {0} rule works on intervals and cubes, not the hemisphere")]
    RuleOnHemisphere(&'static str),
    #[error(
        "the uniform estimator samples D uniformly and takes no pdf; importance sampling draws from the {0} pdf"
    )]
    UniformTakesNoPdf(&'static str),
    #[error("the {0} estimator needs a pdf to draw from")]
    ImportanceNeedsPdf(&'static str),
    #[error("a {pdf} pdf cannot sample {integrand}: it needs a {needs} warp")]
    PdfDoesNotFit { pdf: &'static str, integrand: &'static str, needs: String },
    #[error("a discrete pdf has no density to divide by")]
    DiscretePdf,
    #[error("the {sampler} sampler has at most {max} dimensions")]
    TooManyDimensions { sampler: &'static str, max: u32 },
}

impl Method {
    /// This method ready to run on `gpu`: a typed integrand scanned, a typed pdf tabulated.
    pub async fn realised(&self, gpu: &crate::gpu::Gpu) -> Result<Method, crate::typed::TypedError> {
        let pdf = match &self.pdf {
            Some(w) => Some(crate::typed::pdf::tabulated_async(gpu, w).await?),
            None => None,
        };
        Ok(Method { integrand: self.integrand.realised(gpu).await?, pdf, ..self.clone() })
    }

    /// Checks that the pieces fit, choosing the uniform pdf where none is given.
    pub fn new(
        integrand: Integrand,
        estimator: Estimator,
        pdf: Option<Warp>,
        sampler: Sampler,
        pdf_scale: f64,
    ) -> Result<Method, MethodError> {
        if !(pdf_scale.is_finite() && pdf_scale > 0.0) {
            return Err(MethodError::PdfScale(pdf_scale));
        }
        // f/p is divided by the scale and squared in f32: 1e6 either way leaves f/p room.
        if !(1e-6..=1e6).contains(&pdf_scale) {
            return Err(MethodError::PdfScaleRange(pdf_scale));
        }
        let domain = integrand.domain();
        let pdf = match (estimator, pdf) {
            (e, Some(_)) if e.is_quadrature() => {
                return Err(MethodError::RuleTakesNoPdf(e.name()));
            }
            (e, None) if e.is_quadrature() => {
                if domain == IntegrationDomain::Hemisphere {
                    return Err(MethodError::RuleOnHemisphere(e.name()));
                }
                None
            }
            (Estimator::Uniform, Some(w)) => {
                return Err(MethodError::UniformTakesNoPdf(w.name()));
            }
            (Estimator::Uniform, None) => match domain {
                IntegrationDomain::Interval { a, b } => Some(Warp::Uniform(Uniform { a, b })),
                IntegrationDomain::Hemisphere => Some(Warp::Hemisphere(Hemisphere)),
                IntegrationDomain::Cube { .. } => None,
            },
            (e @ (Estimator::Importance | Estimator::Naive), None) => {
                return Err(MethodError::ImportanceNeedsPdf(e.name()));
            }
            (Estimator::Importance | Estimator::Naive, Some(w)) => {
                let fits = match domain {
                    IntegrationDomain::Interval { .. } => w.is_1d(),
                    IntegrationDomain::Hemisphere => w.dims() == 3,
                    IntegrationDomain::Cube { .. } => false,
                };
                if !fits {
                    return Err(MethodError::PdfDoesNotFit {
                        pdf: w.name(),
                        integrand: integrand.name(),
                        needs: match domain {
                            IntegrationDomain::Interval { .. } => "1D".to_string(),
                            IntegrationDomain::Hemisphere => "3D (direction)".to_string(),
                            IntegrationDomain::Cube { dim } => {
                                format!("{dim}D uniform (importance sampling of cubes is not modelled)")
                            }
                        },
                    });
                }
                if matches!(w, Warp::Discrete(Discrete { .. })) {
                    return Err(MethodError::DiscretePdf);
                }
                Some(w)
            }
            _ => unreachable!("all estimator and pdf combinations are covered"),
        };
        if let IntegrationDomain::Cube { dim } = domain
            && dim > sampler.max_dims()
        {
            return Err(MethodError::TooManyDimensions { sampler: sampler.name(), max: sampler.max_dims() });
        }
        Ok(Method { integrand, estimator, pdf, pdf_scale, sampler })
    }

    /// Canonical dimensions the sampler must provide.
    pub fn dims(&self) -> u32 {
        match (&self.pdf, self.integrand.domain()) {
            (Some(w), _) => w.canonical_dims(),
            (None, IntegrationDomain::Cube { dim }) => dim,
            (None, _) => 1,
        }
    }

    /// A short label such as `importance(cosine-hemisphere), sobol`.
    pub fn label(&self) -> String {
        let scale = match self.pdf_scale {
            1.0 => String::new(),
            s if format!("{s}").len() <= 12 => format!(" x{s}"),
            s => format!(" x{s:e}"),
        };
        match (&self.pdf, self.estimator) {
            (_, e) if e.is_quadrature() => e.name().to_string(),
            (Some(w), Estimator::Importance) => {
                format!("importance({}{scale}), {}", w.label(), self.sampler.name())
            }
            (Some(w), Estimator::Naive) => {
                format!("naive Vol(D) mean f, X from {}, {}", w.label(), self.sampler.name())
            }
            _ => format!("uniform{scale}, {}", self.sampler.name()),
        }
    }

    /// The files of shaders/warps/ its kernel imports: its pdf's.
    pub fn wgsl_imports(&self) -> Vec<&'static str> {
        self.pdf.as_ref().map(|w| w.wgsl_imports()).unwrap_or_default()
    }

    /// The generated WGSL: `fn point_value(index) -> PointValue`, with the warp and
    /// canonical_point it calls, as the method's own kernel takes it ([`CubeDimension::of`]).
    pub fn wgsl(&self) -> String {
        self.wgsl_for(CubeDimension::of(self))
    }

    /// [`Method::wgsl`], with a cube's dimension written in or read from the parameters
    /// (for a method that [`Method::has_any_dimension`]: `integrate_kernel_source_for` checks).
    pub(crate) fn wgsl_for(&self, dimension: CubeDimension) -> String {
        let point_value = match dimension {
            CubeDimension::Compiled => self.point_value_wgsl(),
            CubeDimension::Parameter => self.point_value_any_dimension_wgsl(),
        };
        format!("{}{point_value}", self.integrand.wgsl_definitions())
    }

    /// Whether a kernel built for any dimension can integrate this method: a cube's
    /// integrand without a pdf (the sampler or rule covers the cube itself).
    pub fn has_any_dimension(&self) -> bool {
        self.pdf.is_none() && matches!(self.integrand.domain(), IntegrationDomain::Cube { .. })
    }

    /// `point_value` for the method's integrand on a cube of `cube_dims` dimensions, read
    /// as the kernel starts: one pipeline for every dimension. It computes what
    /// [`Method::point_value_wgsl`] writes out per dimension, in the same order, so the two
    /// agree bit for bit.
    fn point_value_any_dimension_wgsl(&self) -> String {
        let f = self.integrand.wgsl_fn();
        if self.estimator.is_quadrature() {
            return format!(
                "{}fn point_value(index: vec2<u32>, cfg: SamplerConfig) -> PointValue {{\n    \
                 if cube_dims == 1u {{\n{}    }}\n    var out: PointValue;\n    \
                 out.value = 1.0;\n    out.weight = 1.0;\n    for (var d = 0u; d < cube_dims; d++) {{\n        \
                 let q = quadrature_node(index.x, d);\n        out.value *= {f}(q.x);\n        out.weight *= q.y;\n    }}\n    \
                 return out;\n}}\n",
                crate::gpu::compose::prepare_sampler_fn(Sampler::Independent),
                rule_on_the_unit_interval(f)
            );
        }
        let scale = format!("{:?}", self.pdf_scale as f32);
        let sample = self.sampler.wgsl_fn();
        // Samplers that draw a point's two coordinates together do so up to two dimensions,
        // as `canonical_point` does.
        let first = match crate::gpu::compose::joint_point_fn(self.sampler) {
            Some(point) => format!(
                "    var first = 0u;\n    if cube_dims <= 2u {{\n        let s = {point}(index, cube_dims > 1u, cfg);\n        \
                 f *= {f}(s.x);\n        if cube_dims > 1u {{\n            f *= {f}(s.y);\n        }}\n        \
                 first = cube_dims;\n    }}\n"
            ),
            None => "    let first = 0u;\n".into(),
        };
        format!(
            "{}fn point_value(index: vec2<u32>, cfg: SamplerConfig) -> PointValue {{\n    var f = 1.0;\n{first}    \
             for (var d = first; d < cube_dims; d++) {{\n        f *= {f}({sample}(index, d, cfg));\n    }}\n    \
             return mc_value(f, {scale}, true);\n}}\n",
            crate::gpu::compose::prepare_sampler_fn(self.sampler)
        )
    }

    fn point_value_wgsl(&self) -> String {
        let f = self.integrand.wgsl_fn();
        let scale = format!("{:?}", self.pdf_scale as f32);
        let domain = self.integrand.domain();
        if self.estimator.is_quadrature() {
            let body = match domain {
                IntegrationDomain::Interval { a, b } => format!(
                    "    let q = quadrature_node_1d(index);\n    let width = f32({b:?}) - f32({a:?});\n    \
                     let x = f32({a:?}) + width * q.x;\n    var out: PointValue;\n    out.value = width * {f}(x);\n    \
                     out.weight = q.y;\n    return out;\n"
                ),
                // One line per dimension, with literal dimensions the driver can fold.
                IntegrationDomain::Cube { dim: 1 } => rule_on_the_unit_interval(f),
                IntegrationDomain::Cube { dim } => {
                    let mut body = String::from(
                        "    var out: PointValue;\n    out.value = 1.0;\n    out.weight = 1.0;\n",
                    );
                    for d in 0..dim {
                        body += &format!(
                            "    let q{d} = quadrature_node(index.x, {d}u);\n    out.value *= {f}(q{d}.x);\n    out.weight *= q{d}.y;\n"
                        );
                    }
                    body + "    return out;\n"
                }
                IntegrationDomain::Hemisphere => unreachable!("rejected in Method::new"),
            };
            return format!(
                "{}fn point_value(index: vec2<u32>, cfg: SamplerConfig) -> PointValue {{\n{body}}}\n",
                crate::gpu::compose::prepare_sampler_fn(Sampler::Independent)
            );
        }
        let Some(warp) = &self.pdf else {
            let IntegrationDomain::Cube { dim } = domain else { unreachable!("only cubes go without a pdf") };
            // Up to three dimensions a point is drawn whole, as a warp draws its own (the
            // stratified and Latin hypercube samplers draw its coordinates together).
            let (point_fns, point, coords): (String, &str, Vec<String>) = if dim <= 3 {
                let coords = ["s.x", "s.y", "s.z"][..dim as usize].iter().map(|c| c.to_string()).collect();
                let point = "    let s = canonical_point(index, cfg);\n";
                (crate::gpu::compose::canonical_point_fn(self.sampler, dim), point, coords)
            } else {
                let sample = self.sampler.wgsl_fn();
                let coords = (0..dim).map(|d| format!("{sample}(index, {d}u, cfg)")).collect();
                (crate::gpu::compose::prepare_sampler_fn(self.sampler), "", coords)
            };
            let factors: String = coords.iter().map(|c| format!("    f *= {f}({c});\n")).collect();
            return format!(
                "{point_fns}fn point_value(index: vec2<u32>, cfg: SamplerConfig) -> PointValue {{\n{point}    var f = 1.0;\n\
                 {factors}    return mc_value(f, {scale}, true);\n}}\n"
            );
        };
        if let (Estimator::Uniform, IntegrationDomain::Interval { a, b }) = (self.estimator, domain) {
            // p = scale / (b - a) is a constant, b - a the width x spans, f32(b) - f32(a), as
            // the quadrature rules and the mirror take it: v = f(x) (b - a) / scale, with no
            // pdf, no division and no domain test per point. x is the warp `uniform`'s
            // clamp(x, a, b): a + (b - a) xi rounds to a or above, and b - a may round up.
            let weight = format!("{:?}", ((b as f32 - a as f32) as f64 / self.pdf_scale) as f32);
            return format!(
                "{}\nfn point_value(index: vec2<u32>, cfg: SamplerConfig) -> PointValue {{\n    \
                 let x = min(f32({a:?}) + (f32({b:?}) - f32({a:?})) * canonical_point(index, cfg).x, f32({b:?}));\n    \
                 var out: PointValue;\n    out.value = {f}(x) * {weight};\n    out.weight = 1.0;\n    \
                 out.inv_pdf = {weight};\n    out.zero_pdf = false;\n    return out;\n}}\n",
                crate::gpu::compose::canonical_point_fn(self.sampler, 1),
            );
        }
        let (arg, inside, volume) = match domain {
            IntegrationDomain::Interval { a, b } => {
                ("s.x".to_string(), format!("s.x >= f32({a:?}) && s.x <= f32({b:?})"), b - a)
            }
            IntegrationDomain::Hemisphere => ("s.xyz".to_string(), "s.z >= 0.0".to_string(), 2.0 * PI),
            IntegrationDomain::Cube { .. } => unreachable!("cubes have no pdf"),
        };
        // The naive estimator weighs every sample as a uniform one would be, 1/p = Vol(D),
        // whatever density drew it: the lecture's mistake.
        let pdf = if self.estimator == Estimator::Naive {
            format!("{:?}", (1.0 / volume) as f32)
        } else {
            format!("s.w * {scale}")
        };
        format!(
            "{}\n{}\nfn point_value(index: vec2<u32>, cfg: SamplerConfig) -> PointValue {{\n    let s = warp(canonical_point(index, cfg));\n    \
             return mc_value({f}({arg}), {pdf}, {inside});\n}}\n",
            crate::gpu::compose::canonical_point_fn(self.sampler, warp.canonical_dims()),
            warp.wgsl_warp_fn(),
        )
    }

    /// Where p = 0 while f != 0 on the integrand's domain (the estimator is then biased),
    /// found by checking the pdf's domain against the integrand's; None when p covers D.
    pub fn uncovered(&self) -> Option<String> {
        let warp = self.pdf.as_ref()?;
        match (self.integrand.domain(), warp.domain()) {
            (IntegrationDomain::Interval { a, b }, d) => {
                let (lo, hi) = d.bounds();
                let (lo, hi) = match d {
                    Domain::Interval { .. } | Domain::HalfLine { .. } => (lo, hi),
                    _ => return None,
                };
                let gaps: Vec<String> = [(a, lo.min(b)), (hi.max(a), b)]
                    .into_iter()
                    .filter(|(x, y)| y - x > 1e-9 * (b - a))
                    .filter(|(x, y)| {
                        (0..64).any(|k| self.integrand.eval(&[x + (y - x) * (k as f64 + 0.5) / 64.0]) != 0.0)
                    })
                    .map(|(x, y)| format!("[{x:.4}, {y:.4}]"))
                    .collect();
                (!gaps.is_empty())
                    .then(|| format!("p = 0 on {} where f != 0: the estimate is biased", gaps.join(" and ")))
            }
            _ => None,
        }
    }
}
