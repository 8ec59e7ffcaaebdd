//! Merging GPU partial sums into a running estimate (f64, Chan's merge), with its error
//! model (independent samples, or independent replicates of a dependent point set), its
//! interval, the batch-means error and the diagnostics of failing methods.

use serde::Serialize;

/// Laid out as `Partial` in shaders/kernels/integrate.wgsl (checked by src/layout.rs).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Partial {
    /// The f32 sum and the sum of its rounding errors (two-sum): the sum is
    /// `sum + compensation`.
    pub sum: f32,
    pub compensation: f32,
    pub sum_sq: f32,
    pub weight: f32,
    pub inv_pdf: f32,
    pub max_value: f32,
    pub nonfinite: u32,
    pub zero_pdf: u32,
    pub count: u32,
}

/// Weighted mean and sum of squared deviations of a set of values.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Moments {
    pub weight: f64,
    pub mean: f64,
    pub m2: f64,
}

impl Moments {
    /// From the sums of c v and of c (v - shift)^2 over the total weight c.
    pub fn from_sums(shift: f64, sum: f64, sum_sq_shifted: f64, weight: f64) -> Moments {
        if weight <= 0.0 {
            return Moments::default();
        }
        let shifted = sum - shift * weight;
        Moments { weight, mean: sum / weight, m2: (sum_sq_shifted - shifted * shifted / weight).max(0.0) }
    }

    /// Chan, Golub and LeVeque's pairwise merge.
    pub fn merge(self, other: Moments) -> Moments {
        if self.weight == 0.0 {
            return other;
        }
        if other.weight == 0.0 {
            return self;
        }
        let weight = self.weight + other.weight;
        let delta = other.mean - self.mean;
        Moments {
            weight,
            mean: self.mean + delta * other.weight / weight,
            m2: self.m2 + other.m2 + delta * delta * self.weight * other.weight / weight,
        }
    }
}

/// How the error of an estimate is known.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum ErrorModel {
    /// Independent samples: s / sqrt(N), and 1.96 of it for the 95% interval.
    #[default]
    Independent,
    /// R independent randomisations of a dependent point set (stratified, Latin hypercube,
    /// scrambled Halton and Sobol): the spread of their R estimates, Student t with R - 1
    /// degrees of freedom.
    Replicates { replicates: u32 },
    /// The same points for every seed (quadrature, the grid): no error bar.
    Deterministic,
}

impl ErrorModel {
    /// In words, for tables and captions.
    pub fn describe(self) -> String {
        match self {
            ErrorModel::Independent => "independent samples: s / sqrt(N), 95% at 1.96 sigma".into(),
            ErrorModel::Replicates { replicates } => format!(
                "{replicates} independent randomisations: their spread / sqrt({replicates}), 95% at Student t ({} dof)",
                replicates.saturating_sub(1)
            ),
            ErrorModel::Deterministic => "deterministic points: no error bar".into(),
        }
    }
}

/// How the 95% intervals of a set of methods are formed, in a few words for a chart title.
pub fn interval_note(models: impl IntoIterator<Item = ErrorModel>) -> String {
    let mut parts: Vec<String> = Vec::new();
    for model in models {
        let part = match model {
            ErrorModel::Independent => "from s/sqrt(N)".to_string(),
            ErrorModel::Replicates { replicates } => format!("from t over {replicates} replicates"),
            ErrorModel::Deterministic => "rules have none".to_string(),
        };
        if !parts.contains(&part) {
            parts.push(part);
        }
    }
    parts.join("; ")
}

/// The two-sided 95% quantile of Student's t with `dof` degrees of freedom (1.96 as dof
/// grows): P(|T| <= t) = 1 - I_x(dof/2, 1/2) with x = dof / (dof + t^2).
pub fn student_t_95(dof: u32) -> f64 {
    if dof == 0 {
        return f64::NAN;
    }
    let nu = dof as f64;
    let x = puruspe::invbetai(0.05, nu / 2.0, 0.5);
    (nu * (1.0 - x) / x).sqrt()
}

/// An estimate with its error, as the error model gives it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    pub estimate: f64,
    pub standard_error: f64,
    /// Half the width of the 95% interval.
    pub half_width: f64,
}

/// A sum of f64 values with Neumaier's compensation: exact to about one rounding of the
/// total, however many values (a plain f64 sum of 2^24 partials could lose 2^24 roundings).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CompensatedSum {
    sum: f64,
    compensation: f64,
}

impl CompensatedSum {
    pub fn add(&mut self, x: f64) {
        let t = self.sum + x;
        self.compensation += if self.sum.abs() >= x.abs() { (self.sum - t) + x } else { (x - t) + self.sum };
        self.sum = t;
    }

    pub fn value(&self) -> f64 {
        self.sum + self.compensation
    }
}

/// A sum of c v and of c, for a mean without the roundings of a running update.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MeanSum {
    pub sum: CompensatedSum,
    pub weight: CompensatedSum,
}

impl MeanSum {
    fn add(&mut self, sum: f64, weight: f64) {
        self.sum.add(sum);
        self.weight.add(weight);
    }

    /// The mean, NaN without weight.
    pub fn mean(&self) -> f64 {
        let w = self.weight.value();
        if w > 0.0 { self.sum.value() / w } else { f64::NAN }
    }
}

/// The running state of one integration.
#[derive(Clone, Debug, Default)]
pub struct Accumulator {
    pub model: ErrorModel,
    /// Every sample together: the moments (Chan's merge) for the variance, the sums for the
    /// mean.
    pub moments: Moments,
    pub sums: MeanSum,
    /// Each replicate's own (one entry unless the model has replicates).
    pub replicates: Vec<Moments>,
    pub replicate_sums: Vec<MeanSum>,
    /// Samples drawn, including those left out as NaN or Inf.
    pub samples: u64,
    pub inv_pdf_sum: f64,
    pub max_value: f64,
    pub nonfinite: u64,
    pub zero_pdf: u64,
    /// (weight, mean) of each batch, for batch-means errors.
    pub batches: Vec<(f64, f64)>,
    /// (samples, standard error) after each batch.
    pub history: Vec<(u64, f64)>,
    /// The largest per-invocation maxima of |v| (as f64 bits, which order like the values),
    /// for the tail-index estimate, and how many invocation blocks there were.
    top_block_maxima: std::collections::BinaryHeap<std::cmp::Reverse<u64>>,
    pub blocks: u64,
}

/// Block maxima kept for the tail-index estimate.
const TOP_BLOCKS: usize = 1024;

impl Accumulator {
    pub fn new(model: ErrorModel) -> Accumulator {
        let r = match model {
            ErrorModel::Replicates { replicates } => replicates.max(1) as usize,
            _ => 1,
        };
        Accumulator {
            model,
            replicates: vec![Moments::default(); r],
            replicate_sums: vec![MeanSum::default(); r],
            ..Default::default()
        }
    }

    /// Merges one batch's partials, summed with the given shift; partial i belongs to
    /// replicate i mod R.
    pub fn add_batch(&mut self, partials: &[Partial], shift: f64) {
        if self.replicates.is_empty() {
            self.replicates.push(Moments::default());
            self.replicate_sums.push(MeanSum::default());
        }
        let r = self.replicates.len();
        let mut batch = Moments::default();
        for (i, p) in partials.iter().enumerate().filter(|(_, p)| p.count > 0) {
            let sum = p.sum as f64 + p.compensation as f64;
            let m = Moments::from_sums(shift, sum, p.sum_sq as f64, p.weight as f64);
            batch = batch.merge(m);
            self.replicates[i % r] = self.replicates[i % r].merge(m);
            self.sums.add(sum, p.weight as f64);
            self.replicate_sums[i % r].add(sum, p.weight as f64);
            self.samples += p.count as u64;
            self.inv_pdf_sum += p.inv_pdf as f64;
            self.max_value = self.max_value.max(p.max_value as f64);
            self.nonfinite += p.nonfinite as u64;
            self.zero_pdf += p.zero_pdf as u64;
            self.blocks += 1;
            let bits = (p.max_value as f64).to_bits();
            if self.top_block_maxima.len() < TOP_BLOCKS {
                self.top_block_maxima.push(std::cmp::Reverse(bits));
            } else if self.top_block_maxima.peek().is_some_and(|m| m.0 < bits) {
                self.top_block_maxima.pop();
                self.top_block_maxima.push(std::cmp::Reverse(bits));
            }
        }
        if batch.weight > 0.0 {
            self.batches.push((batch.weight, batch.mean));
        }
        self.moments = self.moments.merge(batch);
        self.history.push((self.samples, self.standard_error()));
    }

    /// The replicates' means, of those that have samples.
    pub fn replicate_means(&self) -> Vec<f64> {
        self.replicate_sums.iter().filter(|m| m.weight.value() > 0.0).map(|m| m.mean()).collect()
    }

    /// The estimate: the mean of the samples, or with replicates the mean of their means,
    /// both from compensated sums.
    pub fn estimate(&self) -> f64 {
        match self.model {
            ErrorModel::Replicates { .. } => {
                let means = self.replicate_means();
                let mut sum = CompensatedSum::default();
                means.iter().for_each(|m| sum.add(*m));
                if means.is_empty() { f64::NAN } else { sum.value() / means.len() as f64 }
            }
            _ if self.sums.weight.value() > 0.0 => self.sums.mean(),
            _ => self.moments.mean,
        }
    }

    /// The variance of one sample's value.
    pub fn variance(&self) -> f64 {
        if self.moments.weight > 1.0 { self.moments.m2 / (self.moments.weight - 1.0) } else { f64::NAN }
    }

    /// The standard error of the independent-sample formula, s / sqrt(N), whatever the model.
    pub fn naive_standard_error(&self) -> f64 {
        (self.variance() / self.moments.weight).sqrt()
    }

    /// The standard error the error model gives (0 for deterministic points, NaN while it
    /// cannot be known: one sample, or fewer than two replicates with samples).
    pub fn standard_error(&self) -> f64 {
        self.interval().standard_error
    }

    /// The estimate with its standard error and 95% half-width, by the error model.
    pub fn interval(&self) -> Interval {
        let estimate = self.estimate();
        let (standard_error, quantile) = match self.model {
            ErrorModel::Independent => (self.naive_standard_error(), 1.96),
            ErrorModel::Deterministic => (0.0, 0.0),
            ErrorModel::Replicates { .. } => {
                let means = self.replicate_means();
                let r = means.len();
                if r < 2 {
                    (f64::NAN, f64::NAN)
                } else {
                    let spread = means.iter().map(|m| (m - estimate).powi(2)).sum::<f64>() / (r as f64 - 1.0);
                    ((spread / r as f64).sqrt(), student_t_95(r as u32 - 1))
                }
            }
        };
        Interval { estimate, standard_error, half_width: quantile * standard_error }
    }

    /// Standard error from the spread of batch means (needs 8 or more batches, and
    /// independent samples: batches of a dependent point set are not).
    pub fn batch_means_error(&self) -> Option<f64> {
        if self.batches.len() < 8 || self.model != ErrorModel::Independent {
            return None;
        }
        let total: f64 = self.batches.iter().map(|b| b.0).sum();
        let mean = self.moments.mean;
        let k = self.batches.len() as f64;
        let spread: f64 =
            self.batches.iter().map(|(w, m)| w / total * k * (m - mean).powi(2)).sum::<f64>() / (k - 1.0);
        Some((spread / k).sqrt())
    }

    /// Hill's estimate of the tail index of |v| from the top block maxima (the maxima of
    /// blocks share the tail index of the values). Below 2 the variance is infinite.
    /// None with fewer than 256 blocks; infinite for bounded, equal maxima.
    pub fn tail_index(&self) -> Option<f64> {
        if self.blocks < 256 {
            return None;
        }
        let k = ((self.blocks / 8) as usize).min(TOP_BLOCKS);
        let mut top: Vec<f64> = self.top_block_maxima.iter().map(|r| f64::from_bits(r.0)).collect();
        top.sort_by(|a, b| b.total_cmp(a));
        let threshold = top[k - 1];
        if threshold.is_nan() || threshold <= 0.0 {
            return None;
        }
        let sum: f64 = top[..k - 1].iter().map(|m| (m / threshold).ln()).sum();
        Some(if sum > 0.0 { (k - 1) as f64 / sum } else { f64::INFINITY })
    }

    /// The largest |value|'s share of |sum of values|.
    pub fn max_share(&self) -> f64 {
        let sum = (self.moments.mean * self.moments.weight).abs();
        if sum > 0.0 { self.max_value / sum } else { 0.0 }
    }
}

/// What went wrong, or might have.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Diagnostics {
    pub nonfinite_weights: u64,
    pub zero_pdf_samples: u64,
    pub max_weight_share: f64,
    /// Hill's tail index of the weights: at or below 2, their variance is infinite.
    pub tail_index: Option<f64>,
    /// E[1/p] over samples in D, which estimates Vol(D) for a normalised pdf covering D.
    pub mean_inverse_pdf: Option<f64>,
    pub domain_volume: f64,
    pub batch_means_error: Option<f64>,
    pub warnings: Vec<String>,
}

/// A spread per sample below this share of the estimate is treated as no variance.
const NEGLIGIBLE_SPREAD: f64 = 1e-3;

/// A tail index below this flags infinite variance (2, plus room for the estimate's
/// standard error of about alpha / sqrt(k) with k up to 1024 maxima).
pub const HEAVY_TAIL_INDEX: f64 = 2.3;

impl Diagnostics {
    pub fn new(
        acc: &Accumulator,
        volume: f64,
        monte_carlo: bool,
        pdf_mass: Option<f64>,
        uncovered: Option<String>,
    ) -> Diagnostics {
        let mut d = Diagnostics {
            nonfinite_weights: acc.nonfinite,
            zero_pdf_samples: acc.zero_pdf,
            max_weight_share: acc.max_share(),
            tail_index: if monte_carlo { acc.tail_index().filter(|a| a.is_finite()) } else { None },
            mean_inverse_pdf: monte_carlo.then(|| acc.inv_pdf_sum / acc.samples.max(1) as f64),
            domain_volume: volume,
            batch_means_error: if monte_carlo { acc.batch_means_error() } else { None },
            warnings: Vec::new(),
        };
        if acc.nonfinite > 0 {
            d.warnings.push(format!("{} weights f/p were NaN or Inf and were left out", acc.nonfinite));
        }
        if acc.zero_pdf > 0 {
            d.warnings.push(format!("{} samples had p = 0 but f != 0: the estimate is biased", acc.zero_pdf));
        }
        if let Some(gap) = uncovered {
            d.warnings.push(gap);
        }
        if let Some(mass) = pdf_mass
            && (mass - 1.0).abs() > 1e-3
        {
            d.warnings.push(format!(
                "the pdf integrates to {mass:.4}, not 1: unnormalised, the estimate is off by that factor (E[1/p] = {:.4} against Vol(D) = {volume:.4})",
                d.mean_inverse_pdf.unwrap_or(f64::NAN)
            ));
        }
        if monte_carlo {
            if let Some(alpha) = d.tail_index
                && alpha < HEAVY_TAIL_INDEX
            {
                d.warnings.push(format!(
                    "heavy tail: the weights' tail index is about {alpha:.2} (the largest is {:.2e} of the sum): at 2 or below the variance is infinite and the error bar is not to be trusted",
                    d.max_weight_share
                ));
            }
            if let Some(bm) = d.batch_means_error {
                let se = acc.standard_error();
                if se > 0.0 && (bm / se > 2.0 || se / bm > 2.0) {
                    d.warnings.push(format!(
                        "batch means give a standard error of {bm:.3e}, the samples {se:.3e}: trust neither"
                    ));
                }
            }
            // The standard error times sqrt(N) should settle; growth means it is not
            // shrinking like N^-1/2. A spread per sample under 1/1000 of the estimate is a
            // variance next to zero (p all but proportional to f), whose growth is noise.
            if let (Some(&(n0, e0)), Some(&(n1, e1))) =
                (acc.history.iter().find(|(n, _)| *n as f64 >= acc.samples as f64 / 16.0), acc.history.last())
                && n1 >= 16 * n0.max(1)
                && e0 > 0.0
                && e1 * (n1 as f64).sqrt() > 1.5 * e0 * (n0 as f64).sqrt()
                && e1 * (n1 as f64).sqrt() > NEGLIGIBLE_SPREAD * acc.estimate().abs()
            {
                d.warnings.push(format!(
                    "the standard error is not shrinking like N^-1/2: sqrt(N) x error grew from {:.3e} to {:.3e}",
                    e0 * (n0 as f64).sqrt(),
                    e1 * (n1 as f64).sqrt()
                ));
            }
        }
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chan_merge_equals_the_two_pass_answer() {
        let xs: Vec<f64> = (0..1000).map(|i| ((i * 37) % 101) as f64 * 0.01 + 5.0).collect();
        let moments = |v: &[f64]| {
            let mean = v.iter().sum::<f64>() / v.len() as f64;
            Moments { weight: v.len() as f64, mean, m2: v.iter().map(|x| (x - mean).powi(2)).sum() }
        };
        let whole = moments(&xs);
        let merged = moments(&xs[..313]).merge(moments(&xs[313..]));
        assert!((whole.mean - merged.mean).abs() < 1e-12);
        assert!((whole.m2 - merged.m2).abs() < 1e-9 * whole.m2);
    }

    /// Neumaier's sum keeps what a plain sum loses: 1 + 1e-16 a million times.
    #[test]
    fn compensated_sums_keep_small_terms() {
        let mut s = CompensatedSum::default();
        let mut plain = 0.0f64;
        s.add(1.0);
        plain += 1.0;
        for _ in 0..1_000_000 {
            s.add(1e-16);
            plain += 1e-16;
        }
        assert_eq!(plain, 1.0);
        assert!((s.value() - (1.0 + 1e-10)).abs() < 1e-22);
    }

    #[test]
    fn student_t_quantiles_match_tables() {
        for (dof, t) in [(1, 12.706), (2, 4.303), (15, 2.131), (30, 2.042), (1000, 1.962)] {
            assert!((student_t_95(dof) - t).abs() < 1e-3, "dof {dof}: {}", student_t_95(dof));
        }
    }

    /// Replicates: the estimate is the mean of their means, the error their spread.
    #[test]
    fn replicate_intervals_come_from_the_spread_of_the_replicates() {
        let mut acc = Accumulator::new(ErrorModel::Replicates { replicates: 4 });
        let part = |sum: f32| Partial { sum, weight: 2.0, count: 2, ..Default::default() };
        // Replicate r sums 2 (r + 1) over 2 points: means 1, 2, 3, 4.
        acc.add_batch(&[part(2.0), part(4.0), part(6.0), part(8.0)], 0.0);
        let i = acc.interval();
        assert_eq!(i.estimate, 2.5);
        let se = (5.0f64 / 3.0 / 4.0).sqrt();
        assert!((i.standard_error - se).abs() < 1e-12);
        assert!((i.half_width - student_t_95(3) * se).abs() < 1e-12);
        assert!(acc.batch_means_error().is_none());
    }

    #[test]
    fn sums_keep_zero_variance_exact() {
        let m = Moments::from_sums(0.5, 0.5e6, 0.0, 1e6);
        assert_eq!((m.mean, m.m2), (0.5, 0.0));
        // Values 1 and 3 around a shift of 1.5: mean 2, m2 = 2 (two values, each 1 off).
        let m = Moments::from_sums(1.5, 4.0, 0.25 + 2.25, 2.0);
        assert_eq!((m.mean, m.m2), (2.0, 2.0));
    }
}
