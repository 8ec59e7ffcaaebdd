//! Speed against accuracy: convergence runs fall like N^-1/2 for Monte Carlo and faster
//! for quasi-random points, the dimension runs show the curse of dimensionality, and the
//! chart commands write a PNG with its CSV.

use crate::common::{gpu, warpscope};
use warpscope::figure::chart::{Run, convergence_runs, dimension_runs, sample_counts};
use warpscope::integrate::integrands::Integrand;
use warpscope::scene::Scene;

/// Least-squares slope of log RMSE against log N for one method.
fn slope(runs: &[Run], method: &str) -> f64 {
    let mut points = Vec::new();
    let mut counts: Vec<u64> = runs.iter().filter(|r| r.method == method).map(|r| r.samples).collect();
    counts.dedup();
    for n in counts {
        let at: Vec<&Run> = runs.iter().filter(|r| r.method == method && r.samples == n).collect();
        let mse = at.iter().map(|r| r.absolute_error.powi(2)).sum::<f64>() / at.len() as f64;
        points.push(((n as f64).ln(), 0.5 * mse.ln()));
    }
    let k = points.len() as f64;
    let (mx, my) = (points.iter().map(|p| p.0).sum::<f64>() / k, points.iter().map(|p| p.1).sum::<f64>() / k);
    let sxy: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = points.iter().map(|p| (p.0 - mx).powi(2)).sum();
    sxy / sxx
}

#[test]
fn sample_counts_step_by_four_up_to_the_maximum() {
    assert_eq!(sample_counts(5000), vec![64, 256, 1024, 4096, 5000]);
    assert_eq!(sample_counts(1024), vec![64, 256, 1024]);
}

#[test]
fn monte_carlo_converges_like_n_to_the_minus_half_and_sobol_faster() {
    let Some(gpu) = gpu() else { return };
    let mut spec = Scene::builtin("quarter-circle").unwrap().integration.unwrap();
    spec.samples = 1 << 18;
    spec.seeds = 32;
    let runs = convergence_runs(gpu, &spec, |_, _| {}).expect("runs");
    let mc = slope(&runs, "uniform, independent");
    let qmc = slope(&runs, "uniform, sobol");
    let midpoint = slope(&runs, "midpoint");
    assert!((mc + 0.5).abs() < 0.1, "Monte Carlo slope {mc}");
    assert!(qmc < -1.0, "scrambled Sobol slope {qmc}");
    assert!(midpoint < -1.2, "midpoint slope {midpoint}");
    assert!(runs.iter().all(|r| r.seconds > 0.0 && r.seconds.is_finite()));
}

#[test]
fn chart_figures_carry_the_diagnostics_of_failing_methods() {
    let Some(gpu) = gpu() else { return };
    let scene = Scene::builtin("importance-1d").unwrap();
    let mut spec = scene.integration.clone().unwrap();
    spec.samples = 1 << 14;
    spec.seeds = 2;
    // p = 2x taken as twice itself: a pdf that integrates to 2.
    let mut doubled = spec.methods[1].clone();
    doubled.pdf_scale = 2.0;
    spec.methods.push(doubled);
    let runs = convergence_runs(gpu, &spec, |_, _| {}).expect("runs");
    let figure = warpscope::figure::chart::convergence_figure(&scene, &spec, &runs);
    assert!(
        figure.warnings.iter().any(|w| w.contains("x2") && w.contains("unnormalised")),
        "{:?}",
        figure.warnings
    );
}

#[test]
fn grid_quadrature_degrades_with_dimension_and_monte_carlo_does_not() {
    let Some(gpu) = gpu() else { return };
    let runs = gpu
        .block_on(dimension_runs(
            gpu,
            |dim| Integrand::ProductCos { dim },
            6,
            1 << 16,
            8,
            |_| std::ops::ControlFlow::Continue(()),
        ))
        .expect("runs");
    let rmse = |name: &str, d: u32| {
        let at: Vec<&Run> = runs.iter().filter(|r| r.method == format!("{name}|{d}")).collect();
        (at.iter().map(|r| r.absolute_error.powi(2)).sum::<f64>() / at.len() as f64).sqrt()
    };
    // The grid wins in 1D and loses by 6D; Monte Carlo's error changes little with d.
    assert!(rmse("midpoint", 1) < rmse("uniform, independent", 1) / 100.0);
    assert!(rmse("midpoint", 6) > rmse("uniform, independent", 6));
    assert!(rmse("uniform, independent", 6) < 10.0 * rmse("uniform, independent", 1));
}

#[test]
fn chart_commands_write_png_and_csv() {
    let Some(_gpu) = gpu() else { return };
    let dir = std::env::temp_dir().join(format!("warpscope-charts-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let png = dir.join("conv.png");
    let out = warpscope(&[
        "chart",
        "convergence",
        "--scene",
        "assets/scenes/importance.toml",
        "--samples",
        "65536",
        "--seeds",
        "4",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
    let csv = std::fs::read_to_string(dir.join("conv.csv")).unwrap();
    assert!(csv.starts_with("method,samples,seed,estimate,standard_error,absolute_error,seconds\n"));
    // 3 methods x 6 sample counts x 4 seeds.
    assert_eq!(csv.lines().count(), 1 + 3 * 6 * 4);

    let png = dir.join("curse.png");
    let out = warpscope(&[
        "chart",
        "dimensions",
        "--max-dim",
        "3",
        "--budget",
        "4096",
        "--seeds",
        "2",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(dir.join("curse.csv").exists());

    let out = warpscope(&["chart", "convergence", "--scene", "exponential", "--out", "x.png"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no [integrate] section"));
}

#[test]
fn integrate_prints_json_with_every_field() {
    let Some(_gpu) = gpu() else { return };
    let out = warpscope(&[
        "integrate",
        "--integrand",
        "quarter-circle",
        "--estimator",
        "uniform",
        "--samples",
        "1e6",
        "--seed",
        "3",
        "--json",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    for key in [
        "estimate",
        "standard_error",
        "interval_95",
        "reference",
        "absolute_error",
        "relative_error",
        "samples",
        "seconds",
        "samples_per_second",
        "error_model",
        "independent_formula_error",
        "diagnostics",
    ] {
        assert!(v.get(key).is_some(), "{key} missing");
    }
    assert_eq!(v["samples"], 1_000_000);
    assert_eq!(v["error_model"]["kind"], "independent");
    let quarter = std::f64::consts::FRAC_PI_4;
    assert!((v["reference"].as_f64().unwrap() - quarter).abs() < 1e-15);
    // The numbers are the run's: the estimate within 5 of its standard errors of pi/4, the
    // standard error sqrt(Var[f] / N) to 2%, with Var[f] = integral of (1 - x^2) - (pi/4)^2
    // = 2/3 - pi^2/16; the interval, the errors and the rate follow from them.
    let number = |key: &str| v[key].as_f64().unwrap_or_else(|| panic!("{key} is not a number: {v}"));
    let (estimate, se) = (number("estimate"), number("standard_error"));
    let sigma = ((2.0 / 3.0 - quarter * quarter) / 1e6).sqrt();
    assert!((se / sigma - 1.0).abs() < 0.02, "standard error {se}, expected {sigma}");
    assert!((estimate - quarter).abs() < 5.0 * sigma, "estimate {estimate}, pi/4 = {quarter}");
    let interval = [v["interval_95"][0].as_f64().unwrap(), v["interval_95"][1].as_f64().unwrap()];
    for (end, sign) in interval.iter().zip([-1.0, 1.0]) {
        assert!((end - (estimate + sign * 1.96 * se)).abs() < 1e-3 * se, "interval {interval:?}");
    }
    assert!((number("absolute_error") - (estimate - quarter).abs()).abs() < 1e-15);
    assert!((number("relative_error") - (estimate - quarter).abs() / quarter).abs() < 1e-15);
    assert!((number("independent_formula_error") - se).abs() < 1e-12, "{v}");
    let rate = number("samples_per_second") * number("seconds");
    assert!((rate / 1e6 - 1.0).abs() < 1e-9, "samples_per_second x seconds = {rate}");

    // A dependent sampler says how its error is known, and from what.
    let out =
        warpscope(&["integrate", "--integrand", "cos", "--sampler", "sobol", "--replicates", "8", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(v["error_model"]["kind"], "replicates");
    assert_eq!(v["error_model"]["replicates"], 8);
    let replicates: Vec<f64> =
        v["replicate_estimates"].as_array().expect("replicates").iter().filter_map(|r| r.as_f64()).collect();
    assert_eq!(replicates.len(), 8);
    // The estimate is the replicates' mean, its error their spread: the standard error of
    // a mean of 8, and sin(pi/2) - sin(0) = 1 within 5 of it.
    let mean = replicates.iter().sum::<f64>() / 8.0;
    let spread = (replicates.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / 7.0 / 8.0).sqrt();
    let (estimate, se) = (v["estimate"].as_f64().unwrap(), v["standard_error"].as_f64().unwrap());
    assert!((estimate - mean).abs() < 1e-12, "estimate {estimate}, replicates' mean {mean}");
    assert!((se - spread).abs() < 1e-9 * spread.max(1e-12), "standard error {se}, replicates' {spread}");
    assert_eq!(v["reference"].as_f64(), Some(1.0));
    assert!(se > 0.0 && (estimate - 1.0).abs() < 5.0 * se, "{estimate} +- {se} against 1");
    let out = warpscope(&["integrate", "--integrand", "cos", "--sampler", "sobol", "--replicates", "1"]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("--replicates must be from 2"));

    let out = warpscope(&["integrate", "--scene", "importance", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(v.as_array().map(|a| a.len()), Some(3));
}

#[test]
fn integrate_rejects_bad_input_with_reasons() {
    let run = |args: &[&str]| {
        let out = warpscope(args);
        (out.status.code(), String::from_utf8_lossy(&out.stderr).into_owned())
    };
    let (code, err) = run(&["integrate", "--integrand", "gauss"]);
    assert_eq!(code, Some(1));
    assert!(err.contains("valid integrands: quarter-circle"), "{err}");
    let (code, err) = run(&["integrate", "--integrand", "cos", "--estimator", "importance"]);
    assert_eq!(code, Some(1));
    assert!(err.contains("needs a pdf") && err.contains("--pdf"), "{err}");
    let (_, err) = run(&[
        "integrate",
        "--integrand",
        "cos",
        "--estimator",
        "importance",
        "--pdf",
        "exponential",
        "-p",
        "lambda=-2",
    ]);
    assert!(err.contains("must be > 0"), "{err}");
    let (_, err) =
        run(&["integrate", "--integrand", "constant-sky", "--estimator", "importance", "--pdf", "cosine"]);
    assert!(err.contains("3D (direction)"), "{err}");
    let (_, err) = run(&["integrate", "--integrand", "product-cos", "--dim", "12"]);
    assert!(err.contains("1 to 8"), "{err}");
}
