//! What a coloured series is, so that one kind of thing has one colour on every slide and
//! in the window: each kind of method (uniform, importance, stratified, Sobol, midpoint,
//! trapezoid, ...), the function integrated or drawn from, its CDF, the exact value, and
//! the few roles of the lecture's charts. The colours themselves are `figure::draw`'s.

use crate::integrate::method::{Estimator, Method};
use crate::sampling::Sampler;

/// A kind of integration method, as a figure colours it: a rule by its name; a Monte
/// Carlo method by its sampler where that is not independent (the sampler is what changes
/// its error), and otherwise by its estimator.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum MethodKind {
    Uniform,
    Importance,
    /// The lecture's mistake: X from a pdf, weighted as if uniform.
    Naive,
    Stratified,
    LatinHypercube,
    Halton,
    Sobol,
    Grid,
    Left,
    Midpoint,
    Trapezoid,
}

impl MethodKind {
    pub fn of(estimator: Estimator, sampler: Sampler) -> MethodKind {
        match (estimator, sampler) {
            (Estimator::Left, _) => MethodKind::Left,
            (Estimator::Midpoint, _) => MethodKind::Midpoint,
            (Estimator::Trapezoid, _) => MethodKind::Trapezoid,
            (Estimator::Naive, _) => MethodKind::Naive,
            (_, Sampler::Stratified) => MethodKind::Stratified,
            (_, Sampler::LatinHypercube) => MethodKind::LatinHypercube,
            (_, Sampler::Halton) => MethodKind::Halton,
            (_, Sampler::Sobol) => MethodKind::Sobol,
            (_, Sampler::Grid) => MethodKind::Grid,
            (Estimator::Importance, Sampler::Independent) => MethodKind::Importance,
            (Estimator::Uniform, Sampler::Independent) => MethodKind::Uniform,
        }
    }

    pub fn of_method(method: &Method) -> MethodKind {
        MethodKind::of(method.estimator, method.sampler)
    }

    /// The shade a method of this kind takes unless another in its chart has it: for
    /// importance sampling, its density's, so that one density keeps one shade on every
    /// slide (a linear or cosine-weighted density the base, cos x and exponential the dark,
    /// a table or a typed f the light one, a density scaled away from 1 the fourth).
    pub fn shade(self, pdf: Option<&str>, pdf_scale: f64) -> u8 {
        match (self, pdf) {
            (MethodKind::Importance, _) if pdf_scale != 1.0 => 3,
            (MethodKind::Importance, Some("cosine" | "exponential")) => 1,
            (MethodKind::Importance, Some("typed" | "tabulated")) => 2,
            _ => 0,
        }
    }

    /// [`MethodKind::of_method`] with the method's [`MethodKind::shade`].
    pub fn shaded(method: &Method) -> (MethodKind, u8) {
        let kind = MethodKind::of_method(method);
        (kind, kind.shade(method.pdf.as_ref().map(|w| w.name()), method.pdf_scale))
    }
}

/// What a series shows, which decides its colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Hue {
    /// f or p: the curve that what is measured is measured against.
    Function,
    Cdf,
    /// The exact value: a thin solid line that no guide (dashed, dotted) shares.
    Exact,
    /// A share of the area under a curve (the probability of a range).
    Area,
    /// A method: its kind, and which of its kind it is in its chart (0 for the first), for
    /// a second importance density beside the first.
    Method(MethodKind, u8),
    Mean,
    Variance,
    /// Samples counted (a neutral grey: no method's), against their 1/p-weighted sum
    /// (importance sampling's colour, whose weights they are).
    Counted,
    Weighted,
    /// One of several curves of one quantity (the estimator at successive N, a ladder's
    /// forms, a checked inverse against the numerical one): its place among them.
    Ordinal(u8),
    /// What failed where it should hold: an interval that misses the integral.
    Miss,
}

impl Hue {
    /// The hues of methods in one chart, in order, from each one's kind and shade: a shade
    /// another method of the chart took already gives way to the next free one.
    pub fn of_methods(methods: impl IntoIterator<Item = (MethodKind, u8)>) -> Vec<Hue> {
        let mut taken: Vec<(MethodKind, u8)> = Vec::new();
        methods
            .into_iter()
            .map(|(kind, shade)| {
                let mut shade = shade;
                while taken.contains(&(kind, shade)) {
                    shade += 1;
                }
                taken.push((kind, shade));
                Hue::Method(kind, shade)
            })
            .collect()
    }
}
