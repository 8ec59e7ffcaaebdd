//! Histograms of 1D samples: bins, counts, the density over them, the ranges they span.

use super::Histogram;
use crate::figure::simplify::simplify_curve;
use crate::warp::Discrete;
use crate::warp::{Domain, Warp, warps};

impl Histogram {
    /// A histogram of `total` values from its counts on equal bins of `range`.
    pub fn from_counts(
        title: &str,
        counts: &[u64],
        outside: usize,
        total: usize,
        range: (f64, f64),
        density: &dyn Fn(f64) -> f64,
    ) -> Histogram {
        let width = (range.1 - range.0) / counts.len() as f64;
        let bars: Vec<f64> = counts.iter().map(|c| *c as f64 / (total.max(1) as f64 * width)).collect();
        let curve: Vec<[f64; 2]> = (0..=400)
            .map(|i| {
                let x = range.0 + (range.1 - range.0) * i as f64 / 400.0;
                [x, density(x)]
            })
            .collect();
        let y_max = bars.iter().chain(curve.iter().map(|c| &c[1])).fold(0.0f64, |m, v| m.max(*v)) * 1.1;
        let curve = simplify_curve(&curve);
        Histogram {
            title: title.into(),
            x_label: "x".into(),
            range,
            bars,
            centers: None,
            curve,
            y_max: if y_max > 0.0 { y_max } else { 1.0 },
            outside,
            of_samples: false,
        }
    }
}

pub(crate) fn union(a: (f64, f64), samples: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = a;
    for s in samples.filter(|s| s.is_finite()) {
        lo = lo.min(s);
        hi = hi.max(s);
    }
    (lo, hi)
}

pub(crate) fn pad(r: (f64, f64)) -> (f64, f64) {
    let m = 0.03 * (r.1 - r.0).max(1e-9);
    (r.0 - m, r.1 + m)
}

pub(crate) fn axis_name(warp: &Warp) -> String {
    match warp {
        Warp::Discrete(Discrete { .. }) => "outcome".into(),
        _ => "x".into(),
    }
}

/// Histogram of 1D values with an overlaid density.
/// Bins of a histogram of `n` values: about sqrt(n), from 20 to [`MAX_HISTOGRAM_BINS`].
fn histogram_bins(n: usize) -> usize {
    ((n as f64).sqrt() as usize).clamp(20, MAX_HISTOGRAM_BINS)
}
pub const MAX_HISTOGRAM_BINS: usize = 80;

pub(crate) fn histogram(
    title: &str,
    values: &[f64],
    range: (f64, f64),
    density: &dyn Fn(f64) -> f64,
) -> Histogram {
    let bins = histogram_bins(values.len());
    let width = (range.1 - range.0) / bins as f64;
    let mut counts = vec![0u64; bins];
    let mut outside = 0;
    for &v in values {
        let t = (v - range.0) / width;
        if t >= 0.0 && t < bins as f64 {
            counts[t as usize] += 1;
        } else if v == range.1 {
            counts[bins - 1] += 1;
        } else {
            outside += 1;
        }
    }
    Histogram::from_counts(title, &counts, outside, values.len(), range, density)
}

pub(crate) fn discrete_histogram(warp: &Warp, table: &[f32], values: &[f64]) -> Histogram {
    let Domain::Discrete { first, count } = warp.domain() else { unreachable!("discrete warps only") };
    let mut counts = vec![0usize; count];
    let mut outside = 0;
    for &v in values {
        let k = (v - first).round();
        if k >= 0.0 && (k as usize) < count {
            counts[k as usize] += 1;
        } else {
            outside += 1;
        }
    }
    let centers: Vec<f64> = (0..count).map(|k| first + k as f64).collect();
    let bars: Vec<f64> = counts.iter().map(|c| *c as f64 / values.len() as f64).collect();
    let curve: Vec<[f64; 2]> = centers.iter().map(|&x| [x, warps::pdf(warp, table, [x, 0.0, 0.0])]).collect();
    let y_max = bars.iter().chain(curve.iter().map(|c| &c[1])).fold(0.0f64, |m, v| m.max(*v)) * 1.15;
    Histogram {
        title: "histogram of outcomes, probabilities in red".into(),
        x_label: "outcome".into(),
        range: warp.domain().display_range(),
        bars,
        centers: Some(centers),
        curve,
        y_max,
        outside,
        of_samples: true,
    }
}
