//! Every claim the lecture's captions make, checked on the run it describes: each
//! comparison a caption states in words ("narrower", "no better", "still win", "help
//! more", "N times") is a predicate on the scene's settled run; each number a caption quotes
//! from the run ({width:K}, {error:K}, {n:K}, {narrower:J/K}) is bound to method K by what the
//! caption calls it; and each number typed into a caption is recomputed from its closed
//! form. The deck's captions and the scenes' own are read alike; a comparative word in
//! either that no claim covers fails the test, so a new claim comes with its check.

use crate::common::gpu;
use std::collections::BTreeMap;
use warpscope::figure::Panel;
use warpscope::integrate::method::{Estimator, Method};
use warpscope::integrate::trace::Trace;
use warpscope::sampling::Sampler;
use warpscope::scene::Scene;
use warpscope::session::Session;

/// Words that make a caption's sentence a comparison or a claim about the run.
const CUES: [&str; 22] = [
    "narrower",
    "no better",
    "win",
    "beat",
    "better",
    "worse",
    "help more",
    "less error",
    "times",
    "fewer",
    "more",
    "less",
    "halves",
    "only",
    "alias",
    "zero variance",
    "no error",
    "converge",
    "falls like",
    "approach",
    "agree",
    "miss",
];

/// A scene's settled run, as the slide shows it.
struct Run {
    session: Session,
}

impl Run {
    fn trace(&self, k: usize) -> &Trace {
        &self.session.integrations()[k - 1].trace.trace
    }

    fn method(&self, k: usize) -> &Method {
        self.session.integrations()[k - 1].trace.method()
    }

    fn reference(&self) -> f64 {
        self.session.scene().integration.as_ref().expect("an integration").integrand.reference()
    }

    /// Method K's estimate at its largest N, and its 95% interval's half-width there.
    fn estimate(&self, k: usize) -> f64 {
        self.trace(k).points.last().expect("a point").estimate
    }

    fn width(&self, k: usize) -> f64 {
        self.trace(k).points.last().expect("a point").half_width
    }

    fn error(&self, k: usize) -> f64 {
        (self.estimate(k) - self.reference()).abs()
    }

    /// The figure's first panel whose title starts with `start`.
    fn panel(&self, start: &str) -> Result<&Panel, String> {
        let figure = self.session.figure();
        figure.panels.iter().find(|p| p.title().starts_with(start)).ok_or_else(|| {
            let titles: Vec<&str> = figure.panels.iter().map(|p| p.title()).collect();
            format!("no panel titled '{start}...' among {titles:?}")
        })
    }
}

/// Err(message) unless `condition`.
macro_rules! ensure {
    ($condition:expr, $($message:tt)+) => {
        let holds: bool = $condition;
        if !holds {
            return Err(format!($($message)+));
        }
    };
}

/// What a claim asserts of its scene's settled run.
type Check = fn(&Run) -> Result<(), String>;

/// A claim a caption makes in words: the phrase (which the deck's caption or the scene's own
/// holds) and the predicate it states, on the settled run; None for a definition, a fact
/// about WGSL or a number checked by its closed form, which the run cannot test (the phrase
/// is still required).
struct Claim {
    scene: &'static str,
    phrase: &'static str,
    holds: Option<Check>,
}

/// What a caption calls method K where it quotes K's numbers: its words, and what the
/// method must be for them to be true.
struct Named {
    scene: &'static str,
    k: usize,
    words: &'static str,
    is: fn(&Method) -> bool,
}

fn uniform(m: &Method) -> bool {
    m.estimator == Estimator::Uniform && m.sampler == Sampler::Independent
}

fn importance_by(pdf: &'static str, sampler: Sampler) -> impl Fn(&Method) -> bool {
    move |m| {
        m.estimator == Estimator::Importance
            && m.pdf.as_ref().map(|p| p.name()) == Some(pdf)
            && m.sampler == sampler
    }
}

/// The least-squares slope of log y against log x.
fn slope(points: &[[f64; 2]]) -> f64 {
    let k = points.len() as f64;
    let logs: Vec<(f64, f64)> = points.iter().map(|p| (p[0].ln(), p[1].ln())).collect();
    let (mx, my) = (logs.iter().map(|p| p.0).sum::<f64>() / k, logs.iter().map(|p| p.1).sum::<f64>() / k);
    let sxy: f64 = logs.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = logs.iter().map(|p| (p.0 - mx).powi(2)).sum();
    sxy / sxx
}

/// A line chart's series named `name` (its start).
fn series<'a>(panel: &'a Panel, name: &str) -> Result<&'a [[f64; 2]], String> {
    let Panel::Lines(chart) = panel else { return Err(format!("'{}' is not a line chart", panel.title())) };
    chart.series.iter().find(|s| s.name.starts_with(name)).map(|s| s.points.as_slice()).ok_or_else(|| {
        let names: Vec<&str> = chart.series.iter().map(|s| s.name.as_str()).collect();
        format!("'{}' has no series '{name}...' among {names:?}", chart.title)
    })
}

fn claims() -> Vec<Claim> {
    let c = |scene, phrase, holds: Check| Claim { scene, phrase, holds: Some(holds) };
    let stated = |scene, phrase| Claim { scene, phrase, holds: None };
    vec![
        stated("cosine-hemisphere", "E times its albedo over pi"),
        stated("stability", "WGSL only bounds log's absolute error near 1"),
        c("importance-1d", "p = 2x (proportional to f) has zero variance", linear_pdf_has_zero_variance),
        c("importance-1d", "is worse, its 95% interval", |r| {
            ensure!(r.width(3) > r.width(1), "p = cos x +-{} against uniform's +-{}", r.width(3), r.width(1));
            Ok(())
        }),
        c("importance-1d", "p = 2x (zero variance)", linear_pdf_has_zero_variance),
        c("quarter-circle", "converges like N^-1/2", |r| {
            let t = r.trace(1);
            let widths: Vec<[f64; 2]> = t.points.iter().map(|p| [p.samples as f64, p.half_width]).collect();
            let s = slope(&widths);
            ensure!((s + 0.5).abs() < 0.05, "uniform's interval narrows like N^{s:.3}");
            Ok(())
        }),
        c("quarter-circle", "stratified and quasi-random points do better", |r| {
            for k in [2, 3] {
                ensure!(
                    r.width(k) < r.width(1) / 2.0,
                    "{}: +-{} against +-{}",
                    r.trace(k).label,
                    r.width(k),
                    r.width(1)
                );
            }
            Ok(())
        }),
        c("quarter-circle", "the midpoint rule beats them all by orders of magnitude", |r| {
            let best = (1..=3).map(|k| r.error(k).max(r.width(k))).fold(f64::INFINITY, f64::min);
            ensure!(
                r.error(4) < best / 100.0,
                "midpoint's error {} against the best random {best}",
                r.error(4)
            );
            Ok(())
        }),
        c("mistake", "converges to E_p[f] = 2/3, not the integral 1/2", |r| {
            let (estimate, width) = (r.estimate(2), r.width(2));
            ensure!(
                (estimate - 2.0 / 3.0).abs() < 2.0 * width,
                "the naive mean {estimate} +-{width}, not 2/3"
            );
            ensure!((estimate - 0.5).abs() > 20.0 * width, "the naive mean {estimate} +-{width} is near 1/2");
            Ok(())
        }),
        c("constant-weights", "uniform samples (f/p = 1 each) have no error", |r| {
            ensure!(r.width(1) == 0.0 && r.error(1) == 0.0, "uniform: {} +-{}", r.estimate(1), r.width(1));
            Ok(())
        }),
        c("typed-integrand", "no better", |r| {
            ensure!(
                r.width(2) >= 0.95 * r.width(1),
                "p proportional to x +-{} against uniform's +-{}",
                r.width(2),
                r.width(1)
            );
            Ok(())
        }),
        c("typed-integrand", "times narrower", |r| {
            ensure!(r.width(3) < r.width(1), "p proportional to f +-{} against +-{}", r.width(3), r.width(1));
            Ok(())
        }),
        c("typed-integrand", "near-zero variance once p matches f", |r| {
            // Its table's 4096 bins leave f/p nearly constant: 920 times narrower seen.
            ensure!(
                r.width(3) < r.width(1) / 100.0,
                "p proportional to f +-{} against +-{}",
                r.width(3),
                r.width(1)
            );
            Ok(())
        }),
        c("aliasing", "random and stratified samples do not alias", |r| {
            // At the view's 64 rectangles: the rule sums f's zeros, the samples average f.
            let at = |k: usize| r.trace(k).points.iter().find(|p| p.samples == 64).copied();
            let rule = at(1).ok_or("the rule has no point at N = 64")?;
            ensure!(rule.estimate.abs() < 1e-6, "64 midpoint rectangles sum to {}, not 0", rule.estimate);
            for k in [2, 3] {
                let p = at(k).ok_or(format!("{} has no point at N = 64", r.trace(k).label))?;
                // Within 4 standard errors of 1/2 (the half-width is 1.96 of them).
                ensure!(
                    (p.estimate - r.reference()).abs() < 2.1 * p.half_width,
                    "{} at N = 64: {} +-{}",
                    r.trace(k).label,
                    p.estimate,
                    p.half_width
                );
            }
            Ok(())
        }),
        c(
            "aliasing",
            "64 midpoint rectangles each hit a zero of f and sum to 0",
            midpoint_rectangles_sum_to_zero,
        ),
        c(
            "aliasing",
            "64 midpoint rectangles all land on zeros of f and sum to 0",
            midpoint_rectangles_sum_to_zero,
        ),
        c(
            "noisy-image",
            "which leaves noise only from the ball's shadow: f/p = pi V",
            cosine_weights_are_zero_or_pi,
        ),
        c("noisy-image", "which leaves noise only where the ball is in view", cosine_weights_are_zero_or_pi),
        c("area", "their error falls like N^-2 until it meets a floor near 1e-9", |r| {
            let chart = r.panel("|error| against N")?;
            for name in ["midpoint", "trapezoid"] {
                let points = series(chart, name)?;
                let above: Vec<[f64; 2]> = points.iter().copied().filter(|p| p[1] > 1e-7).collect();
                let s = slope(&above);
                ensure!(
                    above.len() >= 3 && (s + 2.0).abs() < 0.2,
                    "{name}: N^{s:.2} over {} points",
                    above.len()
                );
                let floor = points.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min);
                ensure!((1e-10..1e-8).contains(&floor), "{name}: its floor is {floor:e}");
            }
            Ok(())
        }),
        c("quarter-circle-area", "whose error falls like N^-1.5, between the two guides", |r| {
            let chart = r.panel("|error| against N")?;
            let points = series(chart, "midpoint")?;
            let s = slope(points);
            ensure!((s + 1.5).abs() < 0.15, "the midpoint rule's error falls like N^{s:.2}");
            let (first, guides) = (points[0], [series(chart, "N^-1")?, series(chart, "N^-2")?]);
            for p in &points[1..] {
                let (upper, lower) = (first[1] * first[0] / p[0], first[1] * (first[0] / p[0]).powi(2));
                ensure!(lower < p[1] && p[1] < upper, "at N = {}: {} outside [{lower}, {upper}]", p[0], p[1]);
            }
            ensure!(guides.iter().all(|g| g.len() == 2), "the guides");
            Ok(())
        }),
        c("exponential", "the last two agree", |r| {
            let counts = |title: &str| -> Result<Vec<f64>, String> {
                let Panel::Histogram(h) = r.panel(title)? else {
                    return Err(format!("{title}: not a histogram"));
                };
                let width = (h.range.1 - h.range.0) / h.bars.len() as f64;
                Ok(h.bars.iter().map(|b| b * width * r.session.scene().n as f64).collect())
            };
            let (library, inverted, xi) = (counts("R: ")?, counts("X = P^-1(xi)")?, counts("xi:")?);
            let agree = two_sample_p(&library, &inverted);
            ensure!(
                agree > 1e-4,
                "the library's and the inverted samples' histograms: two-sample p = {agree:e}"
            );
            // The test can tell histograms apart: xi's (uniform) is not the exponential's.
            ensure!(two_sample_p(&xi, &inverted) < 1e-6, "xi's histogram is not told from the exponential's");
            Ok(())
        }),
        c("stability", "near xi = 0 this driver's log is millions of ulps off its tiny result", |r| {
            let worst = series(r.panel("error near xi = 0")?, "-log(1 - xi), the driver's log")?
                .iter()
                .map(|p| p[1])
                .fold(0.0, f64::max);
            ensure!(worst >= 1e6, "the driver's log is at worst {worst} ulps off near 0");
            Ok(())
        }),
        c("stability", "-log(xi) fails the same way near xi = 1", |r| {
            let worst =
                series(r.panel("error near xi = 1")?, "-log(xi)")?.iter().map(|p| p[1]).fold(0.0, f64::max);
            ensure!(worst >= 1e6, "-log(xi) is at worst {worst} ulps off near 1");
            Ok(())
        }),
        c("stability", "holds at both ends", |r| {
            for chart in ["error near xi = 0", "error near xi = 1"] {
                let worst = series(r.panel(chart)?, "2 atanh")?.iter().map(|p| p[1]).fold(0.0, f64::max);
                ensure!(worst <= 4.0, "{chart}: warpscope's form is {worst} ulps off");
            }
            Ok(())
        }),
        c("dice", "a six five times as likely as each other face", |r| {
            let Panel::Histogram(h) = r.panel("histogram of outcomes")? else {
                return Err("not a histogram".into());
            };
            let p: Vec<f64> = h.curve.iter().map(|c| c[1]).collect();
            // The probabilities in f32, as the GPU holds them.
            ensure!(
                p.len() == 6 && p[..5].iter().all(|q| (p[5] / q - 5.0).abs() < 1e-6),
                "probabilities {p:?}"
            );
            // The rolls show it: the six's share within 4 sigma of 1/2.
            let n = r.session.scene().n as f64;
            ensure!((h.bars[5] - 0.5).abs() < 4.0 * (0.25 / n).sqrt(), "the six's share {}", h.bars[5]);
            Ok(())
        }),
        c("range-unnormalized", "nothing lands in [2,4]. Something is missing!", nothing_in_the_range),
        c("range-unnormalized", "every sample lands in [0,1), none in [2,4]", nothing_in_the_range),
        c("grid-linear", "each warped cell's area is its square's times 1/p", |r| {
            // Each warped cell's outline encloses the integral of 1/p over its square (the
            // warp's Jacobian), summed here from the CPU twin's pdf at 16 x 16 points.
            let (Panel::Grid(square), Panel::Grid(warped)) = (r.panel("regular grid")?, r.panel("warped")?)
            else {
                return Err("not grids".into());
            };
            let warp = &r.session.scene().warp;
            let table = warp.table().unwrap_or_default();
            ensure!(!square.cells.is_empty() && square.cells.len() == warped.cells.len(), "the grids' cells");
            for (from, to) in square.cells.iter().zip(&warped.cells) {
                let (lo, hi) = from.iter().fold(([1f64; 2], [0f64; 2]), |(lo, hi), p| {
                    ([lo[0].min(p[0]), lo[1].min(p[1])], [hi[0].max(p[0]), hi[1].max(p[1])])
                });
                // Graded toward each square's low corner (xi = lo + (hi - lo) t^2), where a pdf
                // of sqrt(xi) vanishes: its 1/p is then smooth in t.
                let k = 16;
                let node = |d: usize, i: usize| {
                    let t = (i as f64 + 0.5) / k as f64;
                    (lo[d] + (hi[d] - lo[d]) * t * t, (hi[d] - lo[d]) * 2.0 * t / k as f64)
                };
                let mut integral = 0.0;
                for i in 0..k {
                    for j in 0..k {
                        let ((x, wx), (y, wy)) = (node(0, i), node(1, j));
                        let s = warpscope::warp::warps::sample(warp, &table, [x as f32, y as f32, 0.0]);
                        integral += wx * wy / s[3] as f64;
                    }
                }
                ensure!(
                    (area(to) / integral - 1.0).abs() < 0.02,
                    "a warped cell of area {} over a square whose 1/p integrates to {integral}",
                    area(to)
                );
            }
            Ok(())
        }),
        c("grid-linear", "cells at x = 1 half as wide as the square's", |r| {
            let Panel::Grid(g) = r.panel("warped")? else { return Err("not a grid".into()) };
            let side = (g.cells.len() as f64).sqrt();
            let at_one: Vec<_> =
                g.cells.iter().filter(|c| c.iter().any(|p| (p[0] - 1.0).abs() < 1e-6)).collect();
            ensure!(at_one.len() as f64 == side, "{} cells at x = 1 of {side} rows", at_one.len());
            for cell in at_one {
                let (lo, hi) =
                    cell.iter().fold((f64::INFINITY, 0f64), |(lo, hi), p| (lo.min(p[0]), hi.max(p[0])));
                let ratio = (hi - lo) * side;
                ensure!((ratio - 0.5).abs() < 0.05, "a cell at x = 1 is {ratio} of its square's width");
            }
            Ok(())
        }),
        c("grid-linear", "the area of each warped cell is 1/p", |r| {
            let Panel::Grid(g) = r.panel("warped")? else { return Err("not a grid".into()) };
            let total: f64 = g.cells.iter().map(|c| area(c)).sum();
            ensure!((total - 1.0).abs() < 1e-3, "the cells cover {total}, not the unit square");
            Ok(())
        }),
        c("moments", "approach 1/2 and 1/4", moments_approach_theirs),
        c("moments", "approach them as N grows", moments_approach_theirs),
        c("estimator", "its spread sqrt(Var[f/p] / N) halves each time N grows four times", |r| {
            let Panel::Lines(chart) = r.panel("F_N of")? else { return Err("not a chart".into()) };
            let spreads: Vec<(f64, f64)> = chart
                .series
                .iter()
                .filter_map(|s| {
                    let (n, sd) = s.name.strip_prefix("F_N at N = ")?.split_once(": mean ")?;
                    Some((n.parse().ok()?, sd.split_once(", sd ")?.1.parse().ok()?))
                })
                .collect();
            ensure!(
                spreads.len() >= 2,
                "the chart's runs: {:?}",
                chart.series.iter().map(|s| &s.name).collect::<Vec<_>>()
            );
            for pair in spreads.windows(2) {
                let ((n0, s0), (n1, s1)) = (pair[0], pair[1]);
                // 400 seeds estimate each spread to 3.5%: their ratio within 0.1 of 1/2.
                ensure!(n1 == 4.0 * n0 && (s1 / s0 - 0.5).abs() < 0.1, "N = {n0} to {n1}: sd {s0} to {s1}");
            }
            Ok(())
        }),
        c("intervals", "the misses marked in red", misses_are_marked),
        c("intervals", "the misses marked", misses_are_marked),
        c("intervals", "Independent points miss about 1 run in 20", |r| {
            let misses = interval_misses(r)?;
            let (missed, runs) = misses[0];
            // 400 runs: 20 misses expected, a standard deviation of 4.4.
            ensure!(
                (missed as f64 - runs as f64 / 20.0).abs() < 4.0 * (runs as f64 * 0.05 * 0.95).sqrt(),
                "independent: {missed} of {runs} miss"
            );
            Ok(())
        }),
        c("intervals", "stratified and Sobol points' intervals miss far less often", |r| {
            let misses = interval_misses(r)?;
            for &(missed, runs) in &misses[1..] {
                ensure!(
                    4 * missed <= misses[0].0,
                    "{missed} of {runs} miss, against independent points' {}",
                    misses[0].0
                );
            }
            Ok(())
        }),
        c("curse", "against independent samples the grid wins at d <= 4 and loses from d = 5 on", |r| {
            let chart = r.panel("RMSE over seeds against dimension")?;
            let (grid, independent) = (series(chart, "midpoint")?, series(chart, "uniform, independent")?);
            ensure!(
                grid.len() == 8 && independent.len() == 8,
                "{} and {} dimensions charted",
                grid.len(),
                independent.len()
            );
            for (g, i) in grid.iter().zip(independent) {
                let wins = g[1] < i[1];
                ensure!(wins == (g[0] <= 4.0), "d = {}: the grid's RMSE {} against {}", g[0], g[1], i[1]);
            }
            Ok(())
        }),
        c("curse", "scrambled Sobol points beat it from d = 2", |r| {
            let chart = r.panel("RMSE over seeds against dimension")?;
            let (grid, sobol) = (series(chart, "midpoint")?, series(chart, "uniform, sobol")?);
            ensure!(
                grid.len() == 8 && sobol.len() == 8,
                "{} and {} dimensions charted",
                grid.len(),
                sobol.len()
            );
            for (g, q) in grid.iter().zip(sobol) {
                ensure!(
                    (q[1] < g[1]) == (g[0] >= 2.0),
                    "d = {}: Sobol's RMSE {} against the grid's {}",
                    g[0],
                    q[1],
                    g[1]
                );
            }
            Ok(())
        }),
        c("constant-weights", "each weighs more (dark), standing for more of the area under f", |r| {
            let Panel::Weights(w) = r.panel("f(x) with samples of p")? else {
                return Err("not a weights panel".into());
            };
            // p proportional to 1 + 3x: weights 1/p fall with x, and P(X < 1/2) = 0.35.
            ensure!(
                w.marks.windows(2).all(|m| (m[0][0] < m[1][0]) == (m[0][2] > m[1][2]) || m[0][0] == m[1][0]),
                "1/p does not fall as x grows"
            );
            let low = w.marks.iter().filter(|m| m[0] < 0.5).count() as f64 / w.marks.len() as f64;
            let sigma = (0.35 * 0.65 / w.marks.len() as f64).sqrt();
            ensure!((low - 0.35).abs() < 4.0 * sigma, "{low} of the samples below x = 1/2, expected 0.35");
            Ok(())
        }),
        c("residuals", "too many samples at small r, too few toward the rim", |r| {
            let Panel::Field(f) = r.panel("z = (O - E)")? else { return Err("not a field".into()) };
            let side = f.resolution;
            let column = |lo: f64, hi: f64| -> f64 {
                f.values
                    .iter()
                    .enumerate()
                    .filter(|(k, _)| {
                        let u = ((k % side) as f64 + 0.5) / side as f64;
                        (lo..hi).contains(&u)
                    })
                    .map(|(_, z)| z)
                    .sum()
            };
            let (centre, rim) = (column(0.0, 0.2), column(0.8, 1.0));
            ensure!(centre > 10.0 && rim < -10.0, "summed z: {centre} near the centre, {rim} near the rim");
            Ok(())
        }),
        c("residuals", "the points crowd the centre", |r| {
            let Panel::Field(f) = r.panel("z = (O - E)")? else { return Err("not a field".into()) };
            let largest = f
                .values
                .iter()
                .enumerate()
                .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
                .map(|(k, z)| (k % f.resolution, *z));
            ensure!(
                largest.is_some_and(|(column, z)| z > 0.0 && column < f.resolution / 4),
                "the largest |z| {largest:?}"
            );
            Ok(())
        }),
        stated("importance", "Add a sun 20 times as bright"),
        stated("pseudo-code", "2.0 times less error in expectation"),
        stated("dice", "exceeds xi"),
        c("importance-sky", "so f/p is constant: zero variance", |r| {
            ensure!(r.width(2) <= 1e-6 * r.estimate(2), "cosine-weighted: +-{}", r.width(2));
            Ok(())
        }),
        c("importance-sky", "zero variance; uniform directions do not", |r| {
            ensure!(
                r.width(2) <= 1e-6 * r.estimate(2) && r.width(1) > 1e-3 * r.estimate(1),
                "+-{} and +-{}",
                r.width(1),
                r.width(2)
            );
            Ok(())
        }),
        c("importance", "narrows the 95% interval only from", |r| {
            ensure!(
                r.width(2) < r.width(1) && r.width(2) > 0.5 * r.width(1),
                "+-{} to +-{}",
                r.width(1),
                r.width(2)
            );
            Ok(())
        }),
        c("importance", "times narrower still", |r| {
            ensure!(r.width(3) < r.width(2) / 2.0, "Sobol +-{} against +-{}", r.width(3), r.width(2));
            Ok(())
        }),
        c("importance", "quasi-random points help more", |r| {
            ensure!(r.width(3) < r.width(2) / 2.0, "Sobol +-{} against +-{}", r.width(3), r.width(2));
            Ok(())
        }),
        c("hard-shadow", "Cosine-weighted Sobol points still win", |r| {
            ensure!(r.width(2) < r.width(1), "Sobol +-{} against +-{}", r.width(2), r.width(1));
            Ok(())
        }),
        c("hard-shadow", "times narrower", |r| {
            ensure!(r.width(2) < r.width(1) / 2.0, "Sobol +-{} against +-{}", r.width(2), r.width(1));
            Ok(())
        }),
        c("hard-shadow", "Scrambled Sobol still beats random points", |r| {
            ensure!(r.width(2) < r.width(1), "Sobol +-{} against +-{}", r.width(2), r.width(1));
            Ok(())
        }),
    ]
}

fn naive_by(pdf: &'static str) -> impl Fn(&Method) -> bool {
    move |m| m.estimator == Estimator::Naive && m.pdf.as_ref().map(|p| p.name()) == Some(pdf)
}

/// The aliasing slide's 64 midpoint rectangles, each at a zero of sin^2(128 pi x): their
/// sum is 0 (to rounding).
fn midpoint_rectangles_sum_to_zero(r: &Run) -> Result<(), String> {
    let p = r.trace(1).points.iter().find(|p| p.samples == 64).ok_or("no point at N = 64")?;
    ensure!(
        r.method(1).estimator == Estimator::Midpoint && p.estimate.abs() < 1e-6,
        "{} at 64: {}",
        r.trace(1).label,
        p.estimate
    );
    Ok(())
}

/// p = 2x for f = x: f/p = 1/2 for every sample, an interval of width 0 (to rounding).
fn linear_pdf_has_zero_variance(r: &Run) -> Result<(), String> {
    ensure!(r.width(2) <= 1e-6 * r.estimate(2), "p = 2x: +-{} about {}", r.width(2), r.estimate(2));
    Ok(())
}

/// The cosine-weighted image of the noisy-image slide: each pixel the mean of N weights
/// f/p = pi V, so a multiple of pi / N; the uniform image's are not.
fn cosine_weights_are_zero_or_pi(r: &Run) -> Result<(), String> {
    let n = r.session.scene().n.min(warpscope::figure::views::HALF as u64) as f64;
    let step = std::f64::consts::PI / n;
    let on_steps =
        |values: &[f64]| values.iter().filter(|v| ((*v / step) - (*v / step).round()).abs() < 1e-4).count();
    let field = |start: &str| match r.panel(start)? {
        Panel::Field(f) => Ok(f.values.clone()),
        _ => Err(format!("{start}: not an image")),
    };
    let (cosine, uniform) = (field("cosine-hemisphere directions")?, field("uniform directions")?);
    ensure!(
        on_steps(&cosine) == cosine.len(),
        "{} of {} cosine-weighted pixels are multiples of pi/N",
        on_steps(&cosine),
        cosine.len()
    );
    ensure!(
        on_steps(&uniform) * 2 < uniform.len(),
        "{} of {} uniform pixels are multiples of pi/N too",
        on_steps(&uniform),
        uniform.len()
    );
    Ok(())
}

fn nothing_in_the_range(r: &Run) -> Result<(), String> {
    let report = r.session.report();
    ensure!(
        report.n > 0 && report.outside == report.n,
        "{} of {} samples outside [2,4]^2",
        report.outside,
        report.n
    );
    Ok(())
}

/// The exponential's sample mean and variance at the run's largest N within 4 standard
/// errors of 1/lambda and 1/lambda^2 (the sample variance's is sqrt(8 / N) / lambda^2).
fn moments_approach_theirs(r: &Run) -> Result<(), String> {
    let warpscope::warp::Warp::Exponential(e) = &r.session.scene().warp else {
        return Err("not the exponential".into());
    };
    let lambda = e.lambda;
    let chart = r.panel("sample mean")?;
    let (mean, variance) = (series(chart, "sample mean")?, series(chart, "sample variance")?);
    let (n, m) = (mean.last().unwrap()[0], mean.last().unwrap()[1]);
    let v = variance.last().unwrap()[1];
    ensure!(
        (m - 1.0 / lambda).abs() < 4.0 / lambda / n.sqrt(),
        "mean {m} at N = {n}, against {}",
        1.0 / lambda
    );
    ensure!(
        (v - 1.0 / lambda.powi(2)).abs() < 4.0 * (8.0 / n).sqrt() / lambda.powi(2),
        "variance {v} at N = {n}"
    );
    Ok(())
}

/// Each interval method's misses and runs, from the chart's title ("independent 377/400").
fn interval_misses(r: &Run) -> Result<Vec<(usize, usize)>, String> {
    let title = r.panel("intervals holding the integral")?.title().to_string();
    let shares: Vec<(usize, usize)> = title
        .split(": ")
        .nth(1)
        .unwrap_or_default()
        .split("; ")
        .filter_map(|part| {
            let fraction = part.split_whitespace().find(|w| w.contains('/'))?;
            let (covering, runs) = fraction.split_once('/')?;
            let (covering, runs): (usize, usize) = (covering.parse().ok()?, runs.parse().ok()?);
            Some((runs - covering, runs))
        })
        .collect();
    ensure!(shares.len() == 3, "the title's shares: {title}");
    Ok(shares)
}

fn misses_are_marked(r: &Run) -> Result<(), String> {
    let Panel::Lines(chart) = r.panel("intervals holding the integral")? else {
        return Err("not a chart".into());
    };
    let misses: Vec<_> = chart.series.iter().filter(|s| s.name.ends_with(": misses")).collect();
    ensure!(
        !misses.is_empty()
            && misses.iter().all(|s| s.color == Some(warpscope::figure::model::Hue::Miss) && s.markers),
        "the misses' series"
    );
    Ok(())
}

/// The area of a closed polygon (shoelace).
fn area(polygon: &[[f64; 2]]) -> f64 {
    let n = polygon.len();
    0.5 * (0..n)
        .map(|i| {
            let (p, q) = (polygon[i], polygon[(i + 1) % n]);
            p[0] * q[1] - q[0] * p[1]
        })
        .sum::<f64>()
        .abs()
}

/// The p-value of two histograms' counts coming from one distribution (the two-sample
/// chi-square over the cells either fills).
fn two_sample_p(a: &[f64], b: &[f64]) -> f64 {
    let (na, nb) = (a.iter().sum::<f64>(), b.iter().sum::<f64>());
    let (ka, kb) = ((nb / na).sqrt(), (na / nb).sqrt());
    let mut statistic = 0.0;
    let mut cells = 0;
    for (x, y) in a.iter().zip(b) {
        if x + y > 0.0 {
            statistic += (ka * x - kb * y).powi(2) / (x + y);
            cells += 1;
        }
    }
    warpscope::stats::chi2::upper_regularized_gamma((cells - 1) as f64 / 2.0, statistic / 2.0)
}

fn named() -> Vec<Named> {
    use Sampler::{Independent, Sobol};
    macro_rules! named {
        ($scene:expr, $k:expr, $words:expr, $is:expr) => {
            Named { scene: $scene, k: $k, words: $words, is: |m| ($is)(m) }
        };
    }
    vec![
        named!("importance-1d", 1, "against uniform's", uniform),
        named!("importance-1d", 3, "p = cos x on [0, pi/2]", importance_by("cosine", Independent)),
        named!("constant-weights", 2, "from p proportional to 1 + 3x", importance_by("typed", Independent)),
        named!("typed-integrand", 1, "uniform +-{width:1}", uniform),
        named!("typed-integrand", 2, "p proportional to x +-{width:2}", importance_by("linear", Independent)),
        named!(
            "typed-integrand",
            3,
            "p proportional to f (a 4096-bin table)",
            importance_by("typed", Independent)
        ),
        named!("importance", 1, "narrows the 95% interval only from", uniform),
        named!("importance", 1, "narrows the 95% interval little", uniform),
        named!("importance", 2, "cosine-weighting narrows", importance_by("cosine-hemisphere", Independent)),
        named!("importance", 3, "cosine-weighted Sobol points", importance_by("cosine-hemisphere", Sobol)),
        named!("importance", 3, "quasi-random points help more", importance_by("cosine-hemisphere", Sobol)),
        named!("hard-shadow", 1, "over random ones", importance_by("cosine-hemisphere", Independent)),
        named!("hard-shadow", 1, "beats random points", importance_by("cosine-hemisphere", Independent)),
        named!("hard-shadow", 2, "Cosine-weighted Sobol points", importance_by("cosine-hemisphere", Sobol)),
        named!("hard-shadow", 2, "Scrambled Sobol", importance_by("cosine-hemisphere", Sobol)),
        named!("mistake", 2, "averaged as Vol(D)/N sum f(X_i), as if uniform", naive_by("linear")),
        named!("mistake", 2, "but weighted as if uniform", naive_by("linear")),
        named!("mistake", 3, "divide by p: 1/N sum f(X_i)/p(X_i)", importance_by("linear", Independent)),
        named!("mistake", 3, "1/N sum f(X_i)/p(X_i) is right", importance_by("linear", Independent)),
        named!("pseudo-code", 1, "P_inverse(u) = u with p = 1", uniform),
        named!("pseudo-code", 2, "P_inverse(u) = sqrt(u) with p = 2x", importance_by("linear", Independent)),
    ]
}

/// Numbers typed into captions, each as its closed form prints it.
fn typed_numbers() -> Vec<(&'static str, String)> {
    use warpscope::integrate::integrands::{Integrand, SKY_RADIANCE, SUN_RADIANCE};
    use warpscope::warp::warps;
    let scene = |name: &str| Scene::builtin(name).expect("a built-in scene");
    let reference = |name: &str| scene(name).integration.expect("an integration").integrand.reference();
    // The pdf of a scene's warp at canonical point xi (the CPU twin's).
    let pdf = |name: &str, xi: [f32; 3]| {
        let warp = scene(name).warp;
        warps::sample(&warp, &warp.table().unwrap_or_default(), xi)[3] as f64
    };
    // f = x^3 on [0,1]: Var[f/p] = E[f^2/p^2] - (1/4)^2, under p = 1 and under p = 2x
    // (f/p = x^2 / 2, whose square's mean under 2x dx is 1/12).
    let (var_uniform, var_linear): (f64, f64) = (1.0 / 7.0 - 1.0 / 16.0, 1.0 / 12.0 - 1.0 / 16.0);
    // p = cos x on [0, pi/2]: P(X > 1) = 1 - sin 1.
    let past_one = 100.0 * (1.0 - 1f64.sin());
    // The grid's k^d <= 2^18 points at d = 8.
    let k8 = (0u64..).take_while(|k| k.pow(8) <= 1 << 18).last().unwrap();
    // 2v on [2,4]: c = 4^2 - 2^2, P(2) = 0.
    let c = 4.0f64.powi(2) - 2.0f64.powi(2);
    // The canonical-uniform slide's range and density: P(b) - P(a) = p (b - a).
    let (a, b) = scene("canonical-uniform").interval.expect("the slide's range");
    let range = pdf("canonical-uniform", [0.5, 0.0, 0.0]) * (b - a);
    // Cosine-weighted directions under a constant sky: f/p = L cos(theta) / (cos(theta)/pi).
    let sky = {
        let warp = warpscope::warp::Warp::CosineHemisphere(warpscope::warp::CosineHemisphere);
        let s = warps::sample(&warp, &[], [0.3, 0.7, 0.0]);
        Integrand::ConstantSky.eval(&[s[0] as f64, s[1] as f64, s[2] as f64]) / s[3] as f64
    };
    assert!((sky - std::f64::consts::PI).abs() < 1e-5, "f/p = {sky}");
    let near_one = 1.0 - f32::EPSILON;
    vec![
        ("pseudo-code", format!("(Var[f/p] = {var_uniform:.4})")),
        (
            "pseudo-code",
            format!("(Var[f/p] = {var_linear:.4}: {:.1} times less error", (var_uniform / var_linear).sqrt()),
        ),
        ("pseudo-code", format!("(exactly 1/{})", 1.0 / reference("pseudo-code"))),
        ("importance-1d", format!("({past_one:.0}% of its samples past f's [0,1])")),
        ("curse", format!("(the grid takes the k^d <= 2^18 it can: k = {k8} at d = 8)")),
        ("importance", format!("Add a sun {} times as bright", SUN_RADIANCE / SKY_RADIANCE)),
        ("range-normalized", format!("Normalise by c = {c}, offset by -F(2)/c = -1/{}", c / 4.0)),
        ("range-normalized", format!("P(v) = (v^2 - 4)/{c}")),
        ("range-normalized", format!("c = integral of 2v over [2,4] = {c}")),
        ("canonical-uniform", format!("P({b}) - P({a}) = {range}")),
        (
            "sqrt-2d",
            format!(
                "where p = {:.0}, squares shrink to 1/{:.0}",
                pdf("sqrt-2d", [near_one; 3]),
                pdf("sqrt-2d", [near_one; 3])
            ),
        ),
        ("density-above-one", format!("p = {} everywhere", pdf("density-above-one", [0.3, 0.0, 0.0]))),
        ("mistake", format!("E_p[f] = 2/3, not the integral 1/{}", 1.0 / reference("mistake"))),
        ("area", format!("under cos x on [0, pi/2] (exactly {})", reference("area"))),
        ("noisy-image", "f/p = pi V, pi wherever the ball is not in the way".to_string()),
        ("intervals", format!("Each row is one run of N = {}", warpscope::figure::views::INTERVAL_N)),
        (
            "intervals",
            format!(
                "{} runs of N = {}",
                warpscope::figure::views::INTERVAL_RUNS,
                warpscope::figure::views::INTERVAL_N
            ),
        ),
        ("estimator", format!("over {} seeds", warpscope::figure::lecture::ESTIMATOR_SEEDS)),
    ]
}

/// Each scene's captions: the deck's slides' (each with its scene) and the scene's own.
fn captions() -> BTreeMap<String, Vec<String>> {
    let mut out: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for slide in &warpscope::app::deck::Deck::builtin().unwrap().slides {
        out.entry(slide.scene.clone()).or_default().push(slide.caption.clone());
        if !slide.notes.is_empty() {
            out.entry(slide.scene.clone()).or_default().push(slide.notes.clone());
        }
    }
    for (name, _) in warpscope::scene::BUILTIN_SCENES {
        out.entry(name.to_string()).or_default().push(Scene::builtin(name).unwrap().caption);
    }
    out
}

/// Every comparative word in every caption is inside the phrase of a claim about that
/// scene: a claim added to a caption without its check fails here.
#[test]
fn every_comparison_in_a_caption_has_its_claim() {
    let claims = claims();
    let mut uncovered = Vec::new();
    for (scene, texts) in captions() {
        for text in texts {
            // What the run fills in ({narrower:1/2}) is a number, not the caption's words.
            let text = without_placeholders(&text);
            let phrases: Vec<(usize, usize)> = claims
                .iter()
                .filter(|c| c.scene == scene)
                .flat_map(|c| text.match_indices(c.phrase).map(|(at, p)| (at, at + p.len())))
                .collect();
            // A cue in any case, as a word of its own or one of its forms ("Better", "misses",
            // "missing"; not "moreover").
            let lower = text.to_ascii_lowercase();
            for cue in CUES {
                for (at, _) in lower.match_indices(cue) {
                    let word_start = at == 0 || !lower.as_bytes()[at - 1].is_ascii_alphabetic();
                    let rest: String =
                        lower[at + cue.len()..].chars().take_while(|c| c.is_ascii_alphabetic()).collect();
                    let a_form = ["", "s", "es", "ed", "d", "ing", "er"].contains(&rest.as_str());
                    if word_start && a_form && !phrases.iter().any(|&(a, b)| a <= at && at + cue.len() <= b) {
                        let near: String = text[at.saturating_sub(50)..].chars().take(100).collect();
                        uncovered.push(format!("{scene}: '{cue}' in \"...{near}...\""));
                    }
                }
            }
        }
    }
    assert!(uncovered.is_empty(), "comparisons no claim checks:\n{}", uncovered.join("\n"));
    // And every claim's phrase is in a caption of its scene: none checks words gone.
    let captions = captions();
    for c in &claims {
        let texts = captions.get(c.scene).cloned().unwrap_or_default();
        assert!(texts.iter().any(|t| t.contains(c.phrase)), "{}: no caption says '{}'", c.scene, c.phrase);
    }
}

/// Every number typed into a caption is its closed form's, as the caption rounds it.
#[test]
fn the_numbers_typed_into_captions_are_their_closed_forms() {
    let captions = captions();
    let mut wrong = Vec::new();
    for (scene, text) in typed_numbers() {
        if !captions.get(scene).is_some_and(|texts| texts.iter().any(|t| t.contains(&text))) {
            wrong.push(format!("{scene}: no caption says \"{text}\": {:?}", captions.get(scene)));
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

/// Every claim holds on its scene's settled run (the run the slide shows: the scene's own
/// N and seed).
#[test]
fn every_claim_holds_on_the_run_it_describes() {
    let Some(gpu) = gpu() else { return };
    let claims = claims();
    let mut scenes: Vec<&str> = claims.iter().filter(|c| c.holds.is_some()).map(|c| c.scene).collect();
    scenes.sort();
    scenes.dedup();
    let mut failures = Vec::new();
    for scene in scenes {
        let realised = Scene::builtin(scene).and_then(|s| s.realised(gpu)).expect("the scene");
        let run = Run { session: Session::settled(gpu, realised).expect("the scene settles") };
        for c in claims.iter().filter(|c| c.scene == scene) {
            if let Some(Err(e)) = c.holds.map(|holds| holds(&run)) {
                failures.push(format!("{scene}: \"{}\" does not hold: {e}", c.phrase));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Every method a caption quotes numbers of ({width:K}, {error:K}, {n:K}, {narrower:J/K}) is
/// named in that caption, before the number, by words that fit method K of the scene, as
/// its file defines it: "uniform's +-{width:1}" is method 1's, and method 1 is uniform.
#[test]
fn every_method_a_caption_quotes_is_the_one_its_words_name() {
    let named = named();
    let mut failures = Vec::new();
    for (scene, texts) in captions() {
        let methods =
            Scene::builtin(&scene).ok().and_then(|s| s.integration).map(|i| i.methods).unwrap_or_default();
        for text in texts {
            for (k, first) in quoted_methods(&text) {
                let naming: Vec<&Named> = named
                    .iter()
                    .filter(|n| {
                        n.scene == scene && n.k == k && text.find(n.words).is_some_and(|at| at < first)
                    })
                    .collect();
                if naming.is_empty() {
                    failures.push(format!(
                        "{scene}: a caption quotes method {k} without naming it before: {text}"
                    ));
                }
                for n in naming {
                    match methods.get(k - 1) {
                        Some(m) if (n.is)(m) => {}
                        Some(m) => failures.push(format!(
                            "{scene}: the caption calls method {k} \"{}\", but it is {}",
                            n.words,
                            m.label()
                        )),
                        None => failures.push(format!(
                            "{scene}: the caption quotes method {k}, which the scene does not have"
                        )),
                    }
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// `text` with each `{name:args}` the run fills in blanked out (as many spaces).
fn without_placeholders(text: &str) -> String {
    let mut out = String::new();
    let mut inside = false;
    for c in text.chars() {
        inside |= c == '{';
        out.push(if inside { ' ' } else { c });
        inside &= c != '}';
    }
    out
}

/// The methods a caption quotes numbers of: K of {error:K}, {width:K}, {n:K}, and J and K
/// of {narrower:J/K} and {ratio:J/K}, each with where its first number other than its N
/// is quoted (the caption's N is the methods' common one).
fn quoted_methods(text: &str) -> Vec<(usize, usize)> {
    let mut out: Vec<(usize, usize)> = Vec::new();
    let mut at = 0;
    for part in text.split('{') {
        let here = at;
        at += part.len() + 1;
        let Some((inner, _)) = part.split_once('}') else { continue };
        let Some((name, arg)) = inner.split_once(':') else { continue };
        for k in arg.split('/').filter_map(|k| k.trim().parse::<usize>().ok()) {
            let position = if name == "n" { text.len() } else { here };
            match out.iter_mut().find(|(j, _)| *j == k) {
                Some((_, first)) => *first = (*first).min(position),
                None => out.push((k, position)),
            }
        }
    }
    out
}
