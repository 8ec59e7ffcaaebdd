//! The special functions behind the warps, against f64 at every u = k 2^-24 (the canonical
//! numbers and the points between them), in ulps of the exact value: the forms the warps
//! use within stated bounds on the GPU and in their CPU mirrors, with the largest error and
//! where it is printed for every form of every ladder, the driver's own functions included.

use crate::common::gpu;
use warpscope::stability::{Errors, LADDER_WARPS, ladder, ladder_table, measure_ladder, ulps};
use warpscope::warp::mirror;

/// The largest error the form a warp uses may have, in ulps, on the GPU. Set from
/// llvmpipe (LLVM 15, 256 bits): exponential 2.6 (its log above 1/2), cosine 2.4, sphere
/// 0.8, hemisphere 1.2, linear 0.9; a driver with a correctly rounded log, sqrt and division
/// does no worse.
fn bound(warp: &str) -> f64 {
    match warp {
        "exponential" | "cosine" => 4.0,
        _ => 2.0,
    }
}

#[test]
fn the_forms_the_warps_use_are_accurate_over_every_xi() {
    let Some(gpu) = gpu() else { return };
    let mut failures = Vec::new();
    for warp in LADDER_WARPS {
        let report = measure_ladder(gpu, &ladder(warp).unwrap()).expect("ladder runs");
        eprintln!("{}\n{}\n", report.title, ladder_table(&report).join("\n"));
        let used = report.forms.iter().find(|f| f.used).expect("one form is used");
        let e = &used.errors;
        if e.worst_ulps > bound(warp) || e.nan > 0 || e.inf > 0 {
            failures.push(format!(
                "{warp}: {} is {} ulps off at xi = {:e} ({} NaN, {} Inf), bound {}",
                used.label,
                e.worst_ulps,
                e.worst_at,
                e.nan,
                e.inf,
                bound(warp)
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The ladder can tell a bad form from a good one: sqrt(1 - z^2) cancels near the poles, so
/// it is at least 100 ulps off there while sqrt((1 - z)(1 + z)) is not (llvmpipe: 512). A
/// driver that fuses z * z into the subtraction computes 1 - z^2 almost exactly; there the
/// naive form must then be as good as the product form, within 2 ulps.
#[test]
fn the_ladder_sees_cancellation_near_the_poles() {
    let Some(gpu) = gpu() else { return };
    let report = measure_ladder(gpu, &ladder("sphere").unwrap()).expect("ladder runs");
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
        ("neg_log1m", cpu_errors(mirror::neg_log1m, |u| -(-u).ln_1p())),
        ("asin_unit", cpu_errors(mirror::asin_unit, f64::asin)),
        (
            "sphere sin(theta)",
            cpu_errors(
                |u| {
                    let s = mirror::sample(&warpscope::warp::Warp::Sphere, &[], [u, 0.0, 0.0]);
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
