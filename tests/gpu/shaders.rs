//! Every shader file validates with naga once its imports are resolved (with the
//! per-scene generated functions where a kernel needs them), for every warp and sampler.

use warpscope::check::default_cases;
use warpscope::gpu::compose::{canonical_point_fn, sweep_kernel_source, validate};
use warpscope::gpu::sampling::SampleKernel;
use warpscope::integrate::integrands::Integrand;
use warpscope::integrate::method::{Estimator, Method};
use warpscope::sampling::Sampler;
use warpscope::sampling::sobol::sobol_matrices_wgsl;
use warpscope::shaders::{FILES, NEEDS_GENERATED, resolve_imports};
use warpscope::warp::{CosineHemisphere, Linear, Sphere, Tabulated};

#[test]
fn every_shader_file_validates() {
    let warp = &default_cases()[2].warp;
    let mut failures = Vec::new();
    for file in FILES {
        let name = &file.name;
        let mut source = resolve_imports(name).expect("imports resolve");
        if *name == "integrate" {
            // The integration kernel calls the point_value its method generates.
            let method =
                Method::new(Integrand::QuarterCircle, Estimator::Uniform, None, Sampler::Sobol, 1.0).unwrap();
            source += &method.wgsl();
        } else if *name == "evaluate" {
            // The evaluation kernel calls the wrapper of a typed snippet.
            let snippet = warpscope::snippet::Snippet::new(
                warpscope::snippet::Role::Density,
                "fn f(x: f32) -> f32 { var s = 0.0; for (var i = 0; i < 4; i++) { s += x; } return s; }",
            )
            .unwrap();
            source += &snippet.wgsl("user_fn");
        } else if *name == "stability" {
            // The ladder's kernel evaluates one generated form.
            source = warpscope::gpu::forms::form_kernel_source("form_neg_log(u)", None).unwrap();
        } else if NEEDS_GENERATED.contains(name) {
            // Kernels call the functions generated per scene; give them one warp's.
            source = warpscope::shaders::resolve_imports_with(name, &warp.wgsl_imports())
                .expect("imports resolve");
            source += &warp.wgsl_warp_fn();
            if *name == "sample" {
                source += &canonical_point_fn(Sampler::Independent, 1);
                source += warpscope::gpu::sampling::SampleLayout::Plane.wgsl();
            }
        }
        if let Err(e) = validate(name, &source) {
            failures.push(e.to_string());
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn every_warp_and_sampler_composes_into_a_valid_kernel() {
    let mut failures = Vec::new();
    for case in default_cases() {
        for sampler in Sampler::ALL {
            let source = SampleKernel::full(&case.warp, sampler).source().expect("composes");
            if let Err(e) = validate(&case.label, &source) {
                failures.push(format!("{} / {}: {e}", case.label, sampler.name()));
            }
        }
        if case.warp.is_1d() {
            let source = sweep_kernel_source(&case.warp).expect("composes");
            if let Err(e) = validate(&case.label, &source) {
                failures.push(format!("sweep {}: {e}", case.label));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn a_broken_shader_is_reported_with_its_line() {
    let source = "fn f() -> f32 {\n    return 1.0 +;\n}\n";
    let syntax = validate("broken.wgsl", source).unwrap_err().to_string();
    assert!(syntax.contains("broken.wgsl:2:"), "no line and column in: {syntax}");
    let source = "fn f() -> f32 {\n    return 1u;\n}\n";
    let types = validate("typed.wgsl", source).unwrap_err().to_string();
    assert!(types.contains("typed.wgsl:1:1") && types.contains("does not match"), "{types}");
}

#[test]
fn halton_digits_wgsl_is_generated_from_the_table() {
    assert_eq!(
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/shaders/lib/halton_digits.wgsl"))
            .expect("the generated file exists"),
        warpscope::sampling::halton::halton_digits_wgsl(),
        "regenerate with: cargo run --release -- list --halton-wgsl > shaders/lib/halton_digits.wgsl"
    );
}

#[test]
fn sobol_matrices_wgsl_is_generated_from_the_table() {
    let on_disk =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/shaders/lib/sobol_matrices.wgsl"))
            .expect("readable");
    assert_eq!(
        on_disk,
        sobol_matrices_wgsl(),
        "regenerate with: cargo run --release -- list --sobol-wgsl > shaders/lib/sobol_matrices.wgsl"
    );
}

/// Every sampler's and every rule's kernel on a cube that reads its dimension.
fn any_dimension_methods() -> Vec<Method> {
    let cube = Integrand::ProductCos { dim: 5 };
    let samplers = Sampler::ALL.map(|s| Method::new(cube.clone(), Estimator::Uniform, None, s, 1.0).unwrap());
    let rules = [Estimator::Left, Estimator::Midpoint, Estimator::Trapezoid]
        .map(|e| Method::new(cube.clone(), e, None, Sampler::Independent, 1.0).unwrap());
    samplers.into_iter().chain(rules).collect()
}

#[test]
fn every_integration_method_composes_into_a_valid_kernel() {
    use warpscope::integrate::kernel::{integrate_kernel_source, integrate_kernel_source_for};
    use warpscope::integrate::method::CubeDimension;
    use warpscope::warp::Warp;
    let mut failures = Vec::new();
    let mut count = 0;
    for integrand in Integrand::NAMED {
        let pdfs: Vec<Option<Warp>> = match integrand.domain() {
            warpscope::integrate::integrands::IntegrationDomain::Hemisphere => {
                vec![Some(Warp::CosineHemisphere(CosineHemisphere)), Some(Warp::Sphere(Sphere))]
            }
            warpscope::integrate::integrands::IntegrationDomain::Interval { .. } => {
                vec![
                    Some(Warp::Linear(Linear { a: 0.0, b: 1.0, normalized: true })),
                    Some(Warp::Tabulated(Tabulated {
                        density: warpscope::warp::Density::Builtin(warpscope::warp::Function::Cos),
                        a: 0.0,
                        b: 1.5,
                        bins: 64,
                    })),
                ]
            }
            _ => vec![],
        };
        let mut methods = Vec::new();
        for e in [Estimator::Uniform, Estimator::Left, Estimator::Midpoint, Estimator::Trapezoid] {
            methods.extend(Method::new(integrand.clone(), e, None, Sampler::Halton, 1.0).ok());
        }
        for pdf in pdfs {
            methods
                .extend(Method::new(integrand.clone(), Estimator::Importance, pdf, Sampler::Sobol, 2.0).ok());
        }
        for method in methods {
            count += 1;
            let source = integrate_kernel_source(&method).expect("composes");
            if let Err(e) = validate(&method.label(), &source) {
                failures.push(format!("{} / {}: {e}", integrand.name(), method.label()));
            }
        }
    }
    for method in any_dimension_methods() {
        count += 1;
        let source = integrate_kernel_source_for(&method, CubeDimension::Parameter).expect("composes");
        if let Err(e) = validate(&method.label(), &source) {
            failures.push(format!("{}, for any dimension: {e}", method.label()));
        }
    }
    assert!(count > 50, "only {count} methods composed");
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn snippets_may_not_reuse_any_name_a_kernel_composed_per_scene_defines() {
    use warpscope::integrate::kernel::integrate_kernel_source;
    let warp = &default_cases()[2].warp;
    let method =
        Method::new(Integrand::QuarterCircle, Estimator::Uniform, None, Sampler::Sobol, 1.0).unwrap();
    let sources = vec![
        SampleKernel::full(warp, Sampler::Halton).source().unwrap(),
        sweep_kernel_source(warp).unwrap(),
        integrate_kernel_source(&method).unwrap(),
        resolve_imports("evaluate").unwrap() + "fn user_fn(x: f32) -> vec2<f32> { return vec2<f32>(x); }\n",
        warpscope::gpu::forms::form_kernel_source("form_neg_log(u)", None).unwrap(),
    ];
    let reserved = warpscope::shaders::global_names();
    let mut missing = Vec::new();
    for source in sources {
        let module = naga::front::wgsl::parse_str(&source).expect("composed kernels parse");
        let names = module.functions.iter().filter_map(|(_, f)| f.name.clone());
        let names = names.chain(module.global_variables.iter().filter_map(|(_, g)| g.name.clone()));
        let names = names.chain(module.constants.iter().filter_map(|(_, c)| c.name.clone()));
        let names = names.chain(module.types.iter().filter_map(|(_, t)| t.name.clone()));
        let names = names.chain(module.entry_points.iter().map(|e| e.name.clone()));
        missing.extend(names.filter(|n| !reserved.contains(n) && !n.starts_with("__")));
    }
    missing.sort();
    missing.dedup();
    assert!(missing.is_empty(), "names a snippet could redefine: {missing:?}");
}

/// Why `source` does not translate to Metal's and Direct3D's shading languages, as wgpu's
/// metal and dx12 backends translate it (naga's MSL and HLSL writers, every entry point).
fn untranslatable(name: &str, source: &str) -> Vec<String> {
    let module = match validate(name, source) {
        Ok(m) => m,
        Err(e) => return vec![format!("{name}: {e}")],
    };
    let info = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    )
    .validate(&module)
    .expect("validated above");
    // Pipeline constants take their defaults, as a backend resolves them before writing.
    let constants = naga::back::PipelineConstants::default();
    let (module, info) =
        match naga::back::pipeline_constants::process_overrides(&module, &info, None, &constants) {
            Ok(resolved) => resolved,
            Err(e) => return vec![format!("{name}: its pipeline constants: {e}")],
        };
    let mut problems = Vec::new();
    // MSL 2.3, what macOS 11 (the first on Apple silicon) gives wgpu's metal backend; 2.1
    // (macOS 10.14) is the least for `reverseBits`, which the samplers use.
    let msl = naga::back::msl::Options { lang_version: (2, 3), ..Default::default() };
    if let Err(e) =
        naga::back::msl::write_string(&module, &info, &msl, &naga::back::msl::PipelineOptions::default())
    {
        problems.push(format!("{name} as MSL: {e}"));
    }
    let mut hlsl = String::new();
    let options = naga::back::hlsl::Options::default();
    let pipeline = naga::back::hlsl::PipelineOptions::default();
    if let Err(e) = naga::back::hlsl::Writer::new(&mut hlsl, &options, &pipeline).write(&module, &info, None)
    {
        problems.push(format!("{name} as HLSL: {e}"));
    }
    problems
}

/// Every kernel warpscope builds, composed as a scene composes it (every warp with every
/// sampler, the sweep, every integration method's kind, the views' and the figures'
/// kernels), translates to MSL and HLSL: what a Mac's and a Windows machine's backends
/// compile. Linux runs it through SPIR-V, and the browser takes the WGSL itself.
#[test]
fn every_kernel_translates_for_metal_and_direct3d() {
    use warpscope::integrate::kernel::{integrate_kernel_source, integrate_kernel_source_for};
    use warpscope::integrate::method::CubeDimension;
    let mut sources: Vec<(String, String)> = Vec::new();
    for case in default_cases() {
        for sampler in Sampler::ALL {
            let source = SampleKernel::full(&case.warp, sampler).source().expect("composes");
            sources.push((format!("sample {} / {}", case.label, sampler.name()), source));
        }
        if case.warp.is_1d() {
            sources
                .push((format!("sweep {}", case.label), sweep_kernel_source(&case.warp).expect("composes")));
        }
    }
    for e in [Estimator::Uniform, Estimator::Midpoint, Estimator::Trapezoid] {
        let method = Method::new(Integrand::QuarterCircle, e, None, Sampler::Sobol, 1.0).unwrap();
        sources.push((method.label(), integrate_kernel_source(&method).unwrap()));
    }
    for method in any_dimension_methods() {
        let source = integrate_kernel_source_for(&method, CubeDimension::Parameter).unwrap();
        sources.push((format!("{}, for any dimension", method.label()), source));
    }
    let importance = Method::new(
        Integrand::HemisphereSun,
        Estimator::Importance,
        Some(warpscope::warp::Warp::CosineHemisphere(CosineHemisphere)),
        Sampler::Halton,
        1.0,
    )
    .unwrap();
    sources.push((importance.label(), integrate_kernel_source(&importance).unwrap()));
    sources.push((
        "stability".into(),
        warpscope::gpu::forms::form_kernel_source("exponential_sample(u, 1.0)", None).unwrap(),
    ));
    // A typed snippet's evaluation kernel.
    let snippet = warpscope::snippet::Snippet::new(
        warpscope::snippet::Role::Density,
        "fn f(x: f32) -> f32 { var s = 0.0; for (var i = 0; i < 4; i++) { s += x; } return s; }",
    )
    .unwrap();
    sources.push(("evaluate".into(), resolve_imports("evaluate").unwrap() + &snippet.wgsl("user_fn")));
    for file in FILES.iter().filter(|f| f.kind == warpscope::shaders::ShaderKind::Kernel) {
        if !NEEDS_GENERATED.contains(&file.name) {
            sources.push((file.name.to_string(), resolve_imports(file.name).unwrap()));
        }
    }
    assert!(sources.len() > 60, "{} kernels", sources.len());
    let problems: Vec<String> =
        sources.iter().flat_map(|(name, source)| untranslatable(name, source)).collect();
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}
