//! The one-sample Kolmogorov-Smirnov test against an exact CDF.

#[derive(Clone, Debug, PartialEq)]
pub struct KolmogorovSmirnov {
    pub statistic: f64,
    pub p_value: f64,
}

/// Tests sorted-or-not samples against `cdf`; NaN samples make D = 1.
pub fn kolmogorov_smirnov(samples: &mut [f64], cdf: impl Fn(f64) -> f64) -> KolmogorovSmirnov {
    let n = samples.len();
    if n == 0 || samples.iter().any(|x| x.is_nan()) {
        return KolmogorovSmirnov { statistic: 1.0, p_value: 0.0 };
    }
    samples.sort_by(f64::total_cmp);
    let mut d: f64 = 0.0;
    for (i, &x) in samples.iter().enumerate() {
        let f = cdf(x);
        d = d.max(f - i as f64 / n as f64).max((i + 1) as f64 / n as f64 - f);
    }
    KolmogorovSmirnov { statistic: d, p_value: kolmogorov_q(n, d) }
}

/// P(D_n > d), by the asymptotic Kolmogorov series with Stephens' small-n correction.
pub fn kolmogorov_q(n: usize, d: f64) -> f64 {
    let sqrt_n = (n as f64).sqrt();
    let lambda = (sqrt_n + 0.12 + 0.11 / sqrt_n) * d;
    if lambda < 0.2 {
        return 1.0;
    }
    let mut sum = 0.0;
    for k in 1..=100 {
        let k = k as f64;
        let term = 2.0 * (-1f64).powf(k - 1.0) * (-2.0 * k * k * lambda * lambda).exp();
        sum += term;
        if term.abs() < 1e-16 {
            break;
        }
    }
    sum.clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn critical_values_match_tables() {
        // lambda = 1.358 is the asymptotic 5% point, 1.628 the 1% point.
        let n = 1_000_000;
        assert!((kolmogorov_q(n, 1.358 / (n as f64).sqrt()) - 0.05).abs() < 1e-3);
        assert!((kolmogorov_q(n, 1.628 / (n as f64).sqrt()) - 0.01).abs() < 5e-4);
    }

    #[test]
    fn a_shifted_sample_is_rejected() {
        let mut xs: Vec<f64> = (0..1000).map(|i| (i as f64 + 0.5) / 1000.0 * 0.9).collect();
        assert!(kolmogorov_smirnov(&mut xs, |x| x.clamp(0.0, 1.0)).p_value < 1e-6);
        let mut ys: Vec<f64> = (0..1000).map(|i| (i as f64 + 0.5) / 1000.0).collect();
        assert!(kolmogorov_smirnov(&mut ys, |x| x.clamp(0.0, 1.0)).p_value > 0.99);
    }
}
