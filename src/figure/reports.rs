//! Figures of the checks that have their own subcommands: the stability ladder
//! (`warpscope stability WARP --out`) and the inverse-CDF checker (`check --inverse`).

use super::model::{Figure, Hue, LineChart, Panel, Series};
use crate::gpu::forms::GRID_SIZE;
use crate::stability::LadderReport;
use crate::typed::inverse::InverseCheck;

/// The two error maps of a ladder: near xi = 0 and near xi = 1, one line a form.
pub fn ladder_panels(report: &LadderReport) -> Vec<Panel> {
    let series = |near_one: bool| -> Vec<Series> {
        report
            .forms
            .iter()
            .enumerate()
            .map(|(i, f)| {
                let bins = if near_one { &f.errors.near_one } else { &f.errors.near_zero };
                Series {
                    name: format!("{}{}", f.label, if f.used { " (warpscope)" } else { "" }),
                    points: bins
                        .iter()
                        .enumerate()
                        .filter(|&(_, &e)| e != crate::stability::EMPTY_BIN)
                        .map(|(b, &e)| [crate::stability::bin_start(b), e.max(ULPS_FLOOR)])
                        .collect(),
                    color: Some(Hue::Ordinal(i as u8)),
                    band: Vec::new(),
                    dotted: false,
                    markers: true,
                    points_only: false,
                    segments: false,
                }
            })
            .collect()
    };
    let chart = |title: &str, x_label: &str, near_one| {
        Panel::Lines(LineChart {
            title: title.into(),
            x_label: x_label.into(),
            y_label: "largest error (ulps)".into(),
            log_x: true,
            log_y: true,
            series: series(near_one),
            y_marks: Vec::new(),
        })
    };
    vec![chart("error near xi = 0", "xi", false), chart("error near xi = 1", "1 - xi", true)]
}

/// Errors below this are drawn at it (a log axis has no 0).
pub const ULPS_FLOOR: f64 = 0.1;

/// The ladder as a figure of its own (`warpscope stability WARP --out`).
pub fn ladder_figure(report: &LadderReport) -> Figure {
    Figure {
        title: format!("Stability: {}", report.title),
        caption: "Each form in f32 at every xi = k 2^-24 against f64, in ulps of the exact value: the largest error in each quarter octave of xi near 0 and of 1 - xi near 1."
            .into(),
        footer: format!(
            "{GRID_SIZE} points  ·  errors below {ULPS_FLOOR} ulps drawn at {ULPS_FLOOR}  ·  warpscope {}",
            crate::VERSION
        ),
        warnings: report
            .forms
            .iter()
            .filter(|f| f.errors.nan + f.errors.inf > 0)
            .map(|f| {
                let at_zero =
                    if f.errors.nonfinite_at_zero { " (one at xi = 0, which is never drawn)" } else { "" };
                format!("{}: {} NaN, {} Inf{at_zero}", f.label, f.errors.nan, f.errors.inf)
            })
            .collect(),
        panels: ladder_panels(report),
    }
}

/// The checker's figure: both inverses against u, and their difference.
pub fn inverse_check_figure(check: &InverseCheck) -> Figure {
    let series = |name: &str, color, points: Vec<[f64; 2]>| Series {
        name: name.into(),
        points,
        color,
        band: vec![],
        dotted: false,
        markers: true,
        points_only: false,
        segments: false,
    };
    let yours: Vec<[f64; 2]> =
        check.curve.iter().filter(|(_, y, _)| y.is_finite()).map(|(u, y, _)| [*u, *y]).collect();
    let numerical: Vec<[f64; 2]> = check.curve.iter().map(|(u, _, n)| [*u, *n]).collect();
    // f32's resolution at the range, drawn as a guide: differences below it are rounding.
    let floor = 0.5 * f32::EPSILON as f64 * check.a.abs().max(check.b.abs()).max(1.0);
    // A log axis has no zero: where the two agree exactly, no point is drawn.
    let difference: Vec<[f64; 2]> = check
        .curve
        .iter()
        .filter(|(_, y, _)| y.is_finite())
        .map(|(u, y, n)| [*u, (y - n).abs()])
        .filter(|p| p[1] > 0.0)
        .collect();
    let ends = |v: f64| vec![[0.0, v], [1.0, v]];
    let inverses = LineChart {
        title: "inverse CDF: yours against the numerical inverse".into(),
        x_label: "u".into(),
        y_label: "x".into(),
        log_x: false,
        log_y: false,
        series: vec![
            series("your inv(u)", Some(Hue::Ordinal(0)), yours),
            // The reference over yours, a thin line of its own colour, so that both show where
            // they agree (a dashed line is the tolerance).
            Series::curve("numerical P^-1(u)", numerical, Hue::Ordinal(1)),
            // One guide, one legend entry: the range.
            Series {
                dotted: true,
                ..series(&format!("a = {}, b = {}", check.a, check.b), None, ends(check.a))
            },
            Series {
                dotted: true,
                ..series(&format!("a = {}, b = {}", check.a, check.b), None, ends(check.b))
            },
        ],
        y_marks: Vec::new(),
    };
    let below = if check.max_difference < floor {
        format!(", below f32's resolution {floor:.1e} at the range")
    } else {
        String::new()
    };
    let gap = LineChart {
        title: format!(
            "|inv(u) - P^-1(u)|: largest {:.2e} at u = {:.3}{below}",
            check.max_difference, check.at_u
        ),
        x_label: "u".into(),
        y_label: "difference".into(),
        log_x: false,
        log_y: true,
        series: vec![
            series("difference", Some(Hue::Ordinal(2)), difference),
            series("tolerance (two bins)", None, ends(check.tolerance)),
            Series { dotted: true, ..series("f32's resolution at the range", None, ends(floor)) },
        ],
        y_marks: Vec::new(),
    };
    Figure {
        title: format!("inverse CDF check: {}", if check.passed { "correct" } else { "wrong" }),
        caption: format!(
            "f on [{}, {}], c = {:.6}; {} samples, chi-square p = {:.3e}",
            check.a, check.b, check.c, check.samples, check.chi_square.p_value
        ),
        footer: String::new(),
        warnings: if check.passed { vec![] } else { check.findings.clone() },
        panels: vec![Panel::Lines(inverses), Panel::Lines(gap)],
    }
}
