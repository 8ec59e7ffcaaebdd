//! The statistical suite: every warp passes on the GPU (with every sampler), and the suite
//! has the power to reject deliberately wrong warps at modest N.
//! Significance: 0.01 family-wise over the suite's tests, split by Sidak's correction.

use crate::common::gpu;
use warpscope::check::{check_warp, default_cases, run_suite, test_count};
use warpscope::gpu::sampling::SampleKernel;
use warpscope::sampling::Sampler;
use warpscope::sampling::samplers::CpuSampler;
use warpscope::sampling::{SamplerConfig, rng::rng_xi};
use warpscope::stats::chi2::sidak;
use warpscope::stats::ks::kolmogorov_smirnov;
use warpscope::stats::suite::{ALPHA, Expected, Report, evaluate};
use warpscope::warp::{
    Cosine, CosineHemisphere, Discrete, DiskConcentric, Exponential, Hemisphere, Linear, Sphere, Tabulated,
    Uniform,
};
use warpscope::warp::{Warp, warps};

#[test]
fn every_warp_passes_and_the_unnormalised_range_is_rejected() {
    let Some(gpu) = gpu() else { return };
    let rows =
        run_suite(gpu, default_cases(), Sampler::Independent, 1 << 19, 2024, |_| {}).expect("suite runs");
    let wrong: Vec<String> = rows
        .iter()
        .filter(|r| !r.as_required())
        .map(|r| {
            format!(
                "{}: {:?} {}",
                r.case.label,
                r.report.problems,
                crate::common::dump_cells(&r.case.label, &r.report, true)
            )
        })
        .collect();
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
    // What `warpscope check` prints of each row: its label and its verdict.
    for row in &rows {
        let line = warpscope::check::table_row(row);
        let verdict = if row.case.must_fail { "REJECTED as it must: " } else { " PASS" };
        assert!(line.starts_with(&row.case.label) && line.contains(verdict), "{line}");
    }
    let broken = rows.iter().find(|r| r.case.must_fail).expect("the failure case runs");
    let problems = broken.report.problems.join("; ");
    assert!(problems.contains("outside the domain"), "{problems}");
    assert!(problems.contains("not normalised"), "{problems}");
    // Every 1D warp went through the exhaustive sweep.
    for row in rows.iter().filter(|r| r.case.warp.is_1d() && !r.case.must_fail) {
        let sweep = row.report.sweep.as_ref().expect("1D warps are swept");
        assert!(sweep.passed(), "{}: {}", row.case.label, sweep.summary());
        let (lo, hi) = row.case.warp.domain().bounds();
        assert!(sweep.min as f64 >= lo - 1e-6 && sweep.max as f64 <= hi + 1e-6, "{}", row.case.label);
    }
}

#[test]
fn every_warp_passes_with_every_sampler() {
    let Some(gpu) = gpu() else { return };
    let cases: Vec<_> = default_cases().into_iter().filter(|c| !c.must_fail).collect();
    let samplers = [Sampler::Stratified, Sampler::LatinHypercube, Sampler::Halton, Sampler::Sobol];
    let alpha = sidak(ALPHA, test_count(&cases) * samplers.len());
    for sampler in samplers {
        for case in &cases {
            let report = check_warp(gpu, &case.warp, sampler, 1 << 16, 77, alpha).expect("check runs");
            let dump = crate::common::dump_cells(
                &format!("{}-{}", case.label, sampler.name()),
                &report,
                !report.passed(),
            );
            assert!(report.passed(), "{} with {}: {:?} {dump}", case.label, sampler.name(), report.problems);
        }
    }
}

/// Grid points are not random, so a chi-square p-value means nothing for them (a lattice
/// aliases against the test's cells); their cell frequencies must still converge: total
/// variation distance below 2% at 2^20 points. (A 1024-line lattice against at most 32
/// cells per axis puts k or k + 1 lines in a cell: about 32 / (2 * 1024) = 1.6%.)
#[test]
fn grid_points_converge_to_every_pdf() {
    let Some(gpu) = gpu() else { return };
    for case in default_cases().into_iter().filter(|c| !c.must_fail) {
        let report = check_warp(gpu, &case.warp, Sampler::Grid, 1 << 20, 0, ALPHA).expect("check runs");
        assert!(report.outside == 0 && report.nonfinite == 0, "{}: {:?}", case.label, report.problems);
        assert!(report.total_variation < 0.02, "{}: total variation {}", case.label, report.total_variation);
    }
}

/// Runs the suite on CPU-made samples `sample(xi)` claimed to follow `warp`'s pdf scaled.
fn judge(warp: &Warp, n: u64, sample: impl Fn(f32) -> f32, pdf_scale: f64) -> Report {
    let table = warp.table().unwrap_or_default();
    let xi: Vec<[f32; 3]> = (0..n).map(|i| [rng_xi(i, 0, 99), 0.0, 0.0]).collect();
    // The pdf each sample reports is the warp's own at it; the claim may be scaled.
    let claimed = Expected::of(warp, &table, [None, None]);
    let samples: Vec<[f32; 4]> = xi
        .iter()
        .map(|u| {
            let x = sample(u[0]);
            [x, u[0], 0.0, claimed.pdf([x as f64, 0.0, 0.0]) as f32]
        })
        .collect();
    evaluate(warp, &table, &samples, &xi, &claimed.scaled(pdf_scale), ALPHA, true)
}

const MODEST_N: u64 = 20_000;

#[test]
fn the_correct_inverse_passes_at_modest_n() {
    let warp = Warp::Linear(Linear { a: 2.0, b: 4.0, normalized: true });
    let report = judge(&warp, MODEST_N, |u| 2.0 * (3.0 * u + 1.0).sqrt(), 1.0);
    assert!(report.passed(), "{:?}", report.problems);
}

#[test]
fn a_pdf_off_by_a_factor_of_two_is_rejected() {
    let warp = Warp::Exponential(Exponential { lambda: 2.0 });
    let report = judge(&warp, MODEST_N, |u| -(1.0 - u).ln() / 2.0, 2.0);
    assert!(!report.passed());
    assert!(report.problems.iter().any(|p| p.contains("not normalised")), "{:?}", report.problems);
    assert!(report.chi2.p_value < 1e-10, "chi-square alone rejects it too: p = {}", report.chi2.p_value);
}

/// p(x) = 3x^2/8 on [0, 2]: the inverse is (8 xi)^(1/3), not 8 xi^(1/3).
#[test]
fn a_wrong_inverse_is_rejected() {
    let warp = Warp::Tabulated(Tabulated {
        density: warpscope::warp::Density::Builtin(warpscope::warp::Function::Square),
        a: 0.0,
        b: 2.0,
        bins: 4096,
    });
    let right = judge(&warp, MODEST_N, |u| (8.0 * u).cbrt(), 1.0);
    assert!(right.passed(), "the right inverse: {:?}", right.problems);
    let wrong = judge(&warp, MODEST_N, |u| 8.0 * u.cbrt(), 1.0);
    assert!(wrong.problems.iter().any(|p| p.contains("outside the domain")), "{:?}", wrong.problems);
    assert!(wrong.chi2.p_value < 1e-10);
}

/// A wrong shape that stays inside the domain: only the statistics can catch it.
#[test]
fn a_wrong_shape_inside_the_domain_is_rejected() {
    let warp = Warp::Linear(Linear { a: 2.0, b: 4.0, normalized: true });
    let report = judge(&warp, MODEST_N, |u| 2.0 + 2.0 * u.sqrt(), 1.0);
    assert_eq!(report.outside, 0);
    assert!(report.chi2.p_value < 1e-6, "chi-square p = {}", report.chi2.p_value);
    assert!(report.ks.as_ref().expect("1D").p_value < 1e-6);
    assert!(!report.passed());
}

/// A 10% wrong rate: a subtle error, still rejected at modest N.
#[test]
fn a_slightly_wrong_rate_is_rejected() {
    let warp = Warp::Exponential(Exponential { lambda: 2.0 });
    let report = judge(&warp, MODEST_N, |u| -(1.0 - u).ln() / 2.2, 1.0);
    assert!(report.ks.as_ref().expect("1D").p_value < 1e-4, "{:?}", report.ks);
    assert!(!report.passed());
}

#[test]
fn the_forgotten_offset_is_rejected() {
    // c = 12 but no -P(a): sqrt(12 xi) lands in [0, 3.46], mostly outside [2, 4].
    let warp = Warp::Linear(Linear { a: 2.0, b: 4.0, normalized: true });
    let report = judge(&warp, MODEST_N, |u| (12.0 * u).sqrt(), 1.0);
    assert!(report.outside > 0 && !report.passed());
}

#[test]
fn nan_samples_fail_immediately() {
    let warp = Warp::Uniform(Uniform { a: 0.0, b: 1.0 });
    let report = judge(&warp, 1000, |u| if u > 0.99 { f32::NAN } else { u }, 1.0);
    assert!(report.nonfinite > 0);
    assert!(report.problems.iter().any(|p| p.contains("NaN")), "{:?}", report.problems);
}

/// For a correct warp the p-values over seeds are uniform: a KS test of the 400
/// chi-square p-values and of the 400 KS p-values against U(0, 1) does not reject at 0.01,
/// and chi-square at 0.01 rejects within a binomial 5-sigma band of 4.
#[test]
fn p_values_of_a_correct_warp_are_uniform() {
    let warp = Warp::Cosine(Cosine);
    let table = Vec::new();
    let n = 2000u64;
    let (mut chi2, mut ks) = (Vec::new(), Vec::new());
    for seed in 0..400 {
        let cpu = CpuSampler::new(Sampler::Independent, SamplerConfig::new(seed, n, 1));
        let xi: Vec<[f32; 3]> = (0..n).map(|i| cpu.point(i, 1)).collect();
        let samples: Vec<[f32; 4]> = xi.iter().map(|u| warps::sample(&warp, &table, *u)).collect();
        let report =
            evaluate(&warp, &table, &samples, &xi, &Expected::of(&warp, &table, [None, None]), 0.01, true);
        chi2.push(report.chi2.p_value);
        ks.push(report.ks.expect("a 1D warp has KS").p_value);
    }
    let rejected = chi2.iter().filter(|p| **p < 0.01).count();
    assert!(rejected <= 14, "{rejected} of 400 correct runs rejected at 0.01");
    for (name, mut p) in [("chi-square", chi2), ("KS", ks)] {
        let uniform = kolmogorov_smirnov(&mut p, |x| x.clamp(0.0, 1.0));
        assert!(uniform.p_value > 0.01, "{name} p-values are not uniform: KS p = {}", uniform.p_value);
    }
}

/// The uniformity test has power: p-values of a slightly wrong rate pile up near 0.
#[test]
fn p_values_of_a_wrong_warp_are_not_uniform() {
    let warp = Warp::Exponential(Exponential { lambda: 1.0 });
    let wrong = Warp::Exponential(Exponential { lambda: 1.05 });
    let table = Vec::new();
    let n = 2000u64;
    let mut p: Vec<f64> = (0..100)
        .map(|seed| {
            let cpu = CpuSampler::new(Sampler::Independent, SamplerConfig::new(seed, n, 1));
            let xi: Vec<[f32; 3]> = (0..n).map(|i| cpu.point(i, 1)).collect();
            let samples: Vec<[f32; 4]> = xi.iter().map(|u| warps::sample(&wrong, &table, *u)).collect();
            evaluate(&warp, &table, &samples, &xi, &Expected::of(&warp, &table, [None, None]), 0.01, true)
                .ks
                .unwrap()
                .p_value
        })
        .collect();
    assert!(kolmogorov_smirnov(&mut p, |x| x.clamp(0.0, 1.0)).p_value < 0.01);
}

/// Chi-square assumes independent samples. The points of one scrambled Sobol set are too
/// even for it (its p-values pile up near 1), while one point from each of N independent
/// randomisations is an independent sample: over 100 seeds its chi-square p-values are
/// uniform (KS at 0.01), which is what `check` tests for dependent samplers.
#[test]
fn dependent_points_are_tested_one_per_randomisation() {
    use warpscope::gpu::compose::Draw;
    use warpscope::gpu::sampling::{Batch, SamplePipeline};
    let Some(gpu) = gpu() else { return };
    let warp = Warp::Cosine(Cosine);
    let table = Vec::new();
    let n = 4096;
    let p_values = |draw: Draw| -> Vec<f64> {
        let pipeline = SamplePipeline::new(gpu, SampleKernel::full(&warp, Sampler::Sobol).drawing(draw))
            .expect("pipeline");
        (0..100)
            .map(|seed| {
                let samples = pipeline.generate(gpu, Batch::whole(n, seed)).expect("samples");
                let xi: Vec<[f32; 3]> = samples.iter().map(|s| [s[1], 0.0, 0.0]).collect();
                evaluate(
                    &warp,
                    &table,
                    &samples,
                    &xi,
                    &Expected::of(&warp, &table, [None, None]),
                    ALPHA,
                    true,
                )
                .chi2
                .p_value
            })
            .collect()
    };
    let mut picked = p_values(Draw::OnePerRandomisation);
    let uniform = kolmogorov_smirnov(&mut picked, |x| x.clamp(0.0, 1.0));
    assert!(
        uniform.p_value > 0.01,
        "picked points: chi-square p-values not uniform (KS p = {})",
        uniform.p_value
    );
    let mut one_set = p_values(Draw::PointSet);
    let median = {
        one_set.sort_by(f64::total_cmp);
        one_set[50]
    };
    assert!(median > 0.99, "one Sobol set: median chi-square p = {median}, not piled up near 1");
}

/// Bugs planted in the WGSL of 2D and 3D warps, each rejected by `check` (the same
/// `check_edited` path, with the suite's corrected significance) at 2^16 samples on the
/// GPU; the unedited source passes. Each edit must find its text, so the test cannot pass
/// because the WGSL moved on.
#[test]
fn the_suite_rejects_bugs_planted_in_2d_and_3d_warps() {
    use warpscope::check::check_edited;
    let Some(gpu) = gpu() else { return };
    let alpha = sidak(ALPHA, test_count(&default_cases()));
    let n = 1 << 16;
    // (what was planted, the warp, the edits, what the report must say)
    type Mutant = (&'static str, Warp, Vec<(&'static str, &'static str)>, &'static str);
    let mutants: Vec<Mutant> = vec![
        (
            "disk-concentric with r = sqrt(|o|): a wrong Jacobian",
            Warp::DiskConcentric(DiskConcentric),
            vec![
                ("return o.x * sincos_octant(", "return sign(o.x) * sqrt(abs(o.x)) * sincos_octant("),
                ("return o.y * sincos_octant(", "return sign(o.y) * sqrt(abs(o.y)) * sincos_octant("),
            ],
            "chi-square rejects",
        ),
        (
            "disk-concentric whose pdf is halved",
            Warp::DiskConcentric(DiskConcentric),
            vec![("select(0.0, INV_PI, dot(x, x)", "select(0.0, 0.5 * INV_PI, dot(x, x)")],
            "the kernel's pdf",
        ),
        (
            "cosine-hemisphere whose pdf says sin(theta) for cos(theta)",
            Warp::CosineHemisphere(CosineHemisphere),
            vec![("return max(w.z, 0.0) * INV_PI;", "return sqrt(max(0.0, 1.0 - w.z * w.z)) * INV_PI;")],
            "the kernel's pdf",
        ),
        (
            "cosine-hemisphere that takes the disk's radius r as the angle: theta = pi r / 2",
            Warp::CosineHemisphere(CosineHemisphere),
            vec![(
                "return vec3<f32>(disk_concentric_sample(u), sqrt(max(0.0, (1.0 - r) * (1.0 + r))));",
                "let d = disk_concentric_sample(u) / max(r, 1e-30);\n    return vec3<f32>(sin(0.5 * PI * r) * d, cos(0.5 * PI * r));",
            )],
            "chi-square rejects",
        ),
        (
            "sphere with z uniform in angle: z = cos(pi xi)",
            Warp::Sphere(Sphere),
            vec![("return sphere_point(1.0 - 2.0 * u.x, u.y);", "return sphere_point(cos(PI * u.x), u.y);")],
            "chi-square rejects",
        ),
        (
            "hemisphere with z uniform in angle: z = cos(pi xi / 2)",
            Warp::Hemisphere(Hemisphere),
            vec![("return sphere_point(1.0 - u.x, u.y);", "return sphere_point(cos(0.5 * PI * u.x), u.y);")],
            "chi-square rejects",
        ),
    ];
    let mut passed = Vec::new();
    for (label, warp, edits, must_say) in &mutants {
        let control = check_warp(gpu, warp, Sampler::Independent, n, 5, alpha).expect("check runs");
        assert!(control.passed(), "{} unedited: {:?}", warp.name(), control.problems);
        let report = check_edited(gpu, warp, Sampler::Independent, n, 5, alpha, |mut source| {
            for (find, replace) in edits {
                assert!(source.contains(find), "{label}: the kernel has no '{find}'");
                source = source.replace(find, replace);
            }
            source
        })
        .expect("check runs");
        eprintln!("{label}: {:?}", report.problems);
        if !report.problems.iter().any(|p| p.contains(must_say)) {
            passed.push(*label);
        }
    }
    assert!(passed.is_empty(), "planted bugs that passed (or were not caught as they must be): {passed:?}");
}

/// Tabulated and discrete warps are tested against what they are defined to draw, not
/// against their own table: samples that follow a wrong table exactly (the bins of the
/// wrong function, as a wrong `Function::eval` or `tabulate` would make; two weights
/// swapped on the way to the CDF) are rejected by chi-square, and the right tables pass.
#[test]
fn tables_are_tested_against_their_definition_not_themselves() {
    use warpscope::warp::{Density, Function};
    let judge_table = |warp: &Warp, table: &[f32]| {
        let cpu = CpuSampler::new(Sampler::Independent, SamplerConfig::new(8, MODEST_N, 1));
        let xi: Vec<[f32; 3]> = (0..MODEST_N).map(|i| cpu.point(i, 1)).collect();
        let samples: Vec<[f32; 4]> = xi.iter().map(|u| warps::sample(warp, table, *u)).collect();
        evaluate(warp, table, &samples, &xi, &Expected::of(warp, table, [None, None]), ALPHA, true)
    };
    let tabulated = |f| Warp::Tabulated(Tabulated { density: Density::Builtin(f), a: 0.0, b: 1.5, bins: 64 });
    let cos = tabulated(Function::Cos);
    let discrete = Warp::Discrete(Discrete { weights: vec![1.0, 2.0, 3.0, 4.0], first: 0.0 });
    let swapped = Warp::Discrete(Discrete { weights: vec![1.0, 2.0, 4.0, 3.0], first: 0.0 });
    for (warp, right, wrong) in [
        (&cos, cos.table().unwrap(), tabulated(Function::Sin).table().unwrap()),
        (&discrete, discrete.table().unwrap(), swapped.table().unwrap()),
    ] {
        let good = judge_table(warp, &right);
        assert!(good.passed(), "{}: {:?}", warp.describe(), good.problems);
        let bad = judge_table(warp, &wrong);
        assert!(
            bad.chi2.p_value < 1e-10,
            "{}: a wrong table passes chi-square: {:?}",
            warp.describe(),
            bad.chi2
        );
    }
}

/// A typed density's samples are tested against a quadrature of f apart from the
/// tabulation they come from: a wrong tabulation (equal masses for f = 2x) is rejected by
/// `check` on the GPU, the right one passes.
#[test]
fn a_typed_density_is_tested_against_its_own_quadrature() {
    use std::sync::Arc;
    use warpscope::snippet::{Role, Snippet};
    use warpscope::warp::{Density, Tabulation, TypedDensity};
    let Some(gpu) = gpu() else { return };
    let f = Snippet::new(Role::Density, "fn f(x: f32) -> f32 { return 2.0 * x; }").unwrap();
    let typed = |tabulation| {
        Warp::Tabulated(Tabulated {
            density: Density::Typed(TypedDensity { f: f.clone(), tabulation }),
            a: 0.0,
            b: 1.0,
            bins: 64,
        })
    };
    let right = warpscope::typed::pdf::tabulated(gpu, &typed(None)).unwrap();
    let report = check_warp(gpu, &right, Sampler::Independent, 1 << 16, 3, ALPHA).unwrap();
    assert!(report.passed(), "{:?}", report.problems);
    let wrong = typed(Some(Arc::new(Tabulation { masses: vec![1.0; 64], c: 64.0, jumps: Vec::new() })));
    let report = check_warp(gpu, &wrong, Sampler::Independent, 1 << 16, 3, ALPHA).unwrap();
    assert!(report.chi2.p_value < 1e-10 && !report.passed(), "{:?}", report.chi2);
}
