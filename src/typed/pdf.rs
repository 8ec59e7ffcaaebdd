//! Tabulating a typed density: f evaluated on the GPU at 8 Gauss-Legendre nodes in each of
//! `bins` equal bins of [a, b], the bin masses summed in f64, normalised by c = the
//! integral of f over [a, b], and sampled by CDF search like a built-in tabulated warp.

use super::{Recent, TypedError, check_range, evaluate, first_bad_value};
use crate::gpu::Gpu;
use crate::gpu::evaluate::Evaluation;
use crate::numeric::GAUSS_LEGENDRE_8;
use crate::snippet::Snippet;
use crate::warp::{Density, Tabulation, TypedDensity, Warp};
use std::sync::Arc;

pub const MAX_BINS: u32 = 1 << 20;

/// Tabulates `f` on [a, b] in `bins` bins on `gpu`, remembering the last few results
/// (errors included): a panel re-realises its scene on every edit.
///
/// Errors name the first offending x: f < 0, NaN or Inf, a loop that does not end; or
/// an all-zero f or an empty range.
pub fn tabulate(gpu: &Gpu, f: &Snippet, a: f64, b: f64, bins: u32) -> Result<Arc<Tabulation>, TypedError> {
    type Key = (String, u64, u64, u32);
    static RECENT: Recent<Key, Result<Arc<Tabulation>, TypedError>> = Recent::new(16);
    let key = (f.source.clone(), a.to_bits(), b.to_bits(), bins);
    RECENT.get_or_keep(
        key,
        || {
            if !(1..=MAX_BINS).contains(&bins) {
                return Err(TypedError::Bins { got: bins as f64, max: MAX_BINS });
            }
            check_range(a, b, bins)?;
            let points = nodes(a, b, bins);
            let values = evaluate(gpu, f, &points)?;
            first_bad_value("f", &points, &values, true)?;
            let masses = bin_masses(&values, (b - a) / bins as f64);
            let c: f64 = masses.iter().sum();
            if c == 0.0 {
                return Err(TypedError::AllZero { a, b });
            }
            Ok(Arc::new(Tabulation { masses, c }))
        },
        super::not_a_gpu_failure,
    )
}

/// `warp` with every typed density in it tabulated on `gpu`.
pub fn tabulated(gpu: &Gpu, warp: &Warp) -> Result<Warp, TypedError> {
    Ok(match warp {
        Warp::Tabulated { density: Density::Typed(t), a, b, bins } if t.tabulation.is_none() => {
            let tabulation = Some(tabulate(gpu, &t.f, *a, *b, *bins)?);
            Warp::Tabulated {
                density: Density::Typed(TypedDensity { f: t.f.clone(), tabulation }),
                a: *a,
                b: *b,
                bins: *bins,
            }
        }
        Warp::Product(x, y) => Warp::Product(Box::new(tabulated(gpu, x)?), Box::new(tabulated(gpu, y)?)),
        other => other.clone(),
    })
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

/// Pieces of each bin the reference quadrature takes: at least 2, and few enough that a
/// table of `bins` bins evaluates f at most 2^22 times.
fn reference_pieces(bins: u32) -> u32 {
    ((1u32 << 22) / bins.max(1)).clamp(2, 64)
}

/// The normalised mass of each of `bins` equal bins of f on [a, b] by the composite
/// midpoint rule, a quadrature apart from the tabulation's (none of its nodes, none of its
/// code): what `check` tests a typed density's samples against. Errors as [`tabulate`]'s,
/// at points the tabulation did not see.
pub fn reference_masses(gpu: &Gpu, f: &Snippet, a: f64, b: f64, bins: u32) -> Result<Vec<f64>, TypedError> {
    check_range(a, b, bins)?;
    let pieces = reference_pieces(bins);
    let step = (b - a) / (bins as f64 * pieces as f64);
    let points: Vec<f64> = (0..bins as u64 * pieces as u64).map(|j| a + (j as f64 + 0.5) * step).collect();
    let values = evaluate(gpu, f, &points)?;
    first_bad_value("f", &points, &values, true)?;
    let masses: Vec<f64> =
        values.chunks(pieces as usize).map(|bin| bin.iter().map(|e| e.value as f64 * step).sum()).collect();
    let total: f64 = masses.iter().sum();
    if total == 0.0 {
        return Err(TypedError::AllZero { a, b });
    }
    Ok(masses.iter().map(|m| m / total).collect())
}
