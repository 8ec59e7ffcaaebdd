//! Monte Carlo integration on the GPU: estimates within 4 sigma of the exact values,
//! honest 95% intervals, zero variance when p is proportional to f, diagnostics for the
//! methods that fail, quadrature error orders, lossless accumulation, GPU against CPU.

use crate::common::gpu;
use warpscope::gpu::Gpu;
use warpscope::integrate::integrands::{Integrand, IntegrationDomain};
use warpscope::integrate::kernel::IntegrationPipeline;
use warpscope::integrate::method::{Estimator, Method};
use warpscope::integrate::{IntegrationResult, integrate};
use warpscope::sampling::Sampler;
use warpscope::warp::Warp;
use warpscope::warp::{Cosine, CosineHemisphere, Linear, Sphere, Uniform};

fn run(gpu: &Gpu, method: &Method, n: u64, seed: u32) -> IntegrationResult {
    integrate(gpu, method, n, seed, 1 << 22, |_, _| {}).expect("integration runs")
}

fn method(integrand: &Integrand, estimator: Estimator, pdf: Option<Warp>, sampler: Sampler) -> Method {
    Method::new(integrand.clone(), estimator, pdf, sampler, 1.0).expect("valid method")
}

/// Every finite-variance integrand with uniform sampling, and the importance pairs.
fn finite_variance_methods() -> Vec<Method> {
    let mut methods = Vec::new();
    for integrand in Integrand::NAMED.into_iter().filter(|i| i.finite_variance()) {
        for sampler in [Sampler::Independent, Sampler::Stratified, Sampler::Sobol] {
            methods.push(method(&integrand, Estimator::Uniform, None, sampler));
        }
        // Pairs whose weights f/p stay within a few times their mean.
        let pdf = match &integrand {
            Integrand::Linear | Integrand::Cubic => {
                Some(Warp::Linear(Linear { a: 0.0, b: 1.0, normalized: true }))
            }
            Integrand::Cos => Some(Warp::Cosine(Cosine)),
            i if i.domain() == IntegrationDomain::Hemisphere => {
                Some(Warp::CosineHemisphere(CosineHemisphere))
            }
            _ => None,
        };
        if let Some(pdf) = pdf {
            methods.push(method(&integrand, Estimator::Importance, Some(pdf), Sampler::Independent));
        }
    }
    methods
}

#[test]
fn estimates_lie_within_four_sigma_of_the_reference() {
    let Some(gpu) = gpu() else { return };
    let mut failures = Vec::new();
    for m in finite_variance_methods() {
        let r = run(gpu, &m, 1 << 20, 11);
        let sigma = r.standard_error.max(1e-7 * r.reference.abs());
        if r.absolute_error > 4.0 * sigma || !r.diagnostics.warnings.is_empty() {
            failures.push(format!(
                "{} / {}: {} vs {} ({:.1} sigma) {:?}",
                r.integrand,
                r.method,
                r.estimate,
                r.reference,
                r.absolute_error / sigma,
                r.diagnostics.warnings
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn importance_sampling_with_p_proportional_to_f_has_zero_variance() {
    let Some(gpu) = gpu() else { return };
    for (integrand, pdf) in [
        (Integrand::Cos, Warp::Cosine(Cosine)),
        (Integrand::Linear, Warp::Linear(Linear { a: 0.0, b: 1.0, normalized: true })),
        (Integrand::ConstantSky, Warp::CosineHemisphere(CosineHemisphere)),
    ] {
        let m = method(&integrand, Estimator::Importance, Some(pdf), Sampler::Independent);
        let r = run(gpu, &m, 1 << 20, 5);
        // f/p is constant up to f32 rounding (and measure-zero points where f = p = 0).
        assert!(r.relative_error < 1e-6, "{}: {} vs {}", r.method, r.estimate, r.reference);
        assert!(r.standard_error < 1e-6 * r.reference, "{}: se {}", r.method, r.standard_error);
        let uniform =
            run(gpu, &method(&integrand, Estimator::Uniform, None, Sampler::Independent), 1 << 20, 5);
        assert!(uniform.standard_error > 1e3 * r.standard_error.max(1e-12));
    }
}

#[test]
fn a_pdf_that_is_zero_where_f_is_not_is_flagged_as_biased() {
    let Some(gpu) = gpu() else { return };
    let m = method(
        &Integrand::Cos,
        Estimator::Importance,
        Some(Warp::Uniform(Uniform { a: 0.0, b: 1.0 })),
        Sampler::Independent,
    );
    let r = run(gpu, &m, 1 << 18, 1);
    assert!(r.absolute_error > 10.0 * r.standard_error, "the estimate is biased");
    assert!(r.diagnostics.warnings.iter().any(|w| w.contains("biased")), "{:?}", r.diagnostics.warnings);
    let inv = r.diagnostics.mean_inverse_pdf.unwrap();
    assert!(inv < 0.7 * r.diagnostics.domain_volume, "E[1/p] {inv} shows the uncovered part of D");
}

#[test]
fn infinite_variance_is_flagged() {
    let Some(gpu) = gpu() else { return };
    let m = method(&Integrand::InverseSqrt, Estimator::Uniform, None, Sampler::Independent);
    let r = run(gpu, &m, 1 << 22, 2);
    assert!(r.diagnostics.warnings.iter().any(|w| w.contains("heavy tail")), "{:?}", r.diagnostics.warnings);
    // A finite-variance integrand of the same size is not flagged.
    let ok =
        run(gpu, &method(&Integrand::Polynomial, Estimator::Uniform, None, Sampler::Independent), 1 << 22, 2);
    assert!(ok.diagnostics.warnings.is_empty(), "{:?}", ok.diagnostics.warnings);
}

#[test]
fn an_unnormalised_pdf_is_flagged() {
    let Some(gpu) = gpu() else { return };
    let pdf = Some(Warp::Cosine(Cosine));
    let m = Method::new(Integrand::Cos, Estimator::Importance, pdf, Sampler::Independent, 2.0).unwrap();
    let r = run(gpu, &m, 1 << 18, 3);
    assert!((r.estimate - 0.5).abs() < 1e-5, "dividing by 2p halves the estimate: {}", r.estimate);
    assert!(
        r.diagnostics.warnings.iter().any(|w| w.contains("unnormalised")),
        "{:?}",
        r.diagnostics.warnings
    );
    let inv = r.diagnostics.mean_inverse_pdf.unwrap();
    assert!((inv / r.diagnostics.domain_volume - 0.5).abs() < 0.05, "E[1/p] = {inv}");
    // The uniform estimator's p = scale / (b - a) is a constant: E[1/p] is Vol(D) / 2 up to
    // its plain f32 sums' rounding (1024 terms an invocation), and the estimate halves
    // (within 5 sigma).
    let m = Method::new(Integrand::Cos, Estimator::Uniform, None, Sampler::Independent, 2.0).unwrap();
    let r = run(gpu, &m, 1 << 18, 3);
    assert!((r.estimate - 0.5).abs() < 5.0 * r.standard_error, "{} +- {}", r.estimate, r.standard_error);
    assert!(
        r.diagnostics.warnings.iter().any(|w| w.contains("unnormalised")),
        "{:?}",
        r.diagnostics.warnings
    );
    let inv = r.diagnostics.mean_inverse_pdf.unwrap();
    assert!((inv / r.diagnostics.domain_volume - 0.5).abs() < 1e-4, "E[1/p] = {inv}");
}

/// Midpoint and trapezoid errors fall like h^2 (x4 per halving), left Riemann like h.
#[test]
fn quadrature_error_orders() {
    let Some(gpu) = gpu() else { return };
    for (estimator, order) in
        [(Estimator::Midpoint, 2.0), (Estimator::Trapezoid, 2.0), (Estimator::Left, 1.0)]
    {
        let m = method(&Integrand::Cubic, estimator, None, Sampler::Independent);
        let coarse = run(gpu, &m, 64, 0).absolute_error;
        let fine = run(gpu, &m, 128, 0).absolute_error;
        let observed = (coarse / fine).log2();
        assert!((observed - order).abs() < 0.1, "{}: order {observed}", estimator.name());
    }
    // In 2D, N^2 points: the midpoint rule on the separable product still converges as h^2.
    let m = method(&Integrand::ProductCos { dim: 2 }, Estimator::Midpoint, None, Sampler::Independent);
    let coarse = run(gpu, &m, 32 * 32, 0);
    let fine = run(gpu, &m, 64 * 64, 0);
    assert_eq!((coarse.samples, fine.samples), (1024, 4096));
    assert!(((coarse.absolute_error / fine.absolute_error).log2() - 2.0).abs() < 0.1);
}

#[test]
fn a_regular_grid_aliases_on_the_high_frequency_sine() {
    let Some(gpu) = gpu() else { return };
    // 64 midpoints land on the zeros of sin^2(128 pi x): the estimate is 0, not 1/2.
    let m = method(&Integrand::HighFrequency, Estimator::Midpoint, None, Sampler::Independent);
    let r = run(gpu, &m, 64, 0);
    assert!(r.estimate.abs() < 1e-6, "{}", r.estimate);
    let mc =
        run(gpu, &method(&Integrand::HighFrequency, Estimator::Uniform, None, Sampler::Independent), 64, 0);
    assert!(mc.absolute_error < 5.0 * mc.standard_error);
}

/// Compensated summation survives the driver and is what keeps sums of billions of f32
/// values exact; the same kernel summing plainly is measurably worse. (Mesa's optimiser
/// folds the rounding error of two-sum, like Kahan's (t - sum) - y, to 0 unless t passes
/// through a factor it cannot see; before that the two sums were equal bit for bit.)
///
/// Two sums with references known to f64 precision:
/// - f = x by the midpoint rule on n = 2^34 nodes: the nodes (2k + 1) / 2n are each
///   rounded once to f32, and in pairs k, n - 1 - k (and within each binade) those roundings
///   cancel, so the f32 nodes sum to n / 2 up to O(1e-16) relative;
/// - the quarter circle with scrambled Sobol over 2^32 points (16 replicates of 2^28): each
///   replicate is a (0, 28, 1)-net, so every 2^-23 cell of the canonical grid gets exactly
///   2^5 of its points, and the estimate is the mean of f32 f over the 2^23 canonical
///   numbers, whatever the seed: the GPU evaluates f at each of them (its own f32
///   arithmetic), the CPU sums them with compensation.
///
/// The bound on the compensated result. An invocation's two-sum holds its n = 1024 values'
/// sum S exactly as t + (the sum of the errors e, |e| <= u |S| / 2, u = 2^-24); only that
/// f32 sum of errors rounds, and only where the values span many binades (for f = x on
/// the 2^-24 grid it is exact). Let the errors all have one sign, so the running error sum
/// grows to k u |S| / 2 after k values, and model its roundings as independent and uniform:
/// the invocation loses u / sqrt(12) sqrt(sum_k (k u |S| / 2)^2) = u^2 |S| sqrt(n^3 / 3) /
/// (2 sqrt 12), about 1550 u^2 |S|, at one standard deviation, and the P = N / n
/// invocations, independent, 1550 u^2 |I| / sqrt(P) of the estimate. The partials, the
/// replicates' sums and their means are summed in f64 with Neumaier's compensation, within
/// 2 roundings of their totals, and two divisions round once each: 4 2^-53 |I|. The bound
/// takes both at 8 and 2 times: 8 1550 u^2 |I| / sqrt(P) + 8 2^-53 |I|, about 1e-14.
/// Plain f32 summation rounds the running sum of 1024 values at every step, u |S| each, and
/// must exceed it.
///
/// CI runs 2^26 midpoint nodes and 2^28 Sobol points (replicates of 2^24 are still nets
/// that put 2 points in every 2^-23 cell); the full sizes, about two minutes on llvmpipe:
/// `cargo test --release --test gpu compensated -- --ignored`.
#[test]
fn compensated_sums_stay_exact_and_plain_sums_do_not() {
    compensated_against_plain(1 << 26, 1 << 28);
}

#[test]
#[ignore = "2^34 and 2^32 samples, two minutes: cargo test --release --test gpu compensated -- --ignored"]
fn compensated_sums_stay_exact_over_billions_of_samples_and_plain_sums_do_not() {
    compensated_against_plain(1 << 34, 1 << 32);
}

/// The two sums above at `nodes` midpoint nodes and `points` Sobol points (16 replicates,
/// each at least 2^23 points so that it covers every canonical cell alike).
fn compensated_against_plain(nodes: u64, points: u64) {
    use warpscope::integrate::integrate_planned;
    use warpscope::integrate::kernel::{Plan, Summation};
    assert!(points >= 16 << 23, "each replicate must cover every canonical cell alike");
    let Some(gpu) = gpu() else { return };
    let quarter_circle_f32 = {
        let values = warpscope::gpu::forms::evaluate_on_grid(gpu, "f_quarter_circle(u)", None).unwrap();
        // The canonical numbers are the odd multiples of 2^-24.
        let mut sum = warpscope::integrate::estimate::CompensatedSum::default();
        values.iter().skip(1).step_by(2).for_each(|&v| sum.add(v as f64));
        sum.value() / (1u64 << 23) as f64
    };
    let cases = [
        (method(&Integrand::Linear, Estimator::Midpoint, None, Sampler::Independent), nodes, 0.5),
        (
            method(&Integrand::QuarterCircle, Estimator::Uniform, None, Sampler::Sobol),
            points,
            quarter_circle_f32,
        ),
    ];
    let u = 2f64.powi(-24);
    for (m, n, exact) in cases {
        let invocations = (n / 1024) as f64;
        let lost = u * u * (1024f64.powi(3) / 3.0).sqrt() / (2.0 * 12f64.sqrt());
        let bound = (8.0 * lost / invocations.sqrt() + 8.0 * 2f64.powi(-53)) * exact;
        let mut errors = Vec::new();
        for summation in [Summation::Compensated, Summation::Plain] {
            let p = std::sync::Arc::new(IntegrationPipeline::with_summation(gpu, &m, summation).unwrap());
            let r = integrate_planned(gpu, &p, Plan::new(&m, n, 16), 3, 1 << 30, |_, _| {}).unwrap();
            assert_eq!(r.samples, n);
            errors.push((r.estimate - exact).abs());
        }
        let (compensated, plain) = (errors[0], errors[1]);
        eprintln!(
            "{}: N = {n}, compensated error {compensated:e}, plain {plain:e}, bound {bound:e}",
            m.label()
        );
        assert!(compensated <= bound, "{}: compensated error {compensated:e} > bound {bound:e}", m.label());
        assert!(plain > bound, "{}: plain error {plain:e} within the bound {bound:e}", m.label());
    }
}

/// One kernel that reads its cube's dimension from its parameters gives, in every
/// dimension and for every sampler and rule, the same numbers bit for bit as the kernel
/// compiled for that dimension; and it is refused for a method it was not built for.
#[test]
fn a_kernel_for_any_dimension_equals_the_kernel_compiled_for_each() {
    use warpscope::integrate::integrate_with;
    use warpscope::integrate::kernel::Summation;
    use warpscope::integrate::method::CubeDimension;
    let Some(gpu) = gpu() else { return };
    // Every sampler, every rule, and a pdf taken as twice itself.
    let estimators = Sampler::ALL.into_iter().map(|s| (Estimator::Uniform, s, 1.0)).chain(
        [Estimator::Left, Estimator::Midpoint, Estimator::Trapezoid].map(|e| (e, Sampler::Independent, 1.0)),
    );
    for (estimator, sampler, scale) in estimators.chain([(Estimator::Uniform, Sampler::Sobol, 2.0)]) {
        let at = |dim| Method::new(Integrand::ProductCos { dim }, estimator, None, sampler, scale).unwrap();
        let any = IntegrationPipeline::any_dimension(gpu, &at(1)).expect("compiles");
        for dim in [1, 2, 3, 4, 8] {
            let m = at(dim);
            let label = format!("{}, d = {dim}", m.label());
            // 2^16 points give every invocation its 1024: in 8D the most loop iterations.
            let n = 1 << 16;
            let written =
                IntegrationPipeline::with_options(gpu, &m, Summation::Compensated, CubeDimension::Compiled);
            let written = std::sync::Arc::new(written.expect("compiles"));
            let compiled =
                integrate_with(gpu, &written, n, 7, 1 << 22, |_, _| {}).expect("compiled kernel runs");
            let pipeline = std::sync::Arc::new(any.for_method(gpu, &m).expect("same kernel"));
            // Past three dimensions a method's own kernel is the one that reads d.
            let own = CubeDimension::of(&m);
            assert_eq!(own == CubeDimension::Parameter, dim > CubeDimension::MOST_WRITTEN_OUT, "{label}");
            if dim == 4 && sampler == Sampler::Sobol {
                assert_eq!(IntegrationPipeline::new(gpu, &m).expect("compiles").dimension, own, "{label}");
            }
            let read =
                integrate_with(gpu, &pipeline, n, 7, 1 << 22, |_, _| {}).expect("any-dimension kernel runs");
            assert_eq!(read.samples, compiled.samples, "{label}");
            assert_eq!(
                read.estimate.to_bits(),
                compiled.estimate.to_bits(),
                "{label}: {} against {}",
                read.estimate,
                compiled.estimate
            );
            assert_eq!(read.standard_error.to_bits(), compiled.standard_error.to_bits(), "{label}");
            assert_eq!(read.replicate_estimates, compiled.replicate_estimates, "{label}");
        }
    }
    let uniform = method(&Integrand::ProductCos { dim: 2 }, Estimator::Uniform, None, Sampler::Sobol);
    let any = IntegrationPipeline::any_dimension(gpu, &uniform).unwrap();
    let midpoint = method(&Integrand::ProductCos { dim: 2 }, Estimator::Midpoint, None, Sampler::Independent);
    let refused = any.for_method(gpu, &midpoint).err().expect("another method's kernel is refused");
    assert!(refused.to_string().contains("not built for any dimension of midpoint"), "{refused}");
    let pdf = Warp::Linear(Linear { a: 0.0, b: 1.0, normalized: true });
    let importance = method(&Integrand::Linear, Estimator::Importance, Some(pdf), Sampler::Independent);
    let refused = IntegrationPipeline::any_dimension(gpu, &importance).err().expect("a pdf has no dimension");
    assert!(refused.to_string().contains("only an integrand on a cube"), "{refused}");
}

#[test]
fn bad_methods_are_refused_with_reasons() {
    use warpscope::integrate::integrands::IntegrandError;
    use warpscope::integrate::method::MethodError;
    let err = |e, pdf, s: f64| Method::new(Integrand::Cos, e, pdf, Sampler::Independent, s).unwrap_err();
    assert_eq!(err(Estimator::Importance, None, 1.0), MethodError::ImportanceNeedsPdf("importance"));
    assert_eq!(err(Estimator::Naive, None, 1.0), MethodError::ImportanceNeedsPdf("naive"));
    assert!(err(Estimator::Importance, None, 1.0).to_string().contains("needs a pdf"));
    assert_eq!(
        err(Estimator::Midpoint, Some(Warp::Cosine(Cosine)), 1.0),
        MethodError::RuleTakesNoPdf("midpoint")
    );
    assert!(err(Estimator::Midpoint, Some(Warp::Cosine(Cosine)), 1.0).to_string().contains("takes no pdf"));
    assert!(
        err(Estimator::Importance, Some(Warp::Sphere(Sphere)), 1.0).to_string().contains("needs a 1D warp")
    );
    assert_eq!(err(Estimator::Importance, Some(Warp::Cosine(Cosine)), 0.0), MethodError::PdfScale(0.0));
    assert!(err(Estimator::Importance, Some(Warp::Cosine(Cosine)), 0.0).to_string().contains("> 0"));
    let hemi = Method::new(Integrand::ConstantSky, Estimator::Trapezoid, None, Sampler::Independent, 1.0);
    assert!(hemi.unwrap_err().to_string().contains("not the hemisphere"));
    assert_eq!(Integrand::from_name("product-cos", Some(9)), Err(IntegrandError::Dimensions(9)));
    assert!(Integrand::from_name("product-cos", Some(9)).unwrap_err().to_string().contains("1 to 8"));
    assert!(Integrand::from_name("gauss", None).unwrap_err().to_string().contains("valid integrands"));
}

/// The shape the integration kernel's speed rests on, read from naga's IR of the kernels
/// warpscope generates (its rate against a bare loop is `warpscope bench`'s, a ratio in one
/// run): each invocation sums its points in registers and stores its partial once, after
/// its loop (llvmpipe blends every store inside a loop with the lanes' mask); the uniforms
/// are read before the loop, not in it nor in what it calls (llvmpipe reads a uniform inside
/// a loop once per lane); a trip
/// of the loop takes four points as one chain, each with its own call of `point_value`.
#[test]
fn the_integration_kernel_stores_its_sums_once_an_invocation() {
    use warpscope::integrate::kernel::integrate_kernel_source;
    let uniform = |i: Integrand, s| method(&i, Estimator::Uniform, None, s);
    let linear = Warp::Linear(Linear { a: 0.0, b: 1.0, normalized: true });
    for m in [
        uniform(Integrand::QuarterCircle, Sampler::Independent),
        uniform(Integrand::QuarterCircle, Sampler::Sobol),
        uniform(Integrand::ProductCos { dim: 6 }, Sampler::Halton),
        method(&Integrand::Linear, Estimator::Importance, Some(linear), Sampler::Stratified),
        method(
            &Integrand::ConstantSky,
            Estimator::Importance,
            Some(Warp::CosineHemisphere(CosineHemisphere)),
            Sampler::Independent,
        ),
    ] {
        let source = integrate_kernel_source(&m).expect("a kernel");
        let module = naga::front::wgsl::parse_str(&source).expect("the kernel parses");
        let global = |name: &str| {
            module.global_variables.iter().find(|(_, g)| g.name.as_deref() == Some(name)).expect(name).0
        };
        let (partials, params) = (global("partials"), global("params"));
        let point_value = module
            .functions
            .iter()
            .find(|(_, f)| f.name.as_deref() == Some("point_value"))
            .expect("point_value")
            .0;
        let main = &module.entry_points.iter().find(|e| e.name == "main").expect("main").function;
        let mut seen = Seen::default();
        walk(&module, &main.body, main, 0, &Targets { partials, params, point_value }, &mut seen);
        let label = m.label();
        assert_eq!(seen.stores_outside_loops, 1, "{label}: stores of the partial outside the loop");
        assert_eq!(seen.stores_in_loops, 0, "{label}: stores of the partial inside the loop");
        assert_eq!(seen.uniform_loads_in_loops, 0, "{label}: loads of params inside the loop");
        // Four points a trip in one chain, and the one-point trip beside it.
        assert_eq!(seen.point_calls_in_loops, 5, "{label}: point_value calls inside the loop");
        // Nothing else writes the partials: no function stores to them.
        for (_, f) in module.functions.iter() {
            let mut other = Seen::default();
            walk(&module, &f.body, f, 0, &Targets { partials, params, point_value }, &mut other);
            assert_eq!(
                other.stores_outside_loops + other.stores_in_loops,
                0,
                "{label}: {:?} stores the partials",
                f.name
            );
        }
    }
}

/// The globals and the function the kernel's shape is counted by.
struct Targets {
    partials: naga::Handle<naga::GlobalVariable>,
    params: naga::Handle<naga::GlobalVariable>,
    point_value: naga::Handle<naga::Function>,
}

/// What a walk of a function's statements counted.
#[derive(Default, Debug)]
struct Seen {
    stores_outside_loops: usize,
    stores_in_loops: usize,
    uniform_loads_in_loops: usize,
    point_calls_in_loops: usize,
}

/// The global variable a pointer expression is into, if any (through its accesses).
fn root(
    f: &naga::Function,
    mut e: naga::Handle<naga::Expression>,
) -> Option<naga::Handle<naga::GlobalVariable>> {
    loop {
        match f.expressions[e] {
            naga::Expression::Access { base, .. } | naga::Expression::AccessIndex { base, .. } => e = base,
            naga::Expression::GlobalVariable(g) => return Some(g),
            _ => return None,
        }
    }
}

/// Counts, in `block` of `f` at loop depth `depth`, the stores to the partials, the loads of
/// the uniforms and the calls of `point_value`; a function called inside a loop is walked as
/// inside it (WGSL has no recursion, so the walk ends).
fn walk(
    module: &naga::Module,
    block: &naga::Block,
    f: &naga::Function,
    depth: usize,
    t: &Targets,
    seen: &mut Seen,
) {
    use naga::Statement as S;
    for statement in block.iter() {
        match statement {
            S::Store { pointer, .. } if root(f, *pointer) == Some(t.partials) => {
                if depth == 0 {
                    seen.stores_outside_loops += 1
                } else {
                    seen.stores_in_loops += 1
                }
            }
            S::Emit(range) if depth > 0 => {
                for e in range.clone() {
                    if let naga::Expression::Load { pointer } = f.expressions[e] {
                        seen.uniform_loads_in_loops += usize::from(root(f, pointer) == Some(t.params));
                    }
                }
            }
            S::Call { function, .. } if depth > 0 => {
                seen.point_calls_in_loops += usize::from(*function == t.point_value);
                let callee = &module.functions[*function];
                walk(module, &callee.body, callee, depth, t, seen);
            }
            S::Block(b) => walk(module, b, f, depth, t, seen),
            S::If { accept, reject, .. } => {
                walk(module, accept, f, depth, t, seen);
                walk(module, reject, f, depth, t, seen);
            }
            S::Switch { cases, .. } => cases.iter().for_each(|c| walk(module, &c.body, f, depth, t, seen)),
            S::Loop { body, continuing, .. } => {
                walk(module, body, f, depth + 1, t, seen);
                walk(module, continuing, f, depth + 1, t, seen);
            }
            _ => {}
        }
    }
}

/// The lecture's key mistake: X drawn from p but averaged as Vol(D)/N sum f(X_i), as if
/// uniform, converges to E_p[f], not the integral. For f = x on [0,1] and p = 2x that is
/// the integral of 2x^2, 2/3, against 1/2: within 4 sigma of 2/3 and far from 1/2, in
/// both the interval and the hemisphere's (the constant sky: E_p[L cos] with cosine-weighted
/// directions is 2 pi times E[cos theta] = 2/3, so 2 pi (2/3) against pi).
#[test]
fn the_naive_estimator_converges_to_the_mean_of_f_under_p_not_the_integral() {
    let Some(gpu) = gpu() else { return };
    for (integrand, pdf, wrong) in [
        (Integrand::Linear, Warp::Linear(Linear { a: 0.0, b: 1.0, normalized: true }), 2.0 / 3.0),
        (Integrand::ConstantSky, Warp::CosineHemisphere(CosineHemisphere), 4.0 * std::f64::consts::PI / 3.0),
    ] {
        let m = method(&integrand, Estimator::Naive, Some(pdf), Sampler::Independent);
        let r = run(gpu, &m, 1 << 20, 9);
        assert!(
            (r.estimate - wrong).abs() < 4.0 * r.standard_error,
            "{}: {} against E_p[f] = {wrong} (se {})",
            r.method,
            r.estimate,
            r.standard_error
        );
        assert!((r.estimate - r.reference).abs() > 100.0 * r.standard_error, "{}: unbiased?", r.method);
    }
}
