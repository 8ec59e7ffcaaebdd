//! Views that carry the lecture's arguments: the area under a curve by rectangles and
//! trapezoids, the probability of a range from the CDF, moments against their sample
//! estimates, the estimator F_N as a random variable, and what 1/p does to a segment.
//! Each is a line chart (shading is a band), so one drawing path and one legend serve all.

use super::model::{Hue, LineChart, MethodKind, Panel, Series};
use crate::integrate::integrands::{Integrand, IntegrationDomain};
use crate::integrate::method::Estimator;
use crate::warp::{Domain, Warp, warps};

/// Points a drawn curve is sampled at: 32 per period of the high-frequency integrand.
const CURVE_POINTS: usize = 4096;

/// f sampled on [a, b], without the points that its neighbours' chord passes within a
/// fraction of a pixel of (`simplify_curve`).
fn curve(a: f64, b: f64, f: impl Fn(f64) -> f64) -> Vec<[f64; 2]> {
    let points: Vec<[f64; 2]> =
        (0..=CURVE_POINTS).map(|i| a + (b - a) * i as f64 / CURVE_POINTS as f64).map(|x| [x, f(x)]).collect();
    super::simplify::simplify_curve(&points)
}

fn chart(title: String, x_label: &str, y_label: &str, series: Vec<Series>) -> Panel {
    Panel::Lines(LineChart {
        title,
        x_label: x_label.into(),
        y_label: y_label.into(),
        log_x: false,
        log_y: false,
        series,
        y_marks: Vec::new(),
    })
}

/// The interval of a 1D integrand.
pub fn interval_of(integrand: &Integrand) -> Option<(f64, f64)> {
    match integrand.domain() {
        IntegrationDomain::Interval { a, b } => Some((a, b)),
        _ => None,
    }
}

/// What a title says of a drawn window.
fn shown(window: Option<(f64, f64)>) -> String {
    window.map_or(String::new(), |(a, b)| format!("; drawn on [{a}, {b}]"))
}

/// Where an outline goes down to the axis and up again, it comes up this share of a piece
/// to the side.
const HAIR: f64 = 1e-3;

/// Pieces a rectangles or trapezoids view divides the interval into.
pub fn pieces(n: u64) -> usize {
    n.clamp(1, 4096) as usize
}

/// Rectangles up to this many have their midpoints marked.
const MARKED_MIDPOINTS: usize = 64;

/// The n midpoint rectangles under f on [a, b] (outline and shading) and their sum; those
/// in `window` are drawn (all of them without one).
pub fn rectangles(integrand: &Integrand, n: usize, window: Option<(f64, f64)>) -> Option<Panel> {
    let (a, b) = interval_of(integrand)?;
    let (lo, hi) = window.map_or((a, b), |(l, h)| (l.max(a), h.min(b)));
    let f = |x: f64| integrand.eval(&[x]);
    let h = (b - a) / n as f64;
    // Down to the axis at x1 and up again a hair to its right: a polyline that turns back
    // on itself is drawn with a spike at the turn.
    let hair = HAIR * h;
    let mut outline = vec![[lo, 0.0]];
    let mut band = Vec::with_capacity(2 * n);
    let mut sum = 0.0;
    for i in 0..n {
        let (x0, x1) = (a + i as f64 * h, a + (i + 1) as f64 * h);
        let y = f(0.5 * (x0 + x1));
        sum += y * h;
        if x0 >= lo - 1e-12 && x1 <= hi + 1e-12 {
            outline.extend([[x0 + hair, y], [x1, y], [x1, 0.0], [x1 + hair, 0.0]]);
            band.extend([[x0, 0.0, y], [x1, 0.0, y]]);
        }
    }
    let exact = integrand.reference();
    // Named as the rule's error is in the chart beside it, so the legend lists it once (the
    // sum is in the panel's title).
    let mut shaded = Series::curve(Estimator::Midpoint.name(), outline, Hue::Method(MethodKind::Midpoint, 0));
    shaded.band = band;
    let mut series = vec![
        Series::curve(format!("f(x) = {}", integrand.formula()), curve(lo, hi, f), Hue::Function),
        shaded,
    ];
    // Where the rule evaluates f, marked while there are few enough to see: rectangles of
    // zero height (on f's zeros) show nothing else.
    if n <= MARKED_MIDPOINTS {
        let midpoints: Vec<[f64; 2]> = (0..n)
            .map(|i| a + (i as f64 + 0.5) * h)
            .filter(|x| (lo - 1e-12..=hi + 1e-12).contains(x))
            .map(|x| [x, f(x)])
            .collect();
        let mut marks =
            Series::measured(Estimator::Midpoint.name(), midpoints, Hue::Method(MethodKind::Midpoint, 0));
        marks.points_only = true;
        series.push(marks);
    }
    Some(chart(
        format!("area under f by {n} rectangles: {sum:.6} against F(b) - F(a) = {exact:.6}{}", shown(window)),
        "x",
        "f(x)",
        series,
    ))
}

/// The n trapezoids under f on [a, b] and their sum; those in `window` are drawn.
pub fn trapezoids(integrand: &Integrand, n: usize, window: Option<(f64, f64)>) -> Option<Panel> {
    let (a, b) = interval_of(integrand)?;
    let (lo, hi) = window.map_or((a, b), |(l, h)| (l.max(a), h.min(b)));
    let f = |x: f64| integrand.eval(&[x]);
    let h = (b - a) / n as f64;
    // Along the chords from node to node, down to the axis and back up (a hair to the
    // right, as for the rectangles) at each node.
    let hair = HAIR * h;
    let mut outline = Vec::with_capacity(4 * (n + 1));
    let mut band = Vec::with_capacity(n + 1);
    let mut sum = 0.0;
    for i in 0..=n {
        let x = a + i as f64 * h;
        let y = f(x);
        sum += if i == 0 || i == n { 0.5 * y * h } else { y * h };
        if (lo - 1e-12..=hi + 1e-12).contains(&x) {
            outline.extend([[x - hair, y], [x - hair, 0.0], [x, 0.0], [x, y]]);
            band.push([x, 0.0, y]);
        }
    }
    let exact = integrand.reference();
    let mut shaded =
        Series::curve(Estimator::Trapezoid.name(), outline, Hue::Method(MethodKind::Trapezoid, 0));
    shaded.band = band;
    Some(chart(
        format!("area under f by {n} trapezoids: {sum:.6} against F(b) - F(a) = {exact:.6}{}", shown(window)),
        "x",
        "f(x)",
        vec![
            Series::curve(format!("f(x) = {}", integrand.formula()), curve(lo, hi, f), Hue::Function),
            shaded,
        ],
    ))
}

/// P(a <= X <= b): the pdf shaded over [a, b], and the CDF with P(a) and P(b) marked.
/// `samples` are the first samples of the warp, whose share in [a, b] is reported.
pub fn probability(
    warp: &Warp,
    table: &[f32],
    (a, b): (f64, f64),
    samples: &[f64],
) -> Result<Vec<Panel>, String> {
    let cdf = |x: f64| warps::cdf(warp, table, x);
    let (pa, pb) = match (cdf(a), cdf(b)) {
        (Some(pa), Some(pb)) => (pa, pb),
        _ => {
            return Err(format!(
                "the probability view needs a closed-form CDF, which {} has not",
                warp.name()
            ));
        }
    };
    let (lo, hi) = warp.domain().display_range();
    let (lo, hi) = (lo.min(a), hi.max(b));
    let pdf = |x: f64| warps::pdf(warp, table, [x, 0.0, 0.0]);
    let top = curve(lo, hi, pdf).iter().map(|p| p[1]).fold(0.0f64, f64::max).max(1e-9) * 1.05;
    let inside = samples.iter().filter(|&&x| a <= x && x <= b).count();
    let share = inside as f64 / samples.len().max(1) as f64;
    let mut shaded =
        Series::curve(format!("P({a} <= X <= {b}) = {:.4}", pb - pa), curve(a, b, pdf), Hue::Area);
    shaded.band = curve(a, b, pdf).iter().map(|p| [p[0], 0.0, p[1]]).collect();
    let bounds = |top: f64| {
        vec![
            Series::guide(format!("a = {a}, b = {b}"), vec![[a, 0.0], [a, top]], false),
            Series::guide(format!("a = {a}, b = {b}"), vec![[b, 0.0], [b, top]], false),
        ]
    };
    let mut density = vec![Series::curve("pdf p(x)", curve(lo, hi, pdf), Hue::Function), shaded];
    density.extend(bounds(top));
    let mut cumulative =
        vec![Series::curve("CDF P(x)", curve(lo, hi, |x| cdf(x).unwrap_or(f64::NAN)), Hue::Cdf)];
    cumulative.extend(bounds(1.0));
    cumulative.push(Series::guide(format!("P(a) = {pa:.4}, P(b) = {pb:.4}"), vec![[lo, pa], [a, pa]], true));
    cumulative.push(Series::guide(format!("P(a) = {pa:.4}, P(b) = {pb:.4}"), vec![[lo, pb], [b, pb]], true));
    Ok(vec![
        chart(
            format!(
                "pdf: the shaded area is P({a} <= X <= {b}) = {:.4}; {:.2}% of {} samples fell there",
                pb - pa,
                100.0 * share,
                samples.len()
            ),
            "x",
            "p(x)",
            density,
        ),
        chart(format!("CDF: P(b) - P(a) = {pb:.4} - {pa:.4} = {:.4}", pb - pa), "x", "P(x)", cumulative),
    ])
}

/// E[X] and Var[X] of a 1D warp: closed forms where they are short, otherwise by Simpson's
/// rule over its (bounded) domain, normalised by the mass there.
pub fn moments(warp: &Warp, table: &[f32]) -> Option<(f64, f64)> {
    if let Some(closed) = warp.kind().moments() {
        return Some(closed);
    }
    match warp.domain() {
        Domain::Discrete { first, count } => {
            let (mut m0, mut m1, mut m2) = (0.0, 0.0, 0.0);
            for k in 0..count {
                let x = first + k as f64;
                let p = warps::pdf(warp, table, [x, 0.0, 0.0]);
                (m0, m1, m2) = (m0 + p, m1 + p * x, m2 + p * x * x);
            }
            let mean = m1 / m0;
            Some((mean, m2 / m0 - mean * mean))
        }
        Domain::Interval { lo, hi } => {
            let steps = 4096;
            let h = (hi - lo) / steps as f64;
            let (mut m0, mut m1, mut m2) = (0.0, 0.0, 0.0);
            for i in 0..=steps {
                let x = lo + i as f64 * h;
                let w = if i == 0 || i == steps {
                    1.0
                } else if i % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                let p = w * warps::pdf(warp, table, [x, 0.0, 0.0]);
                (m0, m1, m2) = (m0 + p, m1 + p * x, m2 + p * x * x);
            }
            let mean = m1 / m0;
            (m0 > 0.0).then(|| (mean, m2 / m0 - mean * mean))
        }
        _ => None,
    }
}

/// The sample mean and variance of the first N samples, N = 16, 32, ... up to all of them,
/// against E[X] and Var[X].
pub fn moments_chart(warp: &Warp, table: &[f32], samples: &[f64]) -> Result<Panel, String> {
    let (mean, var) =
        moments(warp, table).ok_or_else(|| format!("the moments view has no E[X] for {}", warp.name()))?;
    let mut ns = Vec::new();
    let mut n = 16usize;
    while n < samples.len() {
        ns.push(n);
        n *= 2;
    }
    ns.push(samples.len());
    let (mut sum, mut sum_sq, mut taken) = (0.0, 0.0, 0usize);
    let (mut means, mut vars) = (Vec::new(), Vec::new());
    for &n in ns.iter().filter(|&&n| n >= 2) {
        for &x in &samples[taken..n] {
            let d = x - mean;
            (sum, sum_sq) = (sum + d, sum_sq + d * d);
        }
        taken = n;
        // About the exact mean, so the sums stay well conditioned; then the unbiased variance.
        let m = sum / n as f64;
        means.push([n as f64, mean + m]);
        vars.push([n as f64, (sum_sq - n as f64 * m * m) / (n as f64 - 1.0)]);
    }
    let (last_mean, last_var) =
        (means.last().map_or(f64::NAN, |p| p[1]), vars.last().map_or(f64::NAN, |p| p[1]));
    let ends = |y: f64| vec![[16.0f64.min(samples.len() as f64), y], [samples.len() as f64, y]];
    let mut panel = chart(
        format!(
            "sample mean {last_mean:.4} and variance {last_var:.4} of {} samples, against E[X] = {mean:.4} and Var[X] = {var:.4}",
            samples.len()
        ),
        "N",
        "value",
        vec![
            Series::curve("sample mean", means, Hue::Mean),
            Series::curve("sample variance", vars, Hue::Variance),
            // One name, so the legend lists the two exact lines once.
            Series::curve(format!("exact E[X] = {mean:.4}, Var[X] = {var:.4}"), ends(mean), Hue::Exact),
            Series::curve(format!("exact E[X] = {mean:.4}, Var[X] = {var:.4}"), ends(var), Hue::Exact),
        ],
    );
    if let Panel::Lines(l) = &mut panel {
        l.log_x = true;
    }
    Ok(panel)
}

/// F_N over many seeds at each N: the estimator as a random variable.
#[derive(Clone, Debug)]
pub struct EstimatorRuns {
    pub method: String,
    pub reference: f64,
    /// (N, one estimate per seed).
    pub runs: Vec<(u64, Vec<f64>)>,
    /// Var[f/p] over every sample of the largest N.
    pub variance: f64,
}

/// Seeds and sample counts of the estimator view.
pub const ESTIMATOR_SEEDS: u32 = 400;
pub const ESTIMATOR_NS: [u64; 3] = [16, 64, 256];

/// Histograms of F_N, one per N, centred on the integral, with their spread against
/// sqrt(Var[f/p] / N).
pub fn estimator_chart(runs: &EstimatorRuns) -> Panel {
    let all = runs.runs.iter().flat_map(|(_, e)| e.iter().copied()).filter(|v| v.is_finite());
    let (lo, hi) = all.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
    let (lo, hi) = if hi > lo { (lo, hi) } else { (runs.reference - 1.0, runs.reference + 1.0) };
    let bins = 40;
    let width = (hi - lo) / bins as f64;
    let mut series = Vec::new();
    let mut spreads = Vec::new();
    let mut top = 0.0f64;
    for (i, (n, estimates)) in runs.runs.iter().enumerate() {
        let mut counts = vec![0usize; bins];
        for &e in estimates.iter().filter(|e| e.is_finite()) {
            counts[(((e - lo) / width) as usize).min(bins - 1)] += 1;
        }
        let density = |c: usize| c as f64 / (estimates.len().max(1) as f64 * width);
        let mut outline = vec![[lo, 0.0]];
        let mut band = Vec::new();
        for (k, &c) in counts.iter().enumerate() {
            let (x0, x1) = (lo + k as f64 * width, lo + (k + 1) as f64 * width);
            outline.extend([[x0, density(c)], [x1, density(c)]]);
            band.extend([[x0, 0.0, density(c)], [x1, 0.0, density(c)]]);
            top = top.max(density(c));
        }
        outline.push([hi, 0.0]);
        let count = estimates.len() as f64;
        let mean = estimates.iter().sum::<f64>() / count;
        let sd = (estimates.iter().map(|e| (e - mean) * (e - mean)).sum::<f64>() / (count - 1.0)).sqrt();
        let predicted = (runs.variance / *n as f64).sqrt();
        spreads.push(format!("{predicted:.3}"));
        let mut s = Series::curve(
            format!("F_N at N = {n}: mean {mean:.4}, sd {sd:.4}"),
            outline,
            Hue::Ordinal(i as u8),
        );
        s.band = band;
        series.push(s);
    }
    // Named and drawn as the integration charts draw it: one legend entry for one value.
    series.push(Series::exact(runs.reference, vec![[runs.reference, 0.0], [runs.reference, top * 1.05]]));
    chart(
        format!(
            "F_N of {} over {} seeds; sd predicted by sqrt(Var[f/p] / N): {} (Var[f/p] measured: {:.4})",
            runs.method,
            runs.runs.first().map_or(0, |r| r.1.len()),
            spreads.join(", "),
            runs.variance
        ),
        "F_N",
        "density over seeds",
        series,
    )
}

/// Width of the segments view's segments.
pub const SEGMENT: f64 = 0.01;

/// Samples of p counted in segments of width 0.01 (against N p dx), and each segment's
/// samples weighted by 1/p over N (against its width): 1/p gives every segment its width back.
pub fn segments(warp: &Warp, table: &[f32], samples: &[f64], marked: Option<(f64, f64)>) -> Vec<Panel> {
    let (lo, hi) = warp.domain().display_range();
    let count = (((hi - lo) / SEGMENT).round() as usize).clamp(1, 2000);
    let n = samples.len().max(1) as f64;
    let pdf = |x: f64| warps::pdf(warp, table, [x, 0.0, 0.0]);
    let mut counts = vec![0usize; count];
    let mut weights = vec![0.0f64; count];
    for &x in samples {
        let k = ((x - lo) / SEGMENT).floor();
        if k >= 0.0 && (k as usize) < count {
            counts[k as usize] += 1;
            let p = pdf(x);
            weights[k as usize] += if p > 0.0 { 1.0 / p } else { f64::INFINITY };
        }
    }
    let steps = |v: &dyn Fn(usize) -> f64| -> (Vec<[f64; 2]>, Vec<[f64; 3]>) {
        let mut outline = vec![[lo, 0.0]];
        let mut band = Vec::new();
        for k in 0..count {
            let (x0, x1) = (lo + k as f64 * SEGMENT, lo + (k + 1) as f64 * SEGMENT);
            outline.extend([[x0, v(k)], [x1, v(k)]]);
            band.extend([[x0, 0.0, v(k)], [x1, 0.0, v(k)]]);
        }
        (outline, band)
    };
    let (outline, band) = steps(&|k| counts[k] as f64);
    let mut counted = Series::curve("samples per segment", outline, Hue::Counted);
    counted.band = band;
    // The two panels' expectations share a name, so the legend's one dashed line is both.
    let expectation = format!("expected: N p(x) dx samples (left), {SEGMENT} (right)");
    let expected = Series::guide(expectation.clone(), curve(lo, hi, |x| n * pdf(x) * SEGMENT), false);
    let (outline, band) = steps(&|k| weights[k] / n);
    let mut weighted = Series::curve("sum of 1/p over N", outline, Hue::Weighted);
    weighted.band = band;
    let width = Series::guide(expectation, vec![[lo, SEGMENT], [hi, SEGMENT]], false);
    let mut count_title = format!("samples of {} in segments of width {SEGMENT}", warp.name());
    let mut weight_title = "each segment's samples weighted by 1/p, over N: about its width".to_string();
    if let Some((a, _)) = marked {
        let k = ((a - lo) / SEGMENT).floor();
        if k >= 0.0 && (k as usize) < count {
            let k = k as usize;
            let x0 = lo + k as f64 * SEGMENT;
            count_title = format!(
                "{count_title}: [{x0:.2}, {:.2}] holds {} (N p dx = {:.1})",
                x0 + SEGMENT,
                counts[k],
                n * pdf(x0 + 0.5 * SEGMENT) * SEGMENT
            );
            weight_title =
                format!("{weight_title}: [{x0:.2}, {:.2}] gives {:.4}", x0 + SEGMENT, weights[k] / n);
        }
    }
    vec![
        chart(count_title, "x", "samples", vec![counted, expected]),
        chart(weight_title, "x", "sum of 1/p / N", vec![weighted, width]),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::warp::{Cosine, Discrete, DiskPolar, Exponential, Linear, Uniform};
    use std::f64::consts::{FRAC_PI_2, PI};

    fn lines(panel: &Panel) -> &LineChart {
        match panel {
            Panel::Lines(l) => l,
            other => panic!("a line chart, not {other:?}"),
        }
    }

    /// The number after `key` in `text` ("sum 0.785398" with key "sum ").
    fn number_after(text: &str, key: &str) -> f64 {
        let at = text.find(key).unwrap_or_else(|| panic!("'{key}' in '{text}'")) + key.len();
        let end = text[at..]
            .find(|c: char| !(c.is_ascii_digit() || ".-e".contains(c)))
            .map_or(text.len(), |e| at + e);
        text[at..end]
            .trim_end_matches('.')
            .parse()
            .unwrap_or_else(|e| panic!("'{}' in '{text}': {e}", &text[at..end]))
    }

    /// The rules' sums for cos on [0, pi/2] against their closed forms with h = pi / 2n:
    /// midpoints h / (2 sin(h/2)), trapezoids (h/2) cot(h/2); their shading has a rectangle
    /// (two band points) a piece, as high as f at its midpoint.
    #[test]
    fn rectangles_and_trapezoids_sum_to_the_rules_closed_forms() {
        for n in [1usize, 4, 7, 64] {
            let h = FRAC_PI_2 / n as f64;
            let midpoint = h / (2.0 * (0.5 * h).sin());
            let trapezoid = 0.5 * h / (0.5 * h).tan();
            let r = rectangles(&Integrand::Cos, n, None).unwrap();
            let shaded = &lines(&r).series[1];
            let title = &lines(&r).title;
            assert!((number_after(title, "rectangles: ") - midpoint).abs() < 1e-6, "{n}: {title}");
            assert!((number_after(&lines(&r).title, "= ") - 1.0).abs() < 1e-6, "{}", lines(&r).title);
            assert_eq!(shaded.band.len(), 2 * n);
            for (i, pair) in shaded.band.chunks(2).enumerate() {
                let y = ((i as f64 + 0.5) * h).cos();
                assert!((pair[0][2] - y).abs() < 1e-12 && (pair[1][2] - y).abs() < 1e-12, "{n}, piece {i}");
            }
            let t = trapezoids(&Integrand::Cos, n, None).unwrap();
            let shaded = &lines(&t).series[1];
            let title = &lines(&t).title;
            assert!((number_after(title, "trapezoids: ") - trapezoid).abs() < 1e-6, "{n}: {title}");
            assert_eq!(shaded.band.len(), n + 1);
        }
        // Drawn on a window, only the pieces inside it are shaded; the sum is all of them.
        let r = rectangles(&Integrand::Cos, 8, Some((0.0, FRAC_PI_2 / 2.0))).unwrap();
        assert_eq!(lines(&r).series[1].band.len(), 8);
    }

    /// P(0.5 <= X <= 1) of exponential(2) is e^-1 - e^-2; the share of samples is counted.
    #[test]
    fn the_probability_of_a_range_is_the_cdfs_difference() {
        let warp = Warp::Exponential(Exponential { lambda: 2.0 });
        let panels = probability(&warp, &[], (0.5, 1.0), &[0.1, 0.6, 0.7, 2.0, 1.0]).unwrap();
        let want = (-1.0f64).exp() - (-2.0f64).exp();
        let title = &lines(&panels[0]).title;
        assert!((number_after(title, "1) = ") - want).abs() < 1e-4, "{title}");
        assert!(title.contains("60.00% of 5 samples"), "{title}");
        let cdf = &lines(&panels[1]).title;
        assert!((number_after(cdf, "P(b) - P(a) = ") - (1.0 - (-2.0f64).exp())).abs() < 1e-4, "{cdf}");
        assert!(probability(&Warp::DiskPolar(DiskPolar::UNIFORM), &[], (0.0, 1.0), &[]).is_err());
    }

    /// E[X] and Var[X] against closed forms: linear on [2, 4] (28/9, 10 - (28/9)^2), cosine
    /// on [0, pi/2] (pi/2 - 1, pi - 3), a fair die (7/2, 35/12), exponential(4) (1/4, 1/16).
    #[test]
    fn moments_match_their_closed_forms() {
        let die = Warp::Discrete(Discrete { weights: vec![1.0; 6], first: 1.0 });
        let mean_linear = 28.0 / 9.0;
        for (warp, mean, var) in [
            (
                Warp::Linear(Linear { a: 2.0, b: 4.0, normalized: true }),
                mean_linear,
                10.0 - mean_linear * mean_linear,
            ),
            (Warp::Cosine(Cosine), FRAC_PI_2 - 1.0, PI - 3.0),
            (die.clone(), 3.5, 35.0 / 12.0),
            (Warp::Exponential(Exponential { lambda: 4.0 }), 0.25, 1.0 / 16.0),
        ] {
            let table = warp.table().unwrap_or_default();
            let (m, v) = moments(&warp, &table).unwrap();
            // A discrete warp's masses come from its f32 CDF: 1/6 within 2^-25.
            let tolerance = if table.is_empty() { 1e-9 } else { 1e-6 };
            assert!(
                (m - mean).abs() < tolerance && (v - var).abs() < tolerance,
                "{}: {m}, {v}",
                warp.describe()
            );
        }
        // The chart's last sample mean and variance are those of all the samples.
        let samples =
            [1.0, 2.0, 2.0, 6.0, 3.0, 5.0, 4.0, 1.0, 6.0, 6.0, 2.0, 3.0, 4.0, 5.0, 1.0, 2.0, 3.0, 6.0];
        let panel = moments_chart(&die, &die.table().unwrap(), &samples).unwrap();
        let chart = lines(&panel);
        let n = samples.len() as f64;
        let mean = samples.iter().sum::<f64>() / n;
        let var = samples.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
        let last = |s: usize| *chart.series[s].points.last().unwrap();
        assert_eq!(last(0)[0], n);
        assert!((last(0)[1] - mean).abs() < 1e-12 && (last(1)[1] - var).abs() < 1e-12, "{:?}", chart.series);
        assert!(chart.title.contains(&format!("sample mean {mean:.4} and variance {var:.4} of 18 samples")));
    }

    /// The estimator view's spreads are the sample standard deviations over seeds (in the
    /// legend), against sqrt(Var[f/p] / N) (in the title).
    #[test]
    fn the_estimators_spread_is_the_sample_deviation() {
        let runs = EstimatorRuns {
            method: "uniform".into(),
            reference: 1.0,
            runs: vec![(16, vec![0.9, 1.1, 1.0, 1.2]), (64, vec![0.95, 1.05, 1.0, 1.0])],
            variance: 0.64,
        };
        let panel = estimator_chart(&runs);
        let chart = lines(&panel);
        let sd = |e: &[f64]| {
            let m = e.iter().sum::<f64>() / e.len() as f64;
            (e.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (e.len() as f64 - 1.0)).sqrt()
        };
        for (k, (n, e)) in runs.runs.iter().enumerate() {
            let said = format!("F_N at N = {n}: mean {:.4}, sd {:.4}", e.iter().sum::<f64>() / 4.0, sd(e));
            assert_eq!(chart.series[k].name, said);
            let predicted = format!("{:.3}", (0.64 / *n as f64).sqrt());
            assert!(chart.title.contains(&predicted), "'{predicted}' in '{}'", chart.title);
        }
        assert!(chart.series[0].name.contains(&format!("mean {:.4}", 1.05)), "{}", chart.series[0].name);
        // Each histogram is a density over seeds: its area is 1.
        for s in &chart.series[..2] {
            let area: f64 = s.band.chunks(2).map(|p| (p[1][0] - p[0][0]) * p[0][2]).sum();
            assert!((area - 1.0).abs() < 1e-9, "{}: area {area}", s.name);
        }
    }

    /// Samples of uniform on [0, 1] counted in segments of 0.01 and weighted by 1/p = 1 over
    /// N; the marked segment's numbers are in the titles.
    #[test]
    fn segments_count_samples_and_weigh_them_by_one_over_p() {
        let warp = Warp::Uniform(Uniform { a: 0.0, b: 1.0 });
        let samples = [0.005, 0.012, 0.013, 0.019, 0.5, 0.999];
        let panels = segments(&warp, &[], &samples, Some((0.01, 0.02)));
        let (count, weight) = (lines(&panels[0]), lines(&panels[1]));
        assert!(count.title.contains("[0.01, 0.02] holds 3 (N p dx = 0.1)"), "{}", count.title);
        assert!(weight.title.contains("[0.01, 0.02] gives 0.5000"), "{}", weight.title);
        // Segment k's step is drawn at its count.
        let height = |s: &Series, k: usize| s.points[1 + 2 * k][1];
        assert_eq!(height(&count.series[0], 0), 1.0);
        assert_eq!(height(&count.series[0], 1), 3.0);
        assert_eq!(height(&count.series[0], 99), 1.0);
        assert!((height(&weight.series[0], 1) - 3.0 / 6.0).abs() < 1e-12);
    }
}
