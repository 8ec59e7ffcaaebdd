//! A typed density: f evaluated on the GPU at 8 Gauss-Legendre nodes in each of `bins`
//! equal bins of [a, b], the bin masses summed in f64, normalised by c = the integral of f
//! over [a, b], and sampled by CDF search like a built-in tabulated warp.

use super::{Recent, Role, Snippet, TypedError, check_range, evaluate, first_bad_value};
use crate::gpu::evaluate::Evaluation;
use crate::stats::quadrature::GAUSS_LEGENDRE_8;
use std::sync::Arc;

/// Bins when none are given: fine enough for a smooth f to pass chi-square at 10^6 samples.
pub const DEFAULT_BINS: u32 = 4096;
pub const MAX_BINS: u32 = 1 << 20;

#[derive(Clone, Debug, PartialEq)]
pub struct TypedPdf {
    pub f: Snippet,
    /// Mass of f in each bin (unnormalised).
    pub masses: Vec<f64>,
    /// The normalising constant c: the integral of f over [a, b].
    pub c: f64,
}

impl TypedPdf {
    /// Checks and tabulates `source` on [a, b].
    ///
    /// Errors name the first offending x: f < 0, NaN or Inf, a loop that does not end; or
    /// an all-zero f or an empty range.
    pub fn new(source: &str, a: f64, b: f64, bins: u32) -> Result<TypedPdf, TypedError> {
        if !(1..=MAX_BINS).contains(&bins) {
            return Err(TypedError::Bins { got: bins as f64, max: MAX_BINS });
        }
        let f = Snippet::new(Role::Density, source)?;
        check_range(a, b, bins)?;
        let points = nodes(a, b, bins);
        let values = evaluate(&f, &points)?;
        first_bad_value("f", &points, &values, true)?;
        let masses = bin_masses(&values, (b - a) / bins as f64);
        let c: f64 = masses.iter().sum();
        if c == 0.0 {
            return Err(TypedError::AllZero { a, b });
        }
        Ok(TypedPdf { f, masses, c })
    }
}

type CacheKey = (String, u64, u64, u32);

impl TypedPdf {
    /// [`TypedPdf::new`], remembering the last few results (errors included).
    pub fn cached(source: &str, a: f64, b: f64, bins: u32) -> Result<Arc<TypedPdf>, TypedError> {
        static RECENT: Recent<CacheKey, Result<Arc<TypedPdf>, TypedError>> = Recent::new(16);
        let key = (source.to_string(), a.to_bits(), b.to_bits(), bins);
        RECENT.get_or(key, || TypedPdf::new(source, a, b, bins).map(Arc::new))
    }
}

/// The integral of f over each bin of `width` from its values at [`nodes`]; NaN for a bin
/// with a value that is not finite or did not finish.
pub fn bin_masses(values: &[Evaluation], width: f64) -> Vec<f64> {
    values
        .chunks(GAUSS_LEGENDRE_8.len())
        .map(|bin| {
            let weighted = bin
                .iter()
                .zip(GAUSS_LEGENDRE_8)
                .map(|(e, (_, w))| if e.looped { f64::NAN } else { 0.5 * width * w * e.value as f64 });
            weighted.sum()
        })
        .collect()
}

/// The Gauss-Legendre nodes of every bin, bin by bin.
pub fn nodes(a: f64, b: f64, bins: u32) -> Vec<f64> {
    let width = (b - a) / bins as f64;
    (0..bins)
        .flat_map(|k| {
            let lo = a + k as f64 * width;
            GAUSS_LEGENDRE_8.iter().map(move |(node, _)| lo + 0.5 * width * (1.0 + node))
        })
        .collect()
}
