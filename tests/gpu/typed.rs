//! Typed WGSL functions: every kind of bad snippet gives its stated error (never a panic or
//! a driver error), typed densities sample the right distribution (chi-square against the
//! analytic CDF at 0.01), the derivation checker passes the lecture's inverse and names the
//! mistake in the wrong ones, and typed integrands converge to their values.

use crate::common::gpu;
use std::sync::Arc;
use warpscope::gpu::sampling::SampleKernel;
use warpscope::gpu::sampling::{Batch, SamplePipeline};
use warpscope::integrate::integrands::Integrand;
use warpscope::integrate::method::{Estimator, Method};
use warpscope::sampling::Sampler;
use warpscope::snippet::LOOP_GUARD_LIMIT;
use warpscope::stats::chi2::chi_square;
use warpscope::typed::inverse::{Tabulated, check_inverse};
use warpscope::typed::{TypedError, TypedIntegrand};
use warpscope::warp::Linear;
use warpscope::warp::{Density, Warp};

/// The typed warp as parsed: checked by naga, not yet run.
fn parsed_warp(f: &str, a: f64, b: f64) -> Result<Warp, String> {
    Warp::from_cli("typed", &[format!("f={f}"), format!("range={a},{b}")]).map_err(|e| e.to_string())
}

/// The typed warp parsed and tabulated on the test GPU.
fn typed_warp(f: &str, a: f64, b: f64) -> Result<Warp, String> {
    let gpu = gpu().expect("checked by the caller");
    warpscope::typed::pdf::tabulated(gpu, &parsed_warp(f, a, b)?).map_err(|e| e.to_string())
}

/// Snippet errors are found by naga before any GPU work, so these need no adapter.
#[test]
fn bad_snippets_are_reported_against_the_users_text() {
    let err = |f: &str| parsed_warp(f, 0.0, 1.0).unwrap_err();
    let e = err("fn f(x: f32) -> f32 {\n    return x * ;\n}");
    assert!(e.contains("line 2"), "{e}");
    assert!(e.contains("return x * ;"), "the offending line is shown: {e}");
    let e = err("fn f(x: f32) -> f32 { return x + 1u; }");
    assert!(e.contains("column"), "{e}");
    let e = err("fn density(x: f32) -> f32 { return x; }");
    assert!(e.contains("only `density`") && e.contains("fn f(x: f32) -> f32"), "{e}");
    let e = err("fn f(x: f32, y: f32) -> f32 { return x; }");
    assert!(e.contains("takes (f32, f32) and returns f32"), "{e}");
    let e = err("fn f(x: f32) -> i32 { return 1; }");
    assert!(e.contains("returns i32"), "{e}");
    let e = err(&format!("fn f(x: f32) -> f32 {{ return x; }}\n{}", "// long\n".repeat(3000)));
    assert!(e.contains("limited to"), "{e}");
}

#[test]
fn bad_values_name_the_first_offending_x() {
    if gpu().is_none() {
        return;
    }
    let e = typed_warp("fn f(x: f32) -> f32 { return x; }", -1.0, 1.0).unwrap_err();
    assert!(e.contains("negative") && e.contains("f(-0.99"), "{e}");
    let e = typed_warp("fn f(x: f32) -> f32 { return sqrt(x); }", -1.0, 1.0).unwrap_err();
    assert!(e.contains("NaN") && e.contains("not a number"), "{e}");
    let e = typed_warp("fn f(x: f32) -> f32 { return exp(100.0 * x); }", 0.0, 1.0).unwrap_err();
    let x: f64 = e.split("f(").nth(1).and_then(|s| s.split(')').next()).and_then(|s| s.parse().ok()).unwrap();
    assert!(
        e.contains("infinite") && (0.88..0.89).contains(&x),
        "exp(100x) overflows f32 past x = 0.887: {e}"
    );
    let e = typed_warp("fn f(x: f32) -> f32 { return 0.0; }", 0.0, 1.0).unwrap_err();
    assert!(e.contains("zero everywhere"), "{e}");
    let e = typed_warp("fn f(x: f32) -> f32 { return 1.0; }", 3.0, 3.0).unwrap_err();
    assert!(e.contains("empty"), "{e}");
    // Very large but finite values normalise like any other: c is simply large.
    let warp = typed_warp("fn f(x: f32) -> f32 { return 1e30 * x; }", 0.0, 1.0).unwrap();
    let Warp::Tabulated(warpscope::warp::Tabulated { density: Density::Typed(t), .. }) = &warp else {
        panic!("typed")
    };
    let pdf = t.tabulation.as_ref().expect("tabulated");
    assert!((pdf.c / 0.5e30 - 1.0).abs() < 1e-5, "c = {}", pdf.c);
}

#[test]
fn loops_are_bounded_by_the_guard() {
    if gpu().is_none() {
        return;
    }
    let e = typed_warp("fn f(x: f32) -> f32 { var s = 1.0; loop { s += 1.0; } return s; }", 0.0, 1.0)
        .unwrap_err();
    assert!(e.contains(&format!("ran past {LOOP_GUARD_LIMIT} iterations")), "{e}");
    // Only some x loop forever: the full evaluation still finds the first one.
    let gpu = gpu().expect("checked above");
    let e = TypedIntegrand::new(
        gpu,
        "fn f(x: f32) -> f32 { var s = x; while x > 0.7 { s += 1.0; } return s; }",
        0.0,
        1.0,
        None,
    )
    .unwrap_err();
    let TypedError::Looped { x, .. } = e else { panic!("{e}") };
    assert!((0.7..0.71).contains(&x), "first looping x: {x}");
    // A loop that ends is fine: sum_{k<1000} x^k / 1000 with a for loop.
    let t = TypedIntegrand::new(
        gpu,
        "fn f(x: f32) -> f32 {\n  var s = 0.0;\n  for (var k = 0; k < 1000; k++) { s += 0.001; }\n  return s * x;\n}",
        0.0,
        1.0,
        None,
    )
    .unwrap();
    assert!((t.quadrature() - 0.5).abs() < 1e-4, "{}", t.quadrature());
}

/// Chi-square of GPU samples against an exact CDF on [a, b], 100 cells, alpha = 0.01.
fn chi_square_against(warp: &Warp, a: f64, b: f64, cdf: impl Fn(f64) -> f64) -> f64 {
    let gpu = gpu().expect("checked by the caller");
    let n = 1_000_000u32;
    let pipeline = SamplePipeline::new(gpu, SampleKernel::full(warp, Sampler::Independent)).unwrap();
    let samples = pipeline.generate(gpu, Batch::whole(n, 7)).unwrap();
    let cells = 100;
    let mut observed = vec![0.0; cells];
    for s in &samples {
        let x = s[0] as f64;
        assert!((a..=b).contains(&x), "sample {x} outside [{a}, {b}]");
        observed[(((x - a) / (b - a) * cells as f64) as usize).min(cells - 1)] += 1.0;
    }
    let total = cdf(b) - cdf(a);
    let expected: Vec<f64> = (0..cells)
        .map(|k| {
            let lo = a + (b - a) * k as f64 / cells as f64;
            let hi = a + (b - a) * (k + 1) as f64 / cells as f64;
            (cdf(hi) - cdf(lo)) / total * n as f64
        })
        .collect();
    let p = chi_square(&observed, &expected).p_value;
    if p < 0.01 {
        let rows = observed.iter().zip(&expected).enumerate().map(|(k, (o, e))| format!("{k},{o},{e}"));
        eprintln!("{}", crate::common::dump_table(&format!("typed-{a}-{b}"), "cell,observed,expected", rows));
    }
    p
}

#[test]
fn a_gaussian_and_the_lectures_2x_pass_chi_square() {
    if gpu().is_none() {
        return;
    }
    let gaussian = typed_warp("fn f(x: f32) -> f32 { return exp(-x * x); }", -3.0, 3.0).unwrap();
    let p = chi_square_against(&gaussian, -3.0, 3.0, |x| 1.0 - 0.5 * puruspe::erfc(x));
    assert!(p >= 0.01, "gaussian on [-3, 3]: p = {p}");
    let linear = typed_warp("fn f(x: f32) -> f32 { return 2.0 * x; }", 2.0, 4.0).unwrap();
    let p = chi_square_against(&linear, 2.0, 4.0, |x| (x * x - 4.0) / 12.0);
    assert!(p >= 0.01, "2x on [2, 4]: p = {p}");
    // And a wrong reference is rejected: the same samples against x on [2, 4] uniform.
    let p = chi_square_against(&linear, 2.0, 4.0, |x| x);
    assert!(p < 0.01, "2x against the uniform CDF: p = {p}");
}

fn lecture_pdf() -> Warp {
    typed_warp("fn f(x: f32) -> f32 { return 2.0 * x; }", 2.0, 4.0).unwrap()
}

#[test]
fn the_checker_passes_the_lectures_inverse_and_explains_the_wrong_ones() {
    if gpu().is_none() {
        return;
    }
    let gpu = gpu().expect("checked above");
    let warp = lecture_pdf();
    let Warp::Tabulated(warpscope::warp::Tabulated { density: Density::Typed(t), .. }) = &warp else {
        panic!("typed")
    };
    let table = t.tabulation.as_ref().expect("tabulated");
    assert!((table.c - 12.0).abs() < 1e-5, "c = int_2^4 2x dx = 12, got {}", table.c);
    let pdf = Tabulated { f: &t.f, table, a: 2.0, b: 4.0 };
    let check = |inv: &str| check_inverse(gpu, pdf, inv, 200_000, 3).unwrap();

    let right = check("fn inv(u: f32) -> f32 { return 2.0 * sqrt(3.0 * u + 1.0); }");
    assert!(right.passed, "{:#?}", right.findings);
    assert!(right.max_difference < 1e-5, "{}", right.max_difference);

    let unnormalised = check("fn inv(u: f32) -> f32 { return sqrt(u); }");
    assert!(!unnormalised.passed);
    assert!(unnormalised.findings[0].starts_with("not normalised"), "{:#?}", unnormalised.findings);
    assert_eq!(unnormalised.outside, unnormalised.samples, "every sample of sqrt(u) lies below 2");

    let offsetless = check("fn inv(u: f32) -> f32 { return 2.0 * sqrt(3.0 * u); }");
    assert!(!offsetless.passed);
    assert!(offsetless.findings[0].starts_with("forgot the offset"), "{:#?}", offsetless.findings);
    assert!(offsetless.findings[0].contains("-0.3333"), "k = -4/12: {:#?}", offsetless.findings);

    let folded = check("fn inv(u: f32) -> f32 { return 2.0 * sqrt(3.0 * abs(2.0 * u - 1.0) + 1.0); }");
    assert!(!folded.passed);
    assert!(folded.findings.iter().any(|f| f.starts_with("not monotone")), "{:#?}", folded.findings);

    let mirrored = check("fn inv(u: f32) -> f32 { return 2.0 * sqrt(4.0 - 3.0 * u); }");
    assert!(mirrored.passed, "P^-1(1 - u) samples p too: {:#?}", mirrored.findings);
    assert!(mirrored.findings[0].starts_with("decreasing"));

    let nan = check("fn inv(u: f32) -> f32 { return sqrt(12.0 * u - 4.0); }");
    assert!(!nan.passed && nan.findings[0].contains("not finite"), "{:#?}", nan.findings);
}

fn integrate(method: &Method, n: u64) -> warpscope::integrate::IntegrationResult {
    let gpu = gpu().expect("checked by the caller");
    warpscope::integrate::integrate(gpu, method, n, 11, 1 << 22, |_, _| {}).unwrap()
}

#[test]
fn typed_integrands_converge_within_four_sigma() {
    if gpu().is_none() {
        return;
    }
    let pi = std::f64::consts::PI;
    let gpu = gpu().expect("checked above");
    let t =
        TypedIntegrand::new(gpu, "fn f(x: f32) -> f32 { return sin(x) * sin(x); }", 0.0, pi, Some(pi / 2.0))
            .unwrap();
    assert!((t.quadrature() - pi / 2.0).abs() < 1e-6, "quadrature {}", t.quadrature());
    assert!(t.reference_note().contains("agrees"));
    let integrand = Integrand::Typed(Arc::new(t));
    let uniform =
        Method::new(integrand.clone(), Estimator::Uniform, None, Sampler::Independent, 1.0).unwrap();
    let pdf = Warp::Linear(Linear { a: 0.0, b: pi, normalized: true });
    let importance =
        Method::new(integrand.clone(), Estimator::Importance, Some(pdf), Sampler::Independent, 1.0).unwrap();
    for method in [uniform, importance] {
        let r = integrate(&method, 1 << 22);
        assert!(
            (r.estimate - pi / 2.0).abs() < 4.0 * r.standard_error,
            "{}: {} +- {}",
            r.method,
            r.estimate,
            r.standard_error
        );
        assert_eq!(r.diagnostics.nonfinite_weights, 0);
    }
    // An integrand with a loop of its own: llvmpipe stops all loops of an invocation after
    // 65535 iterations together, which 1024 points of 200 iterations each would pass; every
    // point is summed and the estimate stays within 4 sigma.
    let looped = TypedIntegrand::new(
        gpu,
        "fn f(x: f32) -> f32 { var s = 0.0; for (var i = 0; i < 200; i++) { s += x; } return s / 200.0; }",
        0.0,
        1.0,
        Some(0.5),
    )
    .unwrap();
    let method =
        Method::new(Integrand::Typed(Arc::new(looped)), Estimator::Uniform, None, Sampler::Independent, 1.0)
            .unwrap();
    let r = integrate(&method, 1 << 20);
    assert_eq!(r.samples, 1 << 20);
    assert!((r.estimate - 0.5).abs() < 4.0 * r.standard_error, "{} +- {}", r.estimate, r.standard_error);
    // A wrong stated value is questioned.
    let wrong = TypedIntegrand::new(gpu, "fn f(x: f32) -> f32 { return x; }", 0.0, 1.0, Some(1.0)).unwrap();
    assert!(wrong.reference_note().contains("is the stated value right?"), "{}", wrong.reference_note());
    // Values too large for the kernel's f32 sums are refused.
    let e = TypedIntegrand::new(gpu, "fn f(x: f32) -> f32 { return 1e35; }", 0.0, 1.0, None).unwrap_err();
    assert!(e.to_string().contains("overflow"), "{e}");
}

#[test]
fn every_builtin_scene_round_trips_through_its_file() {
    // Parsing runs no WGSL: no GPU needed.
    use warpscope::scene::{BUILTIN_SCENES, Scene};
    for (name, _) in BUILTIN_SCENES {
        let scene = Scene::builtin(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        let text = scene.to_toml();
        let again =
            Scene::parse(&format!("{name}.toml"), &text).unwrap_or_else(|e| panic!("{name}: {e}\n{text}"));
        assert_eq!(again.warp, scene.warp, "{name}");
        assert_eq!(again.inverse, scene.inverse, "{name}");
        assert_eq!(again.views, scene.views, "{name}");
        assert_eq!((again.n, again.seed, again.sampler), (scene.n, scene.seed, scene.sampler), "{name}");
        assert_eq!((&again.title, &again.caption), (&scene.title, &scene.caption), "{name}");
        let methods = |s: &Scene| s.integration.as_ref().map(|i| i.methods.clone());
        assert_eq!(methods(&again), methods(&scene), "{name}");
        assert_eq!(again.to_toml(), text, "{name}: writing is stable");
    }
    // The snippets stay readable: one line of WGSL per line of the file.
    let text = Scene::builtin("derive-inverse").unwrap().to_toml();
    assert!(text.contains("    return 2.0 * sqrt(3.0 * u + 1.0);\n"), "{text}");
}

#[test]
fn snippet_errors_in_a_scene_file_point_at_the_file() {
    use warpscope::scene::Scene;
    let text = "n = 1000\n[warp]\ndistribution = \"typed\"\nrange = [2.0, 4.0]\nf = '''\nfn f(x: f32) -> f32 {\n    return 2.0 * y;\n}\n'''\n";
    let e = Scene::parse("mine.toml", text).unwrap_err().to_string();
    assert!(e.starts_with("mine.toml:7:18:"), "the `y` on line 7 of the file: {e}");
    assert!(e.contains("`y`"), "{e}");
    let text =
        "n = 1000\n[warp]\ndistribution = \"uniform\"\ninverse = \"fn inv(u: f32) -> f32 { return u; }\"\n";
    let e = Scene::parse("mine.toml", text).unwrap_err().to_string();
    assert!(e.contains("belongs to a typed warp"), "{e}");
}

#[test]
fn an_unrealised_typed_scene_is_refused_by_kernels_and_warned_in_figures() {
    use warpscope::figure::Figure;
    use warpscope::figure::model::GpuInputs;
    use warpscope::scene::Scene;
    // Parsed only: its density has not been tabulated on any device.
    let scene = Scene::builtin("derive-inverse").unwrap();
    let samples = vec![[3.0f32, 0.5, 0.0, 0.25]; 64];
    let (figure, _) = Figure::new(&scene, &samples, &GpuInputs::default());
    assert!(figure.warnings[0].contains("has not been run on this device"), "{:?}", figure.warnings);
    if let Some(gpu) = gpu() {
        let e =
            SamplePipeline::new(gpu, SampleKernel::full(&scene.warp, scene.sampler)).err().expect("refused");
        assert!(e.to_string().contains("Scene::realise"), "{e}");
        let realised = scene.realised(gpu).unwrap();
        assert!(SamplePipeline::new(gpu, SampleKernel::full(&realised.warp, realised.sampler)).is_ok());
    }
}
