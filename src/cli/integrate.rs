//! `warpscope integrate`: one Monte Carlo or quadrature estimate with its error model and diagnostics.

use super::eta::{LONG_SECONDS, human_duration};
use super::{integration_of, integration_scene, parse_count, parse_range, progress, read_snippet};
use crate::gpu::Gpu;
use crate::integrate::integrands::Integrand;
use crate::integrate::method::{Estimator, Method};
use crate::sampling::Sampler;
use crate::warp::{Warp, distribution_specs};
use anyhow::{Context, bail};
use std::process::ExitCode;

#[derive(clap::Args)]
pub(super) struct IntegrateArgs {
    /// Integrand (see `warpscope list`).
    #[arg(long, required_unless_present_any = ["scene", "expr"], conflicts_with_all = ["expr", "range"])]
    integrand: Option<String>,
    /// Your own integrand as WGSL, `fn f(x: f32) -> f32 { ... }` (or @FILE).
    #[arg(long, value_name = "WGSL", requires = "range", conflicts_with = "scene")]
    expr: Option<String>,
    /// The range of --expr as A,B.
    #[arg(long, value_name = "A,B", allow_hyphen_values = true, value_parser = parse_range, requires = "expr")]
    range: Option<(f64, f64)>,
    /// The exact value of the integral of --expr, if you know it (else quadrature is the reference).
    #[arg(long, requires = "expr", allow_hyphen_values = true)]
    exact: Option<f64>,
    /// Integrate every method of a scene's [integrate] section instead.
    #[arg(long, conflicts_with_all = ["integrand", "pdf"])]
    scene: Option<String>,
    /// Dimension of product-cos.
    #[arg(long, conflicts_with = "scene")]
    dim: Option<u32>,
    #[arg(long, value_enum, default_value = "uniform", conflicts_with = "scene")]
    estimator: Estimator,
    /// The pdf importance sampling draws from: any 1D warp for intervals, a direction warp
    /// (hemisphere, cosine-hemisphere, sphere) for the hemisphere.
    #[arg(long)]
    pdf: Option<String>,
    /// Parameter of the pdf as name=value (repeatable).
    #[arg(long = "param", short = 'p', value_name = "NAME=VALUE", conflicts_with = "scene")]
    params: Vec<String>,
    /// Divide by this multiple of the pdf: the unnormalised-pdf mistake, on purpose.
    #[arg(long, default_value_t = 1.0, conflicts_with = "scene")]
    pdf_scale: f64,
    #[arg(long, value_enum, default_value = "independent", conflicts_with = "scene")]
    sampler: Sampler,
    /// Independent randomisations for samplers whose points are not independent
    /// (stratified, latin-hypercube, halton, sobol): the error bar is their spread.
    #[arg(long, default_value_t = crate::integrate::kernel::DEFAULT_REPLICATES)]
    replicates: u32,
    /// Samples (quadrature: about this many grid points). Accepts 1e8. A scene names its own.
    #[arg(long, short = 'n', alias = "n", default_value = "1000000", value_parser = parse_count, conflicts_with = "scene")]
    samples: u64,
    #[arg(long, default_value_t = 0, allow_negative_numbers = true)]
    seed: u32,
    /// Samples per GPU batch.
    #[arg(long, default_value = "16777216", value_parser = parse_count)]
    batch: u64,
    /// Print the result as JSON.
    #[arg(long)]
    json: bool,
}

pub(super) fn print_result(r: &crate::integrate::IntegrationResult, formula: &str) {
    use crate::integrate::estimate::ErrorModel;
    println!("integrand      {} = {}", r.integrand, formula);
    println!("method         {}", r.method);
    for note in &r.notes {
        println!("points         {note}");
    }
    println!("estimate       {:.10}", r.estimate);
    println!("error model    {}", r.error_model.describe());
    println!("std error      {:.3e}", r.standard_error);
    println!("95% interval   [{:.10}, {:.10}]", r.interval_95[0], r.interval_95[1]);
    if matches!(r.error_model, ErrorModel::Replicates { .. }) {
        println!(
            "s / sqrt(N)    {:.3e} (the independent-sample formula, which these points do not obey)",
            r.independent_formula_error
        );
    }
    println!("reference      {:.10}", r.reference);
    println!("error          {:.3e} absolute, {:.3e} relative", r.absolute_error, r.relative_error);
    println!("samples        {} in {:.3} s ({:.3e} samples/s)", r.samples, r.seconds, r.samples_per_second);
    let d = &r.diagnostics;
    if let Some(inv) = d.mean_inverse_pdf {
        println!("E[1/p] in D    {inv:.6} (Vol(D) = {:.6})", d.domain_volume);
    }
    println!("largest weight {:.3e} of the sum", d.max_weight_share);
    if let Some(alpha) = d.tail_index {
        println!("tail index     {alpha:.2} (Hill, on block maxima; <= 2: infinite variance)");
    }
    if let Some(bm) = d.batch_means_error {
        println!("batch means    std error {bm:.3e}");
    }
    println!("NaN/Inf, p=0   {}, {}", d.nonfinite_weights, d.zero_pdf_samples);
    for w in &d.warnings {
        println!("warning: {w}");
    }
}

/// The most dispatches one integration may take: each costs a submission and a readback,
/// so past this the run is overhead, not samples.
pub const MAX_BATCHES: u64 = 1 << 16;

/// Refuses a batch so small that N samples would take more than [`MAX_BATCHES`] dispatches.
pub(super) fn check_batch(batch: u64, samples: u64) -> anyhow::Result<()> {
    let least = samples.div_ceil(MAX_BATCHES).max(1);
    if batch < least {
        bail!(
            "--batch {batch}: {samples} samples would take {} dispatches, at most {MAX_BATCHES} are sensible: use --batch {least} or more (the default is 16777216)",
            samples.div_ceil(batch.max(1))
        );
    }
    Ok(())
}

/// Times a pilot of the plan's kernel and, when all of it would take more than
/// [`LONG_SECONDS`], says on stderr about how long: whether it did.
pub(super) fn say_how_long(
    gpu: &Gpu,
    pipeline: &std::sync::Arc<crate::integrate::kernel::IntegrationPipeline>,
    plan: &crate::integrate::kernel::Plan,
    seed: u32,
) -> anyhow::Result<bool> {
    const PILOT: u64 = 1 << 24;
    if plan.total <= 4 * PILOT {
        return Ok(false);
    }
    let pilot = crate::integrate::kernel::Plan::new(&pipeline.method, PILOT, plan.replicates);
    let start = web_time::Instant::now();
    crate::integrate::integrate_planned(gpu, pipeline, pilot, seed, PILOT, |_, _| {})?;
    let rate = PILOT as f64 / start.elapsed().as_secs_f64().max(1e-9);
    let seconds = plan.total as f64 / rate;
    if seconds <= LONG_SECONDS {
        return Ok(false);
    }
    eprintln!(
        "{} samples at about {rate:.2e} samples/s on {}: about {} (Ctrl-C stops it)",
        plan.total,
        gpu.describe(),
        human_duration(seconds)
    );
    Ok(true)
}

/// Refuses a replicate count outside 2 to the most the kernel takes.
pub(super) fn check_replicates(replicates: u32) -> anyhow::Result<()> {
    let max = crate::integrate::kernel::MAX_REPLICATES;
    if !(2..=max).contains(&replicates) {
        bail!("--replicates must be from 2 to {max}");
    }
    Ok(())
}

pub(super) fn integrate(args: IntegrateArgs) -> anyhow::Result<ExitCode> {
    if let Some(scene) = &args.scene {
        check_replicates(args.replicates)?;
        let scene = integration_scene(scene)?;
        let gpu = Gpu::new()?;
        let (_, spec) = integration_of(&gpu, scene)?;
        check_batch(args.batch, spec.samples)?;
        let mut results = Vec::new();
        for method in &spec.methods {
            let pipeline =
                std::sync::Arc::new(crate::integrate::kernel::IntegrationPipeline::new(&gpu, method)?);
            let plan = crate::integrate::kernel::Plan::new(method, spec.samples, args.replicates);
            let r =
                crate::integrate::integrate_planned(&gpu, &pipeline, plan, args.seed, args.batch, |_, _| {})?;
            if !args.json {
                print_result(&r, &spec.integrand.formula());
                println!();
            }
            results.push(r);
        }
        if args.json {
            println!("{}", serde_json::to_string_pretty(&results)?);
        }
        for r in &results {
            finite_result(r)?;
        }
        return Ok(ExitCode::SUCCESS);
    }
    let integrand = match &args.expr {
        Some(expr) => {
            let (a, b) = args.range.context("--expr needs --range A,B")?;
            let typed = crate::typed::TypedIntegrand::declare(&read_snippet(expr)?, a, b, args.exact)
                .context("--expr, --range, --exact")?;
            Integrand::Typed(std::sync::Arc::new(typed))
        }
        None => {
            let name = args.integrand.as_deref().context("name an --integrand, an --expr or a --scene")?;
            Integrand::from_name(name, args.dim).map_err(|e| match e {
                crate::integrate::integrands::IntegrandError::Dimensions(d) => anyhow::anyhow!(
                    "--dim {d}: product-cos takes 1 to {} dimensions",
                    crate::integrate::integrands::MAX_DIM
                ),
                crate::integrate::integrands::IntegrandError::NotDimensioned(_) => {
                    anyhow::anyhow!("--dim applies to product-cos, not {name}")
                }
                e => anyhow::anyhow!("--integrand: {e}"),
            })?
        }
    };
    let pdf = match &args.pdf {
        Some(name) => Some(Warp::from_cli(name, &with_integrand_range(name, &args.params, &integrand))?),
        None if !args.params.is_empty() => {
            bail!("--param sets the parameters of --pdf, and no --pdf is given")
        }
        None => None,
    };
    let method = Method::new(integrand.clone(), args.estimator, pdf, args.sampler, args.pdf_scale)
        .map_err(|e| anyhow::anyhow!("{e} (--estimator, --pdf NAME, --pdf-scale, --sampler)"))?;
    if args.samples < 2 {
        bail!("--samples must be at least 2");
    }
    if args.samples > args.sampler.max_count() && !args.estimator.is_quadrature() {
        bail!(
            "the {} sampler indexes 32-bit: --samples must be at most {}",
            args.sampler.name(),
            args.sampler.max_count()
        );
    }
    check_batch(args.batch, args.samples)?;
    check_replicates(args.replicates)?;
    let gpu = Gpu::new()?;
    let method = gpu.block_on(method.realised(&gpu)).context("--expr, --range, --exact, --pdf")?;
    if let Integrand::Typed(t) = &method.integrand {
        eprintln!("{}", t.reference_note());
    }
    let pipeline = std::sync::Arc::new(crate::integrate::kernel::IntegrationPipeline::new(&gpu, &method)?);
    let plan = crate::integrate::kernel::Plan::new(&method, args.samples, args.replicates);
    // Long work says how long before it starts, with --json too, and shows its progress
    // on a terminal.
    let long = say_how_long(&gpu, &pipeline, &plan, args.seed)?;
    let bar = (long || (!args.json && plan.total >= 1 << 28)).then(|| progress(plan.total, "samples"));
    let r =
        crate::integrate::integrate_planned(&gpu, &pipeline, plan, args.seed, args.batch, |done, total| {
            if let Some(bar) = &bar {
                bar.set_length(total);
                bar.set_position(done);
            }
        })?;
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&r)?);
    } else {
        print_result(&r, &integrand.formula());
    }
    finite_result(&r)?;
    Ok(ExitCode::SUCCESS)
}

/// An estimate or error bar that f32 could not hold is a failure, not a result.
pub(super) fn finite_result(r: &crate::integrate::IntegrationResult) -> anyhow::Result<()> {
    if !(r.estimate.is_finite() && r.standard_error.is_finite()) {
        bail!(
            "{}: the estimate ({}) or its standard error ({}) is not finite: f/p or its square overflowed f32 on the GPU; shrink the range (--range) or the pdf scale (--pdf-scale)",
            r.method,
            r.estimate,
            r.standard_error
        );
    }
    if r.estimate == 0.0
        && r.standard_error == 0.0
        && r.reference != 0.0
        && r.error_model != crate::integrate::estimate::ErrorModel::Deterministic
    {
        bail!(
            "{}: every sample was 0 for an integral of {}: f/p underflowed f32 on the GPU, or the pdf misses f",
            r.method,
            r.reference
        );
    }
    Ok(())
}

/// A pdf with a range (a, b) that the user left unset takes the integrand's interval.
pub(super) fn with_integrand_range(
    distribution: &str,
    params: &[String],
    integrand: &Integrand,
) -> Vec<String> {
    let mut params = params.to_vec();
    let crate::integrate::integrands::IntegrationDomain::Interval { a, b } = integrand.domain() else {
        return params;
    };
    let specs = distribution_specs();
    let Some((_, _, spec)) = specs.iter().find(|(n, _, _)| *n == distribution) else { return params };
    let unset = |name: &str| !params.iter().any(|p| p.split('=').next().map(str::trim) == Some(name));
    if spec.iter().any(|p| p.name == "range") && unset("range") {
        params.push(format!("range=[{a:?},{b:?}]"));
    } else if spec.iter().any(|p| p.name == "a") && unset("a") && unset("b") {
        params.push(format!("a={a:?}"));
        params.push(format!("b={b:?}"));
    }
    params
}
