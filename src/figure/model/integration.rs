//! An integration's charts: estimates with their intervals, and errors, against N.

use super::{Hue, LineChart, MethodKind, Panel, Series};

/// An integration's charts: each method's estimate with its 95% interval against N, and
/// |error| against N with the N^-1/2 and N^-1 guides, every point a complete estimate.
pub fn integration_panels(reference: f64, traces: &[crate::integrate::trace::Trace]) -> Vec<Panel> {
    let mut estimates = Vec::new();
    let mut errors = Vec::new();
    let hues = Hue::of_methods(traces.iter().map(|t| {
        let kind = MethodKind::of(t.estimator, t.sampler);
        (kind, kind.shade(t.pdf, t.pdf_scale))
    }));
    for (t, hue) in traces.iter().zip(hues) {
        let xs = |f: &dyn Fn(&crate::integrate::trace::TracePoint) -> f64| -> Vec<[f64; 2]> {
            t.points.iter().map(|p| [p.samples as f64, f(p)]).collect()
        };
        estimates.push(Series {
            name: t.label.clone(),
            points: xs(&|p| p.estimate),
            color: Some(hue),
            band: t
                .points
                .iter()
                .filter(|p| p.half_width > 0.0)
                .map(|p| [p.samples as f64, p.estimate - p.half_width, p.estimate + p.half_width])
                .collect(),
            dotted: false,
            markers: true,
            points_only: false,
            segments: false,
        });
        errors.push(Series {
            name: t.label.clone(),
            points: xs(&|p| (p.estimate - reference).abs()),
            color: Some(hue),
            band: Vec::new(),
            dotted: false,
            markers: true,
            points_only: false,
            segments: false,
        });
    }
    let rules_only = traces.iter().all(|t| t.model == crate::integrate::estimate::ErrorModel::Deterministic);
    let ns: Vec<f64> = traces.iter().flat_map(|t| t.points.iter().map(|p| p.samples as f64)).collect();
    let (lo, hi) = ns.iter().fold((f64::INFINITY, 0.0f64), |(l, h), x| (l.min(*x), h.max(*x)));
    if hi > lo {
        estimates.push(Series::exact(reference, vec![[lo, reference], [hi, reference]]));
        // Guides through the first method's first error, as the convergence chart draws them;
        // rules alone get their own orders, N^-1 and N^-2.
        let guides =
            if rules_only { [("N^-1", -1.0), ("N^-2", -2.0)] } else { [("N^-1/2", -0.5), ("N^-1", -1.0)] };
        // Anchored at the first random method's first error where there is one: a rule's
        // error through N^-1/2 would make the guide read as its rate.
        let random = traces
            .iter()
            .position(|t| t.model != crate::integrate::estimate::ErrorModel::Deterministic)
            .unwrap_or(0);
        if let Some(first) = errors.get(random).and_then(|s| s.points.first().copied()).filter(|p| p[1] > 0.0)
        {
            for (i, (name, power)) in guides.into_iter().enumerate() {
                errors.push(Series {
                    name: name.into(),
                    points: [lo, hi].iter().map(|&n| [n, first[1] * (n / first[0]).powf(power)]).collect(),
                    color: None,
                    band: Vec::new(),
                    dotted: i == 1,
                    markers: true,
                    points_only: false,
                    segments: false,
                });
            }
        }
    }
    let note = crate::integrate::estimate::interval_note(traces.iter().map(|t| t.model));
    let error_chart = Panel::Lines(LineChart {
        // One run's errors scatter about the interval; a rule's is the error itself.
        title: if rules_only { "|error| against N" } else { "this run's |error| against N" }.into(),
        x_label: "N".into(),
        y_label: "|error|".into(),
        log_x: true,
        log_y: true,
        series: errors,
        y_marks: Vec::new(),
    });
    // Rules alone have no interval: their error says everything.
    if rules_only {
        return vec![error_chart];
    }
    vec![
        Panel::Lines(LineChart {
            title: format!("estimate and its 95% interval ({note})"),
            x_label: "N".into(),
            y_label: "estimate".into(),
            log_x: true,
            log_y: false,
            series: estimates,
            y_marks: Vec::new(),
        }),
        error_chart,
    ]
}

/// Each trace's warnings, named by its method.
pub fn trace_warnings(traces: &[crate::integrate::trace::Trace]) -> Vec<String> {
    traces.iter().flat_map(|t| t.warnings.iter().map(move |w| format!("{}: {w}", t.label))).collect()
}

/// A caption with the numbers it quotes from the run filled in, so that none is typed by
/// hand: `{error:K}` is method K's |error| (methods counted from 1) at the largest N it has
/// reached, `{ratio:J/K}` method J's error over method K's there, `{n:K}` that N;
/// `{width:K}` is the half-width of method K's 95% interval there and `{narrower:J/K}`
/// method J's over method K's: what a single run's error scatters about, so a claim that one
/// method beats another rests on them rather than on one run's luck. A value
/// the run has not reached yet reads "..."; an unknown name, or a method the scene does not
/// have, is left as written (so that a test of the captions sees it).
pub fn fill_caption(template: &str, reference: f64, traces: &[crate::integrate::trace::Trace]) -> String {
    // The method, if the scene has it; then its last point, if it has one yet.
    let method = |k: &str| -> Option<&crate::integrate::trace::Trace> {
        let k: usize = k.trim().parse().ok()?;
        traces.get(k.checked_sub(1)?)
    };
    let error = |t: &crate::integrate::trace::Trace| t.points.last().map(|p| (p.estimate - reference).abs());
    let width = |t: &crate::integrate::trace::Trace| t.points.last().map(|p| p.half_width);
    let ratio = |a: Option<f64>, b: Option<f64>| {
        a.zip(b).filter(|(_, b)| *b > 0.0).map(|(a, b)| {
            let r = a / b;
            if r >= 10.0 { format!("{r:.0}") } else { format!("{r:.1}") }
        })
    };
    let value = |name: &str, arg: &str| -> Option<Option<String>> {
        Some(match name {
            "error" => error(method(arg)?).map(|e| format!("{e:.1e}")),
            "n" => method(arg)?.points.last().map(|p| n_as_written(p.samples)),
            "width" => width(method(arg)?).map(|w| format!("{w:.1e}")),
            "ratio" | "narrower" => {
                let (j, k) = arg.split_once('/')?;
                let (j, k) = (method(j)?, method(k)?);
                if name == "ratio" { ratio(error(j), error(k)) } else { ratio(width(j), width(k)) }
            }
            _ => return None,
        })
    };
    let mut out = String::new();
    let mut rest = template;
    while let Some(close) = rest.find('}') {
        // The name is what follows the last '{' before the '}' (a stray '{' stays text).
        let Some(open) = rest[..close].rfind('{') else {
            out.push_str(&rest[..=close]);
            rest = &rest[close + 1..];
            continue;
        };
        let inner = &rest[open + 1..close];
        out.push_str(&rest[..open]);
        match inner.split_once(':').and_then(|(name, arg)| value(name.trim(), arg)) {
            Some(Some(v)) => out.push_str(&v),
            Some(None) => out.push_str("..."),
            None => out.push_str(&rest[open..=close]),
        }
        rest = &rest[close + 1..];
    }
    out.push_str(rest);
    out
}

/// N as the lecture writes it: 10^6 for a power of ten, 2^20 for a power of two, else the
/// number.
fn n_as_written(n: u64) -> String {
    let k = (n as f64).log10().round() as u32;
    if n >= 100 && 10u64.checked_pow(k) == Some(n) {
        format!("10^{k}")
    } else if n >= 1024 && n.is_power_of_two() {
        format!("2^{}", n.trailing_zeros())
    } else {
        n.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::estimate::ErrorModel;
    use crate::integrate::method::Estimator;
    use crate::integrate::trace::{Trace, TracePoint};
    use crate::sampling::Sampler;

    fn trace(estimate: f64, samples: u64) -> Trace {
        Trace {
            label: String::new(),
            estimator: Estimator::Uniform,
            sampler: Sampler::Independent,
            pdf: None,
            pdf_scale: 1.0,
            model: ErrorModel::Deterministic,
            points: vec![TracePoint { samples, estimate, half_width: 0.0 }],
            warnings: Vec::new(),
            done: true,
        }
    }

    /// The numbers come from the traces: errors at their last N, their ratio, that N; a
    /// method the scene lacks and other braces stay as written, one not reached reads "...".
    #[test]
    fn a_caption_quotes_the_run() {
        let traces = [trace(1.03, 1_000_000), trace(1.002, 1_000_000)];
        let filled = fill_caption(
            "from {error:1} to {error:2} at N = {n:2}: {ratio:1/2} times smaller; {error:3}; {x}; { {n:1}",
            1.0,
            &traces,
        );
        assert_eq!(filled, "from 3.0e-2 to 2.0e-3 at N = 10^6: 15 times smaller; {error:3}; {x}; { 10^6");
        // Interval half-widths and their ratio, not the errors.
        let mut wide = traces.clone();
        wide[0].points[0].half_width = 0.04;
        wide[1].points[0].half_width = 0.005;
        let filled = fill_caption("+-{width:1} to +-{width:2}, {narrower:1/2} times narrower", 1.0, &wide);
        assert_eq!(filled, "+-4.0e-2 to +-5.0e-3, 8.0 times narrower");
        // A method not reached yet reads "...".
        let mut waiting = traces.clone();
        waiting[1].points.clear();
        assert_eq!(fill_caption("{error:2} at {n:2}", 1.0, &waiting), "... at ...");
        assert_eq!(n_as_written(1 << 20), "2^20");
        assert_eq!(n_as_written(4000), "4000");
    }
}
