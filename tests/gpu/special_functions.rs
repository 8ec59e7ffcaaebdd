//! The special functions behind the warps, against f64 at every u = k 2^-24 (the canonical
//! numbers and the points between them), in ulps of the exact value: the forms the warps
//! use within stated bounds on the GPU and in their CPU mirrors, with the largest error and
//! where it is printed for every form of every ladder, the driver's own functions included.

use crate::common::gpu;
use warpscope::stability::{Errors, LADDER_WARPS, LadderReport, ladder, ladder_table, measure_ladder, ulps};
use warpscope::warp::kinds::{cosine, exponential};
use warpscope::warp::warps;
use warpscope::warp::{Cosine, Exponential, Linear, Sphere};

/// Every ladder measured on the test GPU, once for all the tests here (each takes 2^24
/// evaluations a form).
fn measured(warp: &str) -> &'static LadderReport {
    static LADDERS: std::sync::OnceLock<Vec<LadderReport>> = std::sync::OnceLock::new();
    let gpu = gpu().expect("a GPU");
    let all = LADDERS.get_or_init(|| {
        LADDER_WARPS.iter().map(|w| measure_ladder(gpu, &ladder(w).unwrap()).expect("ladder runs")).collect()
    });
    all.iter().find(|l| l.warp == warp).expect("a ladder warp")
}

/// Every form of every ladder, the driver's own functions included, stays within the bound
/// it states (what WGSL's accuracy rules allow the built-ins it calls, or for the forms the
/// warps use, a few ulps: llvmpipe, LLVM 15, measured exponential 2.6, cosine 2.4, sphere
/// 0.8, hemisphere 1.2, linear 0.9), with no NaN or Inf.
#[test]
fn every_form_of_every_ladder_is_within_its_bound() {
    if gpu().is_none() {
        return;
    }
    let mut failures = Vec::new();
    for warp in LADDER_WARPS {
        let forms = ladder(warp).unwrap();
        let report = measured(warp);
        eprintln!("{}\n{}\n", report.title, ladder_table(report).join("\n"));
        assert_eq!(report.forms.iter().filter(|f| f.used).count(), 1, "{warp}: one form is used");
        for (form, definition) in report.forms.iter().zip(&forms.forms) {
            let e = &form.errors;
            // u = 0 is no canonical number: -log(0) is rightly infinite there.
            let infinite_at_zero = u32::from(e.nonfinite_at_zero && !(definition.reference)(0.0).is_finite());
            if e.worst_ulps > form.bound_ulps || e.nan > 0 || e.inf > infinite_at_zero {
                failures.push(format!(
                    "{warp}: {} is {} ulps off at xi = {:e} ({} NaN, {} Inf), bound {} ({})",
                    form.label, e.worst_ulps, e.worst_at, e.nan, e.inf, form.bound_ulps, form.bound_why
                ));
            }
        }
        // The forms the warps use are held to a few ulps, not to what WGSL allows a driver.
        let used = report.forms.iter().find(|f| f.used).unwrap();
        assert!(used.bound_ulps <= 4.0, "{warp}: the used form's bound is {}", used.bound_ulps);
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// `check`'s worst-ulps column measures the warp as the sampling kernel composes it
/// (`warp()`, its parameters from the buffer): for each ladder's 1D warp it is the ladder's
/// used row, bit for bit, and not what the CPU mirror's formula would give.
#[test]
fn the_worst_ulps_column_measures_the_composed_warp() {
    use warpscope::warp::Warp;
    let Some(gpu) = gpu() else { return };
    for (name, warp) in [
        ("exponential", Warp::Exponential(Exponential { lambda: 1.0 })),
        ("cosine", Warp::Cosine(Cosine)),
        ("linear", Warp::Linear(Linear { a: 2.0, b: 4.0, normalized: true })),
    ] {
        let column = warpscope::stability::worst_ulps(gpu, &warp).unwrap().expect("a 1D warp has a column");
        let used = &measured(name).forms.iter().find(|f| f.used).unwrap().errors;
        assert_eq!(
            (column.worst_ulps, column.worst_at, column.nan, column.inf),
            (used.worst_ulps, used.worst_at, used.nan, used.inf),
            "{name}"
        );
    }
    // The mirror's -log(1 - u) is not the GPU's: the column does not come from the CPU.
    let mirror = cpu_errors(exponential::neg_log1m, |u| -(-u).ln_1p());
    let column = warpscope::stability::worst_ulps(gpu, &Warp::Exponential(Exponential { lambda: 1.0 }))
        .unwrap()
        .unwrap();
    // The two err differently (llvmpipe's log against the mirror's atanh series): the
    // column's worst error and where it falls are not the mirror's.
    assert_ne!(
        (column.worst_ulps, column.worst_at),
        (mirror.worst_ulps, mirror.worst_at),
        "exponential: the column is the CPU mirror's, not the GPU's"
    );
    // Products take the worse of their warps; warps of more dimensions have no column.
    let product = Warp::product(Warp::Cosine(Cosine), Warp::Exponential(Exponential { lambda: 1.0 }));
    let both = warpscope::stability::worst_ulps(gpu, &product).unwrap().unwrap();
    assert_eq!(
        both.worst_ulps,
        column
            .worst_ulps
            .max(warpscope::stability::worst_ulps(gpu, &Warp::Cosine(Cosine)).unwrap().unwrap().worst_ulps)
    );
    assert!(warpscope::stability::worst_ulps(gpu, &Warp::Sphere(Sphere)).unwrap().is_none());
}

/// `warpscope stability` prints the ladder as measured: a row per form with its worst
/// ulps, where, and its bound, and the same numbers as JSON; `--out` draws the maps.
#[test]
fn the_stability_command_prints_the_ladder_and_its_json() {
    if gpu().is_none() {
        return;
    }
    let report = measured("sphere");
    let out = crate::common::warpscope(&["stability", "sphere"]);
    let text = crate::common::text(&out);
    assert!(out.status.success(), "{text}");
    assert!(text.contains(&report.title), "{text}");
    for form in &report.forms {
        let row = text
            .lines()
            .find(|l| l.starts_with(&form.label))
            .unwrap_or_else(|| panic!("no row for {}", form.label));
        let cells: Vec<&str> = row[56..].split_whitespace().collect();
        assert_eq!(cells[0], warpscope::stability::format_ulps(form.errors.worst_ulps), "{row}");
        assert_eq!(row[..56].trim_end().ends_with(" *"), form.used, "{row}");
        assert_eq!(cells[4], warpscope::stability::format_ulps(form.bound_ulps), "{row}");
    }
    let png = crate::common::temp("stability", "ladder.png");
    let out =
        crate::common::warpscope(&["stability", "hemisphere", "--json", "--out", png.to_str().unwrap()]);
    assert!(out.status.success(), "{}", crate::common::text(&out));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let hemisphere = measured("hemisphere");
    let forms = json["ladder"]["forms"].as_array().expect("forms");
    assert_eq!(forms.len(), hemisphere.forms.len());
    for (j, form) in forms.iter().zip(&hemisphere.forms) {
        assert_eq!(j["label"], form.label.as_str());
        assert_eq!(j["used"], form.used);
        assert_eq!(j["worst_ulps"].as_f64(), Some(form.errors.worst_ulps), "{}", form.label);
        assert_eq!(j["worst_at"].as_f64(), Some(form.errors.worst_at as f64), "{}", form.label);
        assert_eq!(j["bound_ulps"].as_f64(), Some(form.bound_ulps));
        assert!(j["bound_why"].as_str().is_some_and(|w| !w.is_empty()));
    }
    assert!(std::fs::metadata(&png).is_ok_and(|m| m.len() > 1000), "the maps were drawn");
    let bad = crate::common::warpscope(&["stability", "uniform"]);
    assert!(!bad.status.success() && crate::common::text(&bad).contains("the ladders are"));
}

/// The ladder can tell a bad form from a good one: sqrt(1 - z^2) cancels near the poles, so
/// it is at least 100 ulps off there while sqrt((1 - z)(1 + z)) is not (llvmpipe: 512). A
/// driver that fuses z * z into the subtraction computes 1 - z^2 almost exactly; there the
/// naive form must then be as good as the product form, within 2 ulps.
#[test]
fn the_ladder_sees_cancellation_near_the_poles() {
    if gpu().is_none() {
        return;
    }
    let report = measured("sphere");
    let naive = &report.forms[0];
    assert!(naive.label.starts_with("sqrt(1 - z^2)"));
    if naive.errors.worst_ulps <= 100.0 {
        eprintln!("the driver fuses 1 - z * z: sqrt(1 - z^2) is {} ulps off", naive.errors.worst_ulps);
        assert!(naive.errors.worst_ulps <= 2.0, "{:?}", naive.errors);
        return;
    }
    let near_pole = naive.errors.worst_at.min(1.0 - naive.errors.worst_at);
    assert!(near_pole < 1e-2, "the worst error is near a pole, not at xi = {}", naive.errors.worst_at);
}

/// Every u = k 2^-24 through a CPU function, measured like the GPU's.
fn cpu_errors(f: impl Fn(f32) -> f32 + Sync, reference: impl Fn(f64) -> f64 + Sync) -> Errors {
    let values: Vec<f32> = (0u32..1 << 24).map(|k| f(warpscope::gpu::forms::grid_u(k))).collect();
    Errors::measure(&values, |u| reference(u as f64), 0.0)
}

/// The CPU mirrors the tests compare against are themselves accurate: the atanh series of
/// -log(1 - u), Cephes' asin and the sphere's sin(theta), each within 3 ulps over every u.
#[test]
fn the_cpu_mirrors_are_accurate_over_every_xi() {
    for (name, e) in [
        ("neg_log1m", cpu_errors(exponential::neg_log1m, |u| -(-u).ln_1p())),
        ("asin_unit", cpu_errors(cosine::asin_unit, f64::asin)),
        (
            "sphere sin(theta)",
            cpu_errors(
                |u| {
                    let s = warps::sample(&warpscope::warp::Warp::Sphere(Sphere), &[], [u, 0.0, 0.0]);
                    s[0]
                },
                |u| 2.0 * (u * (1.0 - u)).sqrt(),
            ),
        ),
    ] {
        eprintln!("{name}: {} ulps at u = {:e}", e.worst_ulps, e.worst_at);
        assert!(e.worst_ulps <= 3.0 && e.nan == 0 && e.inf == 0, "{name}: {e:?}");
    }
    // One ulp is one f32 spacing at the exact value.
    assert_eq!(ulps(1.0 + f32::EPSILON, 1.0, 0.0), 1.0);
}
