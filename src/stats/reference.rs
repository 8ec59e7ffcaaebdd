//! What a warp is defined to draw, worked out apart from the code that draws it: the
//! statistical suite's expected cell masses and CDF. A tabulated built-in f is integrated by
//! its closed-form antiderivative (not by `Function::eval`, `tabulate` or the CDF table); a
//! discrete warp is its raw weights over their sum; a typed f brings bin masses from a
//! quadrature apart from its tabulation. The other warps' densities are closed forms.

use crate::warp::{Cosine, Discrete, Product, Tabulated};
use crate::warp::{Density, Function, Warp, warps};
use std::f64::consts::PI;

/// An antiderivative of a built-in function, in closed form.
pub fn antiderivative(f: Function, x: f64) -> f64 {
    match f {
        // The integral of exp(-t^2) from 0 is sqrt(pi)/2 erf(x).
        Function::Gaussian => 0.5 * PI.sqrt() * puruspe::erf(x),
        Function::QuarterCircle => {
            let x = x.clamp(-1.0, 1.0);
            0.5 * (x * (1.0 - x * x).sqrt() + x.asin())
        }
        Function::Cos => x.sin(),
        Function::Sin => -x.cos(),
        Function::SinSquared => 0.5 * x - 0.25 * (2.0 * x).sin(),
        Function::Linear => 0.5 * x * x,
        Function::Square => x * x * x / 3.0,
        Function::Exp => x.exp(),
        Function::Step => x.min(0.5) + 0.25 * (x - 0.5).max(0.0),
    }
}

/// The exact mass of each of `bins` equal bins of f on [a, b], normalised.
pub fn builtin_bin_masses(f: Function, a: f64, b: f64, bins: u32) -> Vec<f64> {
    let width = (b - a) / bins as f64;
    let at = |k: u32| antiderivative(f, if k == bins { b } else { a + k as f64 * width });
    let total = at(bins) - at(0);
    (0..bins).map(|k| (at(k + 1) - at(k)) / total).collect()
}

/// Largest relative difference allowed between the pdf a kernel reports at its sample and
/// the density it draws from (f32 formulas: a few ulps, 1e-4 leaves room for any driver).
pub const PDF_TOLERANCE: f64 = 1e-4;

/// The density and CDF a sample set is tested against.
pub struct Expected<'a> {
    warp: &'a Warp,
    /// The mirror's table, for the warps whose stated density is the one they realise
    /// (the deliberately unnormalised linear warp).
    table: &'a [f32],
    /// Normalised bin masses of each tabulated 1D warp in it (x, then y of a product).
    bins: [Option<Vec<f64>>; 2],
    scale: f64,
}

impl<'a> Expected<'a> {
    /// The reference for `warp`. `typed` holds the normalised bin masses of its typed
    /// densities (x, then y), from a quadrature apart from their tabulation; a typed density
    /// without them falls back on its own tabulation.
    pub fn of(warp: &'a Warp, table: &'a [f32], typed: [Option<Vec<f64>>; 2]) -> Expected<'a> {
        let tabulated = |w: &Warp, typed: Option<Vec<f64>>| match w {
            Warp::Tabulated(Tabulated { density: Density::Builtin(f), a, b, bins }) => {
                Some(builtin_bin_masses(*f, *a, *b, *bins))
            }
            Warp::Tabulated(Tabulated { density: Density::Typed(t), .. }) => {
                typed.or_else(|| t.tabulation.as_ref().map(|t| t.masses.iter().map(|m| m / t.c).collect()))
            }
            _ => None,
        };
        let [tx, ty] = typed;
        let bins = match warp {
            Warp::Product(Product { x, y }) => [tabulated(x, tx), tabulated(y, ty)],
            w => [tabulated(w, tx), None],
        };
        Expected { warp, table, bins, scale: 1.0 }
    }

    /// The same density claimed `scale` times too large (a deliberate mistake in tests).
    pub fn scaled(self, scale: f64) -> Expected<'a> {
        Expected { scale: self.scale * scale, ..self }
    }

    fn pdf_1d(&self, warp: &Warp, bins: Option<&Vec<f64>>, x: f64) -> f64 {
        let (lo, hi) = warp.domain().bounds();
        match warp {
            Warp::Discrete(Discrete { weights, first }) => {
                let k = (x - first).round();
                let total: f64 = weights.iter().sum();
                let on = (x - first - k).abs() <= 1e-9 && k >= 0.0 && (k as usize) < weights.len();
                if on { weights[k as usize] / total } else { 0.0 }
            }
            Warp::Tabulated(Tabulated { a, b, .. }) if x >= lo && x <= hi => match bins {
                Some(m) => {
                    let width = (b - a) / m.len() as f64;
                    m[(((x - a) / width) as usize).min(m.len() - 1)] / width
                }
                None => f64::NAN,
            },
            Warp::Tabulated(Tabulated { .. }) => 0.0,
            // A closed form: the mirror's f64 density is the definition.
            other => warps::pdf(other, self.table, [x, 0.0, 0.0]),
        }
    }

    /// The density at a point of the warp's domain.
    pub fn pdf(&self, p: [f64; 3]) -> f64 {
        self.scale
            * match self.warp {
                Warp::Product(Product { x, y }) => {
                    self.pdf_1d(x, self.bins[0].as_ref(), p[0]) * self.pdf_1d(y, self.bins[1].as_ref(), p[1])
                }
                w if w.is_1d() => self.pdf_1d(w, self.bins[0].as_ref(), p[0]),
                w => warps::pdf(w, self.table, p),
            }
    }

    /// How far the f32 density a kernel reports at p may be from [`Expected::pdf`] beyond a
    /// relative [`PDF_TOLERANCE`]: a table's f32 CDF rounds each mass by up to 2^-23 (2^-22
    /// allowed, over the bin's width), and WGSL allows cos an absolute error of 2^-11.
    pub fn pdf_slack(&self, p: [f64; 3]) -> f64 {
        let slack = |w: &Warp| match w {
            Warp::Discrete(Discrete { .. }) => 2f64.powi(-22),
            Warp::Tabulated(Tabulated { a, b, bins, .. }) => 2f64.powi(-22) * *bins as f64 / (b - a),
            Warp::Cosine(Cosine) => 2f64.powi(-11),
            _ => 0.0,
        };
        match self.warp {
            Warp::Product(Product { x, y }) => {
                let (px, py) = (
                    self.pdf_1d(x, self.bins[0].as_ref(), p[0]),
                    self.pdf_1d(y, self.bins[1].as_ref(), p[1]),
                );
                slack(x) * py + slack(y) * px + slack(x) * slack(y)
            }
            w => slack(w),
        }
    }

    /// The mass the density claims on [x0, x1] of a continuous 1D warp, from its CDF
    /// (exact, where quadrature would straddle a table's steps); None without one.
    pub fn mass_between(&self, x0: f64, x1: f64) -> Option<f64> {
        Some(self.scale * (self.cdf(x1)? - self.cdf(x0)?))
    }

    /// The CDF of a continuous 1D warp at x; None for the others.
    pub fn cdf(&self, x: f64) -> Option<f64> {
        match (self.warp, &self.bins[0]) {
            (Warp::Tabulated(Tabulated { a, b, .. }), Some(m)) => {
                let t = ((x - a) / (b - a) * m.len() as f64).clamp(0.0, m.len() as f64);
                let k = (t as usize).min(m.len() - 1);
                let before: f64 = m[..k].iter().sum();
                Some((before + m[k] * (t - k as f64)).clamp(0.0, 1.0))
            }
            (Warp::Tabulated(Tabulated { .. }), None) | (Warp::Discrete(Discrete { .. }), _) => None,
            (w, _) if w.is_1d() => warps::cdf(w, self.table, x),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each antiderivative's derivative is its function (central differences), and the
    /// exact bin masses sum to 1.
    #[test]
    fn antiderivatives_differentiate_to_their_functions() {
        for f in Function::ALL {
            for x in [0.1, 0.3, 0.45, 0.7, 0.9] {
                let h = 1e-6;
                let slope = (antiderivative(f, x + h) - antiderivative(f, x - h)) / (2.0 * h);
                assert!(
                    (slope - f.eval(x)).abs() < 1e-6,
                    "{}: {slope} against {} at {x}",
                    f.name(),
                    f.eval(x)
                );
            }
            let masses = builtin_bin_masses(f, 0.05, 0.95, 37);
            assert!((masses.iter().sum::<f64>() - 1.0).abs() < 1e-12, "{}", f.name());
        }
    }

    /// The slack a table's pdf is allowed covers what its f32 CDF rounds away, and not
    /// much more: on a narrow range (where a slack scaled the wrong way would be too
    /// small) and on a wide one (where it would let anything through), 4096 bins each, so
    /// that the small masses' rounding is beyond the relative tolerance.
    #[test]
    fn a_tables_pdf_slack_covers_its_f32_rounding_and_no_more() {
        for (a, b) in [(4.0, 4.25), (-3.0, 3.0)] {
            let warp = Warp::Tabulated(Tabulated {
                density: Density::Builtin(Function::Gaussian),
                a,
                b,
                bins: 4096,
            });
            let table = warp.table().unwrap();
            let expected = Expected::of(&warp, &table, [None, None]);
            let width = (b - a) / 4096.0;
            let mut worst = 0.0f64;
            for k in 0..4096 {
                let p = [a + (k as f64 + 0.5) * width, 0.0, 0.0];
                let (got, want) = (warps::pdf(&warp, &table, p), expected.pdf(p));
                let beyond = (got - want).abs() - PDF_TOLERANCE * want;
                assert!(beyond <= expected.pdf_slack(p), "[{a}, {b}] bin {k}: {got} against {want}");
                worst = worst.max((got - want).abs() / expected.pdf_slack(p));
            }
            assert!(worst > 1.0 / 16.0, "[{a}, {b}]: the slack is {:.0} times the worst error", 1.0 / worst);
        }
    }
}
