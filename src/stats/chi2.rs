//! Pearson's chi-square goodness-of-fit test in the manner of renderer test suites:
//! cells with expected counts below 5 pooled, dof = terms - 1, p from the regularised
//! upper incomplete gamma function.

pub const MIN_EXPECTED: f64 = 5.0;

#[derive(Clone, Debug, PartialEq)]
pub struct ChiSquare {
    pub statistic: f64,
    pub dof: usize,
    pub p_value: f64,
    pub pooled_cells: usize,
    /// A failure that needs no statistics: samples where the pdf is zero.
    pub failure: Option<String>,
}

/// Tests observed counts against expected counts (same length, cell by cell).
pub fn chi_square(observed: &[f64], expected: &[f64]) -> ChiSquare {
    assert_eq!(observed.len(), expected.len());
    let total: f64 = observed.iter().sum();
    let zero = 1e-12 * total.max(1.0);
    if let Some(i) = (0..observed.len()).find(|&i| expected[i] <= zero && observed[i] > 0.0) {
        return ChiSquare {
            statistic: f64::INFINITY,
            dof: 0,
            p_value: 0.0,
            pooled_cells: 0,
            failure: Some(format!("{} samples in cell {i}, where the pdf integrates to zero", observed[i])),
        };
    }
    let mut order: Vec<usize> = (0..observed.len()).collect();
    order.sort_by(|&a, &b| expected[a].total_cmp(&expected[b]));
    let (mut statistic, mut terms, mut pooled_cells) = (0.0, 0usize, 0usize);
    let (mut pooled_obs, mut pooled_exp) = (0.0, 0.0);
    for i in order {
        if expected[i] <= zero {
            continue;
        }
        if expected[i] < MIN_EXPECTED || (pooled_exp > 0.0 && pooled_exp < MIN_EXPECTED) {
            pooled_obs += observed[i];
            pooled_exp += expected[i];
            pooled_cells += 1;
        } else {
            statistic += (observed[i] - expected[i]).powi(2) / expected[i];
            terms += 1;
        }
    }
    if pooled_exp > 0.0 {
        statistic += (pooled_obs - pooled_exp).powi(2) / pooled_exp;
        terms += 1;
    }
    let dof = terms.saturating_sub(1);
    let p_value = if dof == 0 { 1.0 } else { upper_regularized_gamma(dof as f64 / 2.0, statistic / 2.0) };
    ChiSquare { statistic, dof, p_value, pooled_cells, failure: None }
}

/// Q(a, x) = Gamma(a, x) / Gamma(a): the series below a + 1, Lentz's continued fraction
/// above (as in Numerical Recipes), iterated to convergence so large dof stay accurate.
/// (`puruspe::gammq` returns NaN at a = 2000, x = 1950 and exactly 0 in the far tail, so
/// it is not used here.)
pub fn upper_regularized_gamma(a: f64, x: f64) -> f64 {
    if x.is_nan() || a <= 0.0 {
        return f64::NAN;
    }
    if x <= 0.0 {
        return 1.0;
    }
    if x.is_infinite() {
        return 0.0;
    }
    let prefactor = (-x + a * x.ln() - puruspe::ln_gamma(a)).exp();
    if x < a + 1.0 {
        let (mut ap, mut term) = (a, 1.0 / a);
        let mut sum = term;
        for _ in 0..1_000_000 {
            ap += 1.0;
            term *= x / ap;
            sum += term;
            if term.abs() < sum.abs() * 1e-16 {
                break;
            }
        }
        (1.0 - sum * prefactor).clamp(0.0, 1.0)
    } else {
        let tiny = 1e-300;
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / tiny;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..1_000_000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < tiny {
                d = tiny;
            }
            c = b + an / c;
            if c.abs() < tiny {
                c = tiny;
            }
            d = 1.0 / d;
            let delta = d * c;
            h *= delta;
            if (delta - 1.0).abs() < 1e-16 {
                break;
            }
        }
        (prefactor * h).clamp(0.0, 1.0)
    }
}

/// Per-test significance that keeps the family-wise rate at `alpha` over `tests` tests.
pub fn sidak(alpha: f64, tests: usize) -> f64 {
    1.0 - (1.0 - alpha).powf(1.0 / tests.max(1) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_upper_gamma_is_exact_in_the_body_and_the_far_tail() {
        // For whole a = n, Q(n, x) = e^-x sum_{k<n} x^k / k!.
        let exact = |n: u32, x: f64| {
            let (mut term, mut sum) = (1.0f64, 1.0f64);
            for k in 1..n {
                term *= x / k as f64;
                sum += term;
            }
            (-x).exp() * sum
        };
        for (n, x) in [(5, 2.0), (5, 8.0), (5, 60.0), (5, 200.0), (50, 300.0), (3, 700.0)] {
            let (got, want) = (upper_regularized_gamma(n as f64, x), exact(n, x));
            assert!(want > 0.0 && (got / want - 1.0).abs() < 1e-10, "Q({n}, {x}) = {got:e}, exact {want:e}");
        }
        assert!(upper_regularized_gamma(2.0, f64::NAN).is_nan());
        assert!(upper_regularized_gamma(0.0, 1.0).is_nan());
        assert_eq!(upper_regularized_gamma(2.0, -1.0), 1.0);
        assert_eq!(upper_regularized_gamma(2.0, f64::INFINITY), 0.0);
    }

    #[test]
    fn p_value_matches_tables() {
        // chi2 = 3.84 at 1 dof is the 5% point; 18.307 at 10 dof is the 5% point.
        let p1 = chi_square(&[60.0, 40.0], &[50.0, 50.0]);
        assert_eq!(p1.dof, 1);
        assert!((p1.statistic - 4.0).abs() < 1e-12);
        assert!((p1.p_value - 0.0455).abs() < 1e-3);
        assert!((upper_regularized_gamma(5.0, 18.307 / 2.0) - 0.05).abs() < 1e-4);
    }

    /// Large dof against the Wilson-Hilferty normal approximation (accurate to ~1e-4 there).
    #[test]
    fn p_value_is_accurate_at_large_dof() {
        for (k, x) in [(1000.0f64, 1000.0f64), (1023.0, 1100.0), (4000.0, 3900.0)] {
            let h = 2.0 / (9.0 * k);
            let z = ((x / k).powf(1.0 / 3.0) - (1.0 - h)) / h.sqrt();
            let normal_tail = 0.5 * puruspe::erfc(z / std::f64::consts::SQRT_2);
            let q = upper_regularized_gamma(k / 2.0, x / 2.0);
            assert!((q - normal_tail).abs() < 1e-3, "k = {k}, x = {x}: {q} vs {normal_tail}");
        }
    }

    #[test]
    fn samples_where_pdf_is_zero_fail_at_once() {
        let r = chi_square(&[10.0, 1.0], &[11.0, 0.0]);
        assert!(r.failure.is_some());
        assert_eq!(r.p_value, 0.0);
    }

    #[test]
    fn small_cells_are_pooled() {
        // 1.5 + 1.5 + 2.5 reaches 5 and forms one term; with the two large cells, dof = 2.
        let r = chi_square(&[1.0, 2.0, 3.0, 100.0, 97.0], &[1.5, 1.5, 2.5, 98.5, 98.5]);
        assert_eq!(r.pooled_cells, 3);
        assert_eq!(r.dof, 2);
    }

    /// Šidák's level is the one at which m independent tests, each at it, reject one or
    /// more with probability alpha: 1 - (1 - a)^m = alpha, to rounding. Bonferroni's
    /// alpha / m is smaller and misses that family-wise level (for m = 20, 0.009953).
    #[test]
    fn sidak_gives_the_family_wise_level_exactly() {
        assert!((sidak(0.01, 1) - 0.01).abs() < 1e-15);
        for (alpha, m) in [(0.01, 20usize), (0.05, 3), (0.001, 1000), (0.01, 64)] {
            let level = sidak(alpha, m);
            let family_wise = 1.0 - (1.0 - level).powi(m as i32);
            assert!((family_wise - alpha).abs() < 1e-9 * alpha, "m = {m}: {family_wise}");
            let bonferroni = 1.0 - (1.0 - alpha / m as f64).powi(m as i32);
            assert!(alpha - bonferroni > 1e-4 * alpha, "m = {m}: Bonferroni's {bonferroni} is as close");
            assert!(level > alpha / m as f64, "m = {m}: {level} is no larger than alpha / m");
        }
    }
}
