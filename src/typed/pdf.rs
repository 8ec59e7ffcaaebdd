//! Tabulating a typed density: f evaluated on the GPU at 8 Gauss-Legendre nodes in each of
//! `bins` equal bins of [a, b], the bin masses summed in f64, normalised by c = the
//! integral of f over [a, b], and sampled by CDF search like a built-in tabulated warp.

use super::{Recent, TypedError, check_range, evaluate, first_bad_value};
use crate::gpu::Gpu;
use crate::gpu::evaluate::Evaluation;
use crate::numeric::GAUSS_LEGENDRE_8;
use crate::snippet::Snippet;
use crate::warp::Tabulated;
use crate::warp::{Density, Product, Tabulation, TypedDensity, Warp};
use std::sync::Arc;

pub const MAX_BINS: u32 = 1 << 20;

/// Tabulates `f` on [a, b] in `bins` bins on `gpu`, remembering the last few results
/// (errors included): a panel re-realises its scene on every edit.
///
/// Errors name the first offending x: f < 0, NaN or Inf, a loop that does not end; or
/// an all-zero f or an empty range.
pub async fn tabulate(
    gpu: &Gpu,
    f: &Snippet,
    a: f64,
    b: f64,
    bins: u32,
) -> Result<Arc<Tabulation>, TypedError> {
    type Key = (String, u64, u64, u32);
    static RECENT: Recent<Key, Result<Arc<Tabulation>, TypedError>> = Recent::new(16);
    let key = (f.source.clone(), a.to_bits(), b.to_bits(), bins);
    RECENT
        .get_or_keep(
            key,
            async {
                if !(1..=MAX_BINS).contains(&bins) {
                    return Err(TypedError::Bins { got: bins as f64, max: MAX_BINS });
                }
                check_range(a, b, bins)?;
                let points = nodes(a, b, bins);
                let values = evaluate(gpu, f, &points).await?;
                first_bad_value("f", &points, &values, true)?;
                let masses = bin_masses(&values, (b - a) / bins as f64);
                let (masses, jumps) = refine(gpu, f, a, b, masses, true).await?;
                let c: f64 = masses.iter().sum();
                if c == 0.0 {
                    return Err(TypedError::AllZero { a, b });
                }
                Ok(Arc::new(Tabulation { masses, c, jumps }))
            },
            super::not_a_gpu_failure,
        )
        .await
}

/// Halvings a bin may take where f jumps or bends sharply inside it: its pieces there are
/// then 2^-20 of the bin (unless f32's spacing of x is reached first: f is evaluated at
/// f32 points, so a piece a few ulps wide resolves nothing more).
const MAX_HALVINGS: u32 = 20;
/// A piece that needed this many halvings marks a jump (or a sharp bend) of f.
const JUMP_HALVINGS: u32 = 8;
/// The most points one round of refinement evaluates; past it the pieces left keep the
/// estimates they have (f is rough everywhere, not at a few jumps).
const MAX_REFINED_POINTS: usize = 1 << 22;

/// Adaptive Gauss-Legendre: each bin's mass is integrated again as two halves, and where
/// the two estimates disagree by more than f32's rounding of f could explain (a jump or a
/// kink of f inside the bin, which 8 nodes miss), the halves are halved again, down to
/// [`MAX_HALVINGS`]. Returns the masses, with the points that needed [`JUMP_HALVINGS`] or
/// more: the jumps of f.
/// `non_negative` says f must stay >= 0 at the new points (a density), as at the first ones.
pub async fn refine(
    gpu: &Gpu,
    f: &Snippet,
    a: f64,
    b: f64,
    mut masses: Vec<f64>,
    non_negative: bool,
) -> Result<(Vec<f64>, Vec<f64>), TypedError> {
    let width = (b - a) / masses.len() as f64;
    // The largest |f| a bin averages: f's f32 values round by about 2^-23 of it (sin near
    // its zeros is off by that much absolutely, not relatively).
    let peak = masses.iter().fold(0.0f64, |p, m| p.max(m.abs())) / width;
    // (bin, lo, hi, the mass estimated on [lo, hi])
    let mut pieces: Vec<(usize, f64, f64, f64)> = masses
        .iter()
        .enumerate()
        .map(|(k, m)| (k, a + k as f64 * width, a + (k + 1) as f64 * width, *m))
        .collect();
    let mut jumps = Vec::new();
    for depth in 0..=MAX_HALVINGS {
        if pieces.is_empty() || 2 * pieces.len() * GAUSS_LEGENDRE_8.len() > MAX_REFINED_POINTS {
            break;
        }
        let halves: Vec<(f64, f64)> = pieces
            .iter()
            .flat_map(|&(_, lo, hi, _)| [(lo, 0.5 * (lo + hi)), (0.5 * (lo + hi), hi)])
            .collect();
        let points: Vec<f64> = halves
            .iter()
            .flat_map(|&(lo, hi)| {
                GAUSS_LEGENDRE_8.iter().map(move |(node, _)| lo + 0.5 * (hi - lo) * (1.0 + node))
            })
            .collect();
        let values = evaluate(gpu, f, &points).await?;
        first_bad_value("f", &points, &values, non_negative)?;
        let mut next = Vec::new();
        for (i, &(bin, lo, hi, whole)) in pieces.iter().enumerate() {
            let nodes = GAUSS_LEGENDRE_8.len();
            let half = |j: usize| {
                let (l, h) = halves[2 * i + j];
                bin_masses(&values[(2 * i + j) * nodes..(2 * i + j + 1) * nodes], h - l)[0]
            };
            let (left, right) = (half(0), half(1));
            // Estimates that agree to a few times f32's rounding of f (relatively, and
            // absolutely at the peak's scale) are converged.
            let tolerance = 1e-6 * whole.abs().max((left + right).abs()) + 2f64.powi(-20) * peak * (hi - lo);
            let mid = 0.5 * (lo + hi);
            if (left + right - whole).abs() <= tolerance {
                // Converged: the estimate already counted stands (a smooth f's bins keep
                // their 8-node masses, bit for bit).
                if depth >= JUMP_HALVINGS {
                    jumps.push(mid);
                }
                continue;
            }
            // The halves are the better estimate.
            masses[bin] += left + right - whole;
            let unresolvable = hi - lo < 8.0 * f32::EPSILON as f64 * mid.abs().max(f32::MIN_POSITIVE as f64);
            if depth == MAX_HALVINGS || unresolvable {
                jumps.push(mid);
            } else {
                next.push((bin, lo, mid, left));
                next.push((bin, mid, hi, right));
            }
        }
        pieces = next;
    }
    // The pieces around one jump, within a bin of each other, mark it once, at their middle.
    jumps.sort_by(f64::total_cmp);
    let mut groups: Vec<Vec<f64>> = Vec::new();
    for x in jumps {
        match groups.last_mut() {
            Some(group) if x - group[group.len() - 1] <= width => group.push(x),
            _ => groups.push(vec![x]),
        }
    }
    let jumps = groups.iter().map(|g| 0.5 * (g[0] + g[g.len() - 1])).collect();
    Ok((masses, jumps))
}

/// `warp` with every typed density in it tabulated on `gpu`, waiting for the GPU.
pub fn tabulated(gpu: &Gpu, warp: &Warp) -> Result<Warp, TypedError> {
    gpu.block_on(tabulated_async(gpu, warp))
}

/// [`tabulated`] as a future, ready once every tabulation has been read back.
pub async fn tabulated_async(gpu: &Gpu, warp: &Warp) -> Result<Warp, TypedError> {
    Ok(match warp {
        Warp::Tabulated(Tabulated { density: Density::Typed(t), a, b, bins }) if t.tabulation.is_none() => {
            let tabulation = Some(tabulate(gpu, &t.f, *a, *b, *bins).await?);
            Warp::Tabulated(Tabulated {
                density: Density::Typed(TypedDensity { f: t.f.clone(), tabulation }),
                a: *a,
                b: *b,
                bins: *bins,
            })
        }
        Warp::Product(Product { x, y }) => {
            let (x, y) = (Box::pin(tabulated_async(gpu, x)).await?, Box::pin(tabulated_async(gpu, y)).await?);
            Warp::product(x, y)
        }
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
    gpu.block_on(reference_masses_async(gpu, f, a, b, bins))
}

async fn reference_masses_async(
    gpu: &Gpu,
    f: &Snippet,
    a: f64,
    b: f64,
    bins: u32,
) -> Result<Vec<f64>, TypedError> {
    check_range(a, b, bins)?;
    let pieces = reference_pieces(bins);
    let step = (b - a) / (bins as f64 * pieces as f64);
    let points: Vec<f64> = (0..bins as u64 * pieces as u64).map(|j| a + (j as f64 + 0.5) * step).collect();
    let values = evaluate(gpu, f, &points).await?;
    first_bad_value("f", &points, &values, true)?;
    let masses: Vec<f64> =
        values.chunks(pieces as usize).map(|bin| bin.iter().map(|e| e.value as f64 * step).sum()).collect();
    let total: f64 = masses.iter().sum();
    if total == 0.0 {
        return Err(TypedError::AllZero { a, b });
    }
    Ok(masses.iter().map(|m| m / total).collect())
}
