//! An integration's charts: estimates with their intervals, and errors, against N.

use super::{Hue, LineChart, MethodKind, Panel, Series};

/// An integration's charts: each method's estimate with its 95% interval against N, and
/// |error| against N with the N^-1/2 and N^-1 guides, every point a complete estimate.
pub fn integration_panels(reference: f64, traces: &[crate::integrate::trace::Trace]) -> Vec<Panel> {
    let mut estimates = Vec::new();
    let mut errors = Vec::new();
    let hues = Hue::of_methods(traces.iter().map(|t| MethodKind::of(t.estimator, t.sampler)));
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
        });
        errors.push(Series {
            name: t.label.clone(),
            points: xs(&|p| (p.estimate - reference).abs()),
            color: Some(hue),
            band: Vec::new(),
            dotted: false,
            markers: true,
        });
    }
    let ns: Vec<f64> = traces.iter().flat_map(|t| t.points.iter().map(|p| p.samples as f64)).collect();
    let (lo, hi) = ns.iter().fold((f64::INFINITY, 0.0f64), |(l, h), x| (l.min(*x), h.max(*x)));
    if hi > lo {
        estimates.push(Series::exact(reference, vec![[lo, reference], [hi, reference]]));
        // Guides through the first method's first error, as the convergence chart draws them;
        // rules alone get their own orders, N^-1 and N^-2.
        let rules_only =
            traces.iter().all(|t| t.model == crate::integrate::estimate::ErrorModel::Deterministic);
        let guides =
            if rules_only { [("N^-1", -1.0), ("N^-2", -2.0)] } else { [("N^-1/2", -0.5), ("N^-1", -1.0)] };
        if let Some(first) = errors.iter().find_map(|s| s.points.first().copied()).filter(|p| p[1] > 0.0) {
            for (i, (name, power)) in guides.into_iter().enumerate() {
                errors.push(Series {
                    name: name.into(),
                    points: [lo, hi].iter().map(|&n| [n, first[1] * (n / first[0]).powf(power)]).collect(),
                    color: None,
                    band: Vec::new(),
                    dotted: i == 1,
                    markers: true,
                });
            }
        }
    }
    let note = crate::integrate::estimate::interval_note(traces.iter().map(|t| t.model));
    let error_chart = Panel::Lines(LineChart {
        title: "|error| against N".into(),
        x_label: "N".into(),
        y_label: "|error|".into(),
        log_x: true,
        log_y: true,
        series: errors,
    });
    // Rules alone have no interval: their error says everything.
    if traces.iter().all(|t| t.model == crate::integrate::estimate::ErrorModel::Deterministic) {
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
        }),
        error_chart,
    ]
}

/// Each trace's warnings, named by its method.
pub fn trace_warnings(traces: &[crate::integrate::trace::Trace]) -> Vec<String> {
    traces.iter().flat_map(|t| t.warnings.iter().map(move |w| format!("{}: {w}", t.label))).collect()
}
